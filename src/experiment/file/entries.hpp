#pragma once
// The entries of an experiment file that other front ends describe as keys too (Python's
// twip.Controller and twip.simulate keyword arguments): read here, by the file's own readers
// (experiment_file.cpp), so the checks and messages are the file's.
#include <string>

#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/strict_yaml.hpp"

namespace twip {

/// `f` a mapping {type, name, <the kind's keys>, control_dt, ...}; InputError naming
/// f.file, the key and its value for anything an experiment file would refuse.
ControllerSpec read_controller(const yaml::Field& f);

/// `f` a scenario mapping (experiment_schema::scenario_keys) or undefined (every default),
/// named `default_name` unless it has a name; validated (validate_scenario).
NamedScenario read_scenario(const yaml::Field& f, const std::string& default_name);

}  // namespace twip
