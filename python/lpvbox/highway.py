"""lpvbox.highway: the highway application (spec/highway.md) from Python.

Scenarios, the true traffic simulation, the per-vehicle interval predictor and the robust planner
of ``lpvbox highway``, computed by the same C++ code (the GIL is released inside it):

    from lpvbox import highway
    scenario = highway.load_scenario("examples/scenarios/D.json")   # or scenario_from_dict({...})
    episode = highway.simulate(scenario, planner="robust", seed=3)
    episode.truth          # (steps, vehicles, 4): [x, y, v, heading] of every vehicle
    episode.predictions    # (decisions, others, K+1, 4, 2): [lower, upper] per component
    episode.metrics        # as trajectories.json's "metrics"

A Python simulator can call the predictor and the planner at every step with a Snapshot built
from arrays:

    snap = highway.Snapshot(states=..., target_lanes=..., desired_speeds=..., ego_plan=...)
    highway.predict_traffic(snap, scenario).boxes          # (vehicles, K+1, 4, 2)
    highway.RobustPlanner(scenario).decide(snap)["action"]

Bad input raises ValueError with the command line's message (a scenario's messages name the
file and the JSON path of the field).
"""

import json

from ._highway import (
    Episode,
    RobustPlanner,
    Scenario,
    Snapshot,
    TrafficPrediction,
    builtin_scenario,
    load_scenario,
    parse_scenario,
    predict_traffic,
    simulate,
)

COMPONENTS = ("x", "y", "v", "heading")
"""The order of the state components along the arrays' component axis."""

ACTIONS = ("LANE_LEFT", "IDLE", "LANE_RIGHT", "FASTER", "SLOWER")
"""The ego's meta-actions."""


def scenario_from_dict(scenario, source="<dict>"):
    """A Scenario from a dict with the keys of a scenario file (spec/highway.md "Scenario
    file"), read by the same reader as the file: an unknown key or a bad value raises
    ValueError "SOURCE: PATH: expected ..., got ..."."""
    if not isinstance(scenario, dict):
        raise ValueError(f"{source}: expected a dict of scenario fields, got "
                         f"{type(scenario).__name__}")
    try:
        text = json.dumps(scenario, allow_nan=False)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{source}: expected JSON values (numbers, strings, lists, dicts), "
                         f"got {error}") from None
    return parse_scenario(text, source)


def as_scenario(scenario):
    """A Scenario from a Scenario, a dict, a built-in name ("A".."E") or a file path."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        return scenario_from_dict(scenario)
    text = str(scenario)
    if text in ("A", "B", "C", "D", "E"):
        return builtin_scenario(text)
    return load_scenario(text)


__all__ = [
    "ACTIONS",
    "COMPONENTS",
    "Episode",
    "RobustPlanner",
    "Scenario",
    "Snapshot",
    "TrafficPrediction",
    "as_scenario",
    "builtin_scenario",
    "load_scenario",
    "parse_scenario",
    "predict_traffic",
    "scenario_from_dict",
    "simulate",
]
