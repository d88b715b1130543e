name: every_key
description: every key of the experiment format once
robot: paper.yaml
set: {chassis_mass: 1.2, motor_inductance: 0.001}
models: [paper, reduced, full]
model_options: {accuracy: 1e-8, constraint_tolerance: 1e-10, max_step: 0, integrator: rk-merson}
scenario:
  x0: {s: 0, v: 0, pitch: 0.1, pitch_rate: 0, heading: 0, heading_rate: 0}
  duration: 2
  sample_dt: 0.01
  stop_pitch: 1.2
  voltage_offset: {R: 2, L: -2, from: 1.0}
  slope: 0.05
  disturbances:
    - {type: impulse, t: 1.0, impulse: 0.5, height: 0.1, width: 0.001}
    - {type: force_pulse, t: 2, duration: 0.1, force: 3, height: 0.1}
    - {type: torque_step, t: 3, torque: 0.05}
    - {type: torque_pulse, t: 4, duration: 0.1, torque: 0.2}
controllers:
  - {name: pp, type: pp, placement: decoupled, balance_poles: [-1, -9, -50, -80],
     heading_poles: [-100, -150], design_model: reduced, control_dt: 0, saturation: 0,
     reference: {s: 0, heading: 0}}
  - {name: sb, type: pp, placement: slicot, poles: [-1, -9, -50, -80, -100, -150]}
  - {name: pismc, type: pismc, eta: 100, C: [[7899, 5400, 20, 200, 77, 500],
     [81, 1, 600, 91, 150, 13]], boundary_layer: 0.1, control_dt: 0.001}
  - {name: lqr, type: lqr, Q: [400, 4, 100, 1, 100, 1], R: [0.00694, 0.00694], saturation: 12}
  - {name: k, type: gains, gains: gains.json}
  - {name: off, type: none}
pole_split_study: false
split_poles: [-1, -9, -50, -80, -100, -150]
report: paper
