# a gain file of 3 rows
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: x, type: gains, gains: gains_three_rows.json}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
