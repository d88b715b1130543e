#!/usr/bin/python3
"""Loop-analysis figures for an experiment folder (run by `twip run` / `twip merge` after
plot_results.py; Debian python3-matplotlib).

Reads OUT/margins/index.json and the frequency responses it lists (twip's
frequency_response_csv: loop, omega_radps, re/im of the loop broken at V_R and at V_L,
sigma_max of S and T); writes each pairing's figure (Bode magnitude and phase of the loop at
each input, sigma_max(S) and sigma_max(T), Nyquist of both) to the name the index gives, via a
temporary file then a rename. No index (a paper report): nothing to draw, exit 0.
"""
import cmath
import csv
import json
import math
import os
import signal
import sys

sys.dont_write_bytecode = True  # no __pycache__ beside the scripts in the source tree
from script_exit import die_now, run_guarded  # noqa: E402 - beside this script

signal.signal(signal.SIGINT, die_now)
signal.signal(signal.SIGTERM, die_now)

import matplotlib  # noqa: E402 - after the handlers: a Ctrl-C while importing

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"continuous": "-", "sampled": "--"}
INPUTS = ("V_R", "V_L")


def read_response(path):
    """{loop: {"w": [...], "V_R": [complex], "V_L": [complex], "S": [...], "T": [...]}}"""
    loops = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            d = loops.setdefault(row["loop"], {"w": [], "V_R": [], "V_L": [], "S": [], "T": []})
            d["w"].append(float(row["omega_radps"]))
            for i in INPUTS:
                d[i].append(complex(float(row["re_" + i]), float(row["im_" + i])))
            d["S"].append(float(row["sigma_max_S"]))
            d["T"].append(float(row["sigma_max_T"]))
    return loops


def unwrapped_degrees(values):
    """Phase in degrees, continuous along the frequency axis."""
    out, previous = [], None
    for v in values:
        p = math.degrees(cmath.phase(v))
        if previous is not None:
            p += 360.0 * round((previous - p) / 360.0)
        out.append(p)
        previous = p
    return out


def nyquist_points(values, limit=5.0):
    """Points of l clipped radially to |l| <= limit, so the region around -1 stays readable."""
    clipped = [v if abs(v) <= limit else v / abs(v) * limit for v in values]
    return [v.real for v in clipped], [v.imag for v in clipped]


def draw(loops, title):
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for name, d in loops.items():
        for i, colour in zip(INPUTS, ("C0", "C1")):
            label = "%s, loop at %s" % (name, i)
            magnitude = [20 * math.log10(max(abs(v), 1e-300)) for v in d[i]]
            ax[0][0].semilogx(d["w"], magnitude, STYLE[name], color=colour, label=label)
            ax[1][0].semilogx(d["w"], unwrapped_degrees(d[i]), STYLE[name], color=colour, label=label)
            x, y = nyquist_points(d[i])
            ax[1][1].plot(x, y, STYLE[name], color=colour, label=label)
        ax[0][1].loglog(d["w"], d["S"], STYLE[name], color="C2", label=name + ": sigma_max(S)")
        ax[0][1].loglog(d["w"], d["T"], STYLE[name], color="C3", label=name + ": sigma_max(T)")
    ax[0][0].axhline(0, color="grey", lw=0.5)
    ax[0][0].set(ylabel="|L| (dB)", title="Bode magnitude")
    ax[1][0].set(xlabel="omega (rad/s)", ylabel="arg L (deg)", title="Bode phase")
    ax[0][1].set(xlabel="omega (rad/s)", ylabel="sigma_max", title="Sensitivity (both inputs)")
    t = [2 * math.pi * k / 200 for k in range(201)]
    ax[1][1].plot([math.cos(a) for a in t], [math.sin(a) for a in t], ":", color="grey", lw=0.8)
    ax[1][1].plot([-1], [0], "rx")
    ax[1][1].set(xlabel="Re L", ylabel="Im L", title="Nyquist (|L| clipped at 5)", aspect="equal")
    for a in ax.flat:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def save(fig, path):
    # "<name>.tmp.<pid>.0": the pattern twip removes once <pid> is dead (a killed script)
    tmp = "%s.tmp.%d.0" % (path, os.getpid())
    try:
        fig.savefig(tmp, dpi=90, format="png")
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)


def main(args):
    if len(args) != 1:
        print("usage: plot_margins.py OUT_DIR", file=sys.stderr)
        return 2
    out = args[0]
    index_path = os.path.join(out, "margins", "index.json")
    if not os.path.exists(index_path):
        return 0
    with open(index_path) as f:
        index = json.load(f)
    for entry in index:
        loops = read_response(os.path.join(out, entry["file"]))
        pairing = entry.get("label", "%s / %s" % (entry["controller"], entry["model"]))
        title = "%s: loop broken at the motor inputs" % pairing
        save(draw(loops, title), os.path.join(out, entry["figure"]))
    return 0


if __name__ == "__main__":
    sys.exit(run_guarded(lambda: main(sys.argv[1:]), "plot_margins.py"))
