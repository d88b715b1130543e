#!/usr/bin/python3
"""Figures for an experiment folder (run by `twip run` and `twip merge`; Debian python3-matplotlib).

Reads OUT/experiment.json, OUT/runs.csv (and bisection.csv, trajectories/*.csv); writes PNGs
under OUT/figures/, each to a temporary name then renamed, so none is ever half-written:
  paper report: <controller>_<heading|tilt|position>.png, every model overlaid (Figs. 4-9)
  study report: <scenario>_<controller>.png time histories (first sweep point), models overlaid;
                map_<scenario>_<controller>.png recovery maps over the first two sweep axes;
                scatter_<controller>.png for random sampling; bisection_<scenario>.png
                (the limit against the first sweep axis, a line per controller x model);
                mismatch.png (max tilt difference against full).
A map with one row or column is drawn as a line plot; a figure with nothing to plot is not
drawn. figures/figures.json lists what each figure plots (kind, axes labels and scales, lines)
and each skipped figure with its reason; figures/axes.json (written by twip beforehand) gives
the unit of each swept or bisected parameter. `plot_results.py --describe OUT` prints it.
"""
import csv
import json
import math
import os
import signal
import sys
import types

sys.dont_write_bytecode = True  # no __pycache__ beside the scripts in the source tree
from script_exit import die_now, run_guarded  # noqa: E402 - beside this script

# Until run_guarded: a Ctrl-C while matplotlib is imported ends the script with no traceback.
signal.signal(signal.SIGINT, die_now)
signal.signal(signal.SIGTERM, die_now)

import matplotlib  # noqa: E402 - after the handlers: a Ctrl-C while importing

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402


def load_columns():
    """The column names of runs.csv, bisection.csv and pole_splits.csv as attributes
    (COL.status == "status"), from run_columns.json beside this script: the description the
    C++ column tables are checked against, so a renamed column fails here, not silently."""
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "run_columns.json")) as f:
        d = json.load(f)
    names = [n for table in ("runs", "bisection") for part in d[table].values() for n in part]
    names += d["pole_splits"]
    return types.SimpleNamespace(**{n: n for n in names if n.isidentifier()})


COL = load_columns()


def read_table(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_trajectory(path):
    rows = read_table(path)
    return {k: [float(r[k]) for r in rows] for k in rows[0].keys()} if rows else None


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


DESCRIPTION = {"figures": [], "skipped": []}
UNITS = {}


def label(param):
    """A parameter with its unit, e.g. "payload.mass (kg)"."""
    unit = UNITS.get(param, "")
    return f"{param} ({unit})" if unit else param


def scale_for(values):
    """Linear unless the positive data span more than 10x (then log)."""
    v = [abs(x) for x in values if x is not None and math.isfinite(x) and x != 0]
    return "log" if v and min(x for x in values if x is not None and math.isfinite(x)) > 0 \
        and max(v) > 10 * min(v) else "linear"


def describe(name, kind, ax=None, lines=0, **extra):
    entry = {"file": name, "kind": kind, "lines": lines}
    if ax is not None:
        entry.update(x=ax.get_xlabel(), y=ax.get_ylabel(), xscale=ax.get_xscale(),
                     yscale=ax.get_yscale())
    entry.update(extra)
    DESCRIPTION["figures"].append(entry)


def skip(name, reason):
    DESCRIPTION["skipped"].append({"file": name, "reason": reason})


def save(fig, out, name):
    path = os.path.join(out, "figures", name)
    # "<name>.tmp.<pid>.0": the pattern twip removes once <pid> is dead (a killed script)
    tmp = "%s.tmp.%d.0" % (path, os.getpid())
    try:
        fig.savefig(tmp, dpi=100, format="png")
        os.replace(tmp, path)
    except OSError as e:  # name the figure (a failed write has no file name of its own)
        raise OSError(e.errno, e.strerror or str(e), path) from e
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)


