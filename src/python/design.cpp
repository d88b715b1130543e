// Control design over NumPy arrays: SLICOT's place, LQR, Lyapunov (src/design) unchanged.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "twip/design/control_design.hpp"
#include "twip/format.hpp"

namespace twip::python {

void bind_design(py::module_& m) {
  // Wrong sizes, asymmetric weights, uncontrollable pairs: std::invalid_argument, which
  // pybind11 raises as ValueError; a failing SLICOT routine: RuntimeError naming it.
  py::class_<LqrResult>(m, "LqrResult", "K (u = -K x), the Riccati solution P, eig(A - B K)")
      .def_readonly("K", &LqrResult::K)
      .def_readonly("P", &LqrResult::P)
      .def_readonly("closed_loop_poles", &LqrResult::closed_loop_poles)
      .def("__iter__", [](const LqrResult& r) { return py::iter(py::make_tuple(r.K, r.P, r.closed_loop_poles)); })
      .def("__repr__", [](const LqrResult& r) {
        return "twip.LqrResult(K " + std::to_string(r.K.rows()) + "x" + std::to_string(r.K.cols()) +
               ", P " + std::to_string(r.P.rows()) + "x" + std::to_string(r.P.cols()) + ", " +
               std::to_string(r.closed_loop_poles.size()) + " closed-loop poles)";
      });
  py::class_<LyapunovResult>(m, "LyapunovResult", "P of M^T P + P M = -Q and its verdict")
      .def_readonly("P", &LyapunovResult::P)
      .def_readonly("positive_definite", &LyapunovResult::positive_definite)
      .def_readonly("relative_residual", &LyapunovResult::relative_residual)
      .def_readonly("eigenvalues", &LyapunovResult::eigenvalues)
      .def("__repr__", [](const LyapunovResult& r) {
        return "twip.LyapunovResult(P " + std::to_string(r.P.rows()) + "x" + std::to_string(r.P.cols()) +
               ", positive_definite=" + (r.positive_definite ? "True" : "False") +
               ", relative_residual=" + format_number(r.relative_residual) + ")";
      });

  const py::call_guard<py::gil_scoped_release> no_gil;
  m.def("place", &place, py::arg("A"), py::arg("B"), py::arg("poles"), no_gil,
        "K with eig(A - B K) = poles (SLICOT SB01BD; u = -K x). Complex poles in conjugate pairs.");
  m.def("place_decoupled", &place_decoupled, py::arg("A"), py::arg("B"),
        py::arg("balance_poles"), py::arg("heading_poles"), no_gil,
        "The robot's decoupled placement: 4 balance poles on (s, v, pitch, pitch_rate) by the "
        "voltage sum, 2 heading poles by the difference (docs/control.md).");
  m.def("lqr", &lqr, py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), no_gil,
        "Continuous LQR (SLICOT SB02OD): LqrResult K, P, closed_loop_poles; unpacks as K, P, poles.");
  m.def("lyap", &lyap, py::arg("M"), py::arg("Q"), no_gil,
        "Solves M^T P + P M = -Q (SLICOT SB03MD): LyapunovResult.");
  m.def("ctrb_rank", &controllability_rank, py::arg("A"), py::arg("B"), py::arg("tol") = -1.0,
        no_gil, "Rank of [B, AB, ..., A^(n-1) B] by SVD (tol < 0: n eps sigma_max).");
  m.def("obsv_rank", &observability_rank, py::arg("A"), py::arg("C"), py::arg("tol") = -1.0,
        no_gil, "Rank of [C; CA; ...; CA^(n-1)] by SVD.");
  m.def("discretize_zoh", [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T) {
          const Discretization d = discretize_zoh(A, B, T);
          return py::make_tuple(d.Phi, d.Gamma);
        }, py::arg("A"), py::arg("B"), py::arg("T"),
        "Exact zero-order hold over T (s): (Phi, Gamma).");
}

}  // namespace twip::python
