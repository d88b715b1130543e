// libFuzzer target: read_gain_file() on arbitrary bytes. InputError is the expected outcome for
// bad input; any other exception (uncaught: abort), crash, leak, hang or UB is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = twip::fuzz::write_file("gains.json", "");
  twip::fuzz::write_file("gains.json", twip::fuzz::as_text(data, size));
  try {
    (void)twip::read_gain_file(path);
  } catch (const twip::InputError&) {
  }
  return 0;
}
