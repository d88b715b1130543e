#pragma once
// Shared by the libFuzzer targets: a per-process scratch directory (created once, removed at
// exit) into which each input is written as a file, since the loaders take paths.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>  // mkdtemp (POSIX, declared by glibc's stdlib.h)
#include <filesystem>
#include <fstream>
#include <string>

#include "twip/errors.hpp"

namespace twip::fuzz {

/// The scratch directory of this process (mkdtemp under $TMPDIR or /tmp), removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "twip_fuzz_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror("twip fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes `text` to scratch_dir()/name (truncating) and returns the path.
inline std::string write_file(const std::string& name, const std::string& text) {
  const std::filesystem::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) {
    std::perror(("twip fuzz: write " + path.string()).c_str());
    std::abort();
  }
  return path.string();
}

inline std::string as_text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// One fuzz input: written to scratch_dir()/name and handed to `load(path)`. InputError is the
/// expected outcome for bad input; any other exception escapes (uncaught: abort), a finding.
template <typename Load>
int load_input(const std::string& name, const uint8_t* data, size_t size, const Load& load) {
  const std::string path = write_file(name, as_text(data, size));
  try {
    load(path);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace twip::fuzz
