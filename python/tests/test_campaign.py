"""python3 -m lpvbox.campaign (issue 21, spec/cli.md "Campaigns"): the rows equal the command
line's numbers seed by seed, a rerun runs only the missing seeds, the summary's Wilson interval,
and bad input (exit 2, a message naming the field, no summary)."""

import csv
import json
import os
import re
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from lpvbox import campaign

SOURCE_DIR = Path(__file__).resolve().parents[2]
SCENARIOS = SOURCE_DIR / "examples" / "scenarios"


def run_campaign(*args, check=True):
    result = subprocess.run([sys.executable, "-m", "lpvbox.campaign", *map(str, args)],
                            capture_output=True, text=True, timeout=120)
    if check:
        assert result.returncode == 0, result.stderr
    return result


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_campaign_rows_equal_the_command_line(tmp_path):
    cli = os.environ.get("LPVBOX_CLI")
    if not cli:
        pytest.skip("LPVBOX_CLI (the lpvbox command line) is not set")
    out = tmp_path / "campaign"
    run_campaign(SCENARIOS / "D.json", "--seeds", "2:5", "--output", out, "--workers", "2",
                 "--planner", "robust")
    rows = {int(r["seed"]): r for r in read_csv(out / "episodes.csv")}
    assert sorted(rows) == [2, 3, 4]
    for seed, row in rows.items():
        directory = tmp_path / f"cli-{seed}"
        printed = subprocess.run([cli, "highway", str(SCENARIOS / "D.json"), "--seed", str(seed),
                                  "--planner", "robust", "--output", str(directory)],
                                 capture_output=True, text=True, check=True).stdout
        document = json.loads((directory / "trajectories.json").read_text())
        metrics = document["metrics"]
        for name in ("collisions", "decisions"):
            assert int(row[name]) == metrics[name], (seed, name)
        for name in ("first_collision_time", "overtake_time", "average_speed"):
            expected = metrics[name]
            assert (row[name] == "" if expected is None else float(row[name]) == expected), \
                (seed, name, row[name], expected)
        assert row["overtake_side"] == (metrics["overtake_side"] or "")
        assert int(row["safe_decisions"]) == sum(plan["safe"] for plan in document["plans"])
        checked = re.search(r"(\d+) predicted boxes checked against the truth: (.*)", printed)
        assert int(row["boxes"]) == int(checked.group(1))
        outside = 0 if checked.group(2).startswith("every one") else int(
            checked.group(2).split()[0])
        assert int(row["boxes_outside"]) == outside
        assert float(row["latency_median"]) > 0 and float(row["latency_max"]) >= float(
            row["latency_median"])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["episodes"] == 3
    assert summary["collision_episodes"] == sum(int(r["collisions"]) > 0 for r in rows.values())
    assert summary["mean_speed"] == pytest.approx(
        sum(float(r["average_speed"]) for r in rows.values()) / 3, rel=1e-12)
    assert (out / "summary.png").stat().st_size > 0


