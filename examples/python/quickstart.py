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

# 1. The robot and its linearization at upright rest (x' = A x + B u, u = [V_R, V_L]), on
#    `exact`: the 3D robot's equations in closed form (the paper's printed model has the
#    wrong physics, docs/models.md).
MODEL = "exact"
robot = twip.RobotParams()  # the paper's robot; twip.RobotParams.load("models/paper.yaml")
A, B = twip.linearize(MODEL, robot)
print("open-loop poles:", np.round(np.sort(np.linalg.eigvals(A).real), 3))
print("controllable:", twip.ctrb_rank(A, B) == 6)

# 2. Design: LQR with Bryson weights (SLICOT SB02OD underneath).
K, P, poles = twip.lqr(A, B, np.diag([400, 4, 100, 1, 100, 1.0]), np.diag([1 / 144, 1 / 144]))
print("LQR closed-loop poles:", np.round(np.sort(poles.real), 2))

# 3. Simulate the nonlinear model from a 10 degree tilt with that gain, and with a law
#    written in Python (the same u = -K e through a 1 kHz zero-order hold).
x0 = {"pitch": np.deg2rad(10)}
builtin = twip.simulate(MODEL, robot, twip.Gains(K), x0=x0, duration=4.0)
digital = twip.simulate(MODEL, robot,
                        twip.PythonController(lambda t, e, z: -K @ e, control_dt=0.001),
                        x0=x0, duration=4.0)
# The voltage it needs: the paper's motors run from a 12 V battery, which this LQR exceeds
# from 10 degrees; the same law limited to 12 V (any kind by name: twip.Controller).
SUPPLY_V = 12.0
limited = twip.simulate(MODEL, robot, twip.Controller("gains", K=K, saturation=SUPPLY_V),
                        x0=x0, duration=4.0)
for name, res in (("continuous", builtin), ("python 1 kHz", digital), ("12 V limit", limited)):
    settled = res.metrics["pitch_settling_0.01rad_s"]  # None: not within the run
    peak = res.metrics["peak_abs_voltage_V"]
    print(f"{name}: {res.status}, peak |V| {peak:.2f} V ({peak / SUPPLY_V:.1f} x a "
          f"{SUPPLY_V:g} V supply), |pitch| <= 0.01 rad from "
          f"{settled if settled is None else round(settled, 3)} s on")

# 4. Plot pitch and voltage.
out = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"
fig, (ax_pitch, ax_volts) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
for name, res in (("continuous", builtin), ("python 1 kHz", digital), ("12 V limit", limited)):
    ax_pitch.plot(res.t, np.rad2deg(res.pitch), label=name)
    ax_volts.plot(res.t, res.V_R, label=name)
ax_pitch.set_ylabel("pitch (deg)")
ax_volts.set_ylabel("V_R (V)")
ax_volts.set_xlabel("t (s)")
ax_pitch.legend()
fig.tight_layout()
fig.savefig(out, dpi=80)
print("wrote", out)
