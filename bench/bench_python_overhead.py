#!/usr/bin/python3
"""Overhead of one Python call of lpvbox.predict against the same call in C++ (issue 7).

    PYTHONPATH=BUILD/python /usr/bin/python3 bench/bench_python_overhead.py [--calls N] \
        [--repeats R]

(BUILD: a Release build, e.g. build/release.)

A 4-state system with 8 vertices (Metzler A0, so the novel method uses S = I), a 2 s horizon at
dt = 0.01 s: 200 Euler steps, (201, 4) bounds. Both sides run in this process on the same System:
  native   lpvbox::predict() timed in C++ (lpvbox._lpvbox._time_native_predict, steady_clock);
  python   lpvbox.predict(system, method=..., dt=0.01, horizon=2.0) timed with timeit;
  +arrays  the same, then reading p.t, p.lower, p.upper (NumPy views, no copy);
  copy     np.array(p.lower) + np.array(p.upper): what a copy of the result would cost.
Each figure is the best of R interleaved batches of N calls, per call. overhead = python - native;
the target is overhead < 5 us (plus the copy of the result, which the module avoids). A 1-step
call (horizon = dt) is timed too: there the overhead stands out from the computation.
"""

import argparse
import timeit

import numpy as np

import lpvbox
from lpvbox import _lpvbox

DT, HORIZON = 0.01, 2.0


def make_system(n=4, vertices=8, seed=20190611):
    rng = np.random.default_rng(seed)
    A0 = -(n + 1.0) * np.eye(n) + 0.5 * rng.uniform(0.0, 1.0, (n, n)) * (1.0 - np.eye(n))
    deltas = [0.1 * rng.uniform(-1.0, 1.0, (n, n)) for _ in range(vertices)]
    c = rng.uniform(-1.0, 1.0, n)
    return lpvbox.System(A0=A0, vertices=deltas, B=np.eye(n), d_lower=np.full(n, -0.1),
                         d_upper=np.full(n, 0.1), x0_lower=c - 0.5, x0_upper=c + 0.5)


def interleaved_best(system, method, horizon, calls, repeats):
    """Best per-call time of each measurement, their batches interleaved so that a load spike on
    a shared machine hits all of them alike."""

    def python_call():
        return lpvbox.predict(system, method=method, integrator="euler", dt=DT, horizon=horizon)

    def python_call_and_read():
        q = lpvbox.predict(system, method=method, integrator="euler", dt=DT, horizon=horizon)
        return q.t, q.lower, q.upper

    p = python_call()
    timers = {
        "native": lambda: _lpvbox._time_native_predict(system, method, DT, horizon, calls, 1),
        "python": lambda: timeit.timeit(python_call, number=calls) / calls,
        "arrays": lambda: timeit.timeit(python_call_and_read, number=calls) / calls,
        "copy": lambda: timeit.timeit(lambda: (np.array(p.lower), np.array(p.upper)),
                                      number=calls) / calls,
    }
    best = {name: float("inf") for name in timers}
    for _ in range(repeats):
        for name, timer in timers.items():
            best[name] = min(best[name], timer())
    return p, best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=300)
    args = parser.parse_args()
    system = make_system()
    print(f"4 states, 8 vertices, dt = {DT} s; best of {args.repeats} interleaved batches of "
          f"{args.calls} calls; microseconds per call")
    print()
    print("| method | steps | C++ predict() | Python predict() | overhead "
          "| + read t, lower, upper | overhead with arrays | copy of lower + upper |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for method in ("novel", "naive"):
        for horizon in (HORIZON, DT):
            p, best = interleaved_best(system, method, horizon, args.calls, args.repeats)
            assert p.steps == round(horizon / DT) and p.lower.shape == (p.steps + 1, 4)
            us = {name: value * 1e6 for name, value in best.items()}
            print(f"| {method} | {p.steps} | {us['native']:.2f} | {us['python']:.2f} "
                  f"| {us['python'] - us['native']:.2f} | {us['arrays']:.2f} "
                  f"| {us['arrays'] - us['native']:.2f} | {us['copy']:.2f} |")


if __name__ == "__main__":
    main()
