#!/usr/bin/env bash
# Tests of `lpvbox highway SCENARIO --output DIR` against spec/highway.md ("Scenario file",
# "Output") and spec/cli.md (exit codes, nothing written on failure): the fields of
# trajectories.json, the command-line overrides, and bad input (exit 2, naming file and field);
# `--planner robust` (issue 6, docs/planner.md): the planner's decisions and the episode's metrics,
# checked against the truth the file holds.
#
# Usage: bash test_highway_cli.sh LPVBOX_BINARY SOURCE_DIR WORK_DIR
#
# Each check prints one line ("ok" or "FAIL"); the last line is "N passed, M failed" and the
# exit status is 1 when any check failed.

set -u

# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_init test_highway_cli.sh "$@"
SCENARIOS="$SOURCE_DIR/examples/scenarios"

# ---------------------------------------------------------------------------------------------
# Scenario A: trajectories.json with the fields of the spec.

expect_exit 0 highway "$SCENARIOS/A.json" --output out-a
expect_stderr_empty "A: nothing on stderr when stderr is not a terminal (no progress)"
expect_fixed_in_stdout "scenario A: the ego and 1 other vehicle, 300 steps" "A: the summary names the scenario and its size"
expect_fixed_in_stdout "20 decisions, predictor novel" "A: 20 decisions (every 1 s over 20 s)"
expect_fixed_in_stdout "predicted boxes checked against the truth" "A: the summary reports containment"
expect_fixed_in_stdout "guaranteed: each vehicle's LPV form (theta in Pi, lane switches at decision instants, the order along x); the nonlinear bicycle's containment is measured above, not guaranteed" "A: the summary says what is guaranteed and what is only measured (issue 20)"
expect_fixed_in_stdout "wrote out-a/trajectories.json" "A: the summary names the file"

expect_fixed_in_stdout "wrote out-a/scene.svg, out-a/scene.png, out-a/viewer.html" "A: the summary names the pictures"
if head -c 8 out-a/scene.png 2>/dev/null | od -An -tx1 | tr -d ' \n' | grep -q '^89504e470d0a1a0a$'; then
  pass "A: scene.png is a PNG"
else
  fail "A: scene.png is a PNG" "$(ls -la out-a 2>&1)"
fi
if grep -q '<svg' out-a/scene.svg 2>/dev/null && grep -q 'data-canvas-hash' out-a/viewer.html 2>/dev/null &&
   ! grep -Eq 'https?://' out-a/viewer.html; then
  pass "A: scene.svg is an SVG and viewer.html is a self-contained viewer"
else
  fail "A: scene.svg is an SVG and viewer.html is a self-contained viewer"
fi
expect_json "A: exactly the fields of spec/highway.md, with the scenario's values" out-a/trajectories.json '
assert set(d) == {"scenario", "dt", "horizon", "predictor", "lanes", "vehicles", "truth", "predictions"}, set(d)
assert d["scenario"] == "A" and d["predictor"] == "novel" and d["lanes"] == 3, d["scenario"]
assert abs(d["dt"] - 1 / 15) < 1e-15 and d["horizon"] == 2, (d["dt"], d["horizon"])
assert [v["role"] for v in d["vehicles"]] == ["ego", "target"], d["vehicles"]
for v in d["vehicles"]:
    assert set(v) == {"id", "role", "theta"}, v
assert d["vehicles"][0]["theta"] is None and len(d["vehicles"][1]["theta"]) == 5
assert set(d["truth"]) == {"t", "states"} and len(d["truth"]["t"]) == 301
assert set(d["truth"]["states"]) == {"0", "1"}
for rows in d["truth"]["states"].values():
    assert len(rows) == 301 and all(len(r) == 4 for r in rows)
# the target drives straight at 23 m/s on lane 2 (y = 8): x = 100 + 23 t
t, target = d["truth"]["t"], d["truth"]["states"]["1"]
assert all(abs(r[0] - (100 + 23 * s)) < 1e-9 and r[1] == 8 and r[2] == 23 for s, r in zip(t, target))
assert len(d["predictions"]) == 20
for k, p in enumerate(d["predictions"]):
    assert set(p) == {"t0", "boxes"} and abs(p["t0"] - k) < 1e-12, p.keys()
    assert set(p["boxes"]) == {"1"}
    boxes = p["boxes"]["1"]
    assert len(boxes) == 31, len(boxes)
    for b in boxes:
        assert set(b) == {"x", "y", "v", "heading"}, b
        assert all(len(b[c]) == 2 and b[c][0] <= b[c][1] for c in b), b'

