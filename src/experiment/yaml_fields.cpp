#include "yaml_fields.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"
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

std::string key_text(const YAML::Node& key) {
  if (key.IsScalar()) return shorten_for_message(key.Scalar());
  YAML::Emitter out;
  out << YAML::Flow << key;
  return shorten_for_message(out.c_str());
}

/// An experiment is a page of YAML; a bigger file is the wrong file (or /dev/zero).
constexpr InputFileKind kExperimentFile{
    "experiment file", std::size_t{1} << 20,
    "an experiment file is a page of YAML (sweep long lists with range: and count:)"};

/// Refuses keys that are not plain names and keys given twice in one mapping (yaml-cpp keeps
/// both and node[key] silently returns the first), anywhere in the document. `budget` bounds
/// the nodes visited: aliases (*a) can make a small file expand exponentially.
void check_keys(const YAML::Node& node, const std::string& path, const std::string& file,
                long& budget) {
  if (--budget < 0)
    throw input_error(file, path.empty() ? "<top level>" : path, "aliases",
                      "the document expands to more than 1000000 nodes (aliases of aliases?)");
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i)
      check_keys(node[i], path + "[" + std::to_string(i) + "]", file, budget);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> lines;
  for (const auto& entry : node) {
    const std::string key = key_text(entry.first);
    std::string where = path.empty() ? std::string() : path + ".";
    where += key;
    const int line = entry.first.Mark().line + 1;
    if (!entry.first.IsScalar())
      throw input_error(file, where, "line " + std::to_string(line),
                        "a key must be a plain name, not a list or mapping");
    const auto [it, fresh] = lines.emplace(entry.first.Scalar(), line);
    if (!fresh)
      throw input_error(file, where, Field{entry.second, where, file}.text(),
                        "duplicated key (lines " + std::to_string(it->second) + " and " +
                            std::to_string(line) + ")");
    check_keys(entry.second, where, file, budget);
  }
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
  if (node.IsScalar()) return shorten_for_message(node.Tag() == "!" ? "\"" + node.Scalar() + "\"" : node.Scalar());
  YAML::Emitter out;
  out << YAML::Flow << node;
  return shorten_for_message(out.c_str());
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
    const std::string key = key_text(entry.first);
    if (entry.first.IsScalar() && allowed.count(entry.first.Scalar())) continue;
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
  // Tag "!" marks a quoted scalar: YAML says that is a string (as in model files).
  if (node.Tag() != "?") fail("expected a plain number (quoted or tagged values are strings)");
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
long Field::integer(long min, long max) const {
  const double v = number();
  if (v != std::floor(v) || v < static_cast<double>(min) || v > static_cast<double>(max))
    fail("expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<long>(v);
}
std::vector<double> Field::numbers() const {
  require_sequence();
  std::vector<double> values;
  for (size_t i = 0; i < node.size(); ++i) values.push_back(item(i).number());
  return values;
}

Field load_file(const std::string& path) {
  const std::string text = read_input_file(path, kExperimentFile);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw input_error(path, "yaml", "line " + std::to_string(e.mark.line + 1), shorten_for_message(e.msg));
  }
  if (!root.IsDefined() || root.IsNull()) throw input_error(path, "file", path, "file is empty");
  long budget = 1000000;
  check_keys(root, "", path, budget);
  return Field{root, "", path};
}

}  // namespace twip::yaml_fields
