/// @file The strict YAML reader (see twip/io/strict_yaml.hpp).
#include "twip/io/strict_yaml.hpp"

#include <cstdint>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <sstream>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"
#include "twip/io/input_keys.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::yaml {
namespace {

std::string key_text(const YAML::Node& key) {
  return key.IsScalar() ? shorten_for_message(key.Scalar()) : flow_text(key);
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
      check_keys(node[i], item_key_path(path, i), file, budget);
    return;
  }
  if (!node.IsMap()) return;
  SeenKeys seen;
  for (const auto& entry : node) {
    const std::string where = child_key_path(path, key_text(entry.first));
    const int line = entry.first.Mark().line + 1;
    if (!entry.first.IsScalar())
      throw input_error(file, where, "line " + std::to_string(line),
                        "a key must be a plain name, not a list or mapping");
    if (const auto first_line = seen.add(entry.first.Scalar(), line))
      throw input_error(file, where, Field{entry.second, where, file}.text(),
                        duplicated_key_problem(*first_line, line));
    check_keys(entry.second, where, file, budget);
  }
}

/// Counts the documents of a YAML stream through the parser's events only. yaml-cpp 0.7's
/// LoadAll never returns on a ',' where a document should start (the file ",", or "- 1\n,"):
/// its parser yields an empty document without consuming the token, forever, allocating a node
/// each time (found by fuzzing). Here a document that starts where the previous one started is
/// reported as `stuck`.
class DocumentCounter final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (count > 0 && mark.pos == last_start.pos) stuck = true;
    last_start = mark;
    ++count;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& /*mark*/, YAML::anchor_t /*anchor*/) override {}
  void OnAlias(const YAML::Mark& /*mark*/, YAML::anchor_t /*anchor*/) override {}
  void OnScalar(const YAML::Mark& /*mark*/, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                const std::string& /*value*/) override {}
  void OnSequenceStart(const YAML::Mark& /*mark*/, const std::string& /*tag*/,
                       YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& /*mark*/, const std::string& /*tag*/,
                  YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {}
  void OnMapEnd() override {}

  std::size_t count = 0;
  bool stuck = false;
  YAML::Mark last_start = YAML::Mark::null_mark();
};

}  // namespace

std::string flow_text(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return shorten_for_message(out.c_str());
}

std::string written_text(const YAML::Node& node) {
  if (node.IsNull()) return "";
  if (!node.IsScalar()) return flow_text(node);
  const std::string& tag = node.Tag();
  const std::string core = "tag:yaml.org,2002:";
  if (tag == "?") return shorten_for_message(node.Scalar());
  if (tag == "!") return "\"" + shorten_for_message(node.Scalar()) + "\"";
  const std::string shown_tag =
      tag.compare(0, core.size(), core) == 0 ? "!!" + tag.substr(core.size()) : tag;
  return shown_tag + " " + shorten_for_message(node.Scalar());
}

std::string malformed_yaml(const std::string& path, const YAML::Mark& mark, const std::string& why) {
  return path + ": malformed YAML at line " + std::to_string(mark.line + 1) + ", column " +
         std::to_string(mark.column + 1) + ": " + why;
}

std::size_t count_documents(const std::string& text, const std::string& path) {
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  DocumentCounter counter;
  while (parser.HandleNextDocument(counter)) {
    if (counter.stuck)
      throw InputError(malformed_yaml(path, counter.last_start, "unexpected ','"));
  }
  return counter.count;
}

Field Field::child(const std::string& key) const {
  return Field{node[key], child_key_path(path, key), file};
}
Field Field::item(size_t index) const {
  return Field{node[index], item_key_path(path, index), file};
}
bool Field::has(const std::string& key) const { return node.IsMap() && node[key].IsDefined(); }

std::string Field::text() const {
  if (!node.IsDefined()) return "<missing>";
  if (node.IsScalar())
    return shorten_for_message(node.Tag() == "!" ? "\"" + node.Scalar() + "\"" : node.Scalar());
  return flow_text(node);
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
  const std::vector<std::string> known(allowed.begin(), allowed.end());
  for (const auto& entry : node) {
    if (entry.first.IsScalar() && allowed.count(entry.first.Scalar())) continue;
    const std::string key = key_text(entry.first);
    const Field unknown{entry.second, child_key_path(path, key), file};
    unknown.fail(unknown_key_problem(key, known, kExperimentKeyRule));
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
namespace {

/// Byte offset of the first byte that breaks UTF-8 (RFC 3629: no overlong forms, surrogates
/// or code points above U+10FFFF), or npos when `text` is valid. Text read from a file goes
/// into experiment.json and the report, and a JSON writer refuses invalid UTF-8.
std::size_t first_invalid_utf8(const std::string& text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char b = byte(i);
    const std::size_t length = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || i + length > text.size()) return i;
    std::uint32_t code = length == 1 ? b : b & (0x7F >> length);
    for (std::size_t k = 1; k < length; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) return i;
      code = (code << 6) | (byte(i + k) & 0x3F);
    }
    static constexpr std::uint32_t kSmallest[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += length;
  }
  return std::string::npos;
}

}  // namespace

std::string Field::string() const {
  if (!node.IsDefined()) fail("required value is missing");
  if (!node.IsScalar()) fail("expected a string");
  // "?" plain, "!" quoted, !!str: text. Other tags (!!binary, !custom) would be taken as text
  // they are not.
  const std::string& tag = node.Tag();
  if (tag != "?" && tag != "!" && tag != "tag:yaml.org,2002:str")
  {
    const std::string core = "tag:yaml.org,2002:";
    const std::string shown = tag.rfind(core, 0) == 0 ? "!!" + tag.substr(core.size()) : tag;
    fail("expected a plain string (the tag " + shorten_for_message(shown) + " is not supported)");
  }
  const std::size_t bad = first_invalid_utf8(node.Scalar());
  if (bad != std::string::npos)
    fail("not valid UTF-8 text (byte " + std::to_string(bad) + " is not)");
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
  std::size_t documents = 0;
  try {
    root = YAML::Load(text);
    documents = count_documents(text, path);  // Load reads the first and ignores the rest
  } catch (const YAML::DeepRecursion& e) {
    throw input_error(path, "yaml", "line " + std::to_string(e.mark.line + 1),
                      "nested deeper than " + std::to_string(e.depth()) +
                          " levels (the reader's limit); an experiment file is a page of YAML");
  } catch (const YAML::Exception& e) {
    throw input_error(path, "yaml", "line " + std::to_string(e.mark.line + 1),
                      shorten_for_message(e.msg));
  }
  if (documents > 1)
    throw input_error(path, "file", std::to_string(documents) + " YAML documents",
                      "an experiment file is one YAML document (remove each '---' after the first)");
  if (!root.IsDefined() || root.IsNull()) throw input_error(path, "file", path, "file is empty");
  long budget = 1000000;
  check_keys(root, "", path, budget);
  return Field{root, "", path};
}

}  // namespace twip::yaml
