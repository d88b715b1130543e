#pragma once
/// @file Robot (model) files: a flat YAML mapping `key: value` of RobotParams fields.
#include <string>

#include "twip/models/robot_params.hpp"

namespace twip {

/// Reads a flat YAML mapping `key: value` (every required key exactly once, no unknown key,
/// plain decimal numbers), then validates it (validate_robot_params). Throws InputError naming
/// the file, key and value.
RobotParams load_robot_params(const std::string& path);

}  // namespace twip
