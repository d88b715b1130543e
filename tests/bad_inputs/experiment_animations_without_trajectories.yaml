# sweeps save no trajectories by default
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
sweeps:
  - {param: scenario.x0.pitch, range: [0.1, 0.3], count: 3}
animations: [{scenario: tilt, controller: lqr, models: [reduced], file: a.gif}]
