# a roll inertia breaking the triangle inequality
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
sweeps:
  - {param: robot.chassis_roll_inertia, values: [0.004, 0.1]}
