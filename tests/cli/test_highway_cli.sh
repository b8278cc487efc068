#!/usr/bin/env bash
# Tests of `lpvbox highway SCENARIO --output DIR` against spec/highway.md ("Scenario file",
# "Output") and spec/cli.md (exit codes, nothing written on failure): the fields of
# trajectories.json, the command-line overrides, and bad input (exit 2, naming file and field).
#
# Usage: bash test_highway_cli.sh LPVBOX_BINARY SOURCE_DIR WORK_DIR
#
# Each check prints one line ("ok" or "FAIL"); the last line is "N passed, M failed" and the
# exit status is 1 when any check failed.

set -u

if [[ $# -ne 3 ]]; then
  echo "usage: bash test_highway_cli.sh LPVBOX_BINARY SOURCE_DIR WORK_DIR" >&2
  exit 2
fi
LPVBOX=$1
SOURCE_DIR=$2
WORK=$3
PY=/usr/bin/python3  # Debian's interpreter (the first python3 on PATH may be another one)
SCENARIOS="$SOURCE_DIR/examples/scenarios"

rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 2

PASSED=0
FAILED=0
OUT="$WORK/stdout.txt"
ERR="$WORK/stderr.txt"
RC=0

pass() { PASSED=$((PASSED + 1)); echo "ok   - $1"; }
fail() {
  FAILED=$((FAILED + 1))
  echo "FAIL - $1"
  shift
  if [[ $# -gt 0 ]]; then printf '%s\n' "$@" | sed 's/^/       /'; fi
}
last_output() {
  echo "exit status: $RC"
  echo "stdout: $(head -c 600 "$OUT" | tr '\n' ' ')"
  echo "stderr: $(head -c 600 "$ERR" | tr '\n' ' ')"
}

run() {
  "$LPVBOX" "$@" >"$OUT" 2>"$ERR"
  RC=$?
}

expect_exit() {
  local code=$1
  shift
  run "$@"
  if [[ $RC -eq $code ]]; then
    pass "lpvbox ${*:-(no arguments)} exits $code"
  else
    fail "lpvbox ${*:-(no arguments)} exits $code" "$(last_output)"
  fi
}

expect_fixed_in_stderr() {
  local text=$1
  local description=${2:-"stderr contains '$text'"}
  if grep -Fq -- "$text" "$ERR"; then
    pass "$description"
  else
    fail "$description" "$(last_output)"
  fi
}

expect_fixed_in_stdout() {
  local text=$1
  local description=${2:-"stdout contains '$text'"}
  if grep -Fq -- "$text" "$OUT"; then
    pass "$description"
  else
    fail "$description" "$(last_output)"
  fi
}

expect_stderr_empty() {
  if [[ ! -s "$ERR" ]]; then
    pass "${1:-nothing on stderr}"
  else
    fail "${1:-nothing on stderr}" "$(last_output)"
  fi
}

expect_absent() {
  if [[ ! -e "$1" ]]; then
    pass "${2:-$1 not written}"
  else
    fail "${2:-$1 not written}" "$(ls -la "$1")"
  fi
}

# expect_python DESCRIPTION FILE CODE: runs CODE with `d` = the JSON of FILE; it must exit 0.
expect_python() {
  local description=$1 file=$2 code=$3 message
  if message=$("$PY" -c "import json, sys, math
path = sys.argv[1]
d = json.load(open(path))
$code" "$file" 2>&1); then
    pass "$description"
  else
    fail "$description" "$(echo "$message" | tail -n 3 | tr '\n' ' ')"
  fi
}

# ---------------------------------------------------------------------------------------------
# Scenario A: trajectories.json with the fields of the spec.

expect_exit 0 highway "$SCENARIOS/A.json" --output out-a
expect_stderr_empty "A: nothing on stderr when stderr is not a terminal (no progress)"
expect_fixed_in_stdout "scenario A: the ego and 1 other vehicle, 300 steps" "A: the summary names the scenario and its size"
expect_fixed_in_stdout "20 decisions, predictor novel" "A: 20 decisions (every 1 s over 20 s)"
expect_fixed_in_stdout "predicted boxes checked against the truth" "A: the summary reports containment"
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
expect_python "A: exactly the fields of spec/highway.md, with the scenario's values" out-a/trajectories.json '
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

# The same scenario and seed give the same file; --seed draws another theta.
expect_exit 0 highway "$SCENARIOS/A.json" --output out-a2
if cmp -s out-a/trajectories.json out-a2/trajectories.json; then
  pass "A twice gives the same trajectories.json"
else
  fail "A twice gives the same trajectories.json"
fi
expect_exit 0 highway "$SCENARIOS/A.json" --output out-a-seed --seed 5
expect_python "--seed 5 draws another theta for the target" out-a-seed/trajectories.json '
other = json.load(open("out-a/trajectories.json"))
assert d["vehicles"][1]["theta"] != other["vehicles"][1]["theta"]'

# Overrides: predictor, horizon, lane model.
expect_exit 0 highway "$SCENARIOS/B.json" --output out-b --predictor naive --horizon 1 --lane-model all
expect_fixed_in_stdout "predictor naive, lane model all, horizon 1 s" "overrides are reported"
expect_python "B with --horizon 1: 16 boxes per prediction, predictor naive" out-b/trajectories.json '
assert d["predictor"] == "naive" and d["horizon"] == 1 and d["scenario"] == "B"
assert all(len(p["boxes"]["1"]) == 16 for p in d["predictions"])
# the ego cuts into lane 2 at t = 0: after 5 s it is within 0.1 m of y = 8
assert abs(d["truth"]["states"]["0"][75][1] - 8) < 0.1'

# Dense traffic: 10 random vehicles.
expect_exit 0 highway "$SCENARIOS/D.json" --output out-d --horizon 1
expect_python "D: the ego and 10 others, each predicted at every decision" out-d/trajectories.json '
assert len(d["vehicles"]) == 11 and [v["role"] for v in d["vehicles"]].count("other") == 9
assert all(set(p["boxes"]) == {str(i) for i in range(1, 11)} for p in d["predictions"])'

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

# ---------------------------------------------------------------------------------------------
# Bad input: exit 2, a message naming the file or the option, nothing written.

expect_exit 2 highway does-not-exist.json --output out-missing
expect_fixed_in_stderr "does-not-exist.json: (file): expected a readable scenario file, got no such file"
expect_absent out-missing "missing scenario: no output directory"
expect_exit 2 highway "$SCENARIOS/A.json"
expect_fixed_in_stderr "--output" "--output is required"
printf '{"ego": {"lane": 1, "x": 0, "v": 25}, "vehicle": []}' >unknown-key.json
expect_exit 2 highway unknown-key.json --output out-unknown
expect_fixed_in_stderr "unknown-key.json: vehicle: unknown field" "unknown key: file and field named"
expect_absent out-unknown "bad scenario: no output directory"
printf '{"lanes": 2, "ego": {"lane": 2, "x": 0, "v": 25}}' >bad-lane.json
expect_exit 2 highway bad-lane.json --output out-lane
expect_fixed_in_stderr "bad-lane.json: ego.lane: expected a lane index in [0, 1] (the road has 2 lanes), got 2"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-h --horizon 0.05
expect_fixed_in_stderr "--horizon: expected a number of seconds in (0, 60] that is a whole number of steps"
expect_absent out-h "bad --horizon: no output directory"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-p --predictor exact
expect_fixed_in_stderr "--predictor" "bad --predictor: the message names the option"
expect_exit 2 highway "$SCENARIOS/A.json" --output out-l --lane-model left
expect_exit 2 highway "$SCENARIOS/A.json" --output out-s --seed -3
printf '{"theta_constant": false, "ego": {"lane": 1, "x": 0, "v": 25}}' >varying.json
expect_exit 2 highway varying.json --output out-v --predictor subdivision
expect_fixed_in_stderr "--predictor: expected novel or naive for varying.json (theta_constant is false"
touch a-file
expect_exit 2 highway "$SCENARIOS/A.json" --output a-file
expect_fixed_in_stderr "a-file: --output: expected a directory, got an existing file"

echo "$PASSED passed, $FAILED failed"
[[ $FAILED -eq 0 ]]
