# negative output period
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, sample_dt: -0.01}
