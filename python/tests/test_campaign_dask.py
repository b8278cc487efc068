"""A campaign on a Dask distributed cluster (issue 21): a scheduler and two workers on
127.0.0.1 (free ports), one worker killed by its process id once the first rows are written;
every seed must still be in episodes.csv exactly once, with the numbers of a local run."""

import csv
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip("distributed")

from lpvbox import highway  # noqa: E402

SOURCE_DIR = Path(__file__).resolve().parents[2]
SCENARIOS = SOURCE_DIR / "examples" / "scenarios"
SEEDS = 40


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rows_in(path):
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def wait_for_workers(address, count, deadline):
    while time.monotonic() < deadline:
        try:
            with distributed.Client(address, timeout=2) as client:
                if len(client.scheduler_info()["workers"]) >= count:
                    return
        except OSError:
            pass
        time.sleep(0.2)
    raise AssertionError(f"{count} Dask workers did not connect to {address}")


def test_campaign_survives_a_lost_dask_worker(tmp_path):
    address = f"tcp://127.0.0.1:{free_port()}"
    # The workers import lpvbox as this process does.
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    common = dict(env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                  cwd=tmp_path)
    processes = []
    try:
        processes.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
             "--port", address.rsplit(":", 1)[1], "--no-dashboard"], **common))
        workers = []
        for _ in range(2):  # no nanny: a killed worker stays dead
            workers.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--host",
                 "127.0.0.1", "--nthreads", "1", "--no-nanny", "--no-dashboard"], **common))
        processes += workers
        wait_for_workers(address, 2, time.monotonic() + 30)

        out = tmp_path / "campaign"
        campaign = subprocess.Popen(
            [sys.executable, "-m", "lpvbox.campaign", str(SCENARIOS / "D.json"), "--seeds",
             f"0:{SEEDS}", "--output", str(out), "--planner", "robust", "--scheduler", address],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        processes.append(campaign)
        deadline = time.monotonic() + 60
        while len(rows_in(out / "episodes.csv")) < 2 and time.monotonic() < deadline:
            assert campaign.poll() is None, campaign.communicate()
            time.sleep(0.05)
        assert len(rows_in(out / "episodes.csv")) >= 2
        os.kill(workers[0].pid, signal.SIGKILL)
        workers[0].wait(timeout=10)
        killed_at = len(rows_in(out / "episodes.csv"))
        assert killed_at < SEEDS, "the campaign ended before a worker was lost"
        stdout, stderr = campaign.communicate(timeout=90)
        assert campaign.returncode == 0, stderr
    finally:
        for process in processes:
            if process.poll() is None:
                process.kill()
                process.wait(timeout=10)

    rows = rows_in(out / "episodes.csv")
    seeds = [int(r["seed"]) for r in rows]
    assert sorted(seeds) == list(range(SEEDS))  # every seed, exactly once
    assert (out / "summary.json").exists() and (out / "summary.png").exists()
    # The numbers of a run in this process, for a few seeds.
    scenario = highway.load_scenario(SCENARIOS / "D.json")
    by_seed = {int(r["seed"]): r for r in rows}
    for seed in (0, SEEDS // 2, SEEDS - 1):
        episode = highway.simulate(scenario, planner="robust", seed=seed)
        assert float(by_seed[seed]["average_speed"]) == episode.metrics["average_speed"]
        assert int(by_seed[seed]["collisions"]) == episode.metrics["collisions"]
        assert int(by_seed[seed]["boxes"]) == episode.containment["checked"]
