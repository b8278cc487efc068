"""Twins of tests/python_twins/test_highway_twins.cpp (issue 21): the same tests, with the same
names and numbers, through lpvbox.highway."""

import re
from pathlib import Path

import numpy as np
import pytest

from lpvbox import highway

SOURCE_DIR = Path(__file__).resolve().parents[2]
CPP_TWINS = SOURCE_DIR / "tests" / "python_twins" / "test_highway_twins.cpp"
SCENARIOS = SOURCE_DIR / "examples" / "scenarios"


def test_lone_target_episode():
    episode = highway.simulate(highway.load_scenario(SCENARIOS / "A.json"))
    assert episode.truth.shape == (301, 2, 4)  # 20 s of 1/15 s
    assert episode.predictions.shape == (20, 1, 31, 4, 2)
    assert episode.prediction_ids == [1]
    # Independently of the containment check: every true state of the target in its boxes, and
    # the novel predictor's lateral width below 1 m over 2 s (spec/highway.md, scenario A).
    checked = 0
    for d, s0 in enumerate(episode.decision_steps):
        for k in range(31):
            if s0 + k >= len(episode.t):
                break
            z = episode.truth[s0 + k, 1]
            box = episode.predictions[d, 0, k]
            assert (box[:, 0] <= z + 1e-9).all() and (box[:, 1] >= z - 1e-9).all(), (d, k)
            assert box[1, 1] - box[1, 0] < 1.0
            checked += 1
    assert checked == 605
    assert episode.containment == {"checked": 605, "outside": 0}
    # The overtake from the truth: the first sample at which the ego's rear (x - 2.5) is ahead
    # of the target's front (x + 2.5).
    ahead = np.nonzero(episode.truth[:, 0, 0] - 2.5 > episode.truth[:, 1, 0] + 2.5)[0]
    overtake = episode.t[ahead[0]]
    metrics = episode.metrics
    assert metrics["overtake_time"] == overtake
    assert overtake == pytest.approx(15.0, abs=1e-9)
    assert metrics["overtake_side"] == "left"
    assert metrics["collisions"] == 0
    assert metrics["average_speed"] == pytest.approx(25.0, abs=1e-9)


def test_unknown_scenario_key_message():
    with pytest.raises(ValueError) as error:
        highway.parse_scenario('{"name": "x", "lanez": 3}', "bad.json")
    assert str(error.value) == (
        "bad.json: lanez: unknown field (expected one of name, lanes, duration, horizon, dt, "
        "predictor, lane_model, seed, theta_constant, ego, vehicles, traffic)")
    # The same reader for a dict.
    with pytest.raises(ValueError) as error:
        highway.scenario_from_dict({"name": "x", "lanez": 3}, "bad.json")
    assert str(error.value).startswith("bad.json: lanez: unknown field (expected one of name,")


def test_predict_traffic_from_snapshot_equals_episode():
    scenario = highway.load_scenario(SCENARIOS / "D.json")
    episode = highway.simulate(scenario, seed=1)
    original = episode.snapshot(3)
    # The snapshot rebuilt from arrays, as a Python simulator would.
    snapshot = highway.Snapshot(
        states=np.array(original.states), target_lanes=list(original.target_lanes),
        desired_speeds=np.array(original.desired_speeds),
        lane_changes=list(original.lane_changes), ego_plan=np.array(original.ego_plan),
        ego_target_lanes=list(original.ego_target_lanes), ids=list(original.ids),
        ego_id=original.ego_id, t0=original.t0, lanes=original.lanes,
        lanes_decided=original.lanes_decided)  # taken after t0's lane changes
    scenario.seed = 1
    prediction = highway.predict_traffic(snapshot, scenario)
    assert prediction.ids == episode.prediction_ids
    assert prediction.boxes.shape == (10, 31, 4, 2)
    assert np.array_equal(prediction.boxes, episode.predictions[3])


def test_robust_planner_first_decision():
    scenario = highway.load_scenario(SCENARIOS / "A.json")
    episode = highway.simulate(scenario, planner="robust")
    assert len(episode.plans) == 20
    # At t = 0 the ego's targets are the scenario's (lane 1, 25 m/s) and scenario A has no lane
    # changes: the first snapshot is what the planner saw.
    decision = highway.RobustPlanner(scenario).decide(episode.snapshot(0), ego_target_lane=1,
                                                      ego_target_speed=25.0)
    assert decision["action"] == "FASTER"
    assert decision["action"] == episode.plans[0]["action"]
    assert decision["sequence"] == episode.plans[0]["sequence"]
    assert decision["action_values"] == episode.plans[0]["action_values"]
    assert decision["safe"]
    # The chosen action has the largest value.
    assert decision["action_values"]["FASTER"] == max(decision["action_values"].values())
    metrics = episode.metrics
    assert metrics["collisions"] == 0
    assert metrics["decisions"] == 20
    assert metrics["overtake_time"] == pytest.approx(4.8, abs=1e-9)


def test_dense_traffic_robust_seed_5():
    episode = highway.simulate(highway.load_scenario(SCENARIOS / "D.json"), planner="robust",
                               seed=5)
    metrics = episode.metrics
    assert metrics["collisions"] == 0
    # The time average of the ego's speed, by the trapezoid rule over the truth (by hand here).
    v, t = episode.truth[:, 0, 2], episode.t
    area = sum(0.5 * (v[k] + v[k + 1]) * (t[k + 1] - t[k]) for k in range(len(t) - 1))
    assert metrics["average_speed"] == pytest.approx(area / (t[-1] - t[0]), abs=1e-9)
    assert metrics["average_speed"] > 15.0  # it keeps moving in dense traffic
    assert episode.containment == {"checked": 3200, "outside": 0}
    assert sum(plan["safe"] for plan in episode.plans) == 20


def test_twins_have_the_same_names():
    cpp_names = set(re.findall(r"TEST\(HighwayTwins, (\w+)\)", CPP_TWINS.read_text()))
    python_names = {name for name in globals() if name.startswith("test_")}
    python_names.discard("test_twins_have_the_same_names")
    assert cpp_names == python_names
