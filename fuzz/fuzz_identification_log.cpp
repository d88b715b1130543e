// libFuzzer target: read_identification_log() (`twip identify`, `twip compare`) on arbitrary
// bytes, then reference_from_log() (`twip compare`'s reference from the log's columns). InputError is the expected outcome for bad input; any other exception (uncaught:
// abort), crash, leak, hang or UB is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "twip/identification/compare.hpp"
#include "twip/identification/log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return twip::fuzz::load_input("log.csv", data, size, [](const std::string& path) {
    (void)twip::reference_from_log(twip::read_identification_log(path));
  });
}
