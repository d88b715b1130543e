#pragma once
/// @file The one text form of a number in twip's messages and tables.
#include <charconv>
#include <cstddef>
#include <string>
#include <vector>

namespace twip {

/// Shortest text that reads back as the same double ("0.0041", not "0.0041000000000000003";
/// "nan", "inf", "-inf" for non-finite values), so messages are readable and a table written,
/// read and written again is byte-identical.
inline std::string format_number(double value) {
  if (value != value) return "nan";  // to_chars would print "-nan" for a negative NaN
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// A key or value as shown in a message: at most 80 characters, so a pasted megabyte does not
/// flood the terminal (a longer text keeps 77 and says how long it was: "... (500005
/// characters)"), and control characters (binary garbage, newlines) become '?' so the message
/// stays one line and nothing reaches the terminal raw.
inline std::string shorten_for_message(const std::string& text) {
  constexpr std::size_t kShown = 80;
  std::string shown = text.size() <= kShown ? text
                                            : text.substr(0, kShown - 3) + "... (" +
                                                  std::to_string(text.size()) + " characters)";
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return shown;
}

/// A file key as the command line spells it: "sample_dt" => "--sample-dt". The CLI names the
/// fields it validates through this (lower layers take a key-naming function, never this rule).
inline std::string as_flag(std::string key) {
  for (char& c : key)
    if (c == '_') c = '-';
  return "--" + key;
}

/// The choices of a name for messages: "paper, reduced or full" ("a" for one, "" for none).
/// Every list of known names (models, controller kinds, disturbances) is spelled through this,
/// from the registry that holds the names, never typed into a message.
inline std::string one_of(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

}  // namespace twip
