"""Campaigns: one highway scenario over many seeds (spec/cli.md, "Campaigns").

    python3 -m lpvbox.campaign SCENARIO --seeds A:B --output DIR
        [--planner script|robust] [--predictor novel|naive|subdivision] [--planner-threads T]
        [--workers N | --scheduler ADDRESS]

Runs `lpvbox highway SCENARIO --seed S` (the same simulation, predictor and planner, through
lpvbox.highway) for every seed S in [A, B) (the robust planner on --planner-threads threads,
default 1, where the command line uses 2: the decisions are the same for any count, only the
measured latencies differ), on N local processes (default: the number of cores)
or on a Dask distributed cluster (--scheduler tcp://HOST:PORT; the package `distributed` is
imported on that path only). Every finished episode is appended to DIR/episodes.csv and flushed at
once; a second run on the same DIR runs only the seeds that have no row yet, so a killed campaign
loses nothing. A Dask worker lost mid-run has its episodes run again on the others (the
scheduler's doing); rows are written by this process only, one per finished seed, so every seed
appears exactly once. At the end, DIR/summary.json and DIR/summary.png summarise the rows of the
seeds in [A, B).

episodes.csv columns (one row per episode; empty where there is nothing, e.g. the latency of a
scripted ego): seed, collisions, first_collision_time, overtake_time, overtake_side,
average_speed, decisions, safe_decisions, latency_median, latency_max (s), boxes (predicted boxes
checked against the truth), boxes_outside (those that miss it), wall_time (s, the episode in
its worker). Numbers are written with Python's repr, which reads back to the same double.

summary.json: episodes, collision_episodes (episodes with at least one collision),
collision_rate, collision_rate_ci95 (Wilson score interval, 95 %), mean_speed (mean over episodes
of average_speed), latency_median (median over episodes of their median decision latency),
latency_p99 (99th percentile over episodes of their largest decision latency), boxes_outside
(sum); the latencies are null for a scripted ego. Plus scenario, planner, predictor and seeds.

Bad input (a malformed scenario, A:B with B <= A or a negative seed, an unreachable scheduler, a
DIR holding another campaign) prints "lpvbox.campaign: MESSAGE" on stderr and exits with status 2,
writing nothing. A progress line goes to stderr when it is a terminal.
"""

import argparse
import csv
import io
import json
import math
import os
import sys
import time

COLUMNS = ("seed", "collisions", "first_collision_time", "overtake_time", "overtake_side",
           "average_speed", "decisions", "safe_decisions", "latency_median", "latency_max",
           "boxes", "boxes_outside", "wall_time")
SUMMARY_KEYS = ("episodes", "collision_episodes", "collision_rate", "collision_rate_ci95",
                "mean_speed", "latency_median", "latency_p99", "boxes_outside")
Z95 = 1.959963984540054  # the 97.5 % quantile of the standard normal distribution


class CampaignError(Exception):
    """Bad input: reported as "lpvbox.campaign: MESSAGE", exit status 2."""


# ----------------------------------------------------------------------------------------------
# One episode (runs in a worker process, local or Dask).

_SCENARIOS = {}  # (source, text) -> Scenario, per worker process


def run_episode(scenario_text, source, planner, predictor, planner_threads, seed):
    """The row of episodes.csv for `seed` (a dict of COLUMNS)."""
    from . import highway

    key = (source, scenario_text)
    if key not in _SCENARIOS:
        _SCENARIOS[key] = highway.parse_scenario(scenario_text, source)
    episode = highway.simulate(_SCENARIOS[key], planner=planner, predictor=predictor, seed=seed,
                               planner_threads=planner_threads)
    metrics = episode.metrics
    containment = episode.containment
    row = {"seed": seed}
    for name in ("collisions", "first_collision_time", "overtake_time", "overtake_side",
                 "average_speed", "decisions", "latency_median", "latency_max"):
        row[name] = metrics[name]
    row["safe_decisions"] = sum(1 for plan in episode.plans if plan["safe"])
    row["boxes"] = containment["checked"]
    row["boxes_outside"] = containment["outside"]
    row["wall_time"] = episode.wall_time
    return row


