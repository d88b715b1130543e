#pragma once
// `twip run --set KEY=VALUE` on any key path of an experiment file: the assignment is made in
// the parsed YAML tree before the file's reader runs, so its checks and messages are the file's.
#include <string>
#include <vector>

#include "twip/io/strict_yaml.hpp"

namespace twip {

/// One --set of a key path of the file (robot parameters aside: robot_override()).
struct KeyAssignment {
  std::string text;   ///< as given: "controllers[0].Q[0]=100"
  std::string path;   ///< "controllers[0].Q[0]"
  std::string value;  ///< "100"
};

/// Splits "PATH=VALUE" (the first '='); throws InputError("--set", ...) without one.
KeyAssignment key_assignment(const std::string& text);

/// Puts each assignment's value (command_line_value) at its path in `root`, in order. A
/// missing mapping key on the way is created (the reader then judges it: an unknown one gets
/// its did-you-mean); an index must name an item of the file's list, or of the kind's default
/// list for a controller key the entry does not give (controllers[0].Q[0] without Q: the
/// kind's default Q with item 0 replaced). Throws InputError("--set", path, value, why) for a
/// path that cannot be followed.
void apply_key_assignments(const yaml::Field& root, const std::vector<KeyAssignment>& sets);

/// `error` naming the --set whose path its message names (the file's reader judged the value
/// the --set put there), else `error` as it is.
std::string with_assignment_named(const std::string& error, const std::string& source,
                                  const std::vector<KeyAssignment>& sets);

}  // namespace twip