def unique(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def plot_models(ax, data, column):
    """One line per (model, status, trajectory) in data. Runs that stopped early are dashed and
    the y-range follows the runs that finished, so a fallen run does not flatten the others."""
    finished = [d[column] for _, status, d in data if d and status == "ok"]
    for model, status, d in data:
        if d:
            ax.plot(d["t"], d[column], "-" if status == "ok" else "--",
                    label=model + ("" if status == "ok" else f" ({status})"))
    if finished:
        lo, hi = min(min(v) for v in finished), max(max(v) for v in finished)
        pad = 0.1 * (hi - lo) if hi > lo else 0.05 * max(1.0, abs(hi))  # flat: centred
        ax.set_ylim(lo - pad, hi + pad)


def paper_figures(out, runs):
    quantities = [("heading", "heading", "heading δ (rad)"), ("tilt", "pitch", "tilt θ (rad)"),
                  ("position", "s", "position s (m)")]
    for ctrl in unique(r[COL.controller] for r in runs):
        data = [(r[COL.model], r[COL.status], read_trajectory(os.path.join(out, r[COL.trajectory])))
                for r in runs if r[COL.controller] == ctrl and r[COL.trajectory]]
        for tag, column, label in quantities:
            # Whole run on the left, the first 0.6 s (the recovery) on the right.
            fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), gridspec_kw={"width_ratios": [2, 1]})
            for ax, zoom in zip(axes, (False, True)):
                plot_models(ax, data, column)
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
            describe(f"{ctrl}_{tag}.png", "time_history", axes[0], len(data))
            save(fig, out, f"{ctrl}_{tag}.png")


def time_histories(out, runs):
    panels = [("pitch", "pitch (rad)"), ("s", "s (m)"), ("v", "v (m/s)"),
              ("heading", "heading (rad)"), ("heading_rate", "heading rate (rad/s)"),
              ("V_R", "V_R (V)")]
    groups = unique((r[COL.scenario], r[COL.controller]) for r in runs
                    if r[COL.point] == "0" and r[COL.trajectory])
    for scenario, ctrl in groups:
        data = [(r[COL.model], r[COL.status], read_trajectory(os.path.join(out, r[COL.trajectory])))
                for r in runs if r[COL.point] == "0" and r[COL.scenario] == scenario
                and r[COL.controller] == ctrl and r[COL.trajectory]]
        fig, axes = plt.subplots(2, 3, figsize=(13, 6))
        for ax, (column, label) in zip(axes.flat, panels):
            plot_models(ax, data, column)
            ax.set_xlabel("time (s)")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes.flat[0].legend(fontsize=8)
        fig.suptitle(f"{scenario}: {ctrl}")
        fig.tight_layout()
        describe(f"{scenario}_{ctrl}.png", "time_history", axes.flat[0], len(data))
        save(fig, out, f"{scenario}_{ctrl}.png")


def recovery_maps(out, runs, experiment):
    """Per scenario and controller: a panel per (third-axis value, model) over the first two
    sweep axes; colour = tilt overshoot where the run recovered, grey where it did not. With
    more than three axes a cell holds several runs and shows the fraction recovered."""
    sweeps = experiment["sweeps"]
    a0 = sweeps[0]["param"]
    a1 = sweeps[1]["param"] if len(sweeps) > 1 else None
    a2 = sweeps[2]["param"] if len(sweeps) > 2 else None
    many = len(sweeps) > 3
    models = experiment["models"]
    for scenario in unique(r[COL.scenario] for r in runs):
        for ctrl in unique(r[COL.controller] for r in runs):
            sel = [r for r in runs if r[COL.scenario] == scenario and r[COL.controller] == ctrl]
            x0 = sorted(unique(float(r[a0]) for r in sel))
            x1 = sorted(unique(float(r[a1]) for r in sel)) if a1 else [0.0]
            x2 = sorted(unique(float(r[a2]) for r in sel)) if a2 else [None]
            if not many and (len(x0) == 1 or len(x1) == 1):
                recovery_lines(out, sel, scenario, ctrl, models,
                               a1 if len(x0) == 1 and a1 else a0, a2, x2)
                continue
            fig, axes = plt.subplots(len(x2), len(models), figsize=(4.2 * len(models), 3.4 * len(x2)),
                                     squeeze=False)
            for row, z in enumerate(x2):
                for ax, model in zip(axes[row], models):
                    cells = {}
                    for r in sel:
                        if r[COL.model] == model and (a2 is None or float(r[a2]) == z):
                            key = (x1.index(float(r[a1])) if a1 else 0, x0.index(float(r[a0])))
                            cells.setdefault(key, []).append(r)
                    grid = [[math.nan] * len(x0) for _ in x1]
                    fail = [[0.0] * len(x0) for _ in x1]
                    for (j, i), rs in cells.items():
                        ok = [r for r in rs if r[COL.recovered] == "1"]
                        if many:
                            grid[j][i] = len(ok) / len(rs)
                        elif ok:
                            grid[j][i] = number(ok[0][COL.pitch_overshoot_rad]) or 0.0
                        else:
                            fail[j][i] = 1.0
                    ax.imshow(fail, origin="lower", aspect="auto",
                              cmap=ListedColormap(["white", "0.35"]), vmin=0, vmax=1)
                    im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
                    ax.set_xticks(range(len(x0)))
                    ax.set_xticklabels([f"{v:.3g}" for v in x0], rotation=45, fontsize=7)
                    ax.set_yticks(range(len(x1)))
                    ax.set_yticklabels([f"{v:.3g}" for v in x1] if a1 else [""], fontsize=7)
                    ax.set_xlabel(label(a0), fontsize=8)
                    if a1:
                        ax.set_ylabel(label(a1), fontsize=8)
                    title = model + (f", {a2} = {z:.3g}" if a2 else "")
                    ax.set_title(title + " (grey: not recovered)", fontsize=8)
                    fig.colorbar(im, ax=ax,
                                 label="fraction recovered" if many else "tilt overshoot (rad)")
            fig.suptitle(f"recovery map: {ctrl}, {scenario}")
            fig.tight_layout()
            describe(f"map_{scenario}_{ctrl}.png", "map", axes[0][0], 0, panels=len(x2) * len(models))
            save(fig, out, f"map_{scenario}_{ctrl}.png")