# ----------------------------------------------------------------------------------------------
# episodes.csv

def _cell(value):
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def format_row(row):
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerow([_cell(row[name]) for name in COLUMNS])
    return out.getvalue()


def _parse_cell(name, text):
    if text == "":
        return None
    if name == "overtake_side":
        return text
    if name in ("seed", "collisions", "decisions", "safe_decisions", "boxes", "boxes_outside"):
        return int(text)
    return float(text)


def read_rows(path):
    """The rows of an episodes.csv, by seed. A last line without its newline (a process killed
    while writing it) is cut off the file: its seed runs again."""
    if not os.path.exists(path):
        return {}
    with open(path, "rb") as f:
        data = f.read()
    if data and not data.endswith(b"\n"):
        cut = data.rfind(b"\n") + 1
        with open(path, "r+b") as f:
            f.truncate(cut)
        data = data[:cut]
    lines = data.decode("utf-8").splitlines()
    if not lines:
        return {}
    header = lines[0].split(",")
    if tuple(header) != COLUMNS:
        raise CampaignError(f"{path}: expected the header {','.join(COLUMNS)}, got {lines[0]}")
    rows = {}
    for number, record in enumerate(csv.reader(lines[1:]), start=2):
        if len(record) != len(COLUMNS):
            raise CampaignError(f"{path}: line {number}: expected {len(COLUMNS)} fields, got "
                                f"{len(record)}")
        try:
            row = {name: _parse_cell(name, text) for name, text in zip(COLUMNS, record)}
        except ValueError as error:
            raise CampaignError(f"{path}: line {number}: {error}") from None
        if row["seed"] in rows:
            raise CampaignError(f"{path}: line {number}: seed {row['seed']} appears twice")
        rows[row["seed"]] = row
    return rows


# ----------------------------------------------------------------------------------------------
# summary.json and summary.png

def wilson_interval(successes, n, z=Z95):
    """The Wilson score interval of a binomial proportion."""
    if n == 0:
        return [0.0, 1.0]
    p = successes / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1.0 - p) / n + z * z / (4 * n * n)) / denominator
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return [low, high]


def _percentile(values, q):
    """Linear interpolation between closest ranks (NumPy's default)."""
    values = sorted(values)
    if not values:
        return None
    position = (len(values) - 1) * q / 100.0
    low = math.floor(position)
    high = min(low + 1, len(values) - 1)
    return values[low] + (values[high] - values[low]) * (position - low)


def summarise(rows):
    n = len(rows)
    collided = sum(1 for r in rows if r["collisions"] > 0)
    medians = [r["latency_median"] for r in rows if r["latency_median"] is not None]
    maxima = [r["latency_max"] for r in rows if r["latency_max"] is not None]
    return {
        "episodes": n,
        "collision_episodes": collided,
        "collision_rate": collided / n if n else None,
        "collision_rate_ci95": wilson_interval(collided, n),
        "mean_speed": sum(r["average_speed"] for r in rows) / n if n else None,
        "latency_median": _percentile(medians, 50.0),
        "latency_p99": _percentile(maxima, 99.0),
        "boxes_outside": sum(r["boxes_outside"] for r in rows),
    }


