# Disturbance rejection: pushes, a chassis torque step and a ground slope, on reduced and full.
# Run: build/twip run experiments/disturbance.yaml -o results/disturbance
name: disturbance
description: >
  The largest horizontal push each controller recovers from (bisection to 1 %), the response
  to a reference push, and the steady state under a step chassis torque and a ground slope;
  the paper's controllers with unlimited voltage and with a 12 V supply, LQR for reference.
notes: |
  Physics to read the numbers by. A push of impulse J at height h above the axle changes the
  forward momentum and the angular momentum about the contact line at once; the controller
  must then move the wheels under the COM. With unlimited voltage, the high-gain pole placement
  can recover from pushes far beyond what any real motor delivers, so the 12 V variants are
  the physically meaningful limit. A constant chassis torque tau (or a slope a, which tilts
  gravity by a) needs a constant motor torque in steady state: state feedback without
  integral action holds it with a constant error in tilt and position (or a constant drift
  speed), while PISMC's integral state z removes the error of C e, not of each state.
robot: ../models/paper.yaml
models: [reduced, full]
controllers:
  - {name: pp, type: pp}
  - {name: pismc, type: pismc, control_dt: 0.001}
  - {name: lqr, type: lqr}
  - {name: pp_12V, type: pp, saturation: 12}
  - {name: pismc_12V, type: pismc, control_dt: 0.001, saturation: 12}
  - {name: lqr_12V, type: lqr, saturation: 12}
scenarios:
  - name: push                 # 0.1 N s at the chassis COM height (0.07 m) at t = 1 s
    duration: 6
    disturbances: [{type: impulse, t: 1, impulse: 0.1, height: 0.07, width: 0.001}]
  - name: push_high            # the same push 0.2 m above the axle (top of a taller chassis)
    duration: 6
    disturbances: [{type: impulse, t: 1, impulse: 0.1, height: 0.2, width: 0.001}]
  - name: torque_step          # 0.02 N m about the axle on the chassis from t = 1 s
    duration: 6
    disturbances: [{type: torque_step, t: 1, torque: 0.02}]
  - name: slope                # 2 deg ground slope (rising ahead) from t = 0
    duration: 6
    slope: 0.0349065850
bisection:
  param: scenario.disturbances[0].impulse
  low: 0
  high: 20                     # N s
  tolerance: 0.01
  scenarios: [push, push_high]
trajectories: all
