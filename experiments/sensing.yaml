# Sensing: full-state LQR against LQG (IMU + wheel encoders, Kalman filter) and LQI, at 12 V,
# on reduced and full. How much push tolerance does each lose against full state? Run:
#   build/twip run experiments/sensing.yaml -o results/sensing
name: sensing
description: >
  The largest push each controller recovers from (bisection to 2 %), a recovery from a
  0.2 rad tilt and the steady state on a 2 deg slope, at 12 V and 1, 5 and 10 ms sampling:
  LQR seeing the exact state, LQG seeing a gyro (0.005 rad/s), an accelerometer 5 cm above
  the axle (0.05 m/s^2) and 1024-count encoders, and LQI (LQR with integral action on s).
notes: |
  Not yet run: what follows is the expectation to check against the tables. LQG's loop is
  the LQR's with the estimation error fed through K: the steady-state Kalman filter's pitch
  error std is below 2 mrad here, so the loss in the linear range should be small; what
  should cost tolerance is the filter's model: it is linear about upright, so after a large
  push the accelerometer's motion terms (v' + h pitch'' and the centripetal h pitch'^2) read
  as tilt the linear model does not predict exactly. On the slope LQR and LQG keep a
  position offset that LQI removes (docs/estimation.md). LQG-I (lqg_i: LQG with integral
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
  - {name: lqg_i, type: lqg, integral_weight: 1000, saturation: 12, control_dt: 0.005}
scenarios:
  - name: push                 # impulse at the COM height at t = 0.5 s
    duration: 4
    disturbances: [{type: impulse, t: 0.5, impulse: 0.1, height: 0.07, width: 0.001}]
  - name: tilt
    duration: 4
    x0: {pitch: 0.2}
  - name: slope
    duration: 8
    slope: 0.0349065850
sweeps:
  - {param: controller.control_dt, values: [0.001, 0.005, 0.01]}
bisection:
  param: scenario.disturbances[0].impulse
  low: 0
  high: 2
  tolerance: 0.02
  scenarios: [push]
trajectories: none