# The scripted ego of A drives at 25 m/s in lane 1 (x = 75 + 25 t), the target at 23 m/s in lane 2
# (x = 100 + 23 t): no collision, the ego rear passes the target front when 75 + 25 t - 2.5 =
# 100 + 23 t + 2.5, t = 15 s (within a step), average speed 25 m/s (the console report; a
# scripted trajectories.json keeps the spec's keys only).
expect_fixed_in_stdout "planner script" "A: the summary names the planner"
expect_stdout_matches 'ego \(scripted\): no collision, overtook the target at t = 15(\.0[0-9]*)? s on the left, average speed 25\.00 m/s' \
  "A: the summary reports the scripted overtake and speed of the closed form"

# The same scenario and seed give the same file; --seed draws another theta.
expect_exit 0 highway "$SCENARIOS/A.json" --output out-a2
if cmp -s out-a/trajectories.json out-a2/trajectories.json; then
  pass "A twice gives the same trajectories.json"
else
  fail "A twice gives the same trajectories.json"
fi
expect_exit 0 highway "$SCENARIOS/A.json" --output out-a-seed --seed 5
expect_json "--seed 5 draws another theta for the target" out-a-seed/trajectories.json '
other = json.load(open("out-a/trajectories.json"))
assert d["vehicles"][1]["theta"] != other["vehicles"][1]["theta"]'

# Overrides: predictor, horizon, lane model.
expect_exit 0 highway "$SCENARIOS/B.json" --output out-b --predictor naive --horizon 1 --lane-model all
expect_fixed_in_stdout "predictor naive, lane model all, horizon 1 s" "overrides are reported"
expect_json "B with --horizon 1: 16 boxes per prediction, predictor naive" out-b/trajectories.json '
assert d["predictor"] == "naive" and d["horizon"] == 1 and d["scenario"] == "B"
assert all(len(p["boxes"]["1"]) == 16 for p in d["predictions"])
# the ego cuts into lane 2 at t = 0: after 5 s it is within 0.1 m of y = 8
assert abs(d["truth"]["states"]["0"][75][1] - 8) < 0.1'

# Dense traffic: 10 random vehicles.
expect_exit 0 highway "$SCENARIOS/D.json" --output out-d --horizon 1
expect_json "D: the ego and 10 others, each predicted at every decision" out-d/trajectories.json '
assert len(d["vehicles"]) == 11 and [v["role"] for v in d["vehicles"]].count("other") == 9
assert all(set(p["boxes"]) == {str(i) for i in range(1, 11)} for p in d["predictions"])'

# Lane hypotheses (issue 19, spec/highway.md "modes"): with a 2 s horizon every lane-changing
# vehicle may switch at t0 + 1 s (not at t0: the snapshot is after its lane changes), so it has
# one mode per lane it may then follow; `boxes` is their hull and the truth lies in one of them.
expect_exit 0 highway "$SCENARIOS/D.json" --output out-d-modes
expect_json "D: modes per lane hypothesis, their hull is boxes, the truth in their union" out-d-modes/trajectories.json '
lanes, t = d["lanes"], d["truth"]["t"]
for p in d["predictions"]:
    assert set(p["modes"]) == set(p["boxes"]), "every random vehicle changes lanes"
    s0 = min(range(len(t)), key=lambda s: abs(t[s] - p["t0"]))
    for vid, modes in p["modes"].items():
        paths = [m["lanes"] for m in modes]
        first = paths[0][0]
        assert all(len(q) == 2 and q[0] == first for q in paths), paths
        assert sorted(q[1] for q in paths) == [l for l in (first - 1, first, first + 1) if 0 <= l < lanes], paths
        for k, box in enumerate(p["boxes"][vid]):
            for c in ("x", "y", "v", "heading"):
                assert box[c][0] == min(m["boxes"][k][c][0] for m in modes), (vid, k, c)
                assert box[c][1] == max(m["boxes"][k][c][1] for m in modes), (vid, k, c)
            if s0 + k < len(t):
                z = d["truth"]["states"][vid][s0 + k]
                assert any(all(m["boxes"][k][c][0] - 1e-9 <= z[i] <= m["boxes"][k][c][1] + 1e-9
                               for i, c in enumerate(("x", "y", "v", "heading"))) for m in modes), (vid, k)'

