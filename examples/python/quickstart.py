"""twip from Python in one page: linearize, design, simulate, plot.

Run:  PYTHONPATH=build/python /usr/bin/python3 examples/python/quickstart.py [OUT.png]
(or without PYTHONPATH after `cmake --install build`). Notebook-style: each block stands alone.
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files, no display: the same in CI and on a laptop
import matplotlib.pyplot as plt
import numpy as np

import twip

# 1. The robot and its linearization at upright rest (x' = A x + B u, u = [V_R, V_L]).
robot = twip.RobotParams()  # the paper's robot; twip.RobotParams.load("models/paper.yaml")
A, B = twip.linearize("paper", robot)
print("open-loop poles:", np.round(np.sort(np.linalg.eigvals(A).real), 3))
print("controllable:", twip.ctrb_rank(A, B) == 6)

# 2. Design: LQR with Bryson weights (SLICOT SB02OD underneath).
K, P, poles = twip.lqr(A, B, np.diag([400, 4, 100, 1, 100, 1.0]), np.diag([1 / 144, 1 / 144]))
print("LQR closed-loop poles:", np.round(np.sort(poles.real), 2))

# 3. Simulate the nonlinear model from a 10 degree tilt with that gain, and with a law
#    written in Python (the same u = -K e through a 1 kHz zero-order hold).
x0 = {"pitch": np.deg2rad(10)}
builtin = twip.simulate("paper", robot, twip.Gains(K), x0=x0, duration=4.0)
digital = twip.simulate("paper", robot,
                        twip.PythonController(lambda t, e, z: -K @ e, control_dt=0.001),
                        x0=x0, duration=4.0)
for name, res in (("continuous", builtin), ("python 1 kHz", digital)):
    settled = res.metrics["pitch_settling_0.01rad_s"]  # None: not within the run
    print(f"{name}: {res.status}, peak |V| {res.metrics['peak_abs_voltage_V']:.2f} V, "
          f"|pitch| <= 0.01 rad from {settled if settled is None else round(settled, 3)} s on")

# 4. Plot pitch and voltage.
out = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"
fig, (ax_pitch, ax_volts) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
for name, res in (("continuous", builtin), ("python 1 kHz", digital)):
    ax_pitch.plot(res.t, np.rad2deg(res.pitch), label=name)
    ax_volts.plot(res.t, res.V_R, label=name)
ax_pitch.set_ylabel("pitch (deg)")
ax_volts.set_ylabel("V_R (V)")
ax_volts.set_xlabel("t (s)")
ax_pitch.legend()
fig.tight_layout()
fig.savefig(out, dpi=80)
print("wrote", out)
