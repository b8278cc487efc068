#!/usr/bin/env python3
"""Writes scene_fixture.json, a small trajectories.json document (spec/highway.md "Output") for
the picture tests (tests/highway/test_scene_picture.cpp, test_viewer_chromium.sh).

3 lanes; the ego (id 0) in lane 1 at 25 m/s; the target (id 1) in lane 2 at 23 m/s, changing to
lane 1 from t = 0.6 s; another vehicle (id 2) in lane 0 at 22 m/s. 3 s of truth at dt = 1/15 s,
two prediction sets (t0 = 0 and 1 s, horizon 2 s) for vehicles 1 and 2, boxes that contain the
truth and grow with time. Deterministic: rerun to regenerate the same file.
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


if __name__ == "__main__":
    main()
