// libFuzzer target: viewer_trajectory() — the trajectory/sidecar reader of `twip view` and
// the report — on arbitrary bytes (layout: fuzz/trajectory_input.hpp). InputError is the
// expected outcome for bad input; any other exception (uncaught: abort), crash, leak, hang or
// UB is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "trajectory_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    twip::fuzz::read_trajectory_input(twip::fuzz::scratch_dir(), twip::fuzz::as_text(data, size));
  } catch (const twip::InputError&) {
  }
  return 0;
}
