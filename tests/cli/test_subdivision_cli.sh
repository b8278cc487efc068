#!/usr/bin/env bash
# Tests of `lpvbox predict --method subdivision` against spec/cli.md: exit codes, the JSON
# (method, the constant-theta assumption, bounds that contain exact trajectories), --split
# checks and the help text.
#
# Usage: bash test_subdivision_cli.sh LPVBOX_BINARY SOURCE_DIR WORK_DIR
#
# Each check prints one line ("ok" or "FAIL"); the last line is "N passed, M failed" and the
# exit status is 1 when any check failed. Reference values are closed forms computed here in
# Python, independently of the C++ code.

set -u

# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_init test_subdivision_cli.sh "$@"
MODEL="$SOURCE_DIR/examples/models/motivating-example.json"

# ---------------------------------------------------------------------------------------------
# predict --method subdivision on the paper's motivating example.

expect_exit 0 predict "$MODEL" --method subdivision --split 4
cp "$OUT" split4.json
expect_python_files "split 4: JSON has method subdivision and the constant-theta assumption" '
d = json.load(open(paths[0]))
assert d["method"] == "subdivision", d["method"]
assert "constant" in d["assumption"], d.get("assumption")
assert len(d["t"]) == 1001 and len(d["lower"]) == 1001 and len(d["upper"]) == 1001' split4.json
# Closed form for constant theta and d: x(t) = d/theta + (x0 - d/theta) exp(-theta t).
expect_python_files "split 4: the bounds contain exact trajectories over a grid of theta, d, x0" '
d = json.load(open(paths[0]))
for k, t in enumerate(d["t"]):
    lo, hi = d["lower"][k][0], d["upper"][k][0]
    for th in (0.5, 0.8, 1.0, 1.5):
        for dd in (-0.1, 0.0, 0.1):
            for x0 in (1.0, 1.05, 1.1):
                x = dd / th + (x0 - dd / th) * math.exp(-th * t)
                assert lo <= x <= hi, (t, th, dd, x0, lo, x, hi)' split4.json

expect_exit 0 predict "$MODEL" --method subdivision --split 1 --horizon 2
cp "$OUT" split1.json
expect_exit 0 predict "$MODEL" --method naive --horizon 2
cp "$OUT" naive.json
expect_python_files "split 1 gives the naive bounds" '
a, b = (json.load(open(p)) for p in paths)
assert a["lower"] == b["lower"] and a["upper"] == b["upper"]' split1.json naive.json
expect_python_files "split 4 is tighter than split 1 at t = 1 s" '
a, b = (json.load(open(p)) for p in paths)
k = 100
assert abs(a["t"][k] - 1.0) < 1e-12 and abs(b["t"][k] - 1.0) < 1e-12
wa = a["upper"][k][0] - a["lower"][k][0]
wb = b["upper"][k][0] - b["lower"][k][0]
assert wa < wb, (wa, wb)' split4.json split1.json

expect_exit 0 predict "$MODEL" --method subdivision --split 3 --integrator euler --format csv --horizon 1
expect_stdout_matches '^t,' "subdivision writes CSV too"

# ---------------------------------------------------------------------------------------------
# --split checks.

expect_exit 2 predict "$MODEL" --method subdivision --split 0
expect_stderr_matches 'split' "--split 0: the message names --split"

cat >many-entries.json <<'EOF'
{
  "format": "lpvbox/1",
  "dynamics": {"lower": [[-2, -1, -1], [-1, -2, -1], [-1, -1, -2]],
               "upper": [[-1, 0, 0], [0, -1, 0], [0, 0, -1]]},
  "x0": {"lower": [0, 0, 0], "upper": [1, 1, 1]},
  "horizon": 1.0,
  "dt": 0.1
}
EOF
expect_exit 2 predict many-entries.json --method subdivision --split 8
expect_stderr_matches '--split: expected at most 100000 .*runs.*got' \
  "too many runs: the message names --split with expected versus got"

# ---------------------------------------------------------------------------------------------
# Help.

expect_exit 0 predict --help
expect_stdout_matches 'subdivision' "predict --help describes subdivision"
expect_stdout_matches 'constant|CONSTANT' "predict --help says subdivision needs a constant theta"
expect_stdout_matches '--split' "predict --help describes --split"

cli_test_finish
