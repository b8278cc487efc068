#!/usr/bin/env python3
"""Writes scene_fixture.json, a small trajectories.json document (spec/highway.md "Output") for
the picture tests (tests/highway/output/test_scene_picture.cpp, test_viewer_chromium.sh), and
planner_fixture.json, the same episode as a robust planner's (docs/planner.md: "planner",
"metrics", "plans") for test_viewer_chromium.sh.

3 lanes; the ego (id 0) in lane 1 at 25 m/s; the target (id 1) in lane 2 at 23 m/s, changing to
lane 1 from t = 0.6 s; another vehicle (id 2) in lane 0 at 22 m/s. 3 s of truth at dt = 1/15 s,
two prediction sets (t0 = 0 and 1 s, horizon 2 s) for vehicles 1 and 2, boxes that contain the
truth and grow with time. Deterministic: rerun to regenerate the same files.

The plans: at t0 = 0, IDLE, IDLE, LANE_LEFT (the ego's planned path leaves lane 1 from t = 2 s),
LANE_RIGHT ruled out by the target's box at k = 6, FASTER and SLOWER by its box at k = 30 (one
box, drawn once with both actions); at t0 = 1,
IDLE, IDLE, IDLE, LANE_LEFT ruled out by vehicle 2's box at k = 20 and LANE_RIGHT by the target's
box at k = 0, FASTER not evaluated (null). The constraint boxes are the prediction's own boxes.
"""
import json
import math
import pathlib

DT = 1.0 / 15.0
STEPS = 45            # 3 s
HORIZON_STEPS = 30    # 2 s


def smoothstep(s):
    s = min(max(s, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s)


def target_y(t):
    # Lane 2 (y = 8) to lane 1 (y = 4) over 2.4 s from t = 0.6 s.
    return 8.0 - 4.0 * smoothstep((t - 0.6) / 2.4)


def states():
    out = {"0": [], "1": [], "2": []}
    for k in range(STEPS + 1):
        t = k * DT
        out["0"].append([75.0 + 25.0 * t, 4.0, 25.0, 0.0])
        v1 = 23.0 - 0.3 * t
        x1 = 100.0 + 23.0 * t - 0.15 * t * t
        dy = (target_y(t + 1e-4) - target_y(t - 1e-4)) / 2e-4
        out["1"].append([x1, target_y(t), v1, math.atan2(dy, v1)])
        out["2"].append([130.0 + 22.0 * t, 0.0, 22.0, 0.0])
    return out


def rounded(v):
    return round(v, 4)


def prediction(truth, start):
    boxes = {}
    for vid in ("1", "2"):
        rows = []
        for k in range(HORIZON_STEPS + 1):
            x, y, v, psi = truth[vid][start + k]
            s = k * DT
            wx = 0.05 + 0.8 * s + 0.6 * s * s      # position half-widths grow with time
            wy = 0.02 + (0.35 if vid == "1" else 0.15) * s
            wv = 0.02 + 0.9 * s
            wpsi = 0.002 + 0.05 * s
            rows.append({"x": [rounded(x - wx), rounded(x + 1.3 * wx)],
                         "y": [rounded(y - wy), rounded(y + wy)],
                         "v": [rounded(v - wv), rounded(v + wv)],
                         "heading": [rounded(psi - wpsi), rounded(psi + wpsi)]})
        boxes[vid] = rows
    return {"t0": rounded(start * DT), "boxes": boxes}


ACTIONS = ["LANE_LEFT", "IDLE", "LANE_RIGHT", "FASTER", "SLOWER"]


def ego_plan(t0, lane_left_from):
    # The ego at 25 m/s on lane 1 (y = 4) over 3 s (3 decisions of 1 s), moving to lane 0 over
    # 1.2 s from `lane_left_from` when that is not None.
    rows = []
    for k in range(3 * 15 + 1):
        t = t0 + k * DT
        y = 4.0 if lane_left_from is None else 4.0 - 4.0 * smoothstep((t - lane_left_from) / 1.2)
        rows.append([rounded(75.0 + 25.0 * t), rounded(y), 25.0, 0.0])
    return rows


def constraint(first, prediction_set, vid, k):
    return {"sequence": [first, "IDLE", "IDLE"], "id": int(vid),
            "t": rounded(prediction_set["t0"] + k * DT), "box": prediction_set["boxes"][vid][k]}


def plans(predictions):
    at0, at1 = predictions
    return [
        {"t0": 0.0, "action": "IDLE", "sequence": ["IDLE", "IDLE", "LANE_LEFT"], "value": 2.05,
         "safe": True,
         "action_values": dict(zip(ACTIONS, [1.9, 2.05, -1.0, -0.6, -0.5])),
         "constraints": [constraint("LANE_RIGHT", at0, "1", 6), constraint("FASTER", at0, "1", 30),
                         constraint("SLOWER", at0, "1", 30)],
         "sequences": 31, "distinct_plans": 55, "latency": 0.004, "plan": ego_plan(0.0, 2.0)},
        {"t0": 1.0, "action": "IDLE", "sequence": ["IDLE", "IDLE", "IDLE"], "value": 2.0,
         "safe": True,
         "action_values": dict(zip(ACTIONS, [-0.8, 2.0, -1.0, None, 1.75])),
         "constraints": [constraint("LANE_LEFT", at1, "2", 20), constraint("LANE_RIGHT", at1, "1", 0)],
         "sequences": 28, "distinct_plans": 55, "latency": 0.006, "plan": ego_plan(1.0, None)},
    ]


def main():
    truth = states()
    doc = {
        "scenario": "fixture: target changes lane",
        "dt": DT,
        "horizon": 2.0,
        "predictor": "novel",
        "lanes": 3,
        "vehicles": [{"id": 0, "role": "ego", "theta": None},
                     {"id": 1, "role": "target", "theta": [0.3, 0.3, 2.0, 1.6667, 5.0]},
                     {"id": 2, "role": "other", "theta": [0.25, 0.35, 1.8, 1.6, 4.95]}],
        "truth": {"t": [rounded(k * DT) for k in range(STEPS + 1)],
                  "states": {vid: [[rounded(c) for c in row] for row in rows]
                             for vid, rows in truth.items()}},
        "predictions": [prediction(truth, 0), prediction(truth, 15)],
    }
    path = pathlib.Path(__file__).with_name("scene_fixture.json")
    path.write_text(json.dumps(doc, indent=1) + "\n")

    # The same episode decided by the planner (keys in the order of trajectories_writer.cpp).
    planned = {}
    for key, value in doc.items():
        planned[key] = value
        if key == "predictor":
            planned["planner"] = "robust"
        if key == "lanes":
            planned["metrics"] = {"collisions": 0, "first_collision_time": None,
                                  "overtake_time": None, "overtake_side": None,
                                  "average_speed": 25.0, "decisions": 2,
                                  "latency_median": 0.005, "latency_max": 0.006}
    planned["scenario"] = "fixture: target changes lane, robust planner"
    planned["plans"] = plans(doc["predictions"])
    path.with_name("planner_fixture.json").write_text(json.dumps(planned, indent=1) + "\n")


if __name__ == "__main__":
    main()
