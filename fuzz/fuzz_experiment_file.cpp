// libFuzzer target: load_experiment() on arbitrary bytes. The input is written as
// experiment.yaml into a scratch directory that also holds paper.yaml (a copy of
// models/paper.yaml) and gains.json (a valid gain file), so `robot: paper.yaml` and
// `gains: gains.json` resolve. InputError is the expected outcome for bad input; any other
// exception (uncaught: abort), crash, leak, hang or UB is a finding.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "fuzz_support.hpp"
#include "twip/experiment/experiment.hpp"

namespace {

std::string read_source_file(const std::string& relative) {
  std::ifstream in(std::string(TWIP_SOURCE_DIR) + "/" + relative, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) {
    std::fprintf(stderr, "twip fuzz: cannot read %s\n", relative.c_str());
    std::abort();
  }
  return text.str();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  twip::fuzz::write_file("paper.yaml", read_source_file("models/paper.yaml"));
  twip::fuzz::write_file("gains.json",
                         R"({"K": [[-1, -2, -30, -3, 4, 0.5], [-1, -2, -30, -3, -4, -0.5]]})");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return twip::fuzz::load_input("experiment.yaml", data, size,
                                [](const std::string& path) { (void)twip::load_experiment(path); });
}
