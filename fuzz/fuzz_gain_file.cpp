// libFuzzer target: read_gain_file() on arbitrary bytes. InputError is the expected outcome for
// bad input; any other exception (uncaught: abort), crash, leak, hang or UB is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "twip/io/gain_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return twip::fuzz::load_input("gains.json", data, size,
                                [](const std::string& path) { (void)twip::read_gain_file(path); });
}
