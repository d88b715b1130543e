#!/usr/bin/python3
"""The identification study (issue 24, item 6; docs/identification.md, "The study").

A robot that differs from the nominal paper robot (models/paper.yaml) in mass, COM height,
pitch inertia, motor constant and bearing friction balances under twip's LQR at 200 Hz with
a PRBS on its voltages. Its logs come from the `full` (Simbody) model, with sensor noise and
encoder quantization added the way a real robot's logs carry them. `twip identify` fits the
five keys on `exact` from one log, and a second log with another excitation validates the fit.
`twip compare` then runs the controller on the model before and after calibration against the
held-out log. The same runs are also logged the way a robot without state estimates logs them,
raw gyro and encoder counts only, and fitted by the Kalman predictor; and the robot with gear
backlash, which the fitted model lacks, is logged and fitted too (the wrong-model case). Writes
OUT/report.md: true vs estimated ± SE from each log, and the validation NRMSE before and after
calibration.

    /usr/bin/python3 experiments/identification.py [--twip build/twip] [-o results/identification]

Only the standard library and the twip CLI. Every random draw is seeded: two runs write the
same report.
"""
import argparse
import csv
import json
import math
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER = os.path.join(HERE, "..", "models", "paper.yaml")

# The robot the logs come from: the nominal robot, wrong by 5-20 %, plus bearing friction the
# nominal robot file does not have (its nominal 0 is where the fit starts).
TRUTH = {
    "chassis_mass": 1.30,               # kg (nominal 1.13: +15 %)
    "com_height": 0.063,                # m (0.07: -10 %)
    "chassis_pitch_inertia": 0.00395,   # kg m^2 (0.0041: -3.7 %; the paper robot's roll and yaw allow 0.00382 to 0.00418)
    "motor_torque_constant": 0.005817,  # N m/A (0.006123: -5 %)
    "bearing_viscous_friction": 0.002,  # N m s/rad at each wheel (0)
}
FIT = list(TRUTH)
# The fit scales each key by its starting value, so a key whose nominal is 0 starts elsewhere.
START = {"bearing_viscous_friction": 0.001}

# The sensors of a small balancing robot, as they reach its log (state estimates at 200 Hz):
# a MEMS gyro's rates (MPU-6050 class, ~0.005 deg/s/sqrt(Hz) over 100 Hz: 1e-3 rad/s) and the
# IMU-fused pitch with white noise, wheel odometry quantized by 1024-count encoders (s and
# heading from the wheel angles; v from counts per 5 ms is too coarse to log, so the logged v is
# the driver's filtered encoder speed: modelled as white noise).
NOISE = {"pitch": 2e-4, "pitch_rate": 1e-3, "v": 2e-3, "heading_rate": 1e-3}  # 1-sigma
COUNTS = 1024
# The sensor log: the raw gyro (5 times the state log's rate noise: no fusion filter) and the
# encoders' counts (motor angle relative to the chassis, quantized), no state column.
SENSOR_NOISE = {"gyro_pitch": 5e-3, "gyro_yaw": 5e-3}  # rad/s, 1-sigma
WHEEL_RADIUS = 0.051  # m, models/paper.yaml (true: the truth does not change it)
WHEEL_TRACK = 0.2     # m

CONTROLLER = ["--controller", "lqr", "--control-dt", "0.005", "--saturation", "12"]
LOGS = {  # name: (excitation, seconds)
    "fit": ("prbs:amplitude=1.5,bit_period=0.02,seed=7,from=0.1", 30),
    "validate": ("multisine:amplitude=2,f_min=0.2,f_max=8,tones=12,seed=11,from=0.1", 20),
}


def run(twip, args, out_json=False):
    p = subprocess.run([twip] + args + ["--quiet"], capture_output=True, text=True)
    if p.returncode not in (0,):
        sys.exit("identification.py: %s failed (exit %d): %s" % (" ".join(args[:2]), p.returncode,
                                                                   p.stderr.strip()))
    return json.loads(p.stdout) if out_json else p.stdout


# The wrong-model case: the same robot with gear play that the fitted model (exact without
# backlash: the predictor starts from a logged state, which has no gap angle) cannot represent.
PLAY = {"gear_backlash": 0.02}  # rad at the wheel (1.1 degrees)


def truth_sets(extra=None):
    keys = dict(TRUTH, **(extra or {}))
    return [a for key, value in keys.items() for a in ("--set", "%s=%r" % (key, value))]


