#pragma once
// One controller entry of an experiment file read into a spec (experiment_file.cpp): the
// kind's keys by the kind's own reader, then the keys every controller takes. Every front end
// that describes a controller as keys (twip.Controller's keyword arguments) reads them here.
#include "twip/experiment/controller_spec.hpp"
#include "twip/io/strict_yaml.hpp"

namespace twip {

/// `f` a mapping {type, name, <the kind's keys>, control_dt, ...}; InputError naming
/// f.file, the key and its value for anything an experiment file would refuse.
ControllerSpec read_controller(const yaml::Field& f);

}  // namespace twip
