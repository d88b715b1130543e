// libFuzzer target: load_robot_params() on arbitrary bytes. InputError is the expected outcome
// for bad input; any other exception (uncaught: abort), crash, leak, hang or UB is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "twip/io/robot_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return twip::fuzz::load_input("robot.yaml", data, size,
                                [](const std::string& path) { (void)twip::load_robot_params(path); });
}
