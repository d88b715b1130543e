#pragma once
// One fuzz input of the trajectory/sidecar reader, shared by fuzz/fuzz_trajectory.cpp and its
// replay (tests/test_fuzz_regressions.cpp): the bytes are the CSV, a NUL, then the sidecar
// JSON; without a NUL the whole input is the CSV and there is no sidecar.
#include <filesystem>
#include <fstream>
#include <string>

#include "twip/io/results.hpp"
#include "twip/io/viewer_page.hpp"

namespace twip::fuzz {

/// Writes dir/run.csv (and dir/run.csv.json, or removes it) from `input`, then reads them
/// with viewer_trajectory(). Throws what viewer_trajectory throws.
inline void read_trajectory_input(const std::filesystem::path& dir, const std::string& input) {
  const std::size_t nul = input.find('\0');
  const std::string csv = (dir / "run.csv").string(), sidecar = trajectory_sidecar_path(csv);
  const auto write = [](const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  };
  write(csv, input.substr(0, nul));
  std::error_code ec;
  if (nul == std::string::npos)
    std::filesystem::remove(sidecar, ec);
  else
    write(sidecar, input.substr(nul + 1));
  (void)viewer_trajectory(csv);
}

}  // namespace twip::fuzz
