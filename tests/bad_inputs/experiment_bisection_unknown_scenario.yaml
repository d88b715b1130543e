# no scenario push
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
bisection: {param: scenario.x0.pitch, low: 0, high: 1, scenarios: [push]}
