// A controller written outside twip, built against the installed library: LQR on the paper
// robot's reduced-model linearization, with the tilt feedback softened by a gain schedule,
// simulated on the `reduced` and `full` (Simbody) models from a 0.2 rad tilt. Prints the final
// state of each run with 17 digits (tests compare it with the in-tree build, bit for bit).
#include <cmath>
#include <cstdio>
#include <memory>

#include "twip/controllers/controller.hpp"
#include "twip/design/control_design.hpp"
#include "twip/models/models.hpp"
#include "twip/models/plant.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/sim/simulate.hpp"
#include "twip/version.hpp"

namespace {

/// u = -K e, the pitch feedback scaled down by 10 % once |pitch| < 0.05 rad.
class ScheduledLqr final : public twip::Controller {
 public:
  explicit ScheduledLqr(const twip::GainMatrix& K) : Controller({}), K_(K) {}
  std::string name() const override { return "scheduled_lqr"; }
  twip::Input law(double, const twip::State& e, const Eigen::VectorXd&) const override {
    twip::GainMatrix K = K_;
    if (std::abs(e[2]) < 0.05) K.col(2) *= 0.9;
    return -K * e;
  }

 private:
  twip::GainMatrix K_;
};

}  // namespace

int main() {
  const twip::RobotParams robot = twip::paper_robot_params();
  const twip::LinearModel lin = twip::make_plant("reduced", robot)->linearize();
  Eigen::VectorXd q(6), r(2);
  q << 400, 4, 100, 1, 100, 1;
  r << 0.00694, 0.00694;
  const twip::LqrResult design =
      twip::lqr(lin.A, lin.B, q.asDiagonal().toDenseMatrix(), r.asDiagonal().toDenseMatrix());
  const ScheduledLqr controller(design.K);
  twip::Scenario scenario;
  scenario.initial_state[2] = 0.2;  // pitch, rad
  scenario.duration_s = 2.0;
  std::printf("twip %s\n", twip::version());
  for (const char* model : {"reduced", "full"}) {
    const std::unique_ptr<twip::Plant> plant = twip::make_plant(model, robot);
    const twip::Trajectory run = twip::simulate(*plant, controller, scenario);
    const twip::State& y = run.samples.back().y;
    std::printf("%s %s t=%.17g", model, twip::to_string(run.status), run.samples.back().t_s);
    for (int i = 0; i < 6; ++i) std::printf(" %.17g", y[i]);
    std::printf("\n");
    if (run.status != twip::RunStatus::ok) return 1;
  }
  return 0;
}
