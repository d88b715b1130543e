// --delay of the sampled-loop commands (loop_flags.hpp).
#include "loop_flags.hpp"

#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip::cli {

double measurement_delay_from(const Args& a, double period_s) {
  const double delay = non_negative(a, "--delay", 0.0);
  if (!a.has("--delay")) return delay;
  if (!(period_s > 0.0))
    throw input_error("command line", "--delay", a.get("--delay"),
                      "a measurement delay needs a sampled controller (--control-dt > 0)");
  if (delay > kMaxDelayPeriods * period_s)
    throw input_error("command line", "--delay", a.get("--delay"),
                      "must be at most " + format_number(kMaxDelayPeriods) + " --control-dt (" +
                          format_number(kMaxDelayPeriods * period_s) + " s)");
  return delay;
}

}  // namespace twip::cli
