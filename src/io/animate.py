#!/usr/bin/python3
"""Animated GIF of one or two twip trajectories (run by `twip animate`; needs Debian's
python3-matplotlib and python3-pil).

usage: animate.py -o OUT.gif [--params MODEL.yaml] [--fps N] [--speed X] [--max-frames N]
                  [--labels A,B] TRAJ.csv [TRAJ2.csv]

Each trajectory gets one row: left a side view (ground, wheels of radius r with a spoke showing
the wheel angle, chassis rod from the axle (s, r) to the COM (s + l sin pitch, r + l cos pitch);
pitch > 0 leans toward +s), right a top view (path x(t), y(t) so far, the axle of length D
perpendicular to the heading, an arrow along the heading; heading > 0 counter-clockwise).
Conventions: docs/conventions.md.

The side view is seen from the robot's right (screen out of the page = -a2): wheel and chassis
rotations about +a2 appear clockwise, so rolling forward (toward +s, to the right) turns the
spoke clockwise and a forward lean tips the chassis to the right.

Bad input prints `twip: error: FILE: row N: column C: VALUE: problem` (row N = line N of the
file, the header is row 1) to stderr and exits 2. The GIF is written to a temporary name in the
output directory and renamed, so a failed run never leaves a partial GIF.
"""
import argparse
import errno
import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ beside the scripts in the source tree
from script_exit import run_guarded, shown  # noqa: E402 - beside this script

REQUIRED = ["t", "s", "v", "pitch", "pitch_rate", "heading", "heading_rate", "x", "y",
            "V_R", "V_L"]
PAPER = {"wheel_radius": 0.051, "com_height": 0.07, "wheel_track": 0.2}
MAX_FRAMES_LIMIT = 5000
# A trajectory row is a few hundred characters: a longer line is not a trajectory CSV (binary
# data, /dev/zero), refused as soon as it is read instead of filling memory.
MAX_LINE_CHARS = 1 << 16
# A model file is a dozen lines.
MAX_PARAMS_CHARS = 1 << 20
# A GIF frame's delay is a 16-bit count of centiseconds.
MAX_FRAME_DELAY_S = 655.35


class InputError(Exception):
    pass


def fail(*parts):
    raise InputError(": ".join(shown(p) for p in parts))


def text_lines(path, max_total=None):
    """(line number, line without its end) of a text file, read incrementally; undecodable
    bytes become U+FFFD (and then fail as "not a number"), a line longer than MAX_LINE_CHARS
    or a file longer than max_total characters is refused while reading. A leading UTF-8 byte
    order mark (spreadsheets write one) is dropped, as the YAML readers drop it."""
    try:
        f = open(path, encoding="utf-8-sig", errors="replace")
    except OSError as e:
        fail(path, "cannot read: " + (e.strerror or str(e)))
    total = 0
    with f:
        number = 0
        while True:
            try:
                line = f.readline(MAX_LINE_CHARS + 1)
            except OSError as e:
                fail(path, "cannot read: " + (e.strerror or str(e)))
            if not line:
                return
            number += 1
            total += len(line)
            if len(line) > MAX_LINE_CHARS:
                fail(path, "row %d" % number, "line longer than %d characters" % MAX_LINE_CHARS,
                     "not a text file of the expected kind")
            if max_total is not None and total > max_total:
                fail(path, "file longer than %d characters" % max_total, "not a model file")
            yield number, line.rstrip("\r\n")


# ------------------------------------------------------------------ input
def read_params(path):
    """wheel_radius, com_height, wheel_track from a flat `key: value  # comment` YAML file."""
    found, lines_of = {}, {}
    for number, line in text_lines(path, MAX_PARAMS_CHARS):
        text = line.split("#", 1)[0].rstrip()
        if not text.strip() or text[0].isspace() or ":" not in text:
            continue
        key, value = (p.strip() for p in text.split(":", 1))
        if key not in PAPER:
            continue
        if key in lines_of:
            fail(path, "line %d" % number, key, value or "<empty>",
                 "duplicated key (first on line %d)" % lines_of[key])
        lines_of[key] = number
        try:
            x = float(value)
        except ValueError:
            fail(path, "line %d" % number, key, value or "<empty>", "not a number")
        if not (math.isfinite(x) and x > 0):
            fail(path, "line %d" % number, key, value, "must be a finite number > 0")
        found[key] = x
    missing = [k for k in PAPER if k not in found]
    if missing:
        fail(path, "missing key(s) " + ", ".join(missing))
    return found


