// Each kind's design and the whole loop's eigenvalues for `twip design` (design_report.hpp).
#include "design_report.hpp"

#include <algorithm>
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "twip/analysis/margins_output.hpp"
#include "twip/controllers/lqi.hpp"
#include "twip/controllers/forwarding_controller.hpp"
#include "twip/estimation/complementary.hpp"
#include "twip/estimation/lqg.hpp"
#include "twip/io/results.hpp"

namespace twip::cli {
namespace {

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json kalman_json(const LqgDesign& d) {
  const Eigen::MatrixXd L = d.plant.Phi * d.filter.M;
  nlohmann::json phases = nlohmann::json::object();  // an object of matrices (npz/mat: one array each)
  for (size_t p = 0; p < d.phase_gains.size(); ++p) phases["phase_" + std::to_string(p)] = to_json(d.phase_gains[p]);
  // The estimator's error e_k+1 = (Phi - L C) e_k with every row fresh; with sensors at
  // different rates, the hyperperiod's product of (Phi - Phi M_p C) (eigenvalues per N steps).
  Eigen::MatrixXd error = Eigen::MatrixXd::Identity(6, 6);
  for (const Eigen::MatrixXd& M : d.phase_gains)
    error = (d.plant.Phi - d.plant.Phi * M * d.sensors.C) * error;
  return {{"rows", {"gyro_pitch", "gyro_yaw", "accel_x", "encoder_R", "encoder_L"}},
          {"C", to_json(Eigen::MatrixXd(d.sensors.C))}, {"D", to_json(Eigen::MatrixXd(d.sensors.D))},
          {"M", to_json(d.filter.M)}, {"L", to_json(L)}, {"P", to_json(d.filter.P)},
          {"estimator_eigenvalues", eigenvalues_json(Eigen::MatrixXd(d.plant.Phi - L * d.sensors.C).eigenvalues())},
          {"hyperperiod", d.schedule.hyperperiod()}, {"phase_gains", phases},
          {"hyperperiod_error_eigenvalues", eigenvalues_json(error.eigenvalues())},
          {"initial_gain", to_json(d.initial_gain)}};
}

nlohmann::json complementary_json(const ComplementaryController& c, double period_s) {
  const ComplementaryDesign& d = c.design();
  const double Ta = period_s * static_cast<double>(d.schedule.accel);
  const double Te = period_s * static_cast<double>(d.schedule.encoder);
  return {{"time_constant_s", d.tuning.time_constant_s},
          {"accel_weight_a", d.tuning.time_constant_s / (d.tuning.time_constant_s + Ta)},
          {"accel_period_s", Ta},
          {"velocity_filter_s", d.tuning.velocity_filter_s},
          {"velocity_weight_b", Te / (d.tuning.velocity_filter_s + Te)},
          {"encoder_period_s", Te},
          {"motion_terms", d.tuning.compensate_motion ? "compensate" : "ignore"},
          {"geometry", {{"wheel_radius", d.geometry.wheel_radius_m},
                        {"wheel_track", d.geometry.wheel_track_m},
                        {"gravity", d.geometry.gravity_mps2}}}};
}

}  // namespace

nlohmann::json eigenvalues_json(Eigen::VectorXcd values) {
  std::vector<std::complex<double>> sorted(values.data(), values.data() + values.size());
  std::sort(sorted.begin(), sorted.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  nlohmann::json out = nlohmann::json::array();
  for (const auto& z : sorted) out.push_back({z.real(), z.imag()});
  return out;
}

nlohmann::json kind_design_json(const Controller& controller) {
  if (const auto* wrapper = dynamic_cast<const ForwardingController*>(&controller))
    return kind_design_json(wrapper->inner());  // TrimOffset: the inner controller's design
  nlohmann::json out = nlohmann::json::object();
  if (const auto* lqi = dynamic_cast<const Lqi*>(&controller))
    out["integral_gain"] = vector_json(lqi->gain().integral_gain);
  if (const auto* lqg = dynamic_cast<const LqgController*>(&controller)) {
    out["kalman"] = kalman_json(lqg->design());
    if (lqg->design().integral) out["integral_gain"] = vector_json(lqg->design().integral->gain);
  }
  if (const auto* c = dynamic_cast<const ComplementaryController*>(&controller)) {
    out = kind_design_json(c->state_law());
    out["complementary"] = complementary_json(*c, c->options().sample_period_s);
  }
  return out;
}

nlohmann::json whole_loop_json(const Controller& controller, const LinearModel& lin,
                               const RobotParams& robot, double delay_s) {
  const PairingLoops loops = pairing_loops(controller, lin, robot, delay_s);
  // Keys ending in "eigenvalues": npz/mat write them as complex arrays.
  nlohmann::json out = {{"continuous_eigenvalues", nullptr}, {"sampled_eigenvalues", nullptr}};
  if (loops.continuous) out["continuous_eigenvalues"] = eigenvalues_json(closed_loop_matrix(*loops.continuous).eigenvalues());
  if (loops.sampled) {
    const Eigen::VectorXcd z = closed_loop_matrix(*loops.sampled).eigenvalues();
    out["sampled_eigenvalues"] = eigenvalues_json(z);
    out["sampled_spectral_radius"] = z.cwiseAbs().maxCoeff();
    out["sampled_stable"] = z.cwiseAbs().maxCoeff() < 1.0;
  }
  return out;
}

}  // namespace twip::cli