# ---------------------------------------------------------------------------------------------
# --planner robust (issue 6): the ego's actions from the planner, checked against the truth.

# Checks of a planner episode shared by the predictors: one plan per decision, each starting from
# the ego's true state; the first decision period of the planned path is the ego's truth (the
# ego reacts to nobody, so its motion follows from the action alone); the chosen action has the
# best worst-case value; a safe decision has no box against its own first action; no collision
# where even the bounding boxes of the footprints (5 m x 2 m, rotated by the heading) never meet.
PLAN_CHECKS='
names = ["LANE_LEFT", "IDLE", "LANE_RIGHT", "FASTER", "SLOWER"]
assert d["planner"] == "robust", d["planner"]
plans, t, truth = d["plans"], d["truth"]["t"], d["truth"]["states"]
assert len(plans) == len(d["predictions"]) == 20, (len(plans), len(d["predictions"]))
assert d["metrics"]["decisions"] == 20, d["metrics"]
per = round(1 / d["dt"])
for k, p in enumerate(plans):
    assert set(p) == {"t0", "action", "sequence", "value", "safe", "action_values", "constraints",
                      "sequences", "distinct_plans", "latency", "plan"}, set(p)
    assert abs(p["t0"] - k) < 1e-9 and p["t0"] == d["predictions"][k]["t0"], p["t0"]
    assert p["action"] == p["sequence"][0] and all(a in names for a in p["sequence"]), p["sequence"]
    assert set(p["action_values"]) == set(names), p["action_values"]
    # A first action is unsafe when its best sequence is: then it has a constraint. The chosen
    # action is a safe one of the highest value when there is a safe one.
    assert p["action_values"][p["action"]] == p["value"], (p["action"], p["value"], p["action_values"])
    ruled_out = {c["sequence"][0] for c in p["constraints"]}
    safe_values = [v for a, v in p["action_values"].items() if a not in ruled_out]
    assert p["safe"] == bool(safe_values), (p["safe"], ruled_out)
    if safe_values:
        assert p["value"] == max(safe_values), (p["value"], p["action_values"], ruled_out)
    assert 0 < p["sequences"] <= p["distinct_plans"] <= 5 ** len(p["sequence"]) and p["latency"] >= 0, p
    s = k * per
    for j in range(per + 1):
        if s + j < len(t):
            assert all(abs(a - b) < 1e-6 for a, b in zip(p["plan"][j], truth["0"][s + j])), (k, j, p["plan"][j], truth["0"][s + j])
    for c in p["constraints"]:
        assert set(c) == {"sequence", "id", "t", "box"} and c["sequence"][0] in names, c
        assert p["t0"] - 1e-9 <= c["t"] <= p["t0"] + len(p["sequence"]) + 1e-9, c["t"]
        assert str(c["id"]) in truth and c["id"] != 0, c["id"]
        if p["safe"]:
            assert c["sequence"][0] != p["action"], (p["action"], c)
def extent(z):
    return (2.5 * abs(math.cos(z[3])) + abs(math.sin(z[3])), 2.5 * abs(math.sin(z[3])) + abs(math.cos(z[3])))
separate = True
for i in range(len(t)):
    e = truth["0"][i]
    for vid, rows in truth.items():
        if vid == "0":
            continue
        o = rows[i]
        (ex, ey), (ox, oy) = extent(e), extent(o)
        if abs(e[0] - o[0]) < ex + ox and abs(e[1] - o[1]) < ey + oy:
            separate = False
if separate:
    assert d["metrics"]["collisions"] == 0, d["metrics"]
'