def read_sidecar_geometry(trajectory):
    """The robot of TRAJ.csv's sidecar TRAJ.csv.json (twip writes it beside every trajectory:
    docs/io.md), or None when there is none."""
    path = trajectory + ".json"
    if not os.path.isfile(path):
        return None
    text = "".join(line + "\n" for _, line in text_lines(path, MAX_PARAMS_CHARS))
    try:
        robot = json.loads(text)["robot"]
        geom = {k: robot[k] for k in PAPER}
    except (ValueError, KeyError, TypeError):
        fail(path, "robot", "not a twip trajectory sidecar (no robot with %s)" % ", ".join(PAPER))
    for key, x in geom.items():
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not (math.isfinite(x) and x > 0):
            fail(path, "robot." + key, str(x), "must be a finite number > 0")
    return geom


def read_trajectory(path):
    """Columns as lists of floats, checked: header, numbers, finite, >= 2 rows, t increasing."""
    lines = text_lines(path)
    _, header_line = next(lines, (1, ""))
    if not header_line.strip() and not any(line.strip() for _, line in lines):
        fail(path, "empty file")
    header = [c.strip() for c in header_line.split(",")]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        fail(path, "row 1", "header", header_line.strip() or "<empty>",
             "missing required column(s) " + ", ".join(missing))
    duplicates = sorted({c for c in header if header.count(c) > 1})
    if duplicates:
        fail(path, "row 1", "header", header_line.strip(),
             "duplicate column(s) " + ", ".join(duplicates))
    width, t_column = len(header), header.index("t")
    rows = []
    previous_t = None
    isfinite = math.isfinite
    for number, line in lines:
        if not line.strip():
            continue  # a trailing blank line
        cells = line.split(",")
        if len(cells) != width:
            fail(path, "row %d" % number, "%d cells" % len(cells), line.strip(),
                 "expected %d cells as in the header" % width)
        try:
            values = [float(c) for c in cells]  # float() ignores surrounding blanks
            bad = not all(map(isfinite, values))
        except ValueError:
            bad = True
        if bad:  # the slow path only to name the first bad cell
            for name, cell in zip(header, (c.strip() for c in cells)):
                try:
                    value = float(cell)
                except ValueError:
                    fail(path, "row %d" % number, "column " + name, cell or "<empty>", "not a number")
                if not isfinite(value):
                    fail(path, "row %d" % number, "column " + name, cell, "not finite (NaN or inf)")
        t = values[t_column]
        if previous_t is not None and not t > previous_t:
            fail(path, "row %d" % number, "column t", cells[t_column].strip(),
                 "t must increase (previous row has t = %s)" % repr(previous_t))
        previous_t = t
        rows.append(values)
    columns = {name: list(column) for name, column in zip(header, zip(*rows))} if rows else \
        {name: [] for name in header}
    n = len(columns["t"])
    if n < 2:
        fail(path, "%d data row%s" % (n, "" if n == 1 else "s"), "need at least 2")
    return columns


# ------------------------------------------------------------------ drawing
def nearest_index(ts, t):
    """Index of the sample of sorted `ts` nearest to t (clamped to the ends)."""
    import bisect
    i = bisect.bisect_left(ts, t)
    if i <= 0:
        return 0
    if i >= len(ts):
        return len(ts) - 1
    return i if ts[i] - t < t - ts[i - 1] else i - 1


