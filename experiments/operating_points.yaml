# Designing at the operating point (issue 13): LQR designed at upright rest vs designed at the
# steady motion it runs in, on a 3 deg slope and in a 0.5 m/s, 2 rad/s circle, on reduced,
# exact and full, with a growing push about the steady motion.
# Run: build/twip run experiments/operating_points.yaml -o results/operating_points
name: operating_points
description: >
  How much does designing at the operating point buy? LQR (Bryson weights) designed at upright
  rest vs at each scenario's own trim (design_point: {}), holding a 3 deg slope and driving a
  0.5 m/s, 2 rad/s circle, pushed at t = 4 s with growing impulses.
notes: |
  `lqr_rest` is u = -K0 (y - y_ref), K0 from the linearization at upright rest. `lqr_op` is
  u = u_trim - K (y - y_ref), K from the linearization at the scenario's trim (pitch and wheel
  voltages of the steady motion), the reference moving along it (s = v t, heading = w t,
  pitch = the trim's). On the slope the rest design must find the trim voltage from its own
  error: it settles where -K0 y = u_trim, an s offset (docs/control.md derives it); the
  operating-point design has none. In the circle the rest design lacks the turning trim's
  voltages (back-EMF of each wheel and the pitch the centripetal load needs), so it runs
  behind the reference in s and heading. The push sweep (scenario.disturbances[0].impulse,
  at the COM height) asks which design keeps the robot up after the larger push.
  The pitch-settling criterion of the outcome table measures |pitch| < 0.01 rad about upright,
  which a robot on a 3 deg slope never reaches (its trim leans 0.09 rad): read the status
  (ok = stayed up) and the errors in the design-point table instead.
robot: ../models/paper.yaml
models: [reduced, exact, full]
controllers:
  - {name: lqr_rest, type: lqr}
  - {name: lqr_op, type: lqr, design_point: {}}
scenarios:
  - name: slope3                 # 3 deg ground slope, from upright rest
    duration: 8
    slope: 0.05235987755982988
    disturbances: [{type: impulse, t: 4, impulse: 0, height: 0.07}]
  - name: circle                 # on the steady circle from t = 0
    duration: 8
    x0: {v: 0.5, heading_rate: 2}
    reference: [{t: 0, v: 0.5, heading_rate: 2}]
    disturbances: [{type: impulse, t: 4, impulse: 0, height: 0.07}]
sweeps:
  - {param: "scenario.disturbances[0].impulse", values: [0, 1, 2, 3, 4]}
