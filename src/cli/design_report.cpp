// Each kind's design (its row's design_json) and the whole loop's eigenvalues for
// `twip design` (design_report.hpp).
#include "design_report.hpp"

#include <algorithm>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "../experiment/controller_kinds/kind.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/controllers/forwarding_controller.hpp"
#include "twip/io/results.hpp"

namespace twip::cli {

nlohmann::json kind_design_json(const ControllerSpec& spec, const Controller& controller) {
  if (const auto* wrapper = dynamic_cast<const ForwardingController*>(&controller))
    return kind_design_json(spec, wrapper->inner());  // TrimOffset: the inner's design
  const ControllerKind* kind = find_controller_kind(spec.type);
  return kind && kind->design_json ? kind->design_json(controller) : nlohmann::json::object();
}

nlohmann::json whole_loop_json(const Controller& controller, const LinearModel& lin,
                               const RobotParams& robot, double delay_s,
                               const SensorOperatingPoint& at) {
  const PairingLoops loops = pairing_loops(controller, lin, robot, delay_s, at);
  // Keys ending in "eigenvalues": npz/mat write them as complex arrays.
  nlohmann::json out = {{"continuous_eigenvalues", nullptr}, {"sampled_eigenvalues", nullptr}};
  if (loops.continuous) out["continuous_eigenvalues"] = eigenvalues_json(closed_loop_matrix(*loops.continuous).eigenvalues());
  if (loops.sampled) {
    const Eigen::VectorXcd z = closed_loop_matrix(*loops.sampled).eigenvalues();
    out["sampled_eigenvalues"] = eigenvalues_json(z);
    out["sampled_spectral_radius"] = z.cwiseAbs().maxCoeff();
    out["sampled_stable"] = z.cwiseAbs().maxCoeff() < 1.0;
    // N-periodic (sensors at different rates): the eigenvalues are the monodromy's, per N T.
    out["sampled_hyperperiod_steps"] = std::max<size_t>(1, loops.sampled->phases.size());
  }
  return out;
}

}  // namespace twip::cli