def _write_atomically(path, data):
    temporary = f"{path}.tmp{os.getpid()}"
    with open(temporary, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(temporary, path)


def draw_summary(path, summary, rows, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    rate = summary["collision_rate"] or 0.0
    low, high = summary["collision_rate_ci95"]
    ax = axes[0]
    ax.bar([0], [100 * rate], width=0.5, color="#d62728", alpha=0.8)
    ax.errorbar([0], [100 * rate], yerr=[[max(0.0, 100 * (rate - low))], [max(0.0, 100 * (high - rate))]],
                color="black", capsize=8, lw=1.5)
    ax.set_xlim(-1, 1)
    ax.set_xticks([])
    ax.set_ylim(0, max(100 * high * 1.3, 1.0))
    ax.set_ylabel("episodes with a collision [%]")
    ax.set_title(f"collision rate {100 * rate:.1f} %\n95 % CI [{100 * low:.1f}, {100 * high:.1f}] %"
                 f" over {summary['episodes']} episodes", fontsize=9)
    ax = axes[1]
    speeds = [r["average_speed"] for r in rows]
    ax.hist(speeds, bins=min(30, max(5, len(speeds) // 5)), color="#2ca02c", alpha=0.8)
    ax.set_xlabel("average speed of the ego [m/s]")
    ax.set_ylabel("episodes")
    ax.set_title(f"mean {summary['mean_speed']:.2f} m/s", fontsize=9)
    ax = axes[2]
    medians = [1e3 * r["latency_median"] for r in rows if r["latency_median"] is not None]
    maxima = [1e3 * r["latency_max"] for r in rows if r["latency_max"] is not None]
    if medians:
        # Shared logarithmic bins: medians and maxima differ by a factor of several.
        low, high = min(medians + maxima), max(medians + maxima)
        count = min(40, max(6, len(medians) // 5))
        bins = [low * (high / low) ** (i / count) for i in range(count + 1)] if high > low > 0 \
            else count
        ax.hist(medians, bins=bins, color="#1f77b4", alpha=0.7, label="median per episode")
        ax.hist(maxima, bins=bins, color="#ff7f0e", alpha=0.6, label="max per episode")
        if high > low > 0:
            ax.set_xscale("log")
        ax.set_xlabel("planner decision latency [ms]")
        ax.set_ylabel("episodes")
        ax.legend(fontsize=8)
        ax.set_title(f"median {1e3 * summary['latency_median']:.1f} ms, "
                     f"p99 of maxima {1e3 * summary['latency_p99']:.1f} ms", fontsize=9)
    else:
        ax.text(0.5, 0.5, "scripted ego:\nno planner latency", ha="center", va="center",
                transform=ax.transAxes)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    _write_atomically(path, buffer.getvalue())


# ----------------------------------------------------------------------------------------------
# Running the seeds

class _Progress:
    def __init__(self, total, done):
        self.total, self.done, self.start = total, done, time.monotonic()
        self.enabled = sys.stderr.isatty()

    def step(self):
        self.done += 1
        if self.enabled:
            elapsed = time.monotonic() - self.start
            sys.stderr.write(f"\rlpvbox.campaign: {self.done}/{self.total} episodes "
                             f"({elapsed:.0f} s)")
            sys.stderr.flush()

    def finish(self):
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _run_local(job, seeds, workers, on_row, done):
    """Runs `seeds` on a pool of `workers` processes. A worker that dies (killed, out of memory)
    breaks the pool: a new pool runs the seeds that have no row yet, up to 3 times in a row
    without a new row."""
    import concurrent.futures
    import multiprocessing

    # fork: the workers start at once with lpvbox imported; the parent has started no threads.
    context = multiprocessing.get_context("fork")
    failures = 0
    remaining = list(seeds)
    while remaining:
        before = len(done)
        try:
            with concurrent.futures.ProcessPoolExecutor(max_workers=workers,
                                                        mp_context=context) as pool:
                futures = [pool.submit(run_episode, *job, seed) for seed in remaining]
                try:
                    for future in concurrent.futures.as_completed(futures):
                        on_row(future.result())
                except BaseException:
                    for future in futures:
                        future.cancel()
                    raise
        except concurrent.futures.process.BrokenProcessPool:
            failures = 0 if len(done) > before else failures + 1
            if failures >= 3:
                raise
            remaining = [seed for seed in remaining if seed not in done]
            print(f"lpvbox.campaign: a local worker was lost; running its "
                  f"{len(remaining)} remaining episodes on a new pool", file=sys.stderr)
            continue
        remaining = []


def _connect(address, timeout):
    try:
        from distributed import Client
    except ImportError as error:
        raise CampaignError(f"--scheduler: expected the Python package distributed (Debian: "
                            f"python3-distributed, scripts/setup-debian.sh), got {error}") from None
    try:
        return Client(address, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as error:
        raise CampaignError(f"--scheduler: cannot connect to {address} within {timeout:g} s "
                            f"({type(error).__name__}: {error})") from None


def _run_dask(client, job, seeds, on_row):
    from distributed import as_completed

    token = f"{os.getpid()}-{time.time_ns()}"
    futures = [client.submit(run_episode, *job, seed, key=f"lpvbox-episode-{seed}-{token}",
                             pure=False)
               for seed in seeds]
    try:
        for future in as_completed(futures):
            on_row(future.result())
    finally:
        client.cancel(futures)


def _parse_seeds(text):
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        a, b = int(parts[0]), int(parts[1])
    except ValueError:
        raise CampaignError(f"--seeds: expected A:B with integers 0 <= A < B, got '{text}'") from None
    if a < 0 or b < 0:
        raise CampaignError(f"--seeds: expected seeds >= 0, got '{text}'")
    if b <= a:
        raise CampaignError(f"--seeds: expected A:B with B > A (the seeds A..B-1), got '{text}'")
    return a, b


def _parser():
    parser = argparse.ArgumentParser(
        prog="python3 -m lpvbox.campaign",
        description="Run a highway scenario once per seed in [A, B) on local processes or a "
                    "Dask cluster; write DIR/episodes.csv, DIR/summary.json and DIR/summary.png "
                    "(spec/cli.md, Campaigns).")
    parser.add_argument("scenario", metavar="SCENARIO", help="scenario file (spec/highway.md)")
    parser.add_argument("--seeds", required=True, metavar="A:B", help="the seeds A, A+1, ..., B-1")
    parser.add_argument("--output", required=True, metavar="DIR",
                        help="output directory (created if needed); a rerun resumes it")
    parser.add_argument("--planner", choices=("script", "robust"), default="script",
                        help="the ego's actions, as for lpvbox highway (default: script)")
    parser.add_argument("--predictor", choices=("novel", "naive", "subdivision"),
                        help="interval predictor (default: the scenario's)")
    parser.add_argument("--planner-threads", type=int, default=1, metavar="T",
                        help="threads of each episode's robust planner (default 1: the campaign "
                             "runs episodes in parallel instead; lpvbox highway uses 2; the "
                             "decisions are the same, only the latencies change)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="local worker processes (default: the number of cores)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a Dask distributed scheduler, e.g. tcp://127.0.0.1:8786")
    parser.add_argument("--connect-timeout", type=float, default=10.0, metavar="SECONDS",
                        help="how long to try to reach the scheduler (default 10)")
    return parser


def run(argv=None):
    args = _parser().parse_args(argv)
    from . import highway

    first, last = _parse_seeds(args.seeds)
    if args.workers is not None and args.workers < 1:
        raise CampaignError(f"--workers: expected an integer >= 1, got {args.workers}")
    if args.planner_threads < 1:
        raise CampaignError(f"--planner-threads: expected an integer >= 1, got "
                            f"{args.planner_threads}")
    if args.connect_timeout <= 0:
        raise CampaignError(f"--connect-timeout: expected seconds > 0, got {args.connect_timeout}")
    try:
        with open(args.scenario, "r", encoding="utf-8") as f:
            text = f.read()
    except OSError as error:
        raise CampaignError(f"{args.scenario}: cannot read the scenario ({error.strerror})") from None
    try:
        scenario = highway.parse_scenario(text, args.scenario)
        predictor = args.predictor or scenario.predictor
        if predictor == "subdivision" and not scenario.theta_constant:
            raise ValueError(f"--predictor: expected novel or naive for {args.scenario} "
                             "(theta_constant is false; subdivision assumes theta constant in "
                             "time), got subdivision")
    except ValueError as error:
        raise CampaignError(str(error)) from None

    output = args.output
    if os.path.exists(output) and not os.path.isdir(output):
        raise CampaignError(f"{output}: --output: expected a directory, got an existing file")
    episodes_path = os.path.join(output, "episodes.csv")
    campaign_path = os.path.join(output, "campaign.json")
    identity = {"scenario": scenario.name, "scenario_text": text, "planner": args.planner,
                "predictor": predictor}
    if os.path.exists(campaign_path):
        with open(campaign_path, "r", encoding="utf-8") as f:
            earlier = json.load(f)
        for key in ("scenario", "scenario_text", "planner", "predictor"):
            if earlier.get(key) != identity[key]:
                shown = "the scenario file's text" if key == "scenario_text" else key
                raise CampaignError(
                    f"{output}: holds a campaign with another {shown} "
                    f"({earlier.get(key)!r:.60} there, {identity[key]!r:.60} now); use another "
                    f"--output")
    rows = read_rows(episodes_path)
    missing = [seed for seed in range(first, last) if seed not in rows]

    client = None
    if args.scheduler is not None and missing:
        client = _connect(args.scheduler, args.connect_timeout)

    os.makedirs(output, exist_ok=True)
    if not os.path.exists(campaign_path):
        _write_atomically(campaign_path, (json.dumps(identity, indent=1) + "\n").encode("utf-8"))
    # A new summary only once the seeds are all there.
    for name in ("summary.json", "summary.png"):
        if os.path.exists(os.path.join(output, name)) and missing:
            os.remove(os.path.join(output, name))

    progress = _Progress(last - first, last - first - len(missing))
    new_file = not os.path.exists(episodes_path) or os.path.getsize(episodes_path) == 0
    with open(episodes_path, "a", encoding="utf-8", newline="") as csv_file:
        if new_file:
            csv_file.write(",".join(COLUMNS) + "\n")
            csv_file.flush()

        def on_row(row):
            if row["seed"] in rows:  # never twice (a task run again after its row was written)
                return
            rows[row["seed"]] = row
            csv_file.write(format_row(row))
            csv_file.flush()
            progress.step()

        job = (text, args.scenario, args.planner, predictor, args.planner_threads)
        workers = args.workers or os.cpu_count() or 1
        start = time.perf_counter()
        try:
            if missing and client is not None:
                _run_dask(client, job, missing, on_row)
            elif missing:
                _run_local(job, missing, workers, on_row, rows)
        finally:
            progress.finish()
            if client is not None:
                client.close()

    elapsed = time.perf_counter() - start
    where = (f"the Dask cluster at {args.scheduler}" if args.scheduler is not None
             else f"{workers} local worker{'s' if workers > 1 else ''}")
    print(f"ran {len(missing)} episode{'s' if len(missing) != 1 else ''} in {elapsed:.3f} s on "
          f"{where} ({last - first - len(missing)} of the seeds already done)")
    chosen = [rows[seed] for seed in range(first, last)]
    summary = summarise(chosen)
    summary.update({"scenario": scenario.name, "planner": args.planner, "predictor": predictor,
                    "seeds": [first, last]})
    _write_atomically(os.path.join(output, "summary.json"),
                      (json.dumps(summary, indent=2) + "\n").encode("utf-8"))
    draw_summary(os.path.join(output, "summary.png"), summary, chosen,
                 f"{scenario.name}: planner {args.planner}, predictor {predictor}, "
                 f"seeds {first}..{last - 1}")
    print(f"{summary['episodes']} episodes of {scenario.name} (planner {args.planner}): "
          f"collision rate {summary['collision_rate']:.4f} (95 % CI "
          f"[{summary['collision_rate_ci95'][0]:.4f}, {summary['collision_rate_ci95'][1]:.4f}]), "
          f"mean speed {summary['mean_speed']:.2f} m/s, {summary['boxes_outside']} boxes outside")
    print(f"wrote {episodes_path}, {os.path.join(output, 'summary.json')}, "
          f"{os.path.join(output, 'summary.png')}")
    return 0


def main(argv=None):
    try:
        return run(argv)
    except CampaignError as error:
        print(f"lpvbox.campaign: {error}", file=sys.stderr)
        return 2
    except Exception as error:  # an episode failed, or the pool or the cluster gave up
        print(f"lpvbox.campaign: {type(error).__name__}: {error} (the rows written so far are "
              "kept; run again to resume)", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("lpvbox.campaign: interrupted (the rows written so far are kept; run again to "
              "resume)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    # Through the package's module, not __main__: Dask pickles run_episode by reference.
    from lpvbox.campaign import main as _main

    sys.exit(_main())
