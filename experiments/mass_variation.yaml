# Robustness to mass variation: controllers designed on the nominal robot, run on robots with a
# payload, a moved COM and other wheels. Run:
#   build/twip run experiments/mass_variation.yaml -o results/mass_variation
name: mass_variation
description: >
  Controllers designed on the nominal (paper) robot, run on robots with a point payload of
  0-2 kg on the chassis axis 0.15 m above the axle, the chassis COM height scaled 0.5-1.5,
  and the wheel radius scaled 0.9-1.1, from a 15 deg tilt.
notes: |
  The payload moves the chassis COM up (0.15 m is above the nominal 0.07 m COM) and adds
  mass: the open-loop unstable pole sqrt(m g l / I) of the pendulum rises and the motor
  authority per unit tilt drops, so the fixed gains designed for the nominal robot lose
  margin. The recovery maps show where stability (closed-loop eigenvalues of the run model's
  linearization, each varied robot linearized anew) and simulated recovery from 15 deg part.
robot: ../models/paper.yaml
payload: {mass: 0, height: 0.15}
models: [reduced, full]
controllers:
  - {name: pp, type: pp, design_model: reduced}
  - {name: pismc, type: pismc, design_model: reduced, control_dt: 0.001}
  - {name: lqr, type: lqr, design_model: reduced}
scenario: {x0: {pitch: 0.2617993878}, duration: 5}
sweeps:
  - {param: payload.mass, values: [0, 0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2]}
  - {param: robot.com_height, scale: [0.5, 0.75, 1, 1.25, 1.5]}
  - {param: robot.wheel_radius, scale: [0.9, 1, 1.1]}
