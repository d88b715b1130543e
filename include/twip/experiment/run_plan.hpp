#pragma once
// The runs of an experiment, enumerated without storing them: run index => what to simulate.
//
// Runs are ordered (sweep point, scenario, controller, model), the model fastest. The runs of
// one (point, scenario, controller) form a group: they are simulated together so every model
// sees the same noise and can be compared with `full`. Shards and workers take whole groups.
#include <cstdint>
#include <string>
#include <vector>

#include "twip/experiment/experiment.hpp"

namespace twip {

/// Everything one run needs besides its model name and controller gain.
struct RunSetup {
  RobotParams robot;  ///< nominal robot with the point's robot and payload values applied
  Scenario scenario;
  ControllerSpec controller;  ///< options with the point's controller values and reference
};

struct RunGroup {
  long index = 0;
  long point = 0;
  int scenario = 0;
  int controller = 0;
  std::uint64_t seed = 0;  ///< sensor-noise seed shared by the group's models
};

class RunPlan {
 public:
  explicit RunPlan(const Experiment& experiment);

  long point_count() const { return point_count_; }
  long group_count() const;
  long run_count() const { return group_count() * models(); }
  int models() const { return static_cast<int>(experiment_->models.size()); }
  long run_index(const RunGroup& group, int model) const { return group.index * models() + model; }

  RunGroup group(long index) const;
  /// The sweep values of a point, one per axis (grid: first axis slowest; random: seeded draws).
  std::vector<double> point_values(long point) const;
  /// Applies the point's values. Throws InputError when they make the robot or scenario
  /// impossible (the run is then recorded as an error).
  RunSetup setup(const RunGroup& group) const;

 private:
  const Experiment* experiment_;
  long point_count_ = 1;
};

/// Sets parameter `name` (docs/experiment_files.md "Parameter names") to `value` in the setup;
/// the payload is applied to the robot by the caller. A controller kind's parameter
/// (controller.boundary_layer, Q[i], ...) changes nothing on a controller of another kind; a
/// flag (scenario.reference[i].ramp) takes 0 or 1. Throws InputError(source, key, ...) for an
/// unknown name or an index out of range.
void apply_parameter(const std::string& name, double value, RobotParams& robot, Payload& payload,
                     Scenario& scenario, ControllerSpec& controller, const std::string& source,
                     const std::string& key);

/// Controller `controller` as it runs scenario `scenario` (the scenario's reference, if it has
/// one, replaces the controller's own): what a sweep point's parameters are applied to.
ControllerSpec controller_of(const Experiment& experiment, int scenario, int controller);

/// The nominal value of a parameter (what a `scale` axis multiplies; a flag is 0 or 1; an
/// unset reference s or heading is its continuation). A kind's controller.* parameter is read
/// on the first controller of that kind; InputError naming `key` when no controller has it.
double parameter_value(const std::string& name, const Experiment& experiment,
                       const std::string& key);

/// The SI unit of a parameter's values ("kg", "rad", "1/s"; "" for a dimensionless one such
/// as an LQR weight or a ramp flag, or an unknown name): axis and column labels of reports.
std::string parameter_unit(const std::string& name);
/// "name (unit)", or the name alone when it has no unit.
std::string parameter_label(const std::string& name);

/// The robot with a point-mass payload on the chassis axis: chassis mass, COM height and the
/// pitch and roll inertias about the new COM (parallel-axis theorem); yaw inertia unchanged
/// (the mass is on the yaw axis).
RobotParams with_payload(const RobotParams& robot, const Payload& payload);

/// Deterministic 64-bit mixing (noise_detail::splitmix64 of twip/sim/noise.hpp) and a uniform
/// draw in [0, 1) from (seed, counter): the same on every platform.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t counter);
double uniform01(std::uint64_t seed, std::uint64_t counter);

}  // namespace twip