class Robot:
    """The artists of one row (side view + top view) and their per-frame update."""

    def __init__(self, fig, ax_side, ax_top, traj, label, geom):
        import matplotlib.patches as mp
        self.traj, self.label = traj, label
        self.r, self.l, self.D = geom["wheel_radius"], geom["com_height"], geom["wheel_track"]
        r, l, D = self.r, self.l, self.D
        n = len(traj["t"])
        self.phi_R = traj.get("wheel_angle_R") or [s / r for s in traj["s"]]
        self.phi_L = traj.get("wheel_angle_L") or [s / r for s in traj["s"]]
        self.ax_side, self.ax_top = ax_side, ax_top

        # side view: a window of fixed width that follows the axle; fixed ground ticks show motion
        self.half_width = max(1.6 * (r + l), 2.5 * r)
        height = 2 * r + 1.3 * l
        ax_side.set_aspect("equal")
        ax_side.set_ylim(-0.25 * height, 1.15 * height)
        ax_side.set_xlabel("s [m]")
        ax_side.set_yticks([])
        ax_side.set_title("")
        ax_side.axhline(0.0, color="0.3", lw=1.5, zorder=1)
        # ground hatch at fixed positions along s (redrawn per frame for the visible window)
        self.tick_step = 10 ** math.floor(math.log10(max(self.half_width / 3, 1e-6)))
        self.tick_y = (-0.06 * height, 0.0)
        (self.ticks,) = ax_side.plot([], [], color="0.6", lw=0.8, zorder=1)
        self.wheel_L = mp.Circle((0, r), r, fill=True, fc="0.85", ec="0.45", lw=1.2, ls="--",
                                 zorder=2)
        self.wheel_R = mp.Circle((0, r), r, fill=True, fc=(0.55, 0.7, 0.9, 0.45), ec="navy",
                                 lw=1.8, zorder=4)
        ax_side.add_patch(self.wheel_L)
        ax_side.add_patch(self.wheel_R)
        (self.spoke_L,) = ax_side.plot([], [], color="0.45", lw=1.2, zorder=2)
        (self.spoke_R,) = ax_side.plot([], [], color="navy", lw=2.0, zorder=5)
        # the chassis is drawn over the near wheel so that its lean stays readable
        (self.rod,) = ax_side.plot([], [], color="firebrick", lw=5, solid_capstyle="round",
                                   zorder=4.5)
        (self.com,) = ax_side.plot([], [], "o", color="k", ms=6, zorder=6)
        (self.axle,) = ax_side.plot([], [], "o", color="k", ms=3, zorder=6)
        self.text = ax_side.text(0.02, 0.97, "", transform=ax_side.transAxes, va="top",
                                 ha="left", fontsize=8, family="monospace")
        ax_side.set_ylabel(label, fontsize=9)

        # top view: fixed limits covering the whole path
        xs, ys = traj["x"], traj["y"]
        pad = 0.9 * D
        x0, x1 = min(xs) - pad, max(xs) + pad
        y0, y1 = min(ys) - pad, max(ys) + pad
        span = max(x1 - x0, y1 - y0)
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        ax_top.set_aspect("equal")
        ax_top.set_xlim(cx - span / 2, cx + span / 2)
        ax_top.set_ylim(cy - span / 2, cy + span / 2)
        ax_top.set_xlabel("x [m]")
        ax_top.set_ylabel("y [m]")
        ax_top.grid(True, lw=0.4, color="0.85")
        (self.path,) = ax_top.plot([], [], color="tab:green", lw=1.2, zorder=2)
        (self.axle_top,) = ax_top.plot([], [], color="k", lw=2, zorder=3)
        (self.wheel_top_R,) = ax_top.plot([], [], color="navy", lw=5, solid_capstyle="butt",
                                          zorder=4)
        (self.wheel_top_L,) = ax_top.plot([], [], color="0.45", lw=5, solid_capstyle="butt",
                                          zorder=4)
        self.arrow = None
        self.n = n

    def update(self, t_frame):
        import matplotlib.patches as mp
        tr = self.traj
        i = nearest_index(tr["t"], t_frame)
        r, l, D = self.r, self.l, self.D
        s, pitch, heading = tr["s"][i], tr["pitch"][i], tr["heading"][i]
        # side view (screen x = s, screen y = height); rotations about +a2 are clockwise here
        self.ax_side.set_xlim(s - self.half_width, s + self.half_width)
        step = self.tick_step
        tx, ty = [], []
        for k in range(math.floor((s - self.half_width) / step) - 1,
                       math.ceil((s + self.half_width) / step) + 2):
            tx += [k * step, k * step - 0.4 * step, float("nan")]
            ty += [self.tick_y[0], self.tick_y[1], float("nan")]
        self.ticks.set_data(tx, ty)
        self.wheel_L.center = (s, r)
        self.wheel_R.center = (s, r)
        for line, phi, frac in ((self.spoke_L, self.phi_L[i], 0.9), (self.spoke_R, self.phi_R[i], 1.0)):
            line.set_data([s, s + frac * r * math.sin(phi)], [r, r + frac * r * math.cos(phi)])
        com = (s + l * math.sin(pitch), r + l * math.cos(pitch))
        self.rod.set_data([s, com[0]], [r, com[1]])
        self.com.set_data([com[0]], [com[1]])
        self.axle.set_data([s], [r])
        ended = " (ended)" if t_frame > tr["t"][-1] + 1e-12 else ""
        self.text.set_text("t = %7.3f s%s\npitch   = %+7.3f rad (%+6.1f deg)\n"
                           "heading = %+7.3f rad (%+6.1f deg)"
                           % (tr["t"][i], ended, pitch, math.degrees(pitch), heading,
                              math.degrees(heading)))
        # top view: a1 = (cos, sin) forward, a2 = (-sin, cos) toward the left wheel
        x, y = tr["x"][i], tr["y"][i]
        a1 = (math.cos(heading), math.sin(heading))
        a2 = (-math.sin(heading), math.cos(heading))
        self.path.set_data(tr["x"][: i + 1], tr["y"][: i + 1])
        right = (x - D / 2 * a2[0], y - D / 2 * a2[1])
        left = (x + D / 2 * a2[0], y + D / 2 * a2[1])
        self.axle_top.set_data([right[0], left[0]], [right[1], left[1]])
        for line, c in ((self.wheel_top_R, right), (self.wheel_top_L, left)):
            line.set_data([c[0] - r * a1[0], c[0] + r * a1[0]], [c[1] - r * a1[1], c[1] + r * a1[1]])
        if self.arrow is not None:
            self.arrow.remove()
        length = 0.8 * D
        self.arrow = mp.FancyArrow(x, y, length * a1[0], length * a1[1], width=0.06 * D,
                                   head_width=0.25 * D, head_length=0.25 * D,
                                   length_includes_head=True, color="firebrick", zorder=5)
        self.ax_top.add_patch(self.arrow)


