#pragma once
/// @file The one exception type for bad user input.
#include <functional>
#include <stdexcept>
#include <string>

namespace twip {

/// How a validator names a field in its messages: the experiment file's key (`accuracy`,
/// prefixed with its key path) or the command line's flag (`--accuracy`). Empty: the key itself.
using KeyNamer = std::function<std::string(const std::string& field)>;
/// `field` as `key_of` names it.
inline std::string key_name(const KeyNamer& key_of, const std::string& field) {
  return key_of ? key_of(field) : field;
}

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
