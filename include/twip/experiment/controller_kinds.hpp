#pragma once
/// @file The options types of the built-in controller kinds (ControllerSpec::kind<T>()).
/// Their keys, defaults and units are declared once in src/experiment/controller_kinds/ and
/// listed in docs/experiment_files.md.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twip/experiment/controller_spec.hpp"

namespace twip {

/// Adds clone() to a kind's options type.
template <class Derived>
struct KindOptions : ControllerKindOptions {
  std::unique_ptr<ControllerKindOptions> clone() const override {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
};

/// "none": zero volts; no options.
struct NoOptions : KindOptions<NoOptions> {};

/// "pp", and the K inside "pismc".
struct PolePlacementOptions : KindOptions<PolePlacementOptions> {
  ///  "decoupled" (default): sum/difference voltages, balance_poles on (s, v, pitch,
  ///     pitch_rate) and heading_poles on (heading, heading_rate). Default because the
  ///     split decides whether the robot recovers from 30 deg at all (docs/control.md).
  ///  "slicot": SLICOT SB01BD multi-input placement of `poles` (its K is one of many).
  std::string placement = "decoupled";
  std::vector<double> balance_poles{-1, -9, -50, -80};  ///< 1/s, 4 of them
  std::vector<double> heading_poles{-100, -150};        ///< 1/s, 2
  std::vector<double> poles{-1, -9, -50, -80, -100, -150};  ///< 1/s, 6 (slicot)
};

/// "lqr": diagonals of Q (6, >= 0) and R (2, > 0), checked where they are read. Bryson's
/// rule: 1/max^2 with s 5 cm, v 0.5 m/s, pitch 0.1 rad, pitch rate 1 rad/s, heading 0.1 rad,
/// heading rate 1 rad/s, 12 V.
struct LqrWeights : KindOptions<LqrWeights> {
  std::vector<double> Q{400, 4, 100, 1, 100, 1};
  std::vector<double> R{1.0 / 144, 1.0 / 144};
};

/// "pismc": the paper's eta = 100 and C by default; K from pole placement.
struct PismcOptions : KindOptions<PismcOptions> {
  PolePlacementOptions placement;
  double eta = 100.0;  ///< reaching gain, > 0
  Eigen::Matrix<double, 2, 6> sliding_surface;
  double boundary_layer = 0.0;  ///< sat(sigma/phi) instead of sgn(sigma); 0 = sgn; >= 0
  /// Of z under saturation: "none" (the paper's) or "back_calculation" (PismcDesign).
  std::string anti_windup = "none";
  PismcOptions();
};

/// "gains": a JSON file {"K": [[6 numbers], [6 numbers]]}.
struct GainFileOptions : KindOptions<GainFileOptions> {
  std::string file;  ///< resolved path (experiment files: relative to the file)
};

}  // namespace twip
