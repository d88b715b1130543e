#!/usr/bin/python3
"""Figures of `twip roa --plot FILE`, `twip robustness --plot FILE` and `twip compare --plot
FILE` (Debian
python3-matplotlib): reads the command's JSON (FILE.json, written beside the figure) and
writes FILE (PNG) via a temporary file then a rename (plot_margins.save).

- roa with slices ("slices": `twip roa --slice`, a study's roa.slices): per slice the recovery
  map of its two states (recovered grid points filled), side by side, the sampled boundary (each boundary ray's largest recovered state) and, when the JSON has
  "certificate" = {"P": n x n by the first n states, "level": c} (V = x^T P x <= c,
  `twip roa --certify`, n = 4: s, v, pitch, pitch_rate), the certified ellipse on the slice
  (the other states 0).
- robustness: per loop (continuous, sampled) the parameter box: two parameters as the plane
  of both, with the nominal robot, the box scaled by the certified lower bound, the box
  scaled by the upper bound and the destabilising point over the loop's rate map
  ("rate_map"); one parameter as the slowest rate along it.
- compare: per measured channel, the log and the model's run over time, with the NRMSE.
- a study (--study DIR): the same figures of each entry of DIR/roa.json with slices
  (figures/roa_<controller>_<model>.png) and of DIR/robustness.json with rate maps
  (figures/robustness_<controller>.png).
Usage: plot_figure.py FILE.json FILE.png | plot_figure.py --study DIR
"""
import os
import json
import math
import sys

sys.dont_write_bytecode = True  # no __pycache__ beside the scripts in the source tree
from plot_margins import plt, save  # noqa: E402 - beside this script (Agg backend, handlers)
from script_exit import run_guarded  # noqa: E402

STATES = ("s", "v", "pitch", "pitch_rate", "heading", "heading_rate")
UNITS = {"s": "m", "v": "m/s", "pitch": "rad", "pitch_rate": "rad/s", "heading": "rad",
         "heading_rate": "rad/s"}


def ellipse(P, level, ix, iy):
    """Points of x^T P x = level in the plane of states ix, iy (the others 0)."""
    a, b, c = P[ix][ix], P[ix][iy], P[iy][iy]
    points = []
    for k in range(201):
        t = 2 * math.pi * k / 200
        dx, dy = math.cos(t), math.sin(t)
        q = a * dx * dx + 2 * b * dx * dy + c * dy * dy
        r = math.sqrt(level / q) if q > 0 else float("nan")
        points.append((r * dx, r * dy))
    return points


def draw_slices(out):
    fig, axes = plt.subplots(1, len(out["slices"]), figsize=(6 * len(out["slices"]), 5),
                             squeeze=False)
    for ax, s in zip(axes[0], out["slices"]):
        draw_slice(ax, out, s)
    fig.tight_layout()
    return fig


def draw_slice(ax, out, s):
    x, y = s["x"], s["y"]
    ax.pcolormesh(s["xs"], s["ys"], s["recovered"], shading="nearest", cmap="Greens", vmin=0.0,
                  vmax=1.5, alpha=0.6)  # failed white, recovered green
    ax.plot([], [], "s", color="tab:green", alpha=0.6, label="recovered (grid)")
    if s["boundary"]:
        pts = [(b["limit_state"].get(x, 0.0), b["limit_state"].get(y, 0.0)) for b in s["boundary"]]  # zeros omitted
        pts.append(pts[0])
        ax.plot(*zip(*pts), "k.-", label="sampled boundary (rays)")
    # `twip roa --certify`: V = x^T P x <= level, P by the first len(P) states (4: the
    # straight-motion subspace s, v, pitch, pitch_rate); drawn when both axes are among them.
    cert = out.get("certificate")
    if cert and cert.get("P") and (cert.get("level") or 0) > 0:
        names = STATES[:len(cert["P"])]
        if x in names and y in names:
            e = ellipse(cert["P"], cert["level"], names.index(x), names.index(y))
            ax.plot(*zip(*e), "b-", label="certified level set")
    ax.set(xlabel="%s (%s)" % (x, UNITS[x]), ylabel="%s (%s)" % (y, UNITS[y]),
           title="%s / %s: recovery map" % (out["model"], out["controller"]))
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(True, alpha=0.3)


def box_corners(m, keys, k):
    lo = [m["nominal"][q] - k * m["ranges"][q]["minus"] for q in keys]
    hi = [m["nominal"][q] + k * m["ranges"][q]["plus"] for q in keys]
    return lo, hi


