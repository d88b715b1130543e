"""Cost of a Python controller per call: the same u = -K e as a PythonController and as the
built-in Gains(K), on the same runs (Google Benchmark cannot host the interpreter, so this
script is the benchmark; docs/python.md reports its figures).

Run:  PYTHONPATH=build/python /usr/bin/python3 bench/python_controller_cost.py [repeats]

Per call = (best time with the Python law - best time with Gains) / law calls, the calls
counted on a separate run (the counting law returns the same values, so the integrator takes
the same steps). Best of `repeats` (default 5) against the noise of a shared machine.
"""
import sys
import time

import numpy as np

import twip


def best_time(run, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def measure(name, model, control_dt, duration, repeats):
    K = twip.LQR().gain(model)
    calls = [0]

    def counting(t, e, z):
        calls[0] += 1
        return -K @ e

    def simulate(controller):
        return twip.simulate(model, controller=controller, x0={"pitch": 0.3}, duration=duration)

    simulate(twip.PythonController(counting, control_dt=control_dt))
    python = best_time(lambda: simulate(twip.PythonController(lambda t, e, z: -K @ e,
                                                              control_dt=control_dt)), repeats)
    builtin = best_time(lambda: simulate(twip.Gains(K, control_dt=control_dt)), repeats)
    per_call_us = (python - builtin) / calls[0] * 1e6
    print(f"{name:28s} {calls[0]:8d} calls  built-in {builtin * 1e3:8.2f} ms  "
          f"python {python * 1e3:8.2f} ms  => {per_call_us:6.2f} us per call")
    return per_call_us


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    print(f"numpy {np.__version__}, best of {repeats}")
    measure("paper, 1 kHz ZOH, 10 s", "paper", 0.001, 10.0, repeats)
    measure("paper, continuous, 10 s", "paper", 0.0, 10.0, repeats)
    measure("reduced, continuous, 10 s", "reduced", 0.0, 10.0, repeats)


if __name__ == "__main__":
    main()
