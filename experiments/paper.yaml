# Paper reproduction: Nawawi et al., "Controller Design for Two-wheels Inverted Pendulum
# Mobile Robot Using PISMC". 30 deg initial tilt, all else zero, 10 s, on every model.
# Run: build/twip run experiments/paper.yaml -o results/paper
name: paper
description: pole placement, PISMC (and LQR for reference) from a 30 deg tilt
robot: ../models/paper.yaml
models: [paper, reduced, full]
scenario:
  x0: {pitch: 0.5235987755982988}   # 30 deg
  duration: 10                      # s
  sample_dt: 0.001                  # output sample period, s
  stop_pitch: 1.2                   # rad: beyond this the robot fell
controllers:
  # The paper's poles. The decoupled split gives the heading pair the two fastest poles: the
  # split that recovers from 30 deg with the least voltage (see the pole-split table).
  - name: pp
    type: pp
    placement: decoupled
    balance_poles: [-1, -9, -50, -80]
    heading_poles: [-100, -150]
  # PISMC with the paper's eta and C, K from the same placement. Pure sgn switching makes the
  # right-hand side discontinuous, so it runs as a 1 kHz digital controller (zero-order hold).
  - name: pismc
    type: pismc
    eta: 100
    C: [[7899, 5400, 20, 200, 77, 500], [81, 1, 600, 91, 150, 13]]
    balance_poles: [-1, -9, -50, -80]
    heading_poles: [-100, -150]
    control_dt: 0.001
  # LQR for reference: Bryson weights (docs/control.md).
  - name: lqr
    type: lqr
    Q: [400, 4, 100, 1, 100, 1]
    R: [0.0069444444444444, 0.0069444444444444]
pole_split_study: true
split_poles: [-1, -9, -50, -80, -100, -150]
report: paper