def draw_box(ax, m, keys):
    rm = m.get("rate_map")
    if rm:
        mesh = ax.pcolormesh(rm["axes"][0], rm["axes"][1], rm["rate"], shading="nearest",
                             cmap="coolwarm", vmin=-max(abs(v) for r in rm["rate"] for v in r),
                             vmax=max(abs(v) for r in rm["rate"] for v in r))
        ax.figure.colorbar(mesh, ax=ax, label="slowest closed-loop rate (1/s)")
        ax.contour(rm["axes"][0], rm["axes"][1], rm["rate"], levels=[0.0], colors="k")
    for k, style, label in ((m.get("lower"), "g-", "certified (lower bound)"),
                            (m["upper"], "r--", "upper bound")):
        if k is None:
            continue
        lo, hi = box_corners(m, keys, k)
        ax.plot([lo[0], hi[0], hi[0], lo[0], lo[0]], [lo[1], lo[1], hi[1], hi[1], lo[1]], style,
                label="%s k = %.4g" % (label, k))
    ax.plot(m["nominal"][keys[0]], m["nominal"][keys[1]], "ko", label="nominal")
    if "destabilising_point" in m:
        p = m["destabilising_point"]
        ax.plot(p[keys[0]], p[keys[1]], "rx", markersize=10, label="destabilising point")
    ax.set(xlabel=keys[0], ylabel=keys[1])


def draw_line(ax, m, key):
    rm = m.get("rate_map")
    if rm:
        ax.plot(rm["axes"][0], rm["rate"], "k-", label="slowest closed-loop rate")
    ax.axhline(0.0, color="grey", lw=0.8)
    for k, style, label in ((m.get("lower"), "g", "certified"), (m["upper"], "r", "upper")):
        if k is not None:
            lo, hi = box_corners(m, [key], k)
            ax.axvspan(lo[0], hi[0], color=style, alpha=0.12, label="%s k = %.4g" % (label, k))
    if "destabilising_point" in m:
        ax.axvline(m["destabilising_point"][key], color="r", ls="--", label="destabilising point")
    ax.set(xlabel=key, ylabel="rate (1/s)")


def draw_robustness(out):
    loops = [name for name in ("continuous", "sampled") if name in out]
    fig, axes = plt.subplots(1, len(loops), figsize=(6.5 * len(loops), 5), squeeze=False)
    for ax, name in zip(axes[0], loops):
        m = out[name]
        keys = m["rate_map"]["keys"] if "rate_map" in m else sorted(m["ranges"])
        (draw_box if len(keys) == 2 else draw_line)(ax, m, keys if len(keys) == 2 else keys[0])
        ax.set_title("%s / %s: %s loop" % (out["model"], out["controller"], name))
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def draw_comparison(out):
    c = out["comparison"]
    channels = c["channels"]
    fig, axes = plt.subplots(len(channels), 1, figsize=(7, 1.6 + 1.5 * len(channels)), sharex=True,
                             squeeze=False)
    for ax, name, measured, simulated in zip(axes[:, 0], channels, c["measured"], c["simulated"]):
        ax.plot(c["t"], measured, "k-", lw=1.2, label="measured (log)")
        ax.plot(c["t"], simulated, "r--", lw=1.0, label="simulated (%s)" % out["model"])
        e = out["nrmse"].get(name)
        ax.set_ylabel("%s (%s)" % (name, UNITS[name]), fontsize=8)
        ax.set_title("%s: NRMSE %s" % (name, "%.3g" % e if e is not None else "n/a (constant)"),
                     fontsize=8)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle("%s vs %s / %s (run %s)" % (out["log"], out["model"], out["controller"],
                                             out["status"]), fontsize=9)
    fig.tight_layout()
    return fig


def study_figures(folder):
    """The figures of a study's roa.json and robustness.json entries (the commands' own)."""
    figures = os.path.join(folder, "figures")
    os.makedirs(figures, exist_ok=True)
    for name, wanted, draw, stem in (
            ("roa.json", lambda e: e.get("slices"), draw_slices,
             lambda e: "roa_%s_%s.png" % (e["controller"], e["model"])),
            ("robustness.json", lambda e: any("rate_map" in e.get(k, {}) for k in ("continuous", "sampled")),
             draw_robustness, lambda e: "robustness_%s.png" % e["controller"])):
        path = os.path.join(folder, name)
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for entry in json.load(f):
                if wanted(entry):
                    save(draw(entry), os.path.join(figures, stem(entry)))
    return 0


def main(args):
    if len(args) == 2 and args[0] == "--study":
        return study_figures(args[1])
    if len(args) != 2:
        print("usage: plot_figure.py FILE.json FILE.png | plot_figure.py --study DIR",
              file=sys.stderr)
        return 2
    with open(args[0]) as f:
        out = json.load(f)
    if out.get("slices"):
        save(draw_slices(out), args[1])
    elif "comparison" in out:
        save(draw_comparison(out), args[1])
    elif "continuous" in out or "sampled" in out:
        save(draw_robustness(out), args[1])
    else:
        print("twip: error: %s: no slice, robustness bounds or comparison to draw" % args[0],
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(run_guarded(lambda: main(sys.argv[1:]), "plot_figure.py"))
