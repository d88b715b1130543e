// Controller wrappers forward every virtual of Controller (ForwardingController): a probe
// controller records each call and answers with values of its own, and every wrapper is
// driven through each virtual. A wrapper that drops one answers with Controller's default
// instead, and the probe's log misses the call.
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "twip/controllers/forwarding_controller.hpp"
#include "twip/controllers/trim_offset.hpp"
#include "twip/estimation/sensors.hpp"
#include "twip/sim/metrics.hpp"

namespace {

using Eigen::VectorXd;
using twip::Controller;
using twip::Input;
using twip::State;

/// Answers each virtual with a value no default gives, and logs the call.
class Probe final : public Controller {
 public:
  explicit Probe(std::set<std::string>& log) : Controller({}), log_(log) {}
  std::string name() const override { return note("name"), "probe"; }
  int state_dim() const override { return note("state_dim"), 3; }
  Input law(double, const State&, const VectorXd&) const override {
    return note("law"), Input(1, 2);
  }
  VectorXd state_rate(double, const State&, const VectorXd&) const override {
    return note("state_rate"), VectorXd::Constant(3, 4.0);
  }
  VectorXd update(double, const State&, const VectorXd&, double) const override {
    return note("update"), VectorXd::Constant(3, 5.0);
  }
  const twip::SensorSet* sensors() const override { return note("sensors"), &sensors_; }
  Input law_from_readings(double, const VectorXd&, const VectorXd&) const override {
    return note("law_from_readings"), Input(6, 7);
  }
  VectorXd update_from_readings(double, const VectorXd&, const VectorXd&, const Input&,
                                double) const override {
    return note("update_from_readings"), VectorXd::Constant(3, 8.0);
  }
  VectorXd start_from_readings(const VectorXd&, const VectorXd&) const override {
    return note("start_from_readings"), VectorXd::Constant(3, 9.0);
  }
  std::optional<twip::LinearPart> linear_part(double period_s) const override {
    note("linear_part");
    twip::LinearPart part{twip::state_feedback_compensator(Eigen::MatrixXd::Constant(2, 6, 10.0)),
                          std::nullopt, period_s};
    return part;
  }
  const twip::SensorSet* sensor_set() const { return &sensors_; }

 private:
  void note(const char* call) const { log_.insert(call); }
  std::set<std::string>& log_;
  twip::SensorSet sensors_;
};

/// Calls every virtual of Controller on `c` and checks it gave the probe's answer.
void drive_every_virtual(const Controller& c, const Probe& probe) {
  const State e = State::Zero();
  const VectorXd z = VectorXd::Zero(3), m = VectorXd::Zero(twip::kReadingCount);
  EXPECT_EQ(c.name(), "probe");
  EXPECT_EQ(c.state_dim(), 3);
  EXPECT_EQ(c.law(0.0, e, z), Input(1, 2));
  EXPECT_EQ(c.state_rate(0.0, e, z), VectorXd::Constant(3, 4.0));
  EXPECT_EQ(c.update(0.0, e, z, 0.01), VectorXd::Constant(3, 5.0));
  EXPECT_EQ(c.sensors(), probe.sensor_set());
  EXPECT_EQ(c.law_from_readings(0.0, m, z), Input(6, 7));
  EXPECT_EQ(c.update_from_readings(0.0, m, z, Input::Zero(), 0.01), VectorXd::Constant(3, 8.0));
  EXPECT_EQ(c.start_from_readings(m, z), VectorXd::Constant(3, 9.0));
  const std::optional<twip::LinearPart> part = c.linear_part(0.25);
  ASSERT_TRUE(part);
  EXPECT_EQ(part->compensator.D, Eigen::MatrixXd::Constant(2, 6, 10.0));
  EXPECT_EQ(part->delay_s, 0.25);
}

const std::set<std::string> kEveryVirtual{
    "name", "state_dim", "law", "state_rate", "update", "sensors", "law_from_readings",
    "update_from_readings", "start_from_readings", "linear_part"};

/// Each wrapper of the code base, made around a probe (TrimOffset about the rest trim, whose
/// offsets are zero, so its answers are the probe's).
struct Wrapper {
  std::string name;
  std::function<std::unique_ptr<Controller>(std::unique_ptr<Probe>)> wrap;
};

std::vector<Wrapper> wrappers() {
  static const twip::Scenario scenario;
  static std::vector<std::unique_ptr<Probe>> kept;  // DemandRecorder does not own its inner
  return {
      {"ForwardingController",
       [](std::unique_ptr<Probe> p) -> std::unique_ptr<Controller> {
         return std::make_unique<twip::ForwardingController>(std::move(p));
       }},
      {"TrimOffset",
       [](std::unique_ptr<Probe> p) -> std::unique_ptr<Controller> {
         return std::make_unique<twip::TrimOffset>(std::move(p), 0.0, Input::Zero(),
                                                   VectorXd::Zero(twip::kReadingCount));
       }},
      {"DemandRecorder",
       [](std::unique_ptr<Probe> p) -> std::unique_ptr<Controller> {
         kept.push_back(std::move(p));
         return std::make_unique<twip::DemandRecorder>(*kept.back(), scenario);
       }},
  };
}

TEST(ForwardingController, EveryWrapperForwardsEveryVirtual) {
  for (const Wrapper& w : wrappers()) {
    SCOPED_TRACE(w.name);
    std::set<std::string> log;
    auto probe = std::make_unique<Probe>(log);
    const Probe& p = *probe;
    const std::unique_ptr<Controller> wrapped = w.wrap(std::move(probe));
    log.clear();
    drive_every_virtual(*wrapped, p);
    EXPECT_EQ(log, kEveryVirtual);
  }
}

TEST(ForwardingController, TrimOffsetShiftsReadingsAndVoltagesToTheDeviation) {
  // The inner filter runs on deviations from the trim: readings less the trim's offset, the
  // applied voltage less u_trim; its command gets u_trim added. Exact arithmetic on small
  // integers, so the comparison is exact.
  class Echo final : public Controller {
   public:
    Echo() : Controller({}) {}
    std::string name() const override { return "echo"; }
    Input law(double, const State&, const VectorXd&) const override { return Input::Zero(); }
    Input law_from_readings(double, const VectorXd& m, const VectorXd&) const override {
      return Input(m[twip::kGyroYaw], m[twip::kEncoderR]);
    }
    VectorXd update_from_readings(double, const VectorXd& m, const VectorXd&, const Input& u,
                                  double) const override {
      return (VectorXd(3) << m[twip::kAccelX], u[0], u[1]).finished();
    }
  };
  VectorXd offset = VectorXd::Zero(twip::kReadingCount);
  offset[twip::kGyroYaw] = 1;
  offset[twip::kAccelX] = 2;
  offset[twip::kEncoderR] = 3;
  const twip::TrimOffset trim(std::make_unique<Echo>(), 0.25, Input(10, 20), offset);
  const VectorXd m = VectorXd::Constant(twip::kReadingCount, 8.0);
  EXPECT_EQ(trim.law_from_readings(0.0, m, VectorXd()), Input(10 + 7, 20 + 5));
  EXPECT_EQ(trim.update_from_readings(0.0, m, VectorXd(), Input(11, 22), 0.01),
            (VectorXd(3) << 6, 1, 2).finished());
}

}  // namespace
