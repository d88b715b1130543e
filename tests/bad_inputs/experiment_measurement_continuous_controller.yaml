# noise needs a sampled controller; lqr is continuous
name: corpus
robot: robot.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: tilt, measurement: {noise: {pitch: 0.01}}}
