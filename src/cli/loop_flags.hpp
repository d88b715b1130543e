#pragma once
// --delay of the sampled-loop commands (design, margins): one validation for both.
#include "args.hpp"

namespace twip::cli {

/// At most this many control periods of measurement delay: the exact discretization carries
/// one held measurement per period of delay, so its size (and the eigenvalue work of every
/// stability test) grows with it.
constexpr double kMaxDelayPeriods = 100.0;

/// --delay D (s, default 0): finite, >= 0, only with a sampled loop (period_s > 0: the
/// --control-dt given or the kind's default) and at most kMaxDelayPeriods periods. InputError
/// naming --delay and its value otherwise.
double measurement_delay_from(const Args& args, double period_s);

}  // namespace twip::cli
