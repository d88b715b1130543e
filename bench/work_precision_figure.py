#!/usr/bin/env python3
"""Work-precision figure (bench/bench_work_precision.cpp): CPU per 10 s run against the
largest pitch error from the exact solution, one panel per control mode, one line per
(model, integrator) over its accuracy settings or timesteps.
Usage: work_precision_figure.py WORK_PRECISION.csv OUT.png"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(csv_path, png_path):
    rows = list(csv.DictReader(open(csv_path)))
    modes = ["continuous", "1 kHz ZOH"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, mode in zip(axes, modes):
        lines = defaultdict(list)
        for r in rows:
            if r["mode"] != mode:
                continue
            method = r["setting"].split(",")[0]
            lines[(r["model"], method)].append((float(r["max_pitch_error_rad"]), 1e3 * float(r["cpu_s"])))
        for (model, method), pts in sorted(lines.items()):
            pts = [p for p in pts if p[0] > 0 and p[0] != float("inf")]
            if not pts:
                continue
            pts.sort()
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"{model} ({method})")
        ax.set_title(f"{mode}: LQR from 0.1 rad, 10 s")
        ax.set_xlabel("max |pitch - exact solution| (rad)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("CPU per 10 s run (ms)")
    axes[1].legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
