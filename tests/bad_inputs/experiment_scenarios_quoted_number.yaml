# a quoted duration
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, duration: "5"}
