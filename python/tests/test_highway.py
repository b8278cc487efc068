"""lpvbox.highway beyond the twins (issue 21): an episode's trajectories.json equals the command
line's byte for byte, the GIL is released while C++ runs, messages name the argument, and the
docstrings carry the C++ headers' comments."""

import importlib.util
import json
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from lpvbox import highway

SOURCE_DIR = Path(__file__).resolve().parents[2]
SCENARIOS = SOURCE_DIR / "examples" / "scenarios"


def test_episode_json_equals_the_command_line(tmp_path):
    cli = os.environ.get("LPVBOX_CLI")
    if not cli:
        pytest.skip("LPVBOX_CLI (the lpvbox command line) is not set")
    episode = highway.simulate(highway.load_scenario(SCENARIOS / "D.json"), seed=2,
                               predictor="naive")
    subprocess.run([cli, "highway", str(SCENARIOS / "D.json"), "--seed", "2", "--predictor",
                    "naive", "--output", str(tmp_path)], check=True, capture_output=True)
    text = (tmp_path / "trajectories.json").read_text()
    assert episode.to_json() == text
    # And the arrays are that file's numbers.
    document = json.loads(text)
    ids = [str(i) for i in episode.ids]
    truth = np.array([document["truth"]["states"][i] for i in ids]).transpose(1, 0, 2)
    assert np.array_equal(episode.truth, truth)
    for d, prediction in enumerate(document["predictions"]):
        for i, vid in enumerate(episode.prediction_ids):
            boxes = np.array([[box[c] for c in highway.COMPONENTS]
                              for box in prediction["boxes"][str(vid)]])
            assert np.array_equal(episode.predictions[d, i], boxes)


def test_simulate_releases_the_gil():
    scenario = highway.load_scenario(SCENARIOS / "D.json")
    count = 0
    stop = False

    def counter():
        nonlocal count
        while not stop:
            count += 1

    thread = threading.Thread(target=counter)
    thread.start()
    try:
        time.sleep(0.05)
        start_count, start = count, time.perf_counter()
        time.sleep(0.2)  # the counter alone (the GIL free)
        alone = (count - start_count) / (time.perf_counter() - start)
        ratios = []
        for seed in range(3):
            start_count, start = count, time.perf_counter()
            highway.simulate(scenario, planner="robust", seed=seed)
            ratios.append((count - start_count) / (time.perf_counter() - start) / alone)
            if ratios[-1] > 0.2:
                break
    finally:
        stop = True
        thread.join()
    # With the GIL held through the C++ call the counter would get at most a few 5 ms slices.
    assert max(ratios) > 0.2, ratios


def test_messages_name_the_argument():
    scenario = highway.builtin_scenario("A")
    with pytest.raises(ValueError, match=r"^planner: expected one of script, robust, got 'magic'$"):
        highway.simulate(scenario, planner="magic")
    with pytest.raises(ValueError, match=r"^seed: expected an integer >= 0, got -1$"):
        highway.simulate(scenario, seed=-1)
    with pytest.raises(ValueError, match=r"^predictor: expected one of novel, naive, subdivision"):
        highway.simulate(scenario, predictor="exact")
    with pytest.raises(ValueError, match=r"^name: expected one of A, B, C, D, E, got 'Z'$"):
        highway.builtin_scenario("Z")
    with pytest.raises(ValueError, match=r"^states: expected an array of shape \(n, 4\)"):
        highway.Snapshot(states=[[0.0, 0.0, 20.0]], target_lanes=[0], desired_speeds=[20.0],
                         ego_plan=[[0.0, 4.0, 20.0, 0.0]])
    with pytest.raises(ValueError, match=r"^target_lanes: expected 1 entries \(one per vehicle\), "
                                         r"got 2$"):
        highway.Snapshot(states=[[50.0, 0.0, 20.0, 0.0]], target_lanes=[0, 1],
                         desired_speeds=[20.0], ego_plan=[[0.0, 4.0, 20.0, 0.0]])
    with pytest.raises(ValueError, match=r"^<dict>: lanes: expected"):
        highway.scenario_from_dict({"lanes": "three"})


def test_a_python_simulator_step():
    # One vehicle ahead in the ego's lane, the ego idle at 25 m/s: predicted from arrays, the
    # vehicle's boxes start at its state and contain its constant-speed motion (v = v0, on its
    # lane centre: the exact trajectory of the paper's controller with nothing ahead).
    dt, steps = 1.0 / 15.0, 30
    ego = np.array([[25.0 * k * dt, 4.0, 25.0, 0.0] for k in range(steps + 1)])
    snapshot = highway.Snapshot(states=[[60.0, 4.0, 22.0, 0.0]], target_lanes=[1],
                                desired_speeds=[22.0], ego_plan=ego)
    prediction = highway.predict_traffic(snapshot)
    boxes = prediction.boxes
    assert boxes.shape == (1, steps + 1, 4, 2)
    assert np.allclose(boxes[0, 0, :, 0], [60.0, 4.0, 22.0, 0.0])
    assert np.allclose(boxes[0, 0, :, 1], [60.0, 4.0, 22.0, 0.0])
    for k in range(steps + 1):
        x = 60.0 + 22.0 * k * dt
        assert boxes[0, k, 0, 0] <= x <= boxes[0, k, 0, 1]
        assert boxes[0, k, 1, 0] <= 4.0 <= boxes[0, k, 1, 1]
    decision = highway.RobustPlanner().decide(snapshot)
    assert decision["action"] in highway.ACTIONS
    assert decision["action"] == decision["sequence"][0] and len(decision["sequence"]) == 3
    assert decision["plan"].shape == (3 * 15 + 1, 4)  # depth 3 of 1 s, dt 1/15 s
    assert np.array_equal(decision["plan"][0], ego[0])
    assert set(decision["action_values"]) == set(highway.ACTIONS)
    assert decision["value"] == max(decision["action_values"].values())


