/// @file Key checks shared by the input-file readers (see twip/io/input_keys.hpp).
#include "twip/io/input_keys.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace twip {

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

std::string unknown_key_problem(const std::string& key, const std::vector<std::string>& known,
                                const KeySuggestionRule& rule) {
  const std::string wanted = rule.ignore_case ? lowercase(key) : key;
  const std::string* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& candidate : known) {
    const std::size_t d = edit_distance(wanted, candidate);
    if (d < best_distance) best = &candidate, best_distance = d;
  }
  if (best != nullptr) {
    const std::size_t length = rule.limit_by_suggestion ? best->size() : key.size();
    if (best_distance <= std::max<std::size_t>(2, length / 3))
      return "unknown key; did you mean " + *best + "?";
  }
  if (!rule.list_known_when_far) return "unknown key";
  std::string list;
  for (const std::string& candidate : known) list += (list.empty() ? "" : ", ") + candidate;
  return "unknown key; known keys: " + list;
}

std::string duplicated_key_problem(int first_line, int line) {
  return "duplicated key (lines " + std::to_string(first_line) + " and " + std::to_string(line) +
         ")";
}

std::optional<int> SeenKeys::add(const std::string& key, int line) {
  const auto [it, fresh] = lines_.emplace(key, line);
  if (fresh) return std::nullopt;
  return it->second;
}

std::string child_key_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string item_key_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

}  // namespace twip
