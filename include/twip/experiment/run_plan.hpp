#pragma once
// The runs of an experiment, enumerated without storing them: run index => what to simulate.
//
// Runs are ordered (sweep point, scenario, controller, model), the model fastest. The runs of
// one (point, scenario, controller) form a group: they are simulated together so every model
// sees the same noise and can be compared with `full`. Shards and workers take whole groups.
#include <cstdint>
#include <functional>
#include <optional>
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

/// The parts of one run's setup a sweep or bisection parameter may set (the payload is
/// applied to the robot by the caller).
struct ParameterTarget {
  RobotParams& robot;
  Payload& payload;
  Scenario& scenario;
  ControllerSpec& controller;
};

/// A sweep or bisection parameter (docs/experiment_files.md "Parameter names"), resolved once,
/// where the file is read, to a typed slot: which member of the target it sets, whether it
/// is a number or a flag (0 or 1), and its unit. The families of names and their units come
/// from the declarations: robot_param_fields(), the canonical states, the sweepable scenario
/// numbers (one table in run_plan.cpp), the disturbance kinds' keys, the reference-point
/// fields and the controller kinds' parameters (controller_parameter); parameter_help() lists
/// the same families.
class Parameter {
 public:
  /// Where the value lives in one target: a number, a flag, or neither (the target has no
  /// such element, e.g. an index past its disturbances).
  struct Slot {
    double* number = nullptr;
    bool* flag = nullptr;
    explicit operator bool() const { return number || flag; }
  };
  /// `scratch` receives a controller kind's parameter on a controller of another kind.
  using Locate = std::function<Slot(const ParameterTarget&, double& scratch)>;

  /// Throws InputError(source, key, name, parameter_help()) for a name of no family.
  Parameter(const std::string& name, const std::string& source, const std::string& key);

  const std::string& name() const { return name_; }
  /// SI unit of the values ("kg", "rad", "1/s"); "" for a dimensionless one.
  const std::string& unit() const { return unit_; }
  /// A controller parameter only some controllers have: a kind's own (boundary_layer, Q[i],
  /// ...) or design_point.* (those with a design point); not control_dt or saturation.
  bool kind_parameter() const { return kind_parameter_; }

  /// Sets `value` in the target. A kind's parameter changes nothing on a controller of
  /// another kind. Throws InputError(source, key, ...) when the target has no such element,
  /// the value is not finite, or a flag's value is neither 0 nor 1.
  void apply(double value, const ParameterTarget& target) const;
  /// The value the target holds (a flag as 0 or 1; an unset reference s or heading its
  /// continuation), or empty when the target has no such element.
  std::optional<double> value_in(const ParameterTarget& target) const;
  /// True when `target`'s controller has this parameter itself (always true for one that
  /// is not kind_parameter()).
  bool reaches(const ParameterTarget& target) const;

 private:
  std::string name_, source_, key_, unit_;
  bool kind_parameter_ = false;
  Locate locate_;
};

/// "unknown parameter; expected robot.<model-file key>, payload.mass|height, ...": the
/// families Parameter resolves, for messages.
const std::string& parameter_help();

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
  /// The resolved parameter of sweep axis `axis` / of bisection `b` (an element of the
  /// experiment's bisections).
  const Parameter& axis_parameter(size_t axis) const { return axes_[axis]; }
  const Parameter& bisection_parameter(const Bisection& b) const;

 private:
  const Experiment* experiment_;
  long point_count_ = 1;
  std::vector<Parameter> axes_;        ///< one per sweep axis, resolved at construction
  std::vector<Parameter> bisections_;  ///< one per bisection
};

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
