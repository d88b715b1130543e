#pragma once
/// @file The one exception type for bad user input.
#include <stdexcept>
#include <string>

namespace twip {

/// Thrown for any invalid input a user can give (model file, flag, experiment file).
/// The message always names the source (file or flag), the key path and the offending value,
/// e.g. `models/x.yaml: chassis_mass: -1: must be > 0`.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Builds the canonical message "source: key: value: problem".
inline InputError input_error(const std::string& source, const std::string& key,
                              const std::string& value, const std::string& problem) {
  return InputError(source + ": " + key + ": " + (value.empty() ? "<empty>" : value) + ": " +
                    problem);
}

}  // namespace twip
