/// @file Reading gain files (twip/io/gain_file.hpp) with the shared key checks.
#include "twip/io/gain_file.hpp"

#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/errors.hpp"
#include "twip/input_file.hpp"
#include "twip/io/input_keys.hpp"

namespace twip {
namespace {

/// A gain file is one line of JSON; a bigger file is the wrong file (or /dev/zero).
constexpr InputFileKind kGainFile{"gain file", std::size_t{1} << 16,
                                  "a gain file is {\"K\": [[6 numbers], [6 numbers]]}"};

/// At most 60 characters of `v` for a message. json::dump() recurses once per nesting level,
/// so dumping a deeply nested file (`[[[[...`, some 10^5 levels) overflows the stack; this
/// shows two levels and elides deeper ones as [...] / {...}.
std::string excerpt(const nlohmann::json& v, int depth = 0) {
  constexpr std::size_t kMax = 60;
  if (!v.is_structured()) return v.dump().substr(0, kMax);
  if (depth >= 2) return v.is_array() ? "[...]" : "{...}";
  std::string s = v.is_array() ? "[" : "{";
  for (auto it = v.begin(); it != v.end() && s.size() < kMax; ++it) {
    if (it != v.begin()) s += ",";
    if (v.is_object()) s += nlohmann::json(it.key()).dump() + ":";
    s += excerpt(*it, depth + 1);
  }
  s += v.is_array() ? "]" : "}";
  return s.substr(0, kMax);
}

/// The first line of a file that is not JSON, at most 40 printable ASCII characters.
std::string opening_excerpt(const std::string& content) {
  if (content.empty()) return "<empty file>";
  std::string start = content.substr(0, content.find('\n'));
  if (start.size() > 40) start = start.substr(0, 37) + "...";
  for (char& c : start)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return start;
}

/// The whole text as JSON (trailing garbage is an error), refusing a key given twice in one
/// object: nlohmann would otherwise keep the last one silently.
nlohmann::json parse_strict_json(const std::string& content, const std::string& path) {
  std::vector<SeenKeys> open_objects;
  std::string duplicate;
  const nlohmann::json::parser_callback_t check_keys =
      [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (event == Event::object_start) open_objects.emplace_back();
        if (event == Event::object_end && !open_objects.empty()) open_objects.pop_back();
        if (event == Event::key && !open_objects.empty() &&
            open_objects.back().add(parsed.get<std::string>()) && duplicate.empty())
          duplicate = parsed.get<std::string>();
        return true;
      };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(content, check_keys);
  } catch (const std::exception& e) {
    throw input_error(path, "json", opening_excerpt(content),
                      std::string("malformed JSON: ") + e.what());
  }
  if (!duplicate.empty())
    throw input_error(path, duplicate, "<given twice>", "duplicated key; give each key once");
  return j;
}

/// Row `i` of K: 6 finite numbers.
void read_gain_row(const nlohmann::json& row, int i, const std::string& path, GainMatrix& K) {
  const std::string row_key = item_key_path("K", static_cast<std::size_t>(i));
  if (!row.is_array() || row.size() != 6)
    throw input_error(path, row_key, excerpt(row), "expected 6 numbers");
  for (int c = 0; c < 6; ++c) {
    const nlohmann::json& v = row[c];
    const std::string key = item_key_path(row_key, static_cast<std::size_t>(c));
    if (!v.is_number()) throw input_error(path, key, excerpt(v), "not a number");
    K(i, c) = v.get<double>();
    if (!std::isfinite(K(i, c))) throw input_error(path, key, excerpt(v), "not finite");
  }
}

}  // namespace

GainMatrix read_gain_file(const std::string& path) {
  const nlohmann::json j = parse_strict_json(read_input_file(path, kGainFile), path);
  if (!j.is_object() || !j.contains("K"))
    throw input_error(path, "K", excerpt(j), "expected an object with key K");
  for (const auto& item : j.items())
    if (item.key() != "K")
      throw input_error(path, item.key(), excerpt(item.value()),
                        "unknown key; a gain file holds only K");
  const nlohmann::json& k = j["K"];
  if (!k.is_array() || k.size() != 2)
    throw input_error(path, "K", excerpt(k), "expected 2 rows of 6 numbers");
  GainMatrix K;
  for (int i = 0; i < 2; ++i) read_gain_row(k[i], i, path, K);
  return K;
}

}  // namespace twip
