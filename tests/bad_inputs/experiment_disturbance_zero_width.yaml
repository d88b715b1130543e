# an impulse of zero width
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, disturbances: [{type: impulse, t: 0.1, impulse: 0.1, width: 0}]}
