// Control design over NumPy arrays: SLICOT's place, LQR, Lyapunov (src/design) unchanged.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip::python {

namespace {

/// A real matrix argument: refused (InputError, a ValueError, naming the call and argument)
/// when complex, not numeric or not 2-D; otherwise as Eigen reads it.
Eigen::MatrixXd real_matrix(const py::object& value, const std::string& source, const std::string& key) {
  const py::array array = py::module_::import("numpy").attr("asarray")(value);
  const char kind = array.dtype().kind();
  if (kind == 'c')
    throw input_error(source, key, repr_for_message(value), "complex entries: expected a real matrix");
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw input_error(source, key, repr_for_message(value), "expected a real matrix of numbers");
  if (array.ndim() != 2)
    throw input_error(source, key, repr_for_message(value),
                      "expected a 2-D matrix, got " + std::to_string(array.ndim()) + " dimension(s)");
  return array.cast<Eigen::MatrixXd>();
}

}  // namespace

/// LqrResult and LyapunovResult.
void bind_design_results(py::module_& m) {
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

}

void bind_design(py::module_& m) {
  bind_design_results(m);
  // Every matrix argument is read by real_matrix: a complex array is refused (NumPy would
  // drop its imaginary part with only a warning), then the work runs without the GIL.
  m.def("place", [](const py::object& A, const py::object& B, const Eigen::VectorXcd& poles) {
          const Eigen::MatrixXd a = real_matrix(A, "twip.place", "A"), b = real_matrix(B, "twip.place", "B");
          py::gil_scoped_release release;
          return place(a, b, poles);
        }, py::arg("A"), py::arg("B"), py::arg("poles"),
        "K with eig(A - B K) = poles (SLICOT SB01BD; u = -K x). Complex poles in conjugate pairs.");
  m.def("place_decoupled", [](const py::object& A, const py::object& B, const Eigen::VectorXcd& balance,
                              const Eigen::VectorXcd& heading) {
          const std::string s = "twip.place_decoupled";
          const Eigen::MatrixXd a = real_matrix(A, s, "A"), b = real_matrix(B, s, "B");
          py::gil_scoped_release release;
          return place_decoupled(a, b, balance, heading);
        }, py::arg("A"), py::arg("B"), py::arg("balance_poles"), py::arg("heading_poles"),
        "The robot's decoupled placement: 4 balance poles on (s, v, pitch, pitch_rate) by the "
        "voltage sum, 2 heading poles by the difference (docs/control.md).");
  m.def("lqr", [](const py::object& A, const py::object& B, const py::object& Q, const py::object& R) {
          const std::string s = "twip.lqr";
          const Eigen::MatrixXd a = real_matrix(A, s, "A"), b = real_matrix(B, s, "B"),
                                q = real_matrix(Q, s, "Q"), r = real_matrix(R, s, "R");
          py::gil_scoped_release release;
          return lqr(a, b, q, r);
        }, py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
        "Continuous LQR (SLICOT SB02OD): LqrResult K, P, closed_loop_poles; unpacks as K, P, poles.");
  m.def("lyap", [](const py::object& M, const py::object& Q) {
          const Eigen::MatrixXd a = real_matrix(M, "twip.lyap", "M"), q = real_matrix(Q, "twip.lyap", "Q");
          py::gil_scoped_release release;
          return lyap(a, q);
        }, py::arg("M"), py::arg("Q"), "Solves M^T P + P M = -Q (SLICOT SB03MD): LyapunovResult.");
  m.def("ctrb_rank", [](const py::object& A, const py::object& B, double tol) {
          return controllability_rank(real_matrix(A, "twip.ctrb_rank", "A"), real_matrix(B, "twip.ctrb_rank", "B"), tol);
        }, py::arg("A"), py::arg("B"), py::arg("tol") = -1.0,
        "Rank of [B, AB, ..., A^(n-1) B] by SVD (tol < 0: n eps sigma_max).");
  m.def("obsv_rank", [](const py::object& A, const py::object& C, double tol) {
          return observability_rank(real_matrix(A, "twip.obsv_rank", "A"), real_matrix(C, "twip.obsv_rank", "C"), tol);
        }, py::arg("A"), py::arg("C"), py::arg("tol") = -1.0, "Rank of [C; CA; ...; CA^(n-1)] by SVD.");
  m.def("discretize_zoh", [](const py::object& A, const py::object& B, double T) {
          const Discretization d = discretize_zoh(real_matrix(A, "twip.discretize_zoh", "A"),
                                                  real_matrix(B, "twip.discretize_zoh", "B"), T);
          return py::make_tuple(d.Phi, d.Gamma);
        }, py::arg("A"), py::arg("B"), py::arg("T"),
        "Exact zero-order hold over T (s): (Phi, Gamma).");
}

}  // namespace twip::python