def finish_line_plot(out, name, fig, ax, lines, xlabel, ylabel, title):
    """Labels, legend and grid of a one-axes line plot, then describe and save it."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    if lines > 6:  # beside the axes: a legend this long would hide the lines
        fig.set_size_inches(fig.get_size_inches()[0] + 2.5, fig.get_size_inches()[1])
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    else:
        ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    describe(name, "lines", ax, lines)
    save(fig, out, name)


def recovery_lines(out, sel, scenario, ctrl, models, x_param, a2, x2):
    """A map with one row or column: tilt overshoot against the varying axis, a line per model
    (and third-axis value); runs that did not recover are red crosses on the axis."""
    name = f"map_{scenario}_{ctrl}.png"
    fig, ax = plt.subplots(figsize=(7, 4))
    lines, xs = 0, []
    for model in models:
        for z in x2:
            rs = sorted((float(r[x_param]), r) for r in sel if r[COL.model] == model
                        and (a2 is None or float(r[a2]) == z))
            if not rs:
                continue
            xs += [x for x, _ in rs]
            ax.plot([x for x, _ in rs],
                    [number(r[COL.pitch_overshoot_rad]) if r[COL.recovered] == "1" else math.nan
                     for _, r in rs], "o-",
                    label=model + (f", {a2} = {z:.3g}" if a2 and x_param != a2 else ""))
            bad = [x for x, r in rs if r[COL.recovered] != "1"]
            ax.plot(bad, [0.0] * len(bad), "x", color="tab:red")
            lines += 1
    ax.set_xscale(scale_for(xs))
    finish_line_plot(out, name, fig, ax, lines, label(x_param),
                     "tilt overshoot (rad); red x: not recovered", f"recovery: {ctrl}, {scenario}")


def scatter_maps(out, runs, experiment):
    sweeps = experiment["sweeps"]
    a0 = sweeps[0]["param"]
    a1 = sweeps[1]["param"] if len(sweeps) > 1 else None
    for ctrl in unique(r[COL.controller] for r in runs):
        models = experiment["models"]
        fig, axes = plt.subplots(1, len(models), figsize=(4.2 * len(models), 3.6), squeeze=False)
        for ax, model in zip(axes[0], models):
            sel = [r for r in runs if r[COL.controller] == ctrl and r[COL.model] == model]
            for ok, colour, label in (("1", "tab:green", "recovered"), ("0", "tab:red", "not")):
                pts = [r for r in sel if r[COL.recovered] == ok]
                ax.scatter([float(r[a0]) for r in pts],
                           [float(r[a1]) if a1 else 0.0 for r in pts], s=6, c=colour, label=label)
            ax.set_xlabel(label(a0))
            ax.set_ylabel(label(a1) if a1 else "")
            ax.set_title(model, fontsize=9)
            ax.legend(fontsize=7)
        fig.suptitle(f"random sampling: {ctrl}")
        fig.tight_layout()
        describe(f"scatter_{ctrl}.png", "scatter", axes[0][0], 2 * len(models))
        save(fig, out, f"scatter_{ctrl}.png")


def bisection_figures(out, rows, experiment):
    """Without sweeps: a bar per controller x model. With sweeps: the limit against the first
    axis, one line per controller x model (and per value of the other axes)."""
    axes_params = [a["param"] for a in experiment["sweeps"]]
    for scenario in unique(r[COL.scenario] for r in rows):
        name = f"bisection_{scenario}.png"
        sel = [r for r in rows if r[COL.scenario] == scenario]
        param = sel[0][COL.param]  # one search per scenario (experiment.json "bisections")
        if not any(number(r[COL.largest_recovered]) is not None for r in sel):
            skip(name, "no search recovered even at the low end: nothing to plot")
            continue
        if not axes_params:
            labels = [f"{r[COL.controller]}\n{r[COL.model]}" for r in sel]
            values = [number(r[COL.largest_recovered]) or 0.0 for r in sel]
            fig, ax = plt.subplots(figsize=(max(5, 0.9 * len(sel)), 3.6))
            ax.bar(range(len(sel)), values, color="tab:blue")
            ax.set_xticks(range(len(sel)))
            ax.set_xticklabels(labels, fontsize=8)
            ax.set_ylabel(f"largest recovered {label(param)}")
            ax.set_title(f"{scenario}: bisection")
            ax.grid(True, axis="y", alpha=0.3)
            fig.tight_layout()
            describe(name, "bars", ax, len(sel))
            save(fig, out, name)
            continue
        x_param, others = axes_params[0], axes_params[1:]
        fig, ax = plt.subplots(figsize=(7, 4))
        lines, ys = 0, []
        # One colour per controller, one line style per model: many controllers stay legible
        # (matplotlib's cycle repeats after 10 lines).
        controllers = unique(r[COL.controller] for r in sel)
        models = unique(r[COL.model] for r in sel)
        palette = plt.get_cmap("tab10" if len(controllers) <= 10 else "tab20")
        styles = [("o", "-"), ("s", "--"), ("^", ":"), ("d", "-.")]
        for key in unique((r[COL.controller], r[COL.model]) + tuple(r[p] for p in others) for r in sel):
            pts = sorted((float(r[x_param]), number(r[COL.largest_recovered])) for r in sel
                         if (r[COL.controller], r[COL.model]) + tuple(r[p] for p in others) == key)
            extra = ", ".join(f"{p} = {v}" for p, v in zip(others, key[2:]))
            marker, style = styles[models.index(key[1]) % len(styles)]
            ax.plot([p[0] for p in pts], [math.nan if p[1] is None else p[1] for p in pts],
                    marker=marker, linestyle=style, color=palette(controllers.index(key[0]) % palette.N),
                    label=f"{key[0]} / {key[1]}" + (f" ({extra})" if extra else ""))
            ys += [p[1] for p in pts]
            lines += 1
        ax.set_xscale(scale_for([float(r[x_param]) for r in sel]))
        ax.set_yscale(scale_for(ys))
        finish_line_plot(out, name, fig, ax, lines, label(x_param), f"largest recovered {label(param)}",
                         f"{scenario}: bisection limit against {x_param}")


def mismatch_figure(out, runs):
    """One panel per model compared with full; a bar per (scenario, controller) where both
    runs finished ok (a failed run's difference measures the failure, not the model)."""
    sel = [r for r in runs if r.get(COL.max_diff_vs_full_pitch) and r[COL.point] == "0"]
    if not sel:
        return  # no model compared with full: not a figure of this study
    full_ok = {(r[COL.group]): r[COL.status] == "ok" for r in runs if r[COL.model] == "full"}
    scenarios = unique(r[COL.scenario] for r in sel)
    controllers = unique(r[COL.controller] for r in sel)
    models = unique(r[COL.model] for r in sel)
    fig, axes = plt.subplots(len(models), 1, figsize=(max(7, 1.0 * len(scenarios)), 3.2 * len(models)),
                             squeeze=False)
    width = 0.8 / max(1, len(controllers))
    drawn = []
    for ax, model in zip(axes[:, 0], models):
        for k, ctrl in enumerate(controllers):
            vals = []
            for s in scenarios:
                v = [number(r[COL.max_diff_vs_full_pitch]) for r in sel
                     if r[COL.scenario] == s and r[COL.controller] == ctrl and r[COL.model] == model
                     and r[COL.status] == "ok" and full_ok.get(r[COL.group], False)]
                vals.append(max(v[0], 1e-16) if v and v[0] is not None else math.nan)
            ax.bar([i + k * width for i in range(len(scenarios))], vals, width, label=ctrl)
            drawn += [v for v in vals if math.isfinite(v)]
        ax.set_yscale(scale_for(drawn))
        ax.set_xticks([i + 0.4 - width / 2 for i in range(len(scenarios))])
        ax.set_xticklabels(scenarios, rotation=20, fontsize=8)
        ax.set_ylabel("max |pitch - pitch_full| (rad)")
        ax.set_title(f"{model} against full (bars only where both runs finished ok)", fontsize=9)
        ax.legend(fontsize=7, ncol=3)
        ax.grid(True, axis="y", alpha=0.3)
    if not drawn:
        plt.close(fig)
        skip("mismatch.png", "no run and its full partner both finished ok: no difference to show")
        return
    fig.tight_layout()
    describe("mismatch.png", "bars", axes[0, 0], len(controllers) * len(models))
    save(fig, out, "mismatch.png")


def main(out):
    with open(os.path.join(out, "experiment.json")) as f:
        experiment = json.load(f)
    units_file = os.path.join(out, "figures", "axes.json")
    if os.path.exists(units_file):
        with open(units_file) as f:
            UNITS.update(json.load(f)["units"])
    try:
        draw(out, experiment)
    finally:
        write_description(out)


def write_description(out):
    path = os.path.join(out, "figures", "figures.json")
    tmp = "%s.tmp.%d.0" % (path, os.getpid())
    with open(tmp, "w") as f:
        json.dump(DESCRIPTION, f, indent=1)
    os.replace(tmp, path)


def design_point_figure(out, runs, experiment):
    """Designing at the operating point: per scenario, |final s error| against the first sweep
    axis, a line per controller x model (controllers with a design point solid, rest dashed);
    runs that did not finish ok are red crosses on the axis."""
    op = {c["name"] for c in experiment["controllers"] if c.get("design_point") is not None}
    if not op:
        return
    name = "design_point.png"
    if not experiment["sweeps"] or not runs:
        skip(name, "no sweep axis to plot the design-point comparison against")
        return
    x_param = experiment["sweeps"][0]["param"]
    scenarios = unique(r[COL.scenario] for r in runs)
    fig, axes = plt.subplots(1, len(scenarios), figsize=(5.5 * len(scenarios), 4), squeeze=False)
    lines = 0
    for ax, scenario in zip(axes[0], scenarios):
        sel = [r for r in runs if r[COL.scenario] == scenario]
        for ctrl in unique(r[COL.controller] for r in sel):
            for model in unique(r[COL.model] for r in sel):
                rs = sorted((float(r[x_param]), r) for r in sel
                            if r[COL.controller] == ctrl and r[COL.model] == model)
                ok = [(x, abs(number(r[COL.final_s_error_m]))) for x, r in rs if r[COL.status] == "ok"]
                ax.plot([x for x, _ in ok], [y for _, y in ok], "o-" if ctrl in op else "s--",
                        label=f"{ctrl} / {model}")
                bad = [x for x, r in rs if r[COL.status] != "ok"]
                ax.plot(bad, [0.0] * len(bad), "x", color="tab:red")
                lines += 1
        ax.set_xlabel(label(x_param))
        ax.set_ylabel("|final s error| (m); red x: did not stay up")
        ax.set_title(scenario, fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    fig.suptitle("designed at rest vs at the operating point")
    fig.tight_layout()
    describe(name, "lines", axes[0][0], lines, panels=len(scenarios))
    save(fig, out, name)


def draw(out, experiment):
    runs = read_table(os.path.join(out, "runs.csv"))
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    if experiment["report"] == "paper":
        paper_figures(out, runs)
        return
    time_histories(out, runs)
    if experiment["sweeps"]:
        if experiment["sampling"]["mode"] == "random":
            scatter_maps(out, runs, experiment)
        else:
            recovery_maps(out, runs, experiment)
    bisection = read_table(os.path.join(out, "bisection.csv"))
    if bisection:
        bisection_figures(out, bisection, experiment)
    mismatch_figure(out, runs)
    design_point_figure(out, runs, experiment)


def usage_then_main(argv):
    if len(argv) == 2 and argv[0] == "--describe":
        with open(os.path.join(argv[1], "figures", "figures.json")) as f:
            print(f.read())
        return 0
    if len(argv) != 1:
        print("twip: error: usage: plot_results.py OUT_DIR | --describe OUT_DIR", file=sys.stderr)
        return 2
    main(argv[0])
    return 0


if __name__ == "__main__":
    sys.exit(run_guarded(lambda: usage_then_main(sys.argv[1:]), "plot_results.py"))
