# a negative state weight
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: x, type: lqr, Q: [400, 4, 100, 1, 100, -1]}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
