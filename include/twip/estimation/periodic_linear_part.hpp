#pragma once
/// @file The N-periodic linear part of an estimating controller whose sensors run at different
/// rates (twip/estimation/sensor_timing.hpp): one compensator per phase of the hyperperiod.
///
/// Why a free function and not a field of LinearPart: Controller::linear_part's header is
/// included by nearly every translation unit; the periodic case is declared here, beside the
/// two kinds that have it (lqg, complementary), and Controller::linear_part keeps refusing a
/// multi-rate loop (so no caller can take phase 0 for a time-invariant loop).
#include <vector>

#include "twip/controllers/controller.hpp"

namespace twip {

/// (controller, period T) => the compensator of each phase k mod N (N >= 2 the hyperperiod in
/// control periods, phase 0 at t = 0 as the controllers count), each from the measured
/// outputs m (the SensorLinearization rows, as linear_part's) to u: exactly the discrete
/// update the controller runs at that phase (LQG: the phase's Kalman gain, zero on stale
/// rows; complementary: the accelerometer and the encoder velocity only when fresh, a held
/// gyro or encoder reading through a hold state). Empty when the loop is time invariant (every
/// sensor at every control instant), T is not the controller's period, or the controller is
/// neither kind (a ForwardingController, e.g. TrimOffset, is looked through). Throws
/// std::invalid_argument for a sensor delay that is not a whole number of hyperperiods.
std::vector<LinearCompensator> periodic_linear_part(const Controller& controller, double period_s);

}  // namespace twip
