# an impulse without its impulse
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, disturbances: [{type: impulse, t: 0.1}]}
