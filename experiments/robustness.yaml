# How far can the paper robot be pushed, and how wrong can it be? Regions of attraction and
# parametric robust stability of pp, PISMC, LQR (continuous and at 5 ms) and LQG at 12 V
# (docs/robustness.md). Run:
#   build/twip run experiments/robustness.yaml -o results/robustness --jobs 2
name: robustness
description: >
  pp, PISMC, LQR (continuous and sampled at 5 ms) and LQG at 12 V, designed on the nominal
  paper robot: the region of attraction on exact (rays, two recovery maps, the certified
  inner estimate against the sampled boundary, a Monte-Carlo volume) with the rays checked
  on full, and the robust stability margin of each loop over the paper's mass-variation
  range (chassis mass 1.13 to 3.13 kg).
notes: |
  The paper claims PISMC as the robust choice. Two readings of robustness answer differently.
  The margin over the mass range (robustness.vary, the chassis mass from 1.13 to 3.13 kg at
  scale k = 1) is a property of the linearized loop; the region of attraction is the
  saturated nonlinear loop's. The tables below give both for the same five loops.
robot: ../models/paper.yaml
models: [exact, full]
controllers:
  - {name: pp, type: pp, saturation: 12}
  - {name: pismc, type: pismc, saturation: 12, control_dt: 0.001}
  - {name: lqr, type: lqr, saturation: 12}
  - {name: lqg, type: lqg, saturation: 12, control_dt: 0.005}
  # LQR's K sampled at LQG's period from the true state: the hold's cost without the sensors'
  - {name: lqr_5ms, type: lqr, saturation: 12, control_dt: 0.005}
scenario: {x0: {pitch: 0.05}, duration: 5}
trajectories: none
roa:
  # Back at rest within the noise the sensed loops keep (lqg reads a noisy IMU and encoders,
  # the sgn PISMC chatters at 1 kHz): the default 1e-2 rad/s would count their settled runs
  # as failures. 15 s: the slowest loop pole (lqr's -2.1 +- 1.8i) decays e^-31 by then.
  criterion: {pitch: 0.005, pitch_rate: 0.05, v: 0.05, heading_rate: 0.05, duration: 15}
  certify: true            # pp, lqr, lqr_5ms (static state feedback); pismc and lqg say why not
  map_models: [exact]      # the maps and the volume on exact; the rays on exact and full
  slices:
    - {axes: [pitch, pitch_rate], box: [-0.5, 0.5, -5, 5], grid: 41, rays: 32}
    - {axes: [pitch, v], box: [-0.3, 0.3, -0.6, 0.6], grid: 41, rays: 32}
  volume: {box: {pitch: 0.3, pitch_rate: 3, v: 0.5}, samples: 1000}
robustness:
  vary: chassis_mass=1.13..3.13
