# lag is not a measurement key
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, measurement: {lag: 0.01}}