def load_generator():
    spec = importlib.util.spec_from_file_location(
        "generate_docstrings", SOURCE_DIR / "python" / "tools" / "generate_docstrings.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_docstrings_come_from_the_headers():
    generator = load_generator()
    objects = {
        "highway_scenario": highway.Scenario, "highway_parse_scenario": highway.parse_scenario,
        "highway_read_scenario_file": highway.load_scenario,
        "highway_builtin_scenario": highway.builtin_scenario,
        "highway_simulate": highway.simulate, "highway_episode": highway.Episode,
        "highway_episode_metrics": highway.Episode.metrics,
        "highway_check_containment": highway.Episode.containment,
        "highway_predict_traffic": highway.predict_traffic,
        "highway_traffic_snapshot": highway.Snapshot,
        "highway_traffic_prediction": highway.TrafficPrediction,
        "highway_robust_planner": highway.RobustPlanner,
        "highway_planner_options": highway.RobustPlanner,
        "highway_planner_decide": highway.RobustPlanner.decide,
    }
    assert set(objects) == {n for n in generator.ENTRIES if n.startswith("highway_")}
    for name, obj in objects.items():
        text = generator.extract(SOURCE_DIR / "include", name)
        assert text in obj.__doc__, name


def test_core_messages_unchanged_by_the_highway_module():
    # lpvbox._highway translates its own errors only: the core's keep their keyword names.
    import lpvbox

    with pytest.raises(ValueError, match=r"^method: expected one of novel, naive, subdivision"):
        lpvbox.predict(lpvbox.motivating_example(), method="magic")
    with pytest.raises(lpvbox.NumericalError):
        raise lpvbox.NumericalError("the class the highway module raises too")


def test_planner_threads_change_nothing_but_latency():
    scenario = highway.load_scenario(SCENARIOS / "D.json")
    one = highway.simulate(scenario, planner="robust", seed=4, planner_threads=1)
    two = highway.simulate(scenario, planner="robust", seed=4)  # the command line's 2
    assert np.array_equal(one.truth, two.truth)
    assert np.array_equal(one.predictions, two.predictions)
    for a, b in zip(one.plans, two.plans):
        assert {k: v for k, v in a.items() if k not in ("latency", "plan")} == \
            {k: v for k, v in b.items() if k not in ("latency", "plan")}
        assert np.array_equal(a["plan"], b["plan"])
    with pytest.raises(ValueError, match=r"^planner_threads: expected an integer >= 1, got 0$"):
        highway.simulate(scenario, planner="robust", planner_threads=0)


def test_first_period_remainders_contain_the_bicycle_the_planner_executes():
    # As tests/cli/test_highway_cli.sh: E at seed 342 with the robust planner, whose first-period
    # boxes (the only ones checked with a planner) leave the bicycle in the LPV form, not with
    # the remainders over each prediction's first decision period (issue 19). (Not a test of
    # collisions: from t = 2 s every plan is unsafe there, the ego's lowest target speed being
    # 10 m/s behind a vehicle weaving at 3-4 m/s, and the episode collides with the LPV form too;
    # test_planner_scenarios.cpp has the seeds where the planner must not collide.)
    scenario = highway.load_scenario(SCENARIOS / "E.json")
    assert scenario.remainders == "off"
    lpv = highway.simulate(scenario, planner="robust", seed=342)
    first = highway.simulate(scenario, planner="robust", seed=342, remainders="first-period")
    assert lpv.containment["outside"] > 0  # the seed is a sharp test
    assert first.containment["checked"] > 0 and first.containment["outside"] == 0
    with pytest.raises(
        ValueError,
        match=r'^remainders: expected True, False, "off", "first-period" or "on", got "later"$',
    ):
        highway.simulate(scenario, seed=342, remainders="later")


def test_remainders_contain_the_bicycle_where_its_lpv_form_does_not():
    # As tests/cli/test_highway_cli.sh: E at seed 342 leaves some of its LPV form's boxes, and
    # with the remainders (issue 20) every box contains the nonlinear bicycle.
    scenario = highway.load_scenario(SCENARIOS / "E.json")
    assert scenario.remainders == "off"
    lpv = highway.simulate(scenario, seed=342)
    bicycle = highway.simulate(scenario, seed=342, remainders=True)
    assert lpv.containment["outside"] > 0  # the seed is a sharp test
    assert bicycle.containment == {"checked": lpv.containment["checked"], "outside": 0}
    assert np.array_equal(lpv.truth, bicycle.truth)  # the scripted ego: the same traffic
    # Not a superset of the LPV boxes (the comparison bound cuts some headings), but wider in x
    # on the whole, by the cos lag.
    x_width = lambda e: e.predictions[:, :, :, 0, 1] - e.predictions[:, :, :, 0, 0]
    assert np.mean(x_width(bicycle)) > np.mean(x_width(lpv))
