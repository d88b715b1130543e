# one row of C
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: x, type: pismc, C: [[1,2,3,4,5,6]]}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
