# an unstable pole
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: x, type: pp, balance_poles: [1, -9, -50, -80]}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
