#pragma once
/// @file An identification excitation added to the controller's command (docs/identification.md,
/// "Excitation"): a seeded pseudo-random binary sequence or multisine per motor, bounded by its
/// amplitude, so the same experiment runs on the model and on the real robot.
#include <string>

#include "twip/errors.hpp"
#include "twip/types.hpp"

namespace twip {

struct Excitation {
  std::string type = "none";  ///< "none", "prbs" or "multisine"
  double amplitude_V = 0.0;   ///< |added voltage| <= this on each motor, V (> 0 when active)
  double bit_period_s = 0.02; ///< prbs: each bit is held this long, s (> 0)
  double f_min_Hz = 0.2;      ///< multisine: lowest tone, Hz (> 0)
  double f_max_Hz = 5.0;      ///< multisine: highest tone, Hz (> f_min_Hz)
  long tones = 8;             ///< multisine: tones, log-spaced from f_min to f_max (1..100)
  long seed = 0;              ///< the bits (prbs) or phases (multisine); same seed, same signal
  double from_s = 0.0;        ///< added from this time on, s (>= 0)
  bool active() const { return type != "none"; }
};

/// The excitation's voltages at t: 0 before from_s; prbs: +-amplitude, bit j = floor((t -
/// from) / bit_period) of motor i the sign of the counter-based normal (seed, j, i)
/// (twip/sim/noise.hpp); multisine: (amplitude / tones) sum_n cos(2 pi f_n (t - from) + phi_n,i)
/// with random phases from the seed, so |u| <= amplitude by construction. A sampled
/// controller adds it at its control instants (held in between: the zero-order hold the log
/// format assumes).
Input excitation_at(const Excitation& excitation, double t_s);

/// Throws error(field, value, problem) for the first invalid field, fields named
/// "excitation.type", "excitation.amplitude", ... as the experiment file spells them.
void validate_excitation(const Excitation& excitation, const std::string& source, const KeyNamer& key_of);

}  // namespace twip
