#pragma once
/// @file A controller as a user describes it (CLI flag or experiment file), and its build.
#include <memory>
#include <string>
#include <vector>

#include "twip/controllers/controller.hpp"
#include "twip/io/gain_file.hpp"  // read_gain_file, used by design_gain
#include "twip/types.hpp"

namespace twip {

/// Everything needed to build one controller from a design model's linearization.
struct ControllerSpec {
  std::string label = "pp";  ///< name in results
  /// "none" (zero volts), "pp" (pole placement), "lqr", "pismc", "gains" (from a file).
  std::string type = "pp";
  /// Model whose linearization designs the gains; "" = the model it runs on.
  std::string design_model;
  /// Pole placement method, for pp and the K inside pismc:
  ///  "decoupled" (default): sum/difference voltages, balance_poles on (s, v, pitch,
  ///     pitch_rate) and heading_poles on (heading, heading_rate). Default because the
  ///     split decides whether the robot recovers from 30 deg at all (docs/control.md).
  ///  "slicot": SLICOT SB01BD multi-input placement of `poles` (its K is one of many).
  std::string placement = "decoupled";
  std::vector<double> balance_poles{-1, -9, -50, -80};
  std::vector<double> heading_poles{-100, -150};
  std::vector<double> poles{-1, -9, -50, -80, -100, -150};
  /// LQR weights: diagonals of Q (6) and R (2). Bryson's rule: 1/max^2 with s 5 cm,
  /// v 0.5 m/s, pitch 0.1 rad, pitch rate 1 rad/s, heading 0.1 rad, heading rate 1 rad/s, 12 V.
  std::vector<double> lqr_q{400, 4, 100, 1, 100, 1};
  std::vector<double> lqr_r{1.0 / 144, 1.0 / 144};
  /// PISMC: reaching gain and sliding surface (default: the paper's eta = 100 and C).
  double eta = 100.0;
  Eigen::Matrix<double, 2, 6> sliding_surface;
  /// "gains": JSON file {"K": [[6 numbers], [6 numbers]]}.
  std::string gains_file;
  ControllerOptions options;
  /// Where the spec came from, prefixed to keys in messages ("controllers[1]"); may be empty.
  std::string key_path;

  ControllerSpec();
};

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

/// Throws InputError naming `source` and the key for a negative or non-finite option.
void validate_controller_options(const ControllerSpec& spec, const std::string& source);

/// The state-feedback gain a spec designs (pp, lqr, the K inside pismc, the gain file's K;
/// zero for none). Runs SLICOT: call from one thread at a time.
GainMatrix design_gain(const ControllerSpec& spec, const LinearModel& design,
                       const std::string& source);

}  // namespace twip
