# Model mismatch: controllers designed on `paper` and on `reduced`, run on every model.
# Where does the reduced model stop being trustworthy? Run:
#   build/twip run experiments/mismatch.yaml -o results/mismatch
name: mismatch
description: >
  Pole placement, PISMC and LQR designed on the paper's equations and on the consistent
  reduced model, each run on paper, reduced, exact and full: tilt recovery, a heading step, turning
  while balancing at several rates, a forward-speed change.
notes: |
  Sources of mismatch, from the derivations (docs/models.md):
  - paper vs the others: the paper applies the motor torque to the chassis with the wheel's
    sign, so its pitch authority B[pitch_rate] is 8.4x weaker and its heading gain 6.2x larger;
    a gain designed on it is far too strong in pitch on the real dynamics, and a gain designed
    on the real dynamics is too weak on it. Mismatch against full is large in every scenario.
  - reduced vs full: identical without turning (full adds only 3D pitch-yaw coupling). When
    turning at rate w, full's pitch equation gains (M_p l^2 + I_roll - I_yaw) w^2 sin(pitch) cos(pitch)
    (a destabilizing stiffness that grows with w^2 and with the tilt) and its yaw inertia
    depends on pitch; the reduced model has neither. So the reduced-vs-full mismatch is zero to
    integrator accuracy without turning and grows with the turn rate and with the tilt during
    the turn.
  - exact vs full: the same equations in closed form (Kane, rolling embedded): differences
    at integrator accuracy in every scenario; exact's rows show what reduced's dropped terms
    cost, without Simbody's cost.
  - mujoco vs full: soft wheel contact with finite friction (mujoco_friction 1): slip and
    penetration of ~1 mm. Where the command asks more torque than friction passes to the
    ground (pp_paper's thousands of volts; pp_reduced from 30 deg, in the speed change and the
    drive-turn) mujoco's wheels spin and the run fails, while full's rigid rolling, which
    never slips, recovers: those recoveries need a friction no real wheel has.
robot: ../models/paper.yaml
models: [paper, reduced, exact, full, mujoco]
controllers:
  - {name: pp_paper, type: pp, design_model: paper}
  - {name: pp_reduced, type: pp, design_model: reduced}
  - {name: pismc_paper, type: pismc, design_model: paper, control_dt: 0.001}
  - {name: pismc_reduced, type: pismc, design_model: reduced, control_dt: 0.001}
  - {name: lqr_paper, type: lqr, design_model: paper}
  - {name: lqr_reduced, type: lqr, design_model: reduced}
scenarios:
  - {name: tilt5, x0: {pitch: 0.0872664626}, duration: 5}
  - {name: tilt15, x0: {pitch: 0.2617993878}, duration: 5}
  - {name: tilt30, x0: {pitch: 0.5235987756}, duration: 5}
  - name: heading_step         # heading reference steps to 0.5 rad at t = 0
    duration: 5
    reference: [{t: 0, heading: 0.5}]
  # Turning while balancing: already turning at w, tilted 0.1 rad, heading reference ramping.
  - {name: turn1, x0: {pitch: 0.1, heading_rate: 1}, duration: 5, reference: [{t: 0, heading_rate: 1}]}
  - {name: turn2, x0: {pitch: 0.1, heading_rate: 2}, duration: 5, reference: [{t: 0, heading_rate: 2}]}
  - {name: turn4, x0: {pitch: 0.1, heading_rate: 4}, duration: 5, reference: [{t: 0, heading_rate: 4}]}
  - {name: turn8, x0: {pitch: 0.1, heading_rate: 8}, duration: 5, reference: [{t: 0, heading_rate: 8}]}
  # Driving a circle: 0.5 m/s and 2 rad/s from rest, references ramping from t = 0.5 s.
  - name: drive_turn
    duration: 5
    reference: [{t: 0}, {t: 0.5, v: 0.5, heading_rate: 2}]
  - name: speed_change         # forward speed reference 0 -> 0.5 m/s at t = 1 s
    duration: 5
    reference: [{t: 0}, {t: 1, v: 0.5}]
  - name: differential_voltage # +-1 V differential command from t = 1 s (feedback still on)
    duration: 5
    voltage_offset: {R: 1, L: -1, from: 1}
trajectories: all
animations:
  - {scenario: drive_turn, controller: lqr_reduced, models: [reduced, full], file: drive_turn_reduced_vs_full.gif}