expect_exit 0 highway "$SCENARIOS/A.json" --output out-robust --planner robust
expect_fixed_in_stdout "planner robust" "robust on A: the summary names the planner"
expect_fixed_in_stdout "ego (robust planner): no collision, overtook the target at t = " "robust on A: the summary reports the overtake"
expect_fixed_in_stdout "20 planner decisions, latency median " "robust on A: the summary reports the latency"
expect_json "robust on A (novel): plans consistent with the truth" out-robust/trajectories.json "$PLAN_CHECKS"
# The paper's result: with the novel predictor the ego overtakes the target and never collides.
# The overtake time is recomputed from the truth: the first time the ego's rear (x - 2.5 m along
# its heading) is ahead of the target's front.
expect_json "robust on A (novel): no collision, and the ego overtakes the target (from the truth)" out-robust/trajectories.json '
m = d["metrics"]
assert m["collisions"] == 0 and m["first_collision_time"] is None, m
assert m["overtake_time"] is not None, m
t, ego, target = d["truth"]["t"], d["truth"]["states"]["0"], d["truth"]["states"]["1"]
first = next(s for s, e, o in zip(t, ego, target)
             if e[0] - 2.5 * math.cos(e[3]) > o[0] + 2.5 * math.cos(o[3]))
assert abs(m["overtake_time"] - first) <= d["dt"] + 1e-9, (m["overtake_time"], first)
assert m["overtake_time"] < 20, m
assert m["latency_median"] is not None and m["latency_max"] >= m["latency_median"] > 0, m
n = len(t)
assert abs(m["average_speed"] - sum(r[2] for r in ego) / n) < 0.5, (m["average_speed"], sum(r[2] for r in ego) / n)'
if grep -q '"plans"' out-robust/viewer.html 2>/dev/null && grep -q 'id="plan"' out-robust/viewer.html; then
  pass "robust on A: viewer.html carries the plans and the plan panel"
else
  fail "robust on A: viewer.html carries the plans and the plan panel"
fi

# The paper's other result: with the naive predictor the boxes cover the road, so the ego stays
# behind the target.
expect_exit 0 highway "$SCENARIOS/A.json" --output out-robust-naive --planner robust --predictor naive
expect_fixed_in_stdout "ego (robust planner): no collision, no overtake" "robust on A (naive): the summary says no overtake"
expect_json "robust on A (naive): plans consistent with the truth" out-robust-naive/trajectories.json "$PLAN_CHECKS"
expect_json "robust on A (naive): no collision, no overtake (from the truth too)" out-robust-naive/trajectories.json '
m = d["metrics"]
assert m["collisions"] == 0 and m["overtake_time"] is None and m["overtake_side"] is None, m
ego, target = d["truth"]["states"]["0"], d["truth"]["states"]["1"]
assert all(e[0] - 2.5 * math.cos(e[3]) <= o[0] + 2.5 * math.cos(o[3]) for e, o in zip(ego, target))'

expect_exit 0 highway "$SCENARIOS/A.json" --output out-robust-sub --planner robust --predictor subdivision
expect_json "robust on A (subdivision): plans consistent with the truth" out-robust-sub/trajectories.json "$PLAN_CHECKS"

# Progress goes to stderr only when it is a terminal.
if command -v script >/dev/null 2>&1; then
  script -qec "'$LPVBOX' highway '$SCENARIOS/A.json' --output out-tty --horizon 1 >tty-stdout.txt" \
    /dev/null >tty-terminal.txt 2>&1
  if grep -Fq "step 300/300" tty-terminal.txt; then
    pass "progress shown on a terminal"
  else
    fail "progress shown on a terminal" "$(head -c 300 tty-terminal.txt | tr '\r\n' '  ')"
  fi
fi

