name: block
robot: paper.yaml
models:
  - reduced
scenario:
  x0:
    pitch: 0.5
  disturbances:
    - type: torque_step
      t: 0.5
      torque: 0.01
controllers:
  - name: lqr
    type: lqr
