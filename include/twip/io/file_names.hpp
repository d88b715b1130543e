#pragma once
/// @file The one character rule of every name that becomes (part of) a file name: scenario
/// and controller names (trajectories/<scenario>_<controller>_<model>.csv), animation files.
#include <string>

namespace twip {

/// The characters such a name may hold, for docs and messages.
inline constexpr const char* kFileNameCharacters = "A-Z a-z 0-9 . _ - + = @";

/// Why `name` cannot be part of a file name, or "" when it can: it must be non-empty, hold
/// only kFileNameCharacters (no spaces, commas, quotes, slashes, control characters or
/// non-ASCII bytes) and not start with '.' (a hidden file, "." and "..").
inline std::string file_name_problem(const std::string& name) {
  const std::string rule = std::string("a name of ") + kFileNameCharacters +
                           " only, not starting with '.' (it becomes a file name)";
  if (name.empty()) return "needs " + rule;
  if (name.front() == '.') return "needs " + rule;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-' || c == '+' || c == '=' || c == '@';
    if (!ok) return "needs " + rule;
  }
  return "";
}

}  // namespace twip
