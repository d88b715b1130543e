#pragma once
// twip's version, derived once at build time from `git describe` (cmake/twip_version.cmake;
// the CMake project version when there is no git): `twip --version`, the trajectory sidecars'
// and experiment.json's "twip_version", twip.__version__ and the installed packages' metadata.

namespace twip {

/// "0.1.0" at a tag v0.1.0, "0.1.0+5.gabc1234" five commits after it, "0.1.0+gabc1234" with
/// no tag, ".dirty" appended for uncommitted changes; PEP 440 and Debian compatible.
const char* version();

}  // namespace twip
