# reference times go back
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, reference: [{t: 1, v: 0.5}, {t: 0.5, v: 0}]}
