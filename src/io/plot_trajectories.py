#!/usr/bin/python3
"""Figures for an experiment folder (run by `twip run`; needs Debian's python3-matplotlib).

Reads OUT/metrics.json and the trajectory CSVs it lists; writes OUT/figures/<controller>_<q>.png
for q in heading, tilt, position (the paper's Figs. 4-9 layout: one quantity per figure, every
model overlaid). Each PNG is written to a temporary name and renamed, so none is half-written.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

QUANTITIES = [("heading", "heading", "heading δ (rad)"),
              ("tilt", "pitch", "tilt θ (rad)"),
              ("position", "s", "position s (m)")]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0].keys()} if rows else None


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def main(out):
    with open(os.path.join(out, "metrics.json")) as f:
        metrics = json.load(f)
    runs = metrics.get("runs", [])
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    controllers = sorted({r["controller"] for r in runs}, key=[r["controller"] for r in runs].index)
    for ctrl in controllers:
        data = [(r["model"], r["status"], read_csv(os.path.join(out, r["trajectory"])))
                for r in runs if r["controller"] == ctrl and r["trajectory"]]
        for tag, column, label in QUANTITIES:
            # Whole run on the left, the first 0.6 s (the recovery) on the right. Runs that
            # fell or diverged are drawn dashed up to where they stopped, and the y-range
            # follows the runs that finished, so one blow-up does not flatten the rest.
            fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), gridspec_kw={"width_ratios": [2, 1]})
            finished = [d[column] for _, status, d in data if d and status == "ok"]
            for ax, zoom in zip(axes, (False, True)):
                for model, status, d in data:
                    if not d:
                        continue
                    style = "-" if status == "ok" else "--"
                    ax.plot(d["t"], d[column], style,
                            label=model + ("" if status == "ok" else f" ({status})"))
                if finished:
                    lo = min(min(v) for v in finished)
                    hi = max(max(v) for v in finished)
                    pad = 0.1 * (hi - lo) if hi > lo else 0.05
                    ax.set_ylim(lo - pad, hi + pad)
                if zoom:
                    ax.set_xlim(0, 0.6)
                    ax.set_title("first 0.6 s")
                else:
                    ax.set_title(f"{ctrl}: {label.split(' (')[0]}")
                    ax.set_ylabel(label)
                    ax.legend()
                ax.set_xlabel("time (s)")
                ax.grid(True, alpha=0.3)
            fig.tight_layout()
            save(fig, os.path.join(out, "figures", f"{ctrl}_{tag}.png"))


if __name__ == "__main__":
    main(sys.argv[1])