def process_is_dead(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:
        return False
    return False


def remove_stale_temporaries(directory, name):
    """Removes ".NAME.tmp-<pid>.gif" files of processes that no longer exist (a killed
    animation); a live process's file is kept."""
    prefix, suffix = ".%s.tmp-" % name, ".gif"
    try:
        entries = os.listdir(directory)
    except OSError:
        return
    for entry in entries:
        pid = entry[len(prefix):-len(suffix)]
        if entry.startswith(prefix) and entry.endswith(suffix) and pid.isdigit() \
                and process_is_dead(int(pid)):
            try:
                os.remove(os.path.join(directory, entry))
            except OSError:
                pass


def frame_timing(duration, fps, speed, max_frames):
    """(frames, delay per frame in s) playing `duration` s at `speed` times real time; a delay
    a GIF cannot hold (over 655.35 s, e.g. --speed 1e-300) is refused naming --speed."""
    natural = duration * fps / speed
    frames = max(2, min(max_frames, int(math.floor(min(natural, max_frames) + 1e-9)) + 1))
    delay = duration / speed / (frames - 1)
    if not delay <= MAX_FRAME_DELAY_S:
        fail("command line", "--speed", speed,
             "gives a frame delay of %.3g s; a GIF frame lasts at most %g s (use a larger "
             "--speed)" % (delay, MAX_FRAME_DELAY_S))
    return frames, delay


def reserve_output(out):
    """Creates the temporary file the GIF is written to (next to `out`, renamed at the end), so
    an unwritable destination is refused before any input is read or any frame drawn."""
    directory = os.path.dirname(os.path.abspath(out))
    remove_stale_temporaries(directory, os.path.basename(out))
    tmp = os.path.join(directory, ".%s.tmp-%d.gif" % (os.path.basename(out), os.getpid()))
    try:
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as e:
        fail(out, "cannot write in " + directory + ": " + (e.strerror or str(e)))
    return tmp


def render(trajs, labels, geom, out, tmp, fps, speed, max_frames):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import PillowWriter

    t0 = min(tr["t"][0] for tr in trajs)
    t1 = max(tr["t"][-1] for tr in trajs)
    duration = t1 - t0
    frames, delay = frame_timing(duration, fps, speed, max_frames)
    times = [t0 + duration * k / (frames - 1) for k in range(frames)]
    # GIF frame delay so that playback runs at `speed` times real time
    writer_fps = 1.0 / delay

    rows = len(trajs)
    fig, axes = plt.subplots(rows, 2, figsize=(9, 3.6 * rows), squeeze=False,
                             gridspec_kw={"width_ratios": [1.3, 1]})
    robots = [Robot(fig, axes[k][0], axes[k][1], trajs[k], labels[k], geom) for k in range(rows)]
    axes[0][0].set_title("side view (from the right)", fontsize=9)
    axes[0][1].set_title("top view", fontsize=9)
    fig.tight_layout()

    try:
        writer = PillowWriter(fps=writer_fps)
        with writer.saving(fig, tmp, dpi=80):
            for t in times:
                for robot in robots:
                    robot.update(t)
                writer.grab_frame()
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)
    return frames


