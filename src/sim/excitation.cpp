/// @file Identification excitations (twip/sim/excitation.hpp).
#include "twip/sim/excitation.hpp"

#include <cmath>

#include "twip/format.hpp"
#include "twip/sim/noise.hpp"

namespace twip {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Tone n of `tones`, log-spaced from f_min to f_max, Hz.
double tone_Hz(const Excitation& e, long n) {
  if (e.tones == 1) return e.f_min_Hz;
  return e.f_min_Hz * std::pow(e.f_max_Hz / e.f_min_Hz, static_cast<double>(n) / static_cast<double>(e.tones - 1));
}

}  // namespace

Input excitation_at(const Excitation& e, double t_s) {
  Input u = Input::Zero();
  if (!e.active() || t_s < e.from_s) return u;
  const double t = t_s - e.from_s;
  const auto seed = static_cast<std::uint64_t>(e.seed);
  for (int motor = 0; motor < 2; ++motor) {
    if (e.type == "prbs") {
      const auto bit = static_cast<std::uint64_t>(std::floor(t / e.bit_period_s + 1e-9));
      u[motor] = standard_normal(seed, bit, motor) >= 0.0 ? e.amplitude_V : -e.amplitude_V;
      continue;
    }
    for (long n = 0; n < e.tones; ++n) {  // multisine: uniform phases from two normals
      const auto counter = static_cast<std::uint64_t>(n);
      const double phase = std::atan2(standard_normal(seed, counter, 2 * motor),
                                      standard_normal(seed, counter, 2 * motor + 1));
      u[motor] += e.amplitude_V / static_cast<double>(e.tones) * std::cos(2.0 * kPi * tone_Hz(e, n) * t + phase);
    }
  }
  return u;
}

void validate_excitation(const Excitation& e, const std::string& source, const KeyNamer& key_of) {
  const auto fail = [&](const std::string& field, const std::string& value, const std::string& problem) {
    return input_error(source, key_name(key_of, "excitation." + field), value, problem);
  };
  if (e.type != "none" && e.type != "prbs" && e.type != "multisine")
    throw fail("type", shorten_for_message(e.type), "expected none, prbs or multisine");
  if (!(e.amplitude_V >= 0.0 && std::isfinite(e.amplitude_V)) || (e.active() && !(e.amplitude_V > 0.0)))
    throw fail("amplitude", format_number(e.amplitude_V), "must be > 0 V and finite");
  if (!(e.bit_period_s > 0.0 && std::isfinite(e.bit_period_s)))
    throw fail("bit_period", format_number(e.bit_period_s), "must be > 0 s and finite");
  if (!(e.f_min_Hz > 0.0 && std::isfinite(e.f_min_Hz)))
    throw fail("f_min", format_number(e.f_min_Hz), "must be > 0 Hz and finite");
  if (!(e.f_max_Hz >= e.f_min_Hz && std::isfinite(e.f_max_Hz)))
    throw fail("f_max", format_number(e.f_max_Hz), "must be >= f_min and finite");
  if (e.tones < 1 || e.tones > 100) throw fail("tones", std::to_string(e.tones), "must be 1 to 100");
  if (e.seed < 0) throw fail("seed", std::to_string(e.seed), "must be >= 0");
  if (!(e.from_s >= 0.0 && std::isfinite(e.from_s)))
    throw fail("from", format_number(e.from_s), "must be >= 0 s and finite");
}

}  // namespace twip
