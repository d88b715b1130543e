#pragma once
// Controllers from Python: the built-in kinds as experiment files describe them
// (ControllerSpec), a gain matrix, or a Python callable law u = f(t, e, z).
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "twip/controllers/controller.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/experiment/run_pipeline.hpp"
#include "twip/models/models.hpp"

namespace twip::python {

/// twip.LQR / PolePlacement / PISMC / Gains: a spec of a built-in kind; Gains(K) carries K.
struct BuiltInController {
  ControllerSpec spec;
  std::optional<GainMatrix> gain;  ///< Gains(K): used instead of a design
};

/// twip.PythonController: a law written in Python and the options every controller takes.
struct PythonLaw {
  py::function law;      ///< (t, e, z) => [V_R, V_L]
  py::object state_rate; ///< (t, e, z) => dz/dt, or None
  py::object update;     ///< (t, e, z, T) => z[k+1], or None (Euler step of state_rate)
  int state_dim = 0;
  ControllerOptions options;
  std::string label = "python";
};

/// Runs a PythonLaw inside the C++ loop, taking the GIL for each call. A Python exception (or a
/// malformed return value) ends the run: it is kept and the call throws SimulationError, so
/// the loop unwinds through any integrator; rethrow_if_failed() raises it in Python after.
class CallbackController final : public Controller {
 public:
  explicit CallbackController(const PythonLaw& law);
  std::string name() const override { return law_.label; }
  int state_dim() const override { return law_.state_dim; }
  Input law(double t_s, const State& error, const Eigen::VectorXd& z) const override;
  Eigen::VectorXd state_rate(double t_s, const State& error,
                             const Eigen::VectorXd& z) const override;
  Eigen::VectorXd update(double t_s, const State& error, const Eigen::VectorXd& z,
                         double period_s) const override;
  /// Rethrows the first failure of a callback (with the GIL held, as pybind11 needs).
  void rethrow_if_failed() const;

 private:
  template <class Call>
  Eigen::VectorXd call(const char* what, Call&& python_call) const;
  const PythonLaw& law_;
  mutable std::exception_ptr failure_;
};

/// twip.PythonController (python_controller.cpp).
void bind_python_controller(py::module_& m);

/// twip.Controller(type, **keys) (and the typed wrappers, naming `source` in messages): the
/// keys read as an experiment file's controller entry.
BuiltInController make_controller(const std::string& type, py::dict keys, const std::string& source);

/// The controller designed for a run of `model` in a scenario on `slope_rad`: on its design
/// model, at its design point's trim when it has one (run_pipeline's design_controller).
DesignedController design_for(const BuiltInController& c, const std::string& model,
                              const RobotParams& params, const ModelOptions& options,
                              double slope_rad, const std::string& source);

}  // namespace twip::python