def noisy_log(clean, noisy, seed):
    """The clean trajectory's t, V_R, V_L and state columns with the sensors' noise and the
    encoders' quantization (docs/identification.md, "The study")."""
    rng = random.Random(seed)
    step = 2 * math.pi * WHEEL_RADIUS / COUNTS  # one count of wheel travel, m
    with open(clean) as f, open(noisy + ".tmp", "w", newline="") as g:
        rows = csv.DictReader(f)
        columns = ["t", "V_R", "V_L", "s", "v", "pitch", "pitch_rate", "heading", "heading_rate"]
        w = csv.writer(g, lineterminator="\n")
        w.writerow(columns)
        for row in rows:
            x = {c: float(row[c]) for c in columns}
            # Each wheel's travel is a whole number of counts; s and heading follow from both.
            right = x["s"] + x["heading"] * WHEEL_TRACK / 2
            left = x["s"] - x["heading"] * WHEEL_TRACK / 2
            right, left = step * round(right / step), step * round(left / step)
            x["s"], x["heading"] = (right + left) / 2, (right - left) / WHEEL_TRACK
            for c, sigma in NOISE.items():
                x[c] += rng.gauss(0.0, sigma)
            w.writerow(["%.10g" % x[c] for c in columns])
    os.replace(noisy + ".tmp", noisy)


