# a list where a number belongs
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: x, type: pismc, eta: [1, 2]}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
