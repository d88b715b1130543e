// twip.view (docs/viewer.md): the viewer page of trajectory CSVs, the same function and bytes
// as `twip view` (twip/io/viewer_page.hpp).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "twip/errors.hpp"
#include "twip/io/viewer_page.hpp"

namespace twip::python {

namespace {

/// A path argument as text: str or os.PathLike (os.fspath), else InputError naming `key`.
std::string path_from(const py::handle& value, const std::string& key) {
  try {
    const py::object path = py::module_::import("os").attr("fspath")(value);
    if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  } catch (const py::error_already_set&) {
  }
  throw input_error("twip.view", key, repr_for_message(value),
                    "expected a path (str or os.PathLike)");
}

std::string view(const py::object& trajectories, const py::object& out) {
  std::vector<std::string> paths;
  if (py::isinstance<py::str>(trajectories) || py::hasattr(trajectories, "__fspath__")) {
    paths.push_back(path_from(trajectories, "trajectories"));
  } else if (py::isinstance<py::sequence>(trajectories)) {
    const py::sequence items = trajectories.cast<py::sequence>();
    for (size_t i = 0; i < items.size(); ++i)
      paths.push_back(path_from(items[i], "trajectories[" + std::to_string(i) + "]"));
  } else {
    throw input_error("twip.view", "trajectories", repr_for_message(trajectories),
                      "expected a trajectory CSV path or a list of them");
  }
  const std::string out_path = path_from(out, "out");
  check_viewer_output(out_path, "twip.view", "out");
  write_viewer_page(paths, out_path);
  return out_path;
}

}  // namespace

void bind_view(py::module_& m) {
  m.def("view", &view, py::arg("trajectories"), py::arg("out"),
        "Writes the viewer page (one self-contained HTML file: the robot in 3-D, linked plots; "
        "docs/viewer.md) of one trajectory CSV or a list of up to 8, each with its sidecar "
        "TRAJ.csv.json, to `out` (ending in .html), atomically; the bytes of `twip view`. "
        "Returns out. InputError (a ValueError) naming the file and field for bad input.");
}

}  // namespace twip::python
