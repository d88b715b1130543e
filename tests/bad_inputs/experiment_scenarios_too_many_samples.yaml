# 1e12 output samples
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, duration: 1e6, sample_dt: 1e-6}
