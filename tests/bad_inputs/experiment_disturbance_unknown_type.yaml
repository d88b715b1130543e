# an unknown disturbance
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, disturbances: [{type: shove, t: 1}]}