# --remainders on (issue 20): E at seed 342, where the nonlinear bicycle leaves some of its LPV
# form's boxes (the measurement program found it: the largest LPV miss of 1000 seeds), is inside
# every box with the remainders, and the summary says the bicycle itself is guaranteed.
expect_exit 0 highway "$SCENARIOS/E.json" --seed 342 --output out-e-lpv
expect_fixed_in_stdout " do not contain it (largest miss" "E seed 342: some of the LPV form's boxes miss the bicycle (the seed is a sharp test)"
expect_exit 0 highway "$SCENARIOS/E.json" --seed 342 --output out-e-bicycle --remainders on
expect_fixed_in_stdout "predicted boxes checked against the truth: every one contains it" "E seed 342 with --remainders on: every box contains the bicycle"
expect_fixed_in_stdout "guaranteed: the nonlinear bicycle (theta in Pi, lane switches at decision instants, the order along x)" "--remainders on: the summary says the bicycle is guaranteed"
# --remainders first-period (issue 19): with the robust planner at the same seed the LPV form's
# first-period boxes miss the bicycle; with the remainders over each prediction's first second
# (the steps the planner executes, the only ones checked with a planner) none does.
expect_exit 0 highway "$SCENARIOS/E.json" --seed 342 --planner robust --output out-e-planned-lpv
expect_fixed_in_stdout " do not contain it (largest miss" "E seed 342, robust: some first-period LPV boxes miss the bicycle (a sharp test)"
expect_exit 0 highway "$SCENARIOS/E.json" --seed 342 --planner robust --output out-e-planned-first --remainders first-period
expect_fixed_in_stdout "predicted boxes checked against the truth: every one contains it" "E seed 342, robust, --remainders first-period: every first-period box contains the bicycle"
expect_fixed_in_stdout "guaranteed: the nonlinear bicycle over each prediction's first 1 s, each vehicle's LPV form after" "--remainders first-period: the summary says what is guaranteed"

# ---------------------------------------------------------------------------------------------
# Bad input: exit 2, a message naming the file or the option, nothing written.

expect_exit 2 highway does-not-exist.json --output out-missing
expect_fixed_in_stderr "does-not-exist.json: (file): expected a readable scenario file, got no such file"
expect_file_absent out-missing "missing scenario: no output directory"
expect_exit 2 highway "$SCENARIOS/A.json"
expect_fixed_in_stderr "--output" "--output is required"
printf '{"ego": {"lane": 1, "x": 0, "v": 25}, "vehicle": []}' >unknown-key.json
expect_exit 2 highway unknown-key.json --output out-unknown
expect_fixed_in_stderr "unknown-key.json: vehicle: unknown field" "unknown key: file and field named"
expect_file_absent out-unknown "bad scenario: no output directory"
printf '{"lanes": 2, "ego": {"lane": 2, "x": 0, "v": 25}}' >bad-lane.json
expect_exit 2 highway bad-lane.json --output out-lane
expect_fixed_in_stderr "bad-lane.json: ego.lane: expected a lane index in [0, 1] (the road has 2 lanes), got 2"
printf '{"ego": {"lane": 1, "x": 0, "v": 25, "target_speeds": [20, 30, 25]}}' >bad-speeds.json
expect_exit 2 highway bad-speeds.json --output out-speeds
expect_fixed_in_stderr "bad-speeds.json: ego.target_speeds[2]: expected a speed above ego.target_speeds[1] = 30 (the list ascends strictly), got 25"
expect_file_absent out-speeds "bad target_speeds: no output directory"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-h --horizon 0.05
expect_fixed_in_stderr "--horizon: expected a number of seconds in (0, 60] that is a whole number of steps"
expect_file_absent out-h "bad --horizon: no output directory"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-p --predictor exact
expect_fixed_in_stderr "--predictor" "bad --predictor: the message names the option"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-planner --planner bogus
expect_fixed_in_stderr "--planner" "bad --planner: the message names the option"
expect_file_absent out-planner "bad --planner: no output directory"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-r --remainders maybe
expect_fixed_in_stderr "--remainders" "bad --remainders: the message names the option"
expect_file_absent out-r "bad --remainders: no output directory"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-l --lane-model left
expect_exit 2 highway "$SCENARIOS/A.json" --output out-s --seed -3
printf '{"theta_constant": false, "ego": {"lane": 1, "x": 0, "v": 25}}' >varying.json
expect_exit 2 highway varying.json --output out-v --predictor subdivision
expect_fixed_in_stderr "--predictor: expected novel or naive for varying.json (theta_constant is false"
touch a-file
expect_exit 2 highway "$SCENARIOS/A.json" --output a-file
expect_fixed_in_stderr "a-file: --output: expected a directory, got an existing file"

cli_test_finish
