#pragma once
/// @file A controller as a user describes it (CLI flag or experiment file), and its build.
///
/// Controller kinds are rows of one table, controller_kinds() in
/// src/experiment/controller_kinds/kinds.cpp; each row is made in its own file of that folder
/// (one per kind: none, pp, pismc, lqr, gains, lqg, lqi, complementary) from the kind's
/// options type, its keys (schema: read, experiment.json, docs, the command-line flags and
/// Python's twip.Controller keywords derived from the keys), gain design and build.
/// Adding a kind touches (docs/architecture.md, "How to add"):
///   1. its controller class, with linear_part() for loop analysis, unless it reuses one;
///   2. src/experiment/controller_kinds/<kind>.cpp (new): options type, keys, design, build;
///   3. src/experiment/controller_kinds/kinds.cpp: its maker's declaration and one table row;
///   4. docs/experiment_files.md, regenerated (tests/test_experiment_schema.cpp says how).
/// tests/test_controller_kinds.cpp, test_cli_flags.cpp and tests/python/test_equivalence.py
/// iterate the table, so the kind's documented example is parsed, written to JSON, built and
/// run through every front end without a new test. Its options type goes into
/// twip/experiment/controller_kinds.hpp only if code outside its file needs the fields.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "twip/controllers/controller.hpp"
#include "twip/design/trim.hpp"
#include "twip/io/gain_file.hpp"  // read_gain_file, used by design_gain
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip {

/// A controller kind's own options (pp's poles, LQR's weights, PISMC's eta, C and boundary
/// layer, the gain file): each kind derives its type (twip/experiment/controller_kinds.hpp).
struct ControllerKindOptions {
  virtual ~ControllerKindOptions() = default;
  virtual std::unique_ptr<ControllerKindOptions> clone() const = 0;
};

/// A controller's `design_point` as written (docs/control.md, "Design point"): the steady
/// motion it is designed about. Every unset key takes the value of the scenario it runs in
/// (slope: scenario.slope; v, heading_rate: the reference it follows), so `design_point: {}`
/// designs at each scenario's own operating point.
struct DesignPoint {
  std::optional<double> v_mps;               ///< m/s
  std::optional<double> heading_rate_radps;  ///< rad/s
  std::optional<double> slope_rad;           ///< rad
};

/// Everything needed to build one controller from a design model's linearization.
struct ControllerSpec {
  std::string label = "pp";  ///< name in results
  std::string type = "pp";   ///< the kind: one of controller_kind_names()
  /// Model whose linearization designs the gains; "" = the model it runs on.
  std::string design_model;
  ControllerOptions options;  ///< what every kind takes
  /// Design about this steady motion's trim (resolve_design_point); unset = upright rest.
  std::optional<DesignPoint> design_point;
  /// `redesign: per_point`: under a sweep, design on each point's own robot (and design
  /// point); false = on the nominal robot.
  bool redesign_per_point = false;
  /// Where the spec came from, prefixed to keys in messages ("controllers[1]"); may be empty.
  std::string key_path;
  /// The robot the design model is made of, for what a kind needs of it beyond the
  /// linearization: the estimators' geometry (wheel_radius, wheel_track, gravity). Set by
  /// whoever designs (the runner: the nominal robot, or the run's with redesign: per_point;
  /// twip simulate: --params); default the paper's robot.
  RobotParams design_robot;

  ControllerSpec() = default;
  ControllerSpec(const ControllerSpec& other);
  ControllerSpec& operator=(const ControllerSpec& other);
  ControllerSpec(ControllerSpec&&) noexcept = default;
  ControllerSpec& operator=(ControllerSpec&&) noexcept = default;

  /// The options of kind `type`: those set for it, else (e.g. after `type = "lqr"`) the kind's
  /// defaults. Throws InputError for an unknown type.
  const ControllerKindOptions& kind_options() const;
  /// The same for editing: the kind's defaults are copied in first when needed.
  ControllerKindOptions& kind_options();
  /// kind_options() as the kind's type (std::bad_cast if `type` is another kind).
  template <class Options>
  const Options& kind() const { return dynamic_cast<const Options&>(kind_options()); }
  template <class Options>
  Options& kind() { return dynamic_cast<Options&>(kind_options()); }

 private:
  std::unique_ptr<ControllerKindOptions> kind_options_;
  std::string kind_options_type_;  ///< the type kind_options_ belongs to
};

/// The controller kinds' names in table order ("none", "pp", "pismc", "lqr", "gains", ...).
std::vector<std::string> controller_kind_names();
/// How --controller spells each kind ("none", ..., "gains:FILE", ...), in table order.
std::vector<std::string> controller_kind_flag_forms();

/// Builds the controller; `design` is the design model's linearization. Throws InputError
/// naming `source` for impossible specs (wrong pole counts, unstabilizable, singular C B).
std::unique_ptr<Controller> build_controller(const ControllerSpec& spec, const LinearModel& design,
                                             const std::string& source);

/// The same controller from a gain designed earlier (design_gain): no control design runs, so
/// it is cheap and safe to call from worker threads. `design` is still needed by pismc (C B).
std::unique_ptr<Controller> build_controller_with_gain(const ControllerSpec& spec,
                                                       const GainMatrix& K,
                                                       const LinearModel& design,
                                                       const std::string& source);

/// The steady motion of spec's design point in a scenario on `slope_rad` whose reference is
/// spec.options.reference: unset keys from the scenario. The reference must be that steady
/// motion (every point with the point's v and heading_rate, no ramp, from t = 0 when moving;
/// s and heading steps allowed) or empty; a given slope must be the scenario's. Otherwise
/// InputError(source, "<key path>.design_point.<key>", value, what the scenario has).
OperatingPoint resolve_design_point(const ControllerSpec& spec, double slope_rad,
                                    const std::string& source);

/// spec made to follow `point`: an empty reference becomes the steady motion (s = v t,
/// heading = w t from t = 0); a given one is kept (resolve_design_point checked it).
void follow_steady_motion(ControllerSpec& spec, const OperatingPoint& point);

/// The controller `inner` about `trim` (TrimOffset): u = trim.u + inner's law on the
/// deviation from the trim state.
std::unique_ptr<Controller> about_trim(std::unique_ptr<Controller> inner, const Trim& trim);

/// True when the two resolved points name the same steady motion (v, heading_rate, slope).
bool same_operating_point(const OperatingPoint& a, const OperatingPoint& b);

/// Throws InputError naming `source` and the key for a negative or non-finite option (the
/// shared ones and the kind's, e.g. PISMC's boundary_layer).
void validate_controller_options(const ControllerSpec& spec, const std::string& source);

/// The state-feedback gain a spec designs (pp, lqr, the K inside pismc, the gain file's K;
/// zero for none). Runs SLICOT: call from one thread at a time.
GainMatrix design_gain(const ControllerSpec& spec, const LinearModel& design,
                       const std::string& source);

/// A sweep/bisection parameter `controller.<name>`, its name resolved once: control_dt,
/// saturation, design_point.v|heading_rate|slope, or a kind's (boundary_layer, eta, Q[i],
/// R[i], poles[i], ...: the kinds' key declarations say which names exist and their units).
struct ControllerParameter {
  /// The number in `spec`; for a spec without it (another kind's parameter, no design
  /// point) `scratch` holding its default, which changes nothing there.
  std::function<double*(ControllerSpec& spec, double& scratch)> locate;
  std::string unit;
  bool of_some_kinds = false;  ///< not every controller has it (a kind's, design_point.*)
};
/// Empty when no controller has parameter `name`.
std::optional<ControllerParameter> resolve_controller_parameter(const std::string& name);

/// True when the two specs design the same gain: same kind and kind options (a sweep point
/// that changes Q, R, poles or eta re-designs its controller; shared options do not count).
bool same_design_options(const ControllerSpec& a, const ControllerSpec& b);

/// Throws InputError as validate_controller_options would for `value` of parameter
/// controller.<name> of a kind (boundary_layer), on any spec: a value is refused where it
/// enters, whichever controllers it reaches.
void validate_controller_parameter(const ControllerSpec& spec, const std::string& name,
                                   double value, const std::string& source);

/// A command-line flag of a controller key: the shared design_model, control_dt and saturation,
/// then every key of every kind (controller_kinds()), each spelled as_flag(key): integral_weight
/// is --integral-weight, Q is --Q. A key several kinds have is one flag.
struct ControllerKeyFlag {
  std::string flag;                ///< "--integral-weight"
  std::string key;                 ///< "integral_weight"
  std::vector<std::string> kinds;  ///< the kinds that have the key; empty: every kind
};
const std::vector<ControllerKeyFlag>& controller_key_flags();

/// --help's lines of the kinds' flags, one per kind from the table ("  lqi: --Q --R
/// --integral-weight --anti-windup conditional|none").
std::string controller_flags_help();

/// The spec of `--controller TEXT` (a kind's name, or gains:FILE) and the key flags `given`
/// (flag => its text as written; flags of controller_key_flags() only): each text is the YAML
/// value of its key (a list may drop its brackets: --Q 400,4,100,1,100,1), read by the
/// experiment file's reader of the kind's keys, so checks are the file's and messages name the
/// flag ("command line: --integral-weight: -1: must be > 0"). A flag of another kind is
/// refused. label = TEXT; design_model stays "" unless given; control_dt defaults to the kind's
/// command-line default (pismc 0.001 s without --boundary-layer; lqg, complementary 0.005 s).
/// Throws InputError("--controller", "controller", TEXT, ...) for an unknown kind.
ControllerSpec controller_from_command_line(const std::string& text,
                                            const std::map<std::string, std::string>& given);

}  // namespace twip
