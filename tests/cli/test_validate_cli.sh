#!/usr/bin/env bash
# Tests of `lpvbox validate` against spec/cli.md: exit codes, messages, the JSON keys, and that
# the check fails where it must (explicit Euler on the motivating example) and passes for the
# guaranteed integrator.
#
# Usage: bash test_validate_cli.sh LPVBOX_BINARY SOURCE_DIR WORK_DIR
#
# Each check prints one line ("ok" or "FAIL"); the last line is "N passed, M failed" and the
# exit status is 1 when any check failed. The reference number (the Euler miss) is derived by
# hand below, independently of the C++ code.

set -u

# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_init test_validate_cli.sh "$@"
MODEL="$SOURCE_DIR/examples/models/motivating-example.json"

# ---------------------------------------------------------------------------------------------
# Explicit Euler misses a true trajectory: the upper bound follows dx/dt = -0.5 x + 0.1 as the
# true trajectory theta = 0.5, d = 0.1 from x0 = 1.1 does, x(t) = 0.2 + 0.9 e^{-0.5 t}, but Euler
# gives 0.2 + 0.9 0.995^k. Over 1 s the gap is largest at t = 1: 0.9 (e^{-0.5} - 0.995^100).

expect_exit 1 validate "$MODEL" --integrator euler --horizon 1 --runs 20
cp "$OUT" euler.json
expect_json "euler: violations > 0 and max_violation = 0.9 (e^-0.5 - 0.995^100) = 6.85e-4" \
  euler.json '
expected = 0.9 * (math.exp(-0.5) - 0.995 ** 100)
assert d["violations"] > 0, d
assert abs(d["max_violation"] - expected) < 1e-10, (d["max_violation"], expected)
assert d["integrator"] == "euler" and d["runs"] == 20, d'
expect_stderr_empty "euler: nothing on stderr when stderr is not a terminal (no progress)"

# The default integrator, guaranteed, passes (model horizon 10 s, dt 0.01 s).
expect_exit 0 validate "$MODEL" --runs 40
cp "$OUT" guaranteed.json
expect_json "guaranteed: the keys of spec/cli.md, 0 violations, tube checked, width ratio >= 1" \
  guaranteed.json '
missing = {"runs", "violations", "max_violation", "width_ratio"} - d.keys()
assert not missing, missing
assert d["runs"] == 40 and d["violations"] == 0 and d["max_violation"] == 0, d
assert d["tube_violations"] == 0 and d["checked_tube_points"] > 0, d
assert d["integrator"] == "guaranteed" and d["method"] == "novel", d
assert 1.0 - 1e-9 <= d["width_ratio"] < 1.5, d["width_ratio"]'

for method in naive subdivision; do
  expect_exit 0 validate "$MODEL" --method "$method" --runs 20 --horizon 3
done
cp "$OUT" subdivision.json
expect_json "subdivision: theta held constant in every run (the method assumes it)" \
  subdivision.json '
assert d["method"] == "subdivision" and d["constant_parameter"] is True and d["violations"] == 0, d'

# The same seed gives the same report; another seed other random runs.
run validate "$MODEL" --integrator euler --runs 30 --seed 7 --horizon 3
cp "$OUT" seed7-a.json
run validate "$MODEL" --integrator euler --runs 30 --seed 7 --horizon 3
cp "$OUT" seed7-b.json
if cmp -s seed7-a.json seed7-b.json; then
  pass "--seed 7 twice gives the same report"
else
  fail "--seed 7 twice gives the same report" "$(diff seed7-a.json seed7-b.json | head -5)"
fi
run validate "$MODEL" --integrator euler --runs 30 --seed 8 --horizon 3
cp "$OUT" seed8.json
expect_json "--seed 8 draws other runs than --seed 7" seed8.json '
other = json.load(open("seed7-a.json"))
assert d["seed"] == 8 and other["seed"] == 7, (d, other)
assert (d["violating_runs"], d["violations"], d["width_ratio"]) != \
       (other["violating_runs"], other["violations"], other["width_ratio"]), (d, other)'

# Progress goes to stderr only when it is a terminal, and changes nothing on stdout.
if command -v script >/dev/null 2>&1; then
  script -qec "'$LPVBOX' validate '$MODEL' --integrator euler --runs 30 --seed 7 --horizon 3 >tty-stdout.json" \
    /dev/null >tty-terminal.txt 2>&1
  if grep -Fq "run 30/30" tty-terminal.txt; then
    pass "progress shown on a terminal"
  else
    fail "progress shown on a terminal" "$(head -c 300 tty-terminal.txt | tr '\r\n' '  ')"
  fi
  if cmp -s tty-stdout.json seed7-a.json; then
    pass "the report does not depend on the progress display"
  else
    fail "the report does not depend on the progress display" "$(diff tty-stdout.json seed7-a.json | head -5)"
  fi
fi

# ---------------------------------------------------------------------------------------------
# Bad input: exit 2, nothing on stdout, a message naming the file or the option.

expect_exit 2 validate does-not-exist.json
expect_fixed_in_stderr "does-not-exist.json" "missing file: the message names the file"
expect_stdout_empty "missing file: nothing on stdout"
expect_exit 2 validate "$MODEL" --runs 0
expect_fixed_in_stderr "--runs: expected an integer >= 1, got 0" "--runs 0: expected versus got"
expect_stdout_empty "--runs 0: nothing on stdout"
expect_exit 2 validate "$MODEL" --runs -5
expect_fixed_in_stderr "--runs" "--runs -5: the message names --runs"
expect_exit 2 validate "$MODEL" --runs abc
expect_fixed_in_stderr "--runs" "--runs abc: the message names --runs"
expect_exit 2 validate "$MODEL" --seed -1
expect_exit 2 validate "$MODEL" --interior-points -1
expect_exit 2 validate "$MODEL" --integrator magic
expect_exit 2 validate
printf '{"format": "lpvbox/1", "dynamics": {"A0": [[-1.0]]}}' >no-vertices.json
expect_exit 2 validate no-vertices.json
expect_fixed_in_stderr "no-vertices.json" "bad model: the message names the file"

# A numerical failure: A0 defective and not Metzler, no change of coordinates (exit 3).
cat >defective.json <<'JSON'
{
  "dynamics": {"A0": [[0.0, -1.0], [1.0, -2.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]]]},
  "x0": {"lower": [0.0, 0.0], "upper": [0.1, 0.1]}
}
JSON
expect_exit 3 validate defective.json --runs 5

cli_test_finish