def main(argv):
    p = argparse.ArgumentParser(prog="twip animate", description=__doc__.split("\n")[0])
    p.add_argument("trajectories", nargs="+")
    p.add_argument("-o", dest="out", required=True)
    p.add_argument("--params")
    p.add_argument("--fps", type=float, default=25.0)
    p.add_argument("--speed", type=float, default=1.0)
    p.add_argument("--max-frames", type=int, default=400)
    p.add_argument("--labels")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    try:
        if len(a.trajectories) > 2:
            fail("command line", "trajectories", " ".join(a.trajectories), "give one or two")
        for flag, value in (("--fps", a.fps), ("--speed", a.speed)):
            if not (math.isfinite(value) and value > 0):
                fail("command line", flag, value, "must be > 0")
        if not 2 <= a.max_frames <= MAX_FRAMES_LIMIT:
            fail("command line", "--max-frames", a.max_frames,
                 "must be an integer from 2 to %d" % MAX_FRAMES_LIMIT)
        if not a.out.lower().endswith(".gif"):
            fail("command line", "-o", a.out, "the output must end in .gif")
        if a.labels is not None:
            labels = a.labels.split(",")
            if len(labels) != len(a.trajectories):
                fail("command line", "--labels", a.labels,
                     "need %d label(s), one per trajectory" % len(a.trajectories))
        else:
            labels = [os.path.basename(t) for t in a.trajectories]
        # The output's directory (exists, is a directory) and the output itself (not a
        # directory) are checked by `twip animate` (src/cli/animate_command.cpp) before this
        # runs; reserve_output refuses any destination it cannot write in.
        tmp = reserve_output(a.out)
    except InputError as e:
        print("twip: error: %s" % e, file=sys.stderr)
        return 2
    try:
        try:
            geom = read_params(a.params) if a.params else (
                read_sidecar_geometry(a.trajectories[0]) or dict(PAPER))
            trajs = [read_trajectory(path) for path in a.trajectories]
            frames = render(trajs, labels, geom, a.out, tmp, a.fps, a.speed, a.max_frames)
        except InputError as e:
            print("twip: error: %s" % e, file=sys.stderr)
            return 2
        except OSError as e:  # a full disk (ENOSPC), a file-size limit (EFBIG), ...
            reason = e.strerror or os.strerror(e.errno or errno.EIO)
            print("twip: error: %s: cannot write: %s" % (shown(a.out), shown(reason)),
                  file=sys.stderr)
            return 2
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    if not a.quiet:
        print("wrote %s (%d frames)" % (a.out, frames))
    return 0


if __name__ == "__main__":
    sys.exit(run_guarded(lambda: main(sys.argv[1:]), "animate.py"))
