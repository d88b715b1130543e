# duration given twice inside a scenario
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - name: tilt
    duration: 0.5
    duration: 5
