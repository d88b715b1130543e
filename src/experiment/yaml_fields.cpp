#include "yaml_fields.hpp"

#include <algorithm>
#include <fstream>

#include "twip/errors.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::yaml_fields {
namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

Field Field::child(const std::string& key) const {
  return Field{node[key], path.empty() ? key : path + "." + key, file};
}
Field Field::item(size_t index) const {
  return Field{node[index], path + "[" + std::to_string(index) + "]", file};
}
bool Field::has(const std::string& key) const { return node.IsMap() && node[key].IsDefined(); }

std::string Field::text() const {
  if (!node.IsDefined()) return "<missing>";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  std::string s = out.c_str();
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

void Field::fail(const std::string& problem) const {
  throw input_error(file, path.empty() ? "<top level>" : path, text(), problem);
}

void Field::require_map() const {
  if (!node.IsDefined()) fail("required mapping is missing");
  if (!node.IsMap()) fail("expected a mapping of keys");
}
void Field::require_sequence() const {
  if (!node.IsDefined()) fail("required list is missing");
  if (!node.IsSequence()) fail("expected a list");
}

void Field::only_keys(const std::set<std::string>& allowed) const {
  require_map();
  for (const auto& entry : node) {
    // as<std::string>() would throw YAML::BadConversion for a list or mapping as key.
    if (!entry.first.IsScalar())
      Field{entry.first, path, file}.fail("expected a plain name as key, not a list or mapping");
    const std::string key = entry.first.Scalar();
    if (allowed.count(key)) continue;
    std::string best;
    size_t best_distance = 1000;
    for (const std::string& a : allowed)
      if (edit_distance(key, a) < best_distance) best = a, best_distance = edit_distance(key, a);
    const Field unknown{entry.second, path.empty() ? key : path + "." + key, file};
    unknown.fail(best_distance <= std::max<size_t>(2, key.size() / 3)
                     ? "unknown key; did you mean " + best + "?"
                     : "unknown key");
  }
}

double Field::number() const {
  if (!node.IsDefined()) fail("required number is missing");
  if (!node.IsScalar()) fail("expected a number");
  return parse_number(node.Scalar(), file, path);
}
double Field::number_or(const std::string& key, double fallback) const {
  return has(key) ? child(key).number() : fallback;
}
std::string Field::string() const {
  if (!node.IsDefined()) fail("required value is missing");
  if (!node.IsScalar()) fail("expected a string");
  return node.Scalar();
}
std::string Field::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? child(key).string() : fallback;
}
bool Field::boolean() const {
  const std::string s = string();
  if (s == "true") return true;
  if (s == "false") return false;
  fail("expected true or false");
}
std::vector<double> Field::numbers() const {
  require_sequence();
  std::vector<double> values;
  for (size_t i = 0; i < node.size(); ++i) values.push_back(item(i).number());
  return values;
}

Field load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw input_error(path, "file", path, "cannot open file");
  try {
    YAML::Node root = YAML::Load(in);
    if (!root.IsDefined() || root.IsNull()) throw input_error(path, "file", path, "file is empty");
    return Field{root, "", path};
  } catch (const YAML::Exception& e) {
    throw input_error(path, "yaml", "line " + std::to_string(e.mark.line + 1), e.msg);
  }
}

}  // namespace twip::yaml_fields