def test_rerun_runs_only_the_missing_seeds(tmp_path):
    out = tmp_path / "campaign"
    run_campaign(SCENARIOS / "A.json", "--seeds", "0:3", "--output", out, "--workers", "2")
    first = {r["seed"]: r for r in read_csv(out / "episodes.csv")}
    assert sorted(first, key=int) == ["0", "1", "2"]
    # A campaign killed while writing seed 1's row: the row lost, half of a line left.
    lines = (out / "episodes.csv").read_text().splitlines(keepends=True)
    kept = [line for line in lines if not line.startswith("1,")]
    (out / "episodes.csv").write_text("".join(kept) + "1,0,,15")
    (out / "summary.json").unlink()
    resumed = run_campaign(SCENARIOS / "A.json", "--seeds", "0:5", "--output", out, "--workers",
                           "2")
    assert resumed.stderr == ""  # not a terminal: no progress line
    assert "ran 3 episodes" in resumed.stdout and "2 of the seeds already done" in resumed.stdout
    rows = read_csv(out / "episodes.csv")
    seeds = [int(r["seed"]) for r in rows]
    assert sorted(seeds) == [0, 1, 2, 3, 4]  # each once
    by_seed = {r["seed"]: r for r in rows}
    for seed in ("0", "2"):  # not run again: the same measured wall time
        assert by_seed[seed] == first[seed]
    assert by_seed["1"]["wall_time"] != first["1"]["wall_time"]
    assert by_seed["1"]["average_speed"] == first["1"]["average_speed"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["episodes"] == 5 and summary["seeds"] == [0, 5]
    # Nothing missing: no episode runs, the summary is written again.
    again = run_campaign(SCENARIOS / "A.json", "--seeds", "1:3", "--output", out)
    assert read_csv(out / "episodes.csv") == rows
    assert json.loads((out / "summary.json").read_text())["episodes"] == 2
    assert again.stderr == "" and "ran 0 episodes" in again.stdout


def test_wilson_interval():
    # Independently: both ends solve (p_hat - p)^2 = z^2 p (1 - p) / n.
    z = 1.959963984540054
    for successes, n in ((1, 12), (7, 40), (500, 1000)):
        low, high = campaign.wilson_interval(successes, n)
        p_hat = successes / n
        for p in (low, high):
            assert (p_hat - p) ** 2 == pytest.approx(z * z * p * (1 - p) / n, rel=1e-9)
        assert low < p_hat < high
    assert campaign.wilson_interval(0, 12)[0] == 0.0
    assert campaign.wilson_interval(0, 12)[1] == pytest.approx(0.2424940066552, abs=1e-12)
    assert campaign.wilson_interval(12, 12)[1] == 1.0


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


BAD_SCENARIO = '{"name": "bad", "lanez": 3}'


@pytest.mark.parametrize("case", ["unknown key", "B equal to A", "B below A", "negative seed",
                                  "not a range", "unreachable scheduler"])
def test_bad_input_exits_2_without_summary(tmp_path, case):
    scenario, seeds, extra = SCENARIOS / "A.json", "0:3", []
    expected = ""
    if case == "unknown key":
        scenario = tmp_path / "bad.json"
        scenario.write_text(BAD_SCENARIO)
        expected = f"lpvbox.campaign: {scenario}: lanez: unknown field (expected one of name,"
    elif case == "B equal to A":
        seeds, expected = "5:5", "lpvbox.campaign: --seeds: expected A:B with B > A"
    elif case == "B below A":
        seeds, expected = "5:2", "lpvbox.campaign: --seeds: expected A:B with B > A"
    elif case == "negative seed":
        seeds, expected = "-3:2", "lpvbox.campaign: --seeds: expected seeds >= 0, got '-3:2'"
    elif case == "not a range":
        seeds, expected = "7", "lpvbox.campaign: --seeds: expected A:B with integers"
    else:
        pytest.importorskip("distributed")
        address = f"tcp://127.0.0.1:{free_port()}"
        extra = ["--scheduler", address, "--connect-timeout", "1"]
        expected = f"lpvbox.campaign: --scheduler: cannot connect to {address} within 1 s"
    out = tmp_path / "out"
    # --seeds=A:B: argparse would take "-3:2" after a space for an option.
    result = run_campaign(scenario, f"--seeds={seeds}", "--output", out, *extra, check=False)
    assert result.returncode == 2, result.stderr
    assert result.stderr.startswith(expected), result.stderr
    assert result.stdout == ""
    assert not (out / "summary.json").exists() and not (out / "summary.png").exists()
    assert not (out / "episodes.csv").exists()


def test_other_campaign_in_directory_is_refused(tmp_path):
    out = tmp_path / "campaign"
    run_campaign(SCENARIOS / "A.json", "--seeds", "0:1", "--output", out, "--workers", "1")
    result = run_campaign(SCENARIOS / "A.json", "--seeds", "0:2", "--output", out,
                          "--planner", "robust", check=False)
    assert result.returncode == 2
    assert "holds a campaign with another planner ('script' there, 'robust' now)" in result.stderr
    assert len(read_csv(out / "episodes.csv")) == 1


def children_of(pid):
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(p) for p in text.split()]


def test_lost_local_worker_has_its_episodes_run_again(tmp_path):
    import signal
    import time

    out = tmp_path / "campaign"
    seeds = 30
    campaign = subprocess.Popen(
        [sys.executable, "-m", "lpvbox.campaign", str(SCENARIOS / "D.json"), "--seeds",
         f"0:{seeds}", "--output", str(out), "--workers", "2", "--planner", "robust"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            assert campaign.poll() is None, campaign.communicate()
            if (out / "episodes.csv").exists() and len(read_csv(out / "episodes.csv")) >= 2:
                break
            time.sleep(0.05)
        workers = children_of(campaign.pid)
        assert workers, "no worker process found"
        os.kill(workers[0], signal.SIGKILL)
        assert len(read_csv(out / "episodes.csv")) < seeds, "ended before a worker was lost"
        stdout, stderr = campaign.communicate(timeout=120)
    finally:
        if campaign.poll() is None:
            campaign.kill()
            campaign.wait()
    assert campaign.returncode == 0, stderr
    assert "a local worker was lost" in stderr
    assert sorted(int(r["seed"]) for r in read_csv(out / "episodes.csv")) == list(range(seeds))
