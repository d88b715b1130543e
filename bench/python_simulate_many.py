"""Batch throughput from Python (issue 28 part 5): 10^4 runs of `exact`, 5 s each (default LQR,
initial pitch uniform in [-0.3, 0.3] rad, 10 ms output, columns t and pitch kept), through
twip.simulate_many with 1 and 2 threads, against a Python loop of twip.simulate (timed on the
first 500 runs and scaled). Google Benchmark cannot host the interpreter, so this script is the
benchmark; docs/performance.md reports its figures.

Run:  PYTHONPATH=build/python /usr/bin/python3 bench/python_simulate_many.py [runs]
"""
import resource
import sys
import time

import numpy as np

import twip


def timed(run):
    wall, cpu = time.perf_counter(), time.process_time()
    out = run()
    return out, time.perf_counter() - wall, time.process_time() - cpu


def main(runs):
    x0 = np.zeros((runs, 6))
    x0[:, 2] = np.random.default_rng(1).uniform(-0.3, 0.3, runs)
    keys = dict(controller=twip.LQR(), duration=5.0, columns=["t", "pitch"])
    for jobs in (1, 2):
        batch, wall, cpu = timed(lambda: twip.simulate_many("exact", initial_states=x0, jobs=jobs, **keys))
        ok = batch.status.count("ok")
        print(f"simulate_many, {runs} exact runs of 5 s, jobs {jobs}: {wall:.2f} s wall, {cpu:.2f} s CPU, "
              f"{runs / wall:.0f} runs/s, {ok} ok")
    loop = min(runs, 500)
    _, wall, cpu = timed(lambda: [twip.simulate("exact", controller=twip.LQR(), x0=list(x0[i]), duration=5.0)
                                  for i in range(loop)])
    print(f"a Python loop of twip.simulate: {1e3 * wall / loop:.3f} ms wall per run "
          f"({runs * wall / loop:.1f} s for {runs} runs)")
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 10000)