def sensor_log(clean, out, seed):
    """The clean trajectory's t, V_R, V_L, the gyros (twip's sensor model: pitch_rate and
    heading_rate cos pitch) with SENSOR_NOISE, and the encoders (wheel angle minus pitch,
    mid-count quantized to COUNTS per revolution): docs/identification.md, "The study"."""
    rng = random.Random(seed)
    count = 2 * math.pi / COUNTS
    with open(clean) as f, open(out + ".tmp", "w", newline="") as g:
        w = csv.writer(g, lineterminator="\n")
        columns = ["t", "V_R", "V_L", "gyro_pitch", "gyro_yaw", "encoder_R", "encoder_L"]
        w.writerow(columns)
        for row in csv.DictReader(f):
            x = {c: float(row[c]) for c in ("t", "V_R", "V_L", "pitch", "pitch_rate", "heading_rate")}
            y = {"gyro_pitch": x["pitch_rate"], "gyro_yaw": x["heading_rate"] * math.cos(x["pitch"])}
            for c, sigma in SENSOR_NOISE.items():
                y[c] += rng.gauss(0.0, sigma)
            for side in ("R", "L"):
                angle = float(row["wheel_angle_" + side]) - x["pitch"]
                y["encoder_" + side] = (math.floor(angle / count) + 0.5) * count
            w.writerow(["%.10g" % x[c] for c in columns[:3]] + ["%.10g" % y[c] for c in columns[3:]])
    os.replace(out + ".tmp", out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--twip", default=os.path.join(HERE, "..", "build", "twip"))
    ap.add_argument("-o", "--out", default="results/identification")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    logs = {}
    for variant, extra in (("", None), ("_play", PLAY)):
        for k, (name, (excitation, seconds)) in enumerate(LOGS.items()):
            clean = os.path.join(a.out, name + variant + "_clean.csv")
            run(a.twip, ["simulate", "--model", "full", "--params", PAPER] + truth_sets(extra) + CONTROLLER +
                ["--sample-dt", "0.005", "--x0", "pitch=0.05", "--excitation", excitation,
                 "--duration", str(seconds), "-o", clean])
            logs[name + variant] = os.path.join(a.out, name + variant + ".csv")
            noisy_log(clean, logs[name + variant], seed=100 + k)
            if not variant:
                logs[name + "_sensors"] = os.path.join(a.out, name + "_sensors.csv")
                sensor_log(clean, logs[name + "_sensors"], seed=200 + k)
    fitted = os.path.join(a.out, "fitted.yaml")
    start = [a for key, value in START.items() for a in ("--set", "%s=%r" % (key, value))]
    result = run(a.twip, ["identify", "--model", "exact", "--params", PAPER] + start + ["--log", logs["fit"],
                          "--validate", logs["validate"], "--fit", ",".join(FIT), "--json",
                          "-o", fitted], out_json=True)
    play = run(a.twip, ["identify", "--model", "exact", "--params", PAPER] + start +
               ["--log", logs["fit_play"], "--validate", logs["validate_play"], "--fit", ",".join(FIT), "--json"],
               out_json=True)
    fitted_sensors = os.path.join(a.out, "fitted_sensors.yaml")
    kalman = run(a.twip, ["identify", "--model", "exact", "--params", PAPER] + start +
                 ["--log", logs["fit_sensors"], "--validate", logs["validate_sensors"], "--fit", ",".join(FIT),
                  "--predictor", "kalman", "--json", "-o", fitted_sensors], out_json=True)
    compare = {label: run(a.twip, ["compare", logs["validate"], "--model", "exact", "--params",
                                   params] + CONTROLLER +
                          ["--excitation", LOGS["validate"][0], "--json"], out_json=True)
               for label, params in (("nominal", PAPER), ("fitted", fitted),
                                     ("fitted from sensors", fitted_sensors))}
    with open(os.path.join(a.out, "result.json"), "w") as f:
        json.dump({"identify": result, "identify_sensors": kalman, "identify_play": play, "compare": compare,
                   "truth": TRUTH, "play": PLAY, "noise": NOISE, "sensor_noise": SENSOR_NOISE,
                   "counts": COUNTS}, f, indent=1)
    write_report(a.out, result, kalman, play, compare)
    print("identification.py: wrote %s/report.md" % a.out)


def write_report(out, result, kalman, play, compare):
    lines = ["# Identification study", "",
             "Logs: `full` model of the true robot below, LQR at 200 Hz with 12 V saturation, "
             "PRBS (fit, 30 s) and multisine (validation, 20 s) excitation, sensor noise %s and "
             "%d-count encoders. Fit: `twip identify --model exact` from the nominal robot "
             "(models/paper.yaml; bearing friction from 0.001). Written by experiments/identification.py." %
             (", ".join("%s σ = %g" % kv for kv in NOISE.items()), COUNTS), "",
             "The sensor log of the same runs has only the raw gyros (σ %s rad/s) and the encoder "
             "counts, fitted with `--predictor kalman`." % "/".join("%g" % v for v in SENSOR_NOISE.values()), "",
             "| key | unit | start | true | state log: estimate ± SE | z | sensor log (Kalman): estimate ± SE | z |",
             "|---|---|---|---|---|---|---|---|"]

    def cell(k, true):
        se = k["standard_error"]
        z = (k["estimate"] - true) / se if se and se > 0 else float("nan")
        return "%.6g ± %.2g | %+.2f" % (k["estimate"], se or float("nan"), z)

    for k, ks in zip(result["keys"], kalman["keys"]):
        true = TRUTH[k["key"]]
        lines.append("| %s | %s | %.6g | %.6g | %s | %s |" % (
            k["key"], k["unit"], k["nominal"], true, cell(k, true), cell(ks, true)))

    def verdict(r):
        return "identifiable" if r["identifiable"] else "not identifiable: " + "; ".join(
            u.get("combination", str(u)) for u in r["unidentifiable"])

    lines += ["", "Verdict: state log %s (singular values %s); sensor log %s (%s)." % (
        verdict(result), ", ".join("%.3g" % s for s in result["singular_values"]),
        verdict(kalman), ", ".join("%.3g" % s for s in kalman["singular_values"])), ""]
    channels = sorted(compare["nominal"]["nrmse"])
    lines += ["Validation on the held-out log (closed-loop `twip compare` with the log's "
              "excitation replayed, NRMSE per channel; 0 perfect, 1 no better than the mean):", "",
              "| model | " + " | ".join(channels) + " |", "|---|" + "---|" * len(channels)]
    for label in compare:
        n = compare[label]["nrmse"]
        lines.append("| %s | %s |" % (label, " | ".join(
            "%.3g" % n[c] if n.get(c) is not None else "–" for c in channels)))
    for label, r in (("One-step", result), ("Kalman", kalman)):
        if r.get("validation"):
            v = r["validation"][0]["nrmse"]
            lines += ["", "%s prediction NRMSE on the held-out log (fitted): " % label +
                      ", ".join("%s %.3g" % (c, v[c]) for c in sorted(v) if v[c] is not None) + "."]
    lines += ["", "Wrong model: the same robot with %g rad of gear backlash (logged the same way), "
              "fitted by `exact` without it:" % PLAY["gear_backlash"], "",
              "| key | true | estimate ± SE | z |", "|---|---|---|---|"]
    for k in play["keys"]:
        lines.append("| %s | %.6g | %s |" % (k["key"], TRUTH[k["key"]], cell(k, TRUTH[k["key"]])))
    channels = sorted(result["validation"][0]["nrmse"])
    lines += ["", "One-step prediction NRMSE on the held-out log, without play vs with play:", "",
              "| log | " + " | ".join(channels) + " |", "|---|" + "---|" * len(channels)]
    for label, r in (("no play", result), ("play", play)):
        v = r["validation"][0]["nrmse"]
        lines.append("| %s | %s |" % (label, " | ".join("%.3g" % v[c] for c in channels)))
    with open(os.path.join(out, "report.md.tmp"), "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(os.path.join(out, "report.md.tmp"), os.path.join(out, "report.md"))


if __name__ == "__main__":
    main()
