// script_path: the helper scripts of an installed or an in-tree twip.
#include "twip/io/script_path.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace twip {
namespace {

namespace fs = std::filesystem;

/// The file of the loaded object holding this code: the twip executable, or the Python
/// extension (the library is linked statically into both).
fs::path this_object() {
  Dl_info info{};
  std::error_code ec;
  if (dladdr(reinterpret_cast<void*>(&script_path), &info) && info.dli_fname && *info.dli_fname) {
    const fs::path object = fs::canonical(info.dli_fname, ec);
    if (!ec) return object;
  }
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

}  // namespace

std::string script_path(const std::string& name) {
  std::vector<fs::path> folders;
  if (const char* dir = std::getenv("TWIP_SCRIPT_DIR"); dir && *dir) folders.emplace_back(dir);
  const fs::path object_dir = this_object().parent_path();
  if (!object_dir.empty()) {
    folders.push_back(object_dir / "share/twip/scripts");              // twip/ of a wheel
    folders.push_back(object_dir / "../share/twip/scripts");           // PREFIX/bin/twip
    folders.push_back(object_dir / "../../../../share/twip/scripts");  // PREFIX/lib/pythonX.Y/...
  }
  folders.emplace_back(TWIP_SOURCE_SCRIPT_DIR);  // the build tree
  std::error_code ec;
  for (const fs::path& folder : folders)
    if (fs::is_regular_file(folder / name, ec)) return (folder / name).lexically_normal().string();
  // None has it: the source tree's path, whose absence the caller reports.
  return (fs::path(TWIP_SOURCE_SCRIPT_DIR) / name).string();
}

}  // namespace twip
