# Realism: the paper's controllers under a 12 V supply, 1-20 ms sampling, sensor noise and
# measurement delay. Which still balance, from which initial tilt? Run:
#   build/twip run experiments/realism.yaml -o results/realism
name: realism
description: >
  Pole placement (the paper's poles), PISMC (the paper's eta and C) and LQR for reference,
  each limited to a 12 V supply and run as a digital controller sampled every 1-20 ms, with
  ideal sensors and with noisy, delayed ones, from initial tilts of 0.05-0.52 rad.
notes: |
  The paper's pole placement puts poles down to -150 1/s: its gains (about 3000 V/rad on the
  tilt) saturate a 12 V supply at a few milliradians, and poles that fast are beyond what a
  1-20 ms sampler can realize (the Nyquist rate of 20 ms is 157 rad/s). LQR was designed
  with Bryson weights for 12 V. The noisy scenario adds Gaussian noise (1 mm, 0.01 m/s, 2 mrad,
  0.02 rad/s, 2 mrad, 0.02 rad/s on s, v, pitch, pitch_rate, heading, heading_rate) and a
  5 ms measurement delay.
robot: ../models/paper.yaml
models: [reduced, full]
controllers:
  - {name: pp, type: pp, saturation: 12, control_dt: 0.001}
  - {name: pismc, type: pismc, saturation: 12, control_dt: 0.001}
  - {name: lqr, type: lqr, saturation: 12, control_dt: 0.001}
scenarios:
  - {name: ideal_sensors, duration: 5}
  - name: noisy_delayed
    duration: 5
    measurement:
      noise: {s: 0.001, v: 0.01, pitch: 0.002, pitch_rate: 0.02, heading: 0.002, heading_rate: 0.02}
      delay: 0.005
seed: 2026
sweeps:
  - {param: controller.control_dt, values: [0.001, 0.002, 0.005, 0.01, 0.02]}
  - {param: scenario.x0.pitch, values: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5236]}
