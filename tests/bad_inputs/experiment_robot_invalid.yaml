# the robot file has a negative radius
name: corpus
robot: model_negative_radius.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
