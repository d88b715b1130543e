#pragma once
/// @file The key checks every input-file reader shares (robot and experiment YAML, gain JSON,
/// --set): did-you-mean for an unknown key, a key given twice, and key paths for messages.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace twip {

/// How unknown_key_problem judges and words a suggestion. Robot-file keys are lowercase
/// names from one fixed table, so a miss lists them all; experiment keys are case-sensitive
/// and differ per mapping, so a miss just says "unknown key".
struct KeySuggestionRule {
  bool ignore_case;          ///< compare the lowercased key with the known keys
  bool limit_by_suggestion;  ///< "close": a third of the suggestion's length (else the key's)
  bool list_known_when_far;  ///< nothing close: "unknown key; known keys: a, b" (else just
                             ///< "unknown key")
};
inline constexpr KeySuggestionRule kRobotKeyRule{true, true, true};
inline constexpr KeySuggestionRule kExperimentKeyRule{false, false, false};

/// `text` with its letters in lower case, byte by byte (std::tolower).
std::string lowercase(std::string text);

/// Levenshtein distance (insertions, deletions, substitutions) between two byte strings.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// "unknown key; did you mean X?" when a key of `known` (tried in order, first best wins) is
/// at most max(2, a third of the length the rule names) edits away; otherwise as the rule says.
std::string unknown_key_problem(const std::string& key, const std::vector<std::string>& known,
                                const KeySuggestionRule& rule);

/// "duplicated key (lines 3 and 7)": lines are 1-based.
std::string duplicated_key_problem(int first_line, int line);

/// The keys of one mapping (or JSON object) read so far: a reader refuses a second one,
/// since every parser underneath silently keeps only one of them.
class SeenKeys {
 public:
  /// Records `key` seen on `line` (1-based; 0 when the format has no lines). Returns the line
  /// of its earlier occurrence when it was seen already (then nothing is recorded).
  std::optional<int> add(const std::string& key, int line = 0);
  bool contains(const std::string& key) const { return lines_.count(key) != 0; }

 private:
  std::map<std::string, int> lines_;
};

/// The key path of `key` inside `path` for messages: "controllers[1].eta"; `key` alone at
/// the top level (empty path).
std::string child_key_path(const std::string& path, const std::string& key);
/// The key path of list item `index` inside `path`: "K[1]".
std::string item_key_path(const std::string& path, std::size_t index);

}  // namespace twip
