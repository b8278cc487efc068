#!/usr/bin/python3
"""Throughput of python3 -m lpvbox.campaign (issue 21; docs/benchmarks.md, "Campaigns").

    /usr/bin/python3 bench/bench_campaign.py [--build build/release] [--episodes 40]
        [--repeats 3] [--planner script] [--scenario examples/scenarios/D.json] [--no-dask]

1. Local scaling: the same episodes (seeds 0..N-1 of the scenario) on --workers 1 and --workers 2,
   each in a fresh output directory, best of --repeats; the time is the campaign's own "ran N
   episodes in T s" (from the first submission to the last row: no interpreter start-up, no
   summary picture). Target: 2 workers >= 1.7x the throughput of one.
2. Dask overhead per episode: a scheduler and one worker (one thread, no nanny) on free ports of
   127.0.0.1; overhead = (T - sum of the episodes' own wall_time) / N, against the same quantity
   for one local worker. Target: < 20 ms per episode.
Prints one line per figure and a verdict per target; exits 0 (the figures are for
docs/benchmarks.md, not a gate: the box is shared).
"""

import argparse
import csv
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_campaign(env, scenario, episodes, planner, output, extra):
    result = subprocess.run(
        [sys.executable, "-m", "lpvbox.campaign", str(scenario), "--seeds", f"0:{episodes}",
         "--output", str(output), "--planner", planner, *extra],
        env=env, capture_output=True, text=True, check=True)
    elapsed = float(re.search(r"ran \d+ episodes? in ([0-9.]+) s", result.stdout).group(1))
    with open(output / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == episodes, result.stdout
    return elapsed, sum(float(r["wall_time"]) for r in rows)


def best(env, scenario, episodes, planner, work, extra, repeats, label):
    results = []
    for r in range(repeats):
        output = work / f"{label}-{r}"
        shutil.rmtree(output, ignore_errors=True)
        results.append(run_campaign(env, scenario, episodes, planner, output, extra))
    return min(results)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(ROOT / "build" / "release"))
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--planner", default="script", choices=("script", "robust"))
    parser.add_argument("--scenario", default=str(ROOT / "examples" / "scenarios" / "D.json"))
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()

    env = dict(os.environ, PYTHONPATH=str(Path(args.build) / "python"), MPLBACKEND="Agg")
    work = Path(tempfile.mkdtemp(prefix="bench-campaign-"))
    n = args.episodes
    print(f"scenario {args.scenario}, {n} episodes, planner {args.planner}, best of "
          f"{args.repeats}; load average before: {os.getloadavg()[0]:.2f}")
    one, one_compute = best(env, args.scenario, n, args.planner, work, ["--workers", "1"],
                            args.repeats, "local1")
    two, two_compute = best(env, args.scenario, n, args.planner, work, ["--workers", "2"],
                            args.repeats, "local2")
    speedup = one / two
    print(f"local, 1 worker : {one:.3f} s ({1e3 * one / n:.2f} ms per episode; the episodes' own "
          f"time {1e3 * one_compute / n:.2f} ms)")
    print(f"local, 2 workers: {two:.3f} s ({1e3 * two / n:.2f} ms per episode; the episodes' own "
          f"time {1e3 * two_compute / n:.2f} ms: above the 1-worker figure when the two workers "
          f"do not each get a core)")
    print(f"speedup 2 workers / 1: {speedup:.2f}x (target >= 1.7x: "
          f"{'met' if speedup >= 1.7 else 'NOT met'})")
    local_overhead = (one - one_compute) / n
    print(f"local overhead per episode (1 worker): {1e3 * local_overhead:.2f} ms")

    if not args.no_dask:
        address = f"tcp://127.0.0.1:{free_port()}"
        common = dict(env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=work)
        processes = [subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
             "--port", address.rsplit(":", 1)[1], "--no-dashboard"], **common)]
        try:
            processes.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--host",
                 "127.0.0.1", "--nthreads", "1", "--no-nanny", "--no-dashboard"], **common))
            time.sleep(3.0)  # the worker registers
            dask, dask_compute = best(env, args.scenario, n, args.planner, work,
                                      ["--scheduler", address], args.repeats, "dask")
        finally:
            for process in processes:
                process.terminate()
                process.wait(timeout=10)
        overhead = (dask - dask_compute) / n
        print(f"Dask, 1 worker (1 thread): {dask:.3f} s ({1e3 * dask / n:.2f} ms per episode; "
              f"the episodes' own time {1e3 * dask_compute / n:.2f} ms)")
        print(f"Dask overhead per episode: {1e3 * overhead:.2f} ms (target < 20 ms: "
              f"{'met' if overhead < 0.020 else 'NOT met'})")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
