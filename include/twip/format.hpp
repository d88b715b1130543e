#pragma once
/// @file The one text form of a number in twip's messages and tables.
#include <charconv>
#include <string>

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

}  // namespace twip
