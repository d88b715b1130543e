// A controller's design point (docs/control.md, "Design point"): resolved against the scenario
// it runs in, and the controller about its trim.
#include <cmath>
#include <memory>

#include "kind.hpp"
#include "twip/controllers/trim_offset.hpp"
#include "twip/estimation/sensors.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

/// "v = 0.5" for messages.
std::string named(const char* name, double value) {
  return std::string(name) + " = " + format_number(value);
}

/// Refuses a reference that is not the steady motion (v, w): every point must hold v and w
/// (no ramp), from t = 0 when moving, so the feedforward of the trim is right at every t.
void require_steady_reference(const ControllerSpec& spec, double v, double w,
                              const std::string& source) {
  const Reference& r = spec.options.reference;
  for (size_t i = 0; i < r.points.size(); ++i) {
    const ReferencePoint& p = r.points[i];
    const char* key = p.v_mps != v ? "design_point.v" : "design_point.heading_rate";
    const double mine = p.v_mps != v ? v : w;
    const std::string where = "reference[" + std::to_string(i) + "]";
    if (p.v_mps != v || p.heading_rate_radps != w)
      throw input_error(source, key_of(spec, key), format_number(mine),
                        "the reference it follows has " + named("v", p.v_mps) + ", " +
                            named("heading_rate", p.heading_rate_radps) + " at " + where +
                            ": a design-point controller tracks its steady motion (every "
                            "reference point at the design point's v and heading_rate)");
    if (p.ramp)
      throw input_error(source, key_of(spec, "design_point"), where + ".ramp",
                        "a design-point controller tracks a steady motion: no ramps");
  }
  if ((v != 0.0 || w != 0.0) && !r.points.empty() && r.points.front().t_s != 0.0)
    throw input_error(source, key_of(spec, "design_point"), "reference[0].t = " +
                          format_number(r.points.front().t_s),
                      "a moving design point's reference starts at t = 0 (before its first "
                      "point a reference is rest)");
}

}  // namespace

OperatingPoint resolve_design_point(const ControllerSpec& spec, double slope_rad,
                                    const std::string& source) {
  const DesignPoint& given = spec.design_point.value();
  const Reference& r = spec.options.reference;
  OperatingPoint point;
  point.v_mps = given.v_mps.value_or(r.points.empty() ? 0.0 : r.points.front().v_mps);
  point.heading_rate_radps =
      given.heading_rate_radps.value_or(r.points.empty() ? 0.0 : r.points.front().heading_rate_radps);
  point.slope_rad = given.slope_rad.value_or(slope_rad);
  if (point.slope_rad != slope_rad)
    throw input_error(source, key_of(spec, "design_point.slope"), format_number(point.slope_rad),
                      "the scenario's slope is " + format_number(slope_rad) +
                          " rad: a controller runs on the slope it is designed for (leave "
                          "design_point.slope unset to take the scenario's)");
  require_steady_reference(spec, point.v_mps, point.heading_rate_radps, source);
  return point;
}

void follow_steady_motion(ControllerSpec& spec, const OperatingPoint& point) {
  if (!spec.options.reference.points.empty()) return;
  ReferencePoint p;
  p.v_mps = point.v_mps;
  p.heading_rate_radps = point.heading_rate_radps;
  spec.options.reference.points = {p};
}

namespace {

/// What the trim's steady motion adds to the readings an estimator designed about it expects
/// at its reference (pitch 0, flat, no acceleration: the rows of SensorLinearization read 0
/// deviation there): the lean in the encoders (phi - pitch) and the gyro's yaw axis, and the
/// specific force of the leaning chassis on the trim's slope. Exact at the trim itself.
Eigen::VectorXd trim_readings_offset(const SensorSet& sensors, const Trim& trim) {
  const double pitch = trim.y[kPitch], w = trim.y[kHeadingRate];
  State reference = trim.y;
  reference[kPitch] = 0.0;
  const State at_rest = State::Zero();  // steady: no acceleration
  Readings offset = Readings::Zero();
  offset[kGyroYaw] = w * (std::cos(pitch) - 1.0);
  offset.segment<3>(kAccelX) =
      specific_force(trim.y, at_rest, sensors.imu_height_m, trim.gravity_mps2,
                     trim.load.ground_slope_rad) -
      specific_force(reference, at_rest, sensors.imu_height_m, trim.gravity_mps2, 0.0);
  offset[kEncoderR] = offset[kEncoderL] = -pitch;
  return offset;
}

}  // namespace

std::unique_ptr<Controller> about_trim(std::unique_ptr<Controller> inner, const Trim& trim) {
  Eigen::VectorXd readings_offset;
  if (const SensorSet* sensors = inner->sensors())
    readings_offset = trim_readings_offset(*sensors, trim);
  return std::make_unique<TrimOffset>(std::move(inner), trim.y[kPitch], trim.u,
                                      std::move(readings_offset));
}

bool same_operating_point(const OperatingPoint& a, const OperatingPoint& b) {
  return a.v_mps == b.v_mps && a.heading_rate_radps == b.heading_rate_radps &&
         a.slope_rad == b.slope_rad;  // design points carry no loads
}

}  // namespace twip
