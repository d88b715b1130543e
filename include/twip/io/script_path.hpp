#pragma once
// Where the Python helper scripts (plot_results.py, plot_margins.py, animate.py and what they
// read beside them) are: in the build tree the source folder src/io/; installed, the package's
// share/twip/scripts/ (docs/packaging.md).
#include <string>

namespace twip {

/// The path of helper script `name`: the first folder holding it of $TWIP_SCRIPT_DIR, the
/// Python package's share/twip/scripts beside the loaded object (a pip-installed wheel),
/// PREFIX/share/twip/scripts for an installed object in PREFIX/bin or
/// PREFIX/lib/pythonX.Y/*-packages/twip, and the source tree it was built from.
std::string script_path(const std::string& name);

}  // namespace twip
