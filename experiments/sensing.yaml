# Sensing: full-state LQR against LQG (IMU + wheel encoders, Kalman filter) and LQI, at 12 V,
# on reduced and full. How much push tolerance does each lose against full state? Run:
#   build/twip run experiments/sensing.yaml -o results/sensing
name: sensing
description: >
  The largest push and the largest initial tilt each controller recovers from (bisections
  to 2 %) and the steady state on a 2 deg slope, at 12 V and 1, 5 and 10 ms sampling:
  LQR seeing the exact state, LQG seeing a gyro (0.005 rad/s), an accelerometer 5 cm above
  the axle (0.05 m/s^2) and 1024-count encoders, and LQI (LQR with integral action on s).
notes: |
  Not yet run: what follows is the expectation to check against the tables. LQG's loop is
  the LQR's with the estimation error fed through K: the steady-state Kalman filter's pitch
  error std is below 2 mrad here, so the loss in the linear range should be small; what
  should cost tolerance is the filter's model: it is linear about upright, so after a large
  push the accelerometer's motion terms (v' + h pitch'' and the centripetal h pitch'^2) read
  as tilt the linear model does not predict exactly. On the slope LQR and LQG keep a
  position offset that LQI removes (docs/estimation.md).
  Complementary filter (cf, cf_raw, cf_i; tau 0.5 s, 20 ms velocity low-pass): expected to
  hold the linear range like lqg (probe at 5 ms on reduced: 0.1 N s push and 0.1 rad tilt
  recovered by all three, peak pitch on the push 0.044 / 0.049 / 0.066 rad against lqr's
  0.049). cf_raw reads v' + h pitch'' as tilt: during a recovery that is m/s^2, ~0.1 rad of
  false tilt per m/s^2 (1/g), low-passed by tau, so it should lose push tolerance and recoverable tilt
  against cf first (test_complementary: pitch-estimate rms error over the first second from
  0.1 rad, 10.2 mrad compensated vs 16.1 mrad ignored). On the slope cf keeps lqr's offset
  (-7.3 cm vs -7.7 cm), cf_i removes it (0.5 mm).
  LQG-I (lqg_i: LQG with integral
  action) should shrink LQG's slope offset but not remove it: the integrator zeroes the
  estimate's error, and the flat-ground filter's pitch bias on the slope is an s bias it does
  not see (about a third of LQG's offset on reduced, tests/test_lqg_nonlinear.cpp); in the
  push and tilt scenarios it should behave like LQG.
robot: ../models/paper.yaml
models: [reduced, full]
controllers:
  - {name: lqr, type: lqr, saturation: 12, control_dt: 0.005}
  - {name: lqg, type: lqg, saturation: 12, control_dt: 0.005}
  - {name: lqi, type: lqi, saturation: 12, control_dt: 0.005}
  # LQR on a complementary pitch filter (tau 0.5 s) + wheel odometry, the same IMU and
  # encoders as lqg; cf subtracts the linear model's v' + h pitch'' from accel_x, cf_raw
  # takes accel_x as gravity alone (docs/estimation.md, "Complementary filter and odometry").
  - {name: cf, type: complementary, saturation: 12, control_dt: 0.005, motion_terms: compensate}
  - {name: cf_raw, type: complementary, saturation: 12, control_dt: 0.005, motion_terms: ignore}
  - {name: cf_i, type: complementary, saturation: 12, control_dt: 0.005, integral_weight: 1000}
  - {name: lqg_i, type: lqg, integral_weight: 1000, saturation: 12, control_dt: 0.005}
scenarios:
  - name: push                 # a 20 ms push at the COM height from t = 0.5 s (a hand, not a hammer)
    duration: 4
    disturbances: [{type: impulse, t: 0.5, impulse: 0.1, height: 0.07, width: 0.02}]
  - name: tilt
    duration: 4
    x0: {pitch: 0.1}             # nominal runs; the bisection finds the limit
  - name: slope
    duration: 8
    slope: 0.0349065850
sweeps:
  - {param: controller.control_dt, values: [0.001, 0.005, 0.01]}
bisection:                   # each scenario its own search
  - {param: "scenario.disturbances[0].impulse", low: 0, high: 2, tolerance: 0.02, scenarios: [push]}
  - {param: scenario.x0.pitch, low: 0.01, high: 1.2, tolerance: 0.02, scenarios: [tilt]}
trajectories: none
