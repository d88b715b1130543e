# Sensing: full-state LQR against LQG (IMU + wheel encoders, Kalman filter) and LQI, at 12 V,
# on reduced and full. How much push tolerance does each lose against full state? Run:
#   build/twip run experiments/sensing.yaml -o results/sensing
name: sensing
description: >
  The largest push and the largest initial tilt each controller recovers from (bisections
  to 2 %) and the steady state on a 2 deg slope, at 12 V and 1, 5 and 10 ms sampling:
  LQR seeing the exact state, LQG seeing a gyro (0.005 rad/s), an accelerometer 5 cm above
  the axle (0.05 m/s^2) and 1024-count encoders, LQR on a complementary filter of the same
  sensors (with and without the accelerometer's motion terms), and integral action on s
  (LQI on the state, LQG-I, complementary with integral action).
notes: |
  Measured (twip run experiments/sensing.yaml, --jobs 2, 3.3 min). Reduced and full give the
  same limits to the bisection's 2 % everywhere (no turning: full = reduced to integrator
  accuracy), so the numbers below hold for both. At 12 V and 5 ms:
  - Largest initial tilt: full-state lqr 0.1355 rad; lqg 0.1331 (98 %); lqi 0.1238 (91 %);
    cf 0.1262 (93 %); cf_raw 0.1308 (97 %); cf_i 0.1111 (82 %); lqg_i 0.1238 (91 %). A tilt
    is in the filter's state: LQG fixes it from its first reading (docs/estimation.md, "First
    reading") and then recovers like LQR.
  - Largest 20 ms push: lqr 0.246 N s; lqg 0.150 (61 %); lqi 0.178 (72 %); cf 0.273 (111 %);
    cf_raw 0.164 (67 %); cf_i 0.184 (75 %); lqg_i 0.119 (48 %). The push is a force the
    Kalman filter's model does not have (its process noise is a motor voltage, which moves
    v' and pitch'' in other proportions); with realistic noise the filter leans on that
    model, and the push's acceleration, which the accelerometer does measure, ends up as
    errors of pitch and speed. Probes on reduced at 5 ms (not shipped): near-ideal sensors
    (gyro 1e-6 rad/s, accel 1e-5 m/s^2, 1e6 counts) let LQG recover 0.39 N s, more than LQR,
    because the measured push acceleration then acts at once, as in cf (which reads it as
    tilt: 111 %); 10 or 100 times the process noise does not help (0.145 N s). A force
    disturbance state in the filter is the design this points to.
  - Sampling 1 -> 10 ms costs lqr 3 % of its push tolerance (0.250 -> 0.242) and lqg 12 %
    (0.168 -> 0.148); tilt limits move by at most 2 %, except cf_raw (0.1331 -> 0.1099 on
    reduced at 10 ms).
  - The accelerometer's motion terms: cf_raw, which reads v' + h pitch'' as tilt (about
    0.1 rad of false tilt per m/s^2), keeps 60 % of cf's push tolerance at 5 ms (0.164 vs
    0.273) and 69 % at 1 ms; for the tilt start it is 4 % better than cf at 1 and 5 ms and
    14 % worse at 10 ms.
  - 2 deg slope, final s after 8 s (full, 5 ms): lqr -76.6 mm (the offset K_s s that balances
    the slope); lqi -0.8 um; lqg +6.5 mm: the flat-ground filter reads the accelerometer's
    gravity from the true vertical, so its pitch is off by about the slope and the LQR
    balances at another point; lqg_i +2.4 mm (it zeroes the estimate's s error, not the
    filter's bias); cf -73 mm, cf_raw -13 mm, cf_i +0.5 mm.
  - No run lifted a wheel, slipped, or fell in the nominal scenarios (0.1 N s push, 0.1 rad
    tilt, the slope).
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
