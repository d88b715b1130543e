# one parameter swept twice
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
sweeps:
  - {param: scenario.x0.pitch, values: [0.1]}
  - {param: scenario.x0.pitch, values: [0.2]}
