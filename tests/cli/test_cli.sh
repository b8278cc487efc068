#!/usr/bin/env bash
# Tests of the lpvbox command line against spec/cli.md: exit codes, messages, outputs.
#
# Usage: bash test_cli.sh LPVBOX_BINARY SOURCE_DIR WORK_DIR
#
# Each check prints one line ("ok" or "FAIL"); the last line is "N passed, M failed" and the
# exit status is 1 when any check failed. Reference numbers are re-derived here by an explicit
# Euler loop of the paper's equations in Python, independently of the C++ code.

set -u

# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_init test_cli.sh "$@"

# ---------------------------------------------------------------------------------------------
# Models, written here so that the test does not depend on files edited elsewhere.

cat >motivating.json <<'EOF'
{
  "format": "lpvbox/1",
  "name": "motivating-example",
  "states": ["x"],
  "dynamics": {"A0": [[-1.5]], "vertices": [[[0.0]], [[1.0]]]},
  "B": [[1.0]],
  "input": {"lower": [-0.1], "upper": [0.1]},
  "x0": {"lower": [1.0], "upper": [1.1]},
  "horizon": 10.0,
  "dt": 0.01
}
EOF

# A0 Metzler (nonnegative off-diagonal): identity.
cat >metzler.json <<'EOF'
{
  "dynamics": {"A0": [[-2.0, 0.5], [0.3, -1.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]]]},
  "x0": {"lower": [0.0, 0.0], "upper": [0.1, 0.1]}
}
EOF

# Real, distinct eigenvalues, not Metzler, Hurwitz: A0 = [[0, -1], [1, -6]] has eigenvalues
# -3 +- sqrt(8) (about -0.17, -5.83). The split is unstable: M + N = [[0, 1], [1, -6]] has
# eigenvalue -3 + sqrt(10) = 0.16 >= 0, so the only stable candidate is eigen.
cat >real-eigen.json <<'EOF'
{
  "dynamics": {"A0": [[0.0, -1.0], [1.0, -6.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]]]},
  "x0": {"lower": [0.0, 0.0], "upper": [0.1, 0.1]}
}
EOF

# Real eigenvalues -3.5 +- sqrt(2.75) with a stable split: M + N = [[-2, 1], [0.5, -5]] has
# abscissa -3.5 + sqrt(2.75) = -1.84 with cond(S) = 1, which beats the eigenvector basis on
# cond(S) / |alpha| (the rule of choose_metzler_transform): split.
cat >real-split.json <<'EOF'
{
  "dynamics": {"A0": [[-2.0, -1.0], [-0.5, -5.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]]]},
  "x0": {"lower": [0.0, 0.0], "upper": [0.1, 0.1]}
}
EOF

# Lane keeping: A0 = [[0, 20], [-0.416, -5]], eigenvalues -2.5 +- i sqrt(8.32 - 6.25) =
# -2.5 +- 1.44i. The split is unstable (M + N = [[0, 20], [0.416, -5]] has eigenvalue 1.32); the
# real Jordan form [[a, b], [-b, a]] has a symmetric mode a + |b| = -1.06 < 0: real-jordan.
# (Beware: [[0, 20], [-0.3125, -5]] has det 6.25 = 2.5^2, a double eigenvalue -2.5, defective.)
cat >lane-keeping.json <<'EOF'
{
  "name": "lane-keeping",
  "dynamics": {"A0": [[0.0, 20.0], [-0.416, -5.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]]]},
  "x0": {"lower": [-0.1, -0.01], "upper": [0.1, 0.01]}
}
EOF

# A Hurwitz but defective, non-Metzler A0 = [[0, -1], [1, -2]]: eigenvalue -1 twice with a single
# eigenvector (A0 + I = [[1, -1], [1, -1]] has rank 1), so neither eigen nor real-jordan applies;
# the split M = [[0, 0], [1, -2]], N = [[0, 1], [0, 0]] gives M + N = [[0, 1], [1, -2]] with
# eigenvalues -1 +- sqrt(2): 0.414 >= 0, unstable. So transform must fail with exit 3.
cat >defective.json <<'EOF'
{
  "dynamics": {"A0": [[0.0, -1.0], [1.0, -2.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]]]},
  "x0": {"lower": [0.0, 0.0], "upper": [0.1, 0.1]}
}
EOF

# The same with a Jordan block: A0 = [[1, -1], [0, 1]], M + N = [[1, 1], [0, 1]] (eigenvalue 1).
cat >jordan-block.json <<'EOF'
{
  "dynamics": {"A0": [[1.0, -1.0], [0.0, 1.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]]]},
  "x0": {"lower": [0.0, 0.0], "upper": [0.1, 0.1]}
}
EOF

printf '{"dynamics": {"A0": [[-1.5]], "vertices": [[[0.0]]]},\n "x0": {"lower": [1.0], ' >not-json.json
printf '"upper": [1.1]\n' >>not-json.json

cat >unknown-field.json <<'EOF'
{
  "dynamics": {"A0": [[-1.5]], "vertices": [[[0.0]], [[1.0]]]},
  "x0": {"lower": [1.0], "upper": [1.1], "uper": [1.2]}
}
EOF

cat >zero-dt.json <<'EOF'
{
  "dynamics": {"A0": [[-1.5]], "vertices": [[[0.0]], [[1.0]]]},
  "x0": {"lower": [1.0], "upper": [1.1]},
  "dt": 0.0
}
EOF

cat >negative-dt.json <<'EOF'
{
  "dynamics": {"A0": [[-1.5]], "vertices": [[[0.0]], [[1.0]]]},
  "x0": {"lower": [1.0], "upper": [1.1]},
  "dt": -0.01
}
EOF

cat >bad-shape.json <<'EOF'
{
  "dynamics": {"A0": [[-1.5, 0.0], [0.0, -1.0]], "vertices": [[[0.0, 0.0], [0.0, 0.0]], [[1.0, 0.0]]]},
  "x0": {"lower": [1.0, 0.0], "upper": [1.1, 0.1]}
}
EOF

# Reference bounds: explicit Euler (dt = 0.01) of the paper's equations for the motivating
# example dx/dt = -theta x + d, theta in [0.5, 1.5], |d| <= 0.1, x(0) in [1, 1.1].
#   novel (IP_main), A0 = -1.5, DeltaA_+ = 1, DeltaA_- = 0:
#     lo' = A0 lo - DeltaA_+ lo^- - 0.1,   up' = A0 up + DeltaA_+ up^+ + 0.1
#   naive (IP_direct) on A in [-1.5, -0.5]:
#     lo' = Al^+ lo^+ - Au^+ lo^- - Al^- up^+ + Au^- up^- - 0.1
#     up' = Au^+ up^+ - Al^+ up^- - Au^- lo^+ + Al^- lo^- + 0.1
cat >reference.py <<'EOF'
import json
pos = lambda v: max(v, 0.0)
neg = lambda v: max(-v, 0.0)
dt, steps = 0.01, 1000
al, au = -1.5, -0.5
lo, up, nlo, nup = 1.0, 1.1, 1.0, 1.1
novel, naive = [(lo, up)], [(nlo, nup)]
for k in range(steps):
    lo, up = lo + dt * (-1.5 * lo - 1.0 * neg(lo) - 0.1), up + dt * (-1.5 * up + 1.0 * pos(up) + 0.1)
    nlo, nup = (nlo + dt * (pos(al) * pos(nlo) - pos(au) * neg(nlo) - neg(al) * pos(nup) + neg(au) * neg(nup) - 0.1),
                nup + dt * (pos(au) * pos(nup) - pos(al) * neg(nup) - neg(au) * pos(nlo) + neg(al) * neg(nlo) + 0.1))
    novel.append((lo, up))
    naive.append((nlo, nup))
json.dump({"novel": novel, "naive": naive}, open("reference.json", "w"))
EOF
if "$PY" reference.py; then
  pass "reference bounds computed by an independent Euler loop"
else
  fail "reference bounds computed by an independent Euler loop" "python failed"
fi
expect_python "reference (independent) novel at t = 1 s is [0.168650, 0.745193], at 10 s [-0.196662, 0.205989]" \
  reference.json '
r = json.load(open(path))["novel"]
assert [round(v, 6) for v in r[100]] == [0.168650, 0.745193], r[100]
assert [round(v, 6) for v in r[1000]] == [-0.196662, 0.205989], r[1000]'

# ---------------------------------------------------------------------------------------------
echo "# usage"

expect_exit 0 --help
expect_stdout_matches 'predict' "--help lists the predict subcommand"
expect_stdout_matches 'transform' "--help lists the transform subcommand"
expect_stdout_matches 'demo' "--help lists the demo subcommand"
expect_exit 0 --version
expect_stdout_matches '^lpvbox [0-9]+\.[0-9]+\.[0-9]+' "--version prints 'lpvbox X.Y.Z'"
expect_exit 0 predict --help
expect_stdout_matches '--method' "predict --help describes --method"
expect_stdout_matches '--integrator' "predict --help describes --integrator"
expect_exit 0 transform --help
expect_exit 0 demo --help
expect_exit 2
expect_exit 2 --no-such-option
expect_exit 2 frobnicate
expect_exit 2 predict
expect_exit 2 predict motivating.json --no-such-option
expect_exit 2 predict motivating.json --method magic
expect_exit 2 predict motivating.json --format xml
expect_exit 2 predict motivating.json --dt 0
expect_exit 2 predict motivating.json --dt -0.1
expect_exit 2 predict motivating.json --horizon abc

# ---------------------------------------------------------------------------------------------
echo "# predict, the motivating example (novel, euler)"

expect_exit 0 predict motivating.json --integrator euler
cp "$OUT" novel.json
expect_python "JSON has keys name, states, method, integrator, dt, t, lower, upper" novel.json '
d = json.load(open(path))
missing = {"name", "states", "method", "integrator", "dt", "t", "lower", "upper"} - d.keys()
assert not missing, missing'
expect_python "JSON metadata: name, states [x], method novel, integrator euler, dt 0.01" novel.json '
d = json.load(open(path))
assert d["name"] == "motivating-example", d["name"]
assert d["states"] == ["x"], d["states"]
assert d["method"] == "novel", d["method"]
assert d["integrator"] == "euler", d["integrator"]
assert d["dt"] == 0.01, d["dt"]'
expect_python "1001 times, t[0] == 0, t[100] == 1, t[1000] == 10" novel.json '
d = json.load(open(path))
t = d["t"]
assert len(t) == 1001, len(t)
assert t[0] == 0.0 and abs(t[100] - 1.0) < 1e-12 and abs(t[1000] - 10.0) < 1e-12, (t[0], t[100], t[1000])'
expect_python "lower and upper: 1001 rows of 1 number, lower <= upper" novel.json '
d = json.load(open(path))
assert len(d["lower"]) == 1001 and len(d["upper"]) == 1001
assert all(len(r) == 1 for r in d["lower"] + d["upper"])
assert all(l[0] <= u[0] for l, u in zip(d["lower"], d["upper"]))
assert d["lower"][0] == [1.0] and d["upper"][0] == [1.1], (d["lower"][0], d["upper"][0])'
expect_python "novel at t = 1 s is [0.168650, 0.745193]" novel.json '
d = json.load(open(path))
got = [round(d["lower"][100][0], 6), round(d["upper"][100][0], 6)]
assert got == [0.168650, 0.745193], got'
expect_python "novel at t = 10 s is [-0.196662, 0.205989]" novel.json '
d = json.load(open(path))
got = [round(d["lower"][1000][0], 6), round(d["upper"][1000][0], 6)]
assert got == [-0.196662, 0.205989], got'
expect_python "novel matches the independent Euler loop at every step (1e-9)" novel.json '
d = json.load(open(path))
r = json.load(open("reference.json"))["novel"]
err = max(max(abs(d["lower"][k][0] - r[k][0]), abs(d["upper"][k][0] - r[k][1])) for k in range(1001))
assert err < 1e-9, err'

expect_exit 0 predict motivating.json --method naive --integrator euler
cp "$OUT" naive.json
expect_python "naive: method naive" naive.json '
assert json.load(open(path))["method"] == "naive"'
expect_python "naive at t = 1 s is [-0.677791, 1.235477]" naive.json '
d = json.load(open(path))
got = [round(d["lower"][100][0], 6), round(d["upper"][100][0], 6)]
assert got == [-0.677791, 1.235477], got'
expect_python "naive diverges: |bound| about 6.75e5 at t = 10 s" naive.json '
d = json.load(open(path))
lo, up = d["lower"][1000][0], d["upper"][1000][0]
assert 6.7e5 < -lo < 6.8e5 and 6.7e5 < up < 6.8e5, (lo, up)'
expect_python "naive matches the independent Euler loop at every step (1e-9 relative)" naive.json '
d = json.load(open(path))
r = json.load(open("reference.json"))["naive"]
rel = lambda a, b: abs(a - b) / max(1.0, abs(b))
err = max(max(rel(d["lower"][k][0], r[k][0]), rel(d["upper"][k][0], r[k][1])) for k in range(1001))
assert err < 1e-9, err'

# The default integrator (spec/cli.md) is guaranteed: it contains the true trajectory Euler
# misses (theta = 0.5, d = 0.1 held from 1.1: 0.2 + 0.9 e^-0.5 at 1 s) and gives a tube.
expect_exit 0 predict motivating.json --output guaranteed.json
expect_python "guaranteed is the default and contains x(1) = 0.2 + 0.9 e^-0.5 that Euler misses" guaranteed.json '
d = json.load(open(path))
assert d["integrator"] == "guaranteed", d["integrator"]
assert d["upper"][100][0] >= 0.2 + 0.9 * math.exp(-0.5), d["upper"][100][0]
assert d["lower"][100][0] <= -1 / 15 + 16 / 15 * math.exp(-1.5), d["lower"][100][0]'
expect_python "guaranteed: a tube of K rows, each containing both ends of its step" guaranteed.json '
d = json.load(open(path))
tl, tu, lo, up = d["tube"]["lower"], d["tube"]["upper"], d["lower"], d["upper"]
assert len(tl) == len(tu) == len(d["t"]) - 1, (len(tl), len(d["t"]))
assert all(tl[k][0] <= min(lo[k][0], lo[k + 1][0]) and tu[k][0] >= max(up[k][0], up[k + 1][0]) for k in range(len(tl)))'
expect_python "guaranteed: width at 10 s within 1 % of the continuous predictor (0.402669)" guaranteed.json '
d = json.load(open(path))
t1 = math.log(16) / 1.5
exact = 0.2 + 0.9 * math.exp(-5) + 0.2 * (1 - math.exp(-(10 - t1) / 2))
w = d["upper"][1000][0] - d["lower"][1000][0]
assert exact <= w <= 1.01 * exact, (w, exact)'
for aggregation in sum max max-lemma1; do
  expect_exit 0 predict motivating.json --aggregation "$aggregation" --horizon 1 --output agg.json
  expect_python "--aggregation $aggregation is reported" agg.json "
d = json.load(open(path))
assert d['aggregation'] == '$aggregation', d['aggregation']"
done
expect_exit 2 predict motivating.json --aggregation mean
expect_stderr_matches 'aggregation' "--aggregation mean: the message names the option"
expect_stdout_empty "--aggregation mean: nothing on stdout"
expect_exit 0 predict motivating.json --method naive --horizon 1 --output naive-guaranteed.json
expect_python "naive with guaranteed contains the extremes too" naive-guaranteed.json '
d = json.load(open(path))
assert d["upper"][100][0] >= 0.2 + 0.9 * math.exp(-0.5) and d["lower"][100][0] <= 0.171347, d'

# ---------------------------------------------------------------------------------------------
echo "# predict: formats, output file, overrides"

expect_exit 0 predict motivating.json --integrator euler --format csv
cp "$OUT" novel.csv
if [[ "$(head -n 1 novel.csv)" == "t,x_lower,x_upper" ]]; then
  pass "CSV header is exactly t,x_lower,x_upper"
else
  fail "CSV header is exactly t,x_lower,x_upper" "got: $(head -n 1 novel.csv)"
fi
lines=$(wc -l <novel.csv)
if [[ $lines -eq 1002 ]]; then pass "CSV has 1002 lines"; else fail "CSV has 1002 lines" "got $lines"; fi
expect_python "CSV row t = 1 agrees with the JSON output" novel.csv '
import csv
rows = list(csv.DictReader(open(path)))
d = json.load(open("novel.json"))
r = rows[100]
assert abs(float(r["t"]) - 1.0) < 1e-12, r
assert abs(float(r["x_lower"]) - d["lower"][100][0]) < 1e-9, (r, d["lower"][100])
assert abs(float(r["x_upper"]) - d["upper"][100][0]) < 1e-9, (r, d["upper"][100])'

expect_exit 0 predict motivating.json --integrator euler --output written.json
expect_stdout_empty "--output: nothing on stdout"
expect_file_exists written.json "--output writes the file"
expect_python "--output file is the same prediction as stdout" written.json '
a, b = json.load(open(path)), json.load(open("novel.json"))
assert a == b'

expect_exit 0 predict motivating.json --integrator euler --horizon 2 --dt 0.1
expect_python "--horizon 2 --dt 0.1 gives 21 times ending at 2, dt 0.1" "$OUT" '
d = json.load(open(path))
assert len(d["t"]) == 21, len(d["t"])
assert abs(d["t"][-1] - 2.0) < 1e-12 and d["dt"] == 0.1, (d["t"][-1], d["dt"])
assert len(d["lower"]) == 21 and len(d["upper"]) == 21'
expect_exit 0 predict motivating.json --integrator euler --horizon 1
expect_python "--horizon 1 keeps the model dt: 101 times" "$OUT" '
d = json.load(open(path))
assert len(d["t"]) == 101 and d["dt"] == 0.01, (len(d["t"]), d["dt"])'

expect_exit 0 predict motivating.json --integrator euler --plot plot.svg --output plot-data.json
expect_file_exists plot.svg "--plot out.svg writes the plot"
if grep -q '<svg' plot.svg 2>/dev/null; then pass "the plot is an SVG (contains <svg)"; else fail "the plot is an SVG (contains <svg)"; fi
expect_exit 2 predict motivating.json --integrator euler --plot plot.png --output png-data.json
expect_stderr_matches '\.svg' "--plot out.png: the message asks for .svg"
expect_file_absent plot.png "--plot out.png: no PNG written"
expect_file_absent png-data.json "--plot out.png: nothing written to --output"

# ---------------------------------------------------------------------------------------------
echo "# bad model files: exit 2, the file and the JSON path on stderr, nothing written"

bad_model() {  # bad_model FILE PATH_TEXT
  local file=$1 field=$2
  rm -f bad-out.json
  expect_exit 2 predict "$file" --integrator euler --output bad-out.json
  expect_fixed_in_stderr "$file" "$file: stderr names the file"
  if [[ -n $field ]]; then expect_fixed_in_stderr "$field" "$file: stderr names the field '$field'"; fi
  expect_file_absent bad-out.json "$file: nothing written to --output"
  expect_stdout_empty "$file: nothing on stdout"
}
bad_model missing-model.json ""
bad_model not-json.json ""
bad_model unknown-field.json "x0.uper"
bad_model zero-dt.json "dt"
bad_model negative-dt.json "dt"
bad_model bad-shape.json "dynamics.vertices[1]"
expect_stderr_matches 'expected' "bad shape: stderr says what was expected"

# An existing output file is left untouched by a failed run.
echo "previous" >kept.json
expect_exit 2 predict zero-dt.json --integrator euler --output kept.json
if [[ "$(cat kept.json)" == "previous" ]]; then
  pass "a failed run leaves an existing --output file unchanged"
else
  fail "a failed run leaves an existing --output file unchanged" "got: $(head -c 100 kept.json)"
fi
leftovers=$(find . -maxdepth 1 -name '*.tmp*' -o -maxdepth 1 -name '.*bad-out*' | head -n 3)
if [[ -z $leftovers ]]; then pass "no temporary files left behind"; else fail "no temporary files left behind" "$leftovers"; fi

# ---------------------------------------------------------------------------------------------
echo "# transform"

expect_exit 0 transform metzler.json
expect_python "Metzler A0: method identity, metzler true, S = I" "$OUT" '
d = json.load(open(path))
assert d["method"] == "identity", d["method"]
assert d["metzler"] is True
assert d["S"] == [[1.0, 0.0], [0.0, 1.0]], d["S"]
for key in ("S_inverse", "A0", "condition_number"):
    assert key in d, key'

expect_exit 0 transform real-eigen.json
expect_python "real non-Metzler A0 with an unstable split: method eigen, S^-1 A0 S diagonal (eigenvalues -3 +- sqrt(8)), stable" "$OUT" '
d = json.load(open(path))
assert d["method"] == "eigen", d["method"]
assert d["stable"] is True, d.get("stable")
a = d["A0"]
assert abs(a[0][1]) < 1e-9 and abs(a[1][0]) < 1e-9, a
ev = sorted([a[0][0], a[1][1]])
want = sorted([-3 + math.sqrt(8), -3 - math.sqrt(8)])
assert all(abs(x - y) < 1e-9 for x, y in zip(ev, want)), ev
S, Si = d["S"], d["S_inverse"]
prod = [[sum(S[i][k] * Si[k][j] for k in range(2)) for j in range(2)] for i in range(2)]
assert all(abs(prod[i][j] - (i == j)) < 1e-9 for i in range(2) for j in range(2)), prod
assert d["condition_number"] >= 1.0, d["condition_number"]'

expect_exit 0 transform real-split.json
expect_python "real non-Metzler A0 with a stable split of smaller cond(S) / |alpha|: method split" "$OUT" '
d = json.load(open(path))
assert d["method"] == "split", d["method"]
assert d["stable"] is True and d["metzler"] is False, d
assert d["S"] == [[1.0, 0.0], [0.0, 1.0]], d["S"]'

expect_exit 0 transform lane-keeping.json
expect_python "lane keeping A0 (eigenvalues -2.5 +- 1.44i): method real-jordan, stable, block [[a, b], [-b, a]]" "$OUT" '
d = json.load(open(path))
assert d["method"] == "real-jordan", d["method"]
assert d["stable"] is True, d.get("stable")
a = d["A0"]
assert abs(a[0][0] + 2.5) < 1e-9 and abs(a[1][1] + 2.5) < 1e-9, a
# the block is similar to [[a, w], [-w, a]]: its off-diagonal product is -w^2
assert abs(a[0][1] * a[1][0] + (0.416 * 20 - 2.5 ** 2)) < 1e-9, a
assert d["symmetric_mode_abscissa"] < 0, d["symmetric_mode_abscissa"]'
expect_exit 0 predict lane-keeping.json --integrator euler --horizon 2
expect_python "lane keeping: novel bounds stay finite and ordered" "$OUT" '
d = json.load(open(path))
assert all(math.isfinite(v) for row in d["lower"] + d["upper"] for v in row)
assert all(l <= u for lr, ur in zip(d["lower"], d["upper"]) for l, u in zip(lr, ur))'

cp "$SOURCE_DIR/examples/models/oscillatory.json" oscillatory.json
expect_exit 0 transform oscillatory.json
expect_python "oscillatory A0 (eigenvalues -0.5 +- 2i, no stable static basis): method rotating, frequency 2, abscissa -0.5, stable" "$OUT" '
d = json.load(open(path))
assert d["method"] == "rotating", d["method"]
assert d["time_varying"] is True and d["stable"] is True, d
assert len(d["frequencies"]) == 1 and abs(d["frequencies"][0] - 2.0) < 1e-12, d["frequencies"]
assert abs(d["abscissa"] + 0.5) < 1e-12, d["abscissa"]
assert d["blocks"] == [{"first": 0, "size": 2, "real_part": d["blocks"][0]["real_part"], "frequency": d["frequencies"][0]}], d["blocks"]'
expect_exit 0 validate oscillatory.json --runs 50
expect_python "oscillatory example: validate finds no violation and reports the ratio per state at 10 s (below 8)" "$OUT" '
d = json.load(open(path))
assert d["violations"] == 0, d
assert len(d["final_width_ratio"]) == 2 and all(1.0 <= r < 8.0 for r in d["final_width_ratio"]), d["final_width_ratio"]'
expect_exit 0 certify oscillatory.json
expect_python "oscillatory example: certified through the dominating predictor" "$OUT" '
d = json.load(open(path))
assert d["feasible"] is True, d'

# Several bases at once (issue 23): the complex-eigenvalue model's stable bases are the real
# Jordan one and the rotating one; the default intersects them, --coordinates single does not.
cp "$SOURCE_DIR/examples/models/complex-eigenvalues.json" complex.json
expect_exit 0 transform complex.json
expect_python "complex A0: transform lists the further basis predict intersects" "$OUT" '
d = json.load(open(path))
assert d["method"] == "real-jordan" and d["intersected_with"] == ["rotating"], d'
expect_exit 0 predict complex.json --output both.json
expect_exit 0 predict complex.json --coordinates single --output alone.json
expect_python_files "--coordinates intersect (default) is reported and nowhere wider than single" '
both, alone = (json.load(open(p)) for p in paths)
assert both["transform"]["intersected_with"] == ["rotating"], both["transform"]
assert "intersected_with" not in alone["transform"], alone["transform"]
for key, sign in (("lower", 1), ("upper", -1)):
    for rb, ra in zip(both[key], alone[key]):
        assert all(sign * (b - a) >= -1e-9 * (1 + abs(a)) for b, a in zip(rb, ra)), (rb, ra)' both.json alone.json
expect_exit 2 predict complex.json --coordinates both
expect_stderr_matches 'coordinates' "--coordinates both: the message names the option"
expect_exit 0 validate complex.json --runs 20 --extremal-runs
expect_python "validate --extremal-runs adds two runs per state" "$OUT" '
d = json.load(open(path))
assert d["violations"] == 0 and d["runs"] == 24 and d["extremal_runs"] == 4, d'

expect_exit 3 transform defective.json
expect_stderr_matches 'What to try' "defective A0 with an unstable split: stderr says what to try"
expect_stderr_matches 'Metzler' "defective A0: stderr gives the reason"
expect_stdout_empty "defective A0: nothing on stdout"
expect_exit 3 transform jordan-block.json
expect_stderr_matches 'What to try' "Jordan block A0: stderr says what to try"
expect_exit 3 predict defective.json --integrator euler --output defective-out.json
expect_file_absent defective-out.json "predict with no change of coordinates: nothing written to --output"
expect_exit 0 predict defective.json --integrator euler --method naive --horizon 1
expect_exit 2 transform missing-model.json
expect_fixed_in_stderr missing-model.json "transform of a missing file: stderr names the file"

# ---------------------------------------------------------------------------------------------
echo "# issue 24: extreme entries and unstable Euler steps end in exit 2 or 3, never 4"

cp "$SOURCE_DIR/fuzz/corpus/predict/issue24-internal-error.json" issue24.json
for integrator in guaranteed euler; do
  expect_exit 2 predict issue24.json --integrator "$integrator" --output issue24-out.json
  expect_fixed_in_stderr 'dynamics.A0[1][2]' "issue 24 model ($integrator): stderr names the field"
  expect_file_absent issue24-out.json "issue 24 model ($integrator): nothing written to --output"
done
expect_exit 2 certify issue24.json
expect_fixed_in_stderr 'dynamics.A0[1][2]' "issue 24 model (certify): stderr names the field"
cat >euler-stiff.json <<'EOF'
{"dynamics": {"A0": [[-100.0]], "vertices": [[[0.0]]]}, "x0": {"lower": [1.0], "upper": [2.0]},
 "horizon": 2.0, "dt": 0.5}
EOF
expect_exit 3 predict euler-stiff.json --integrator euler --output euler-out.json
expect_stderr_matches 'explicit Euler is unstable' "Euler at dt = 0.5 on -100: stderr says why"
expect_stderr_matches 'dt <= 0\.005 s' "Euler at dt = 0.5 on -100: stderr gives a step that works"
expect_file_absent euler-out.json "unstable Euler: nothing written to --output"
expect_exit 0 predict euler-stiff.json --integrator euler --dt 0.005 --output euler-out.json
expect_exit 0 predict euler-stiff.json --output euler-out.json

# ---------------------------------------------------------------------------------------------
echo "# demo"

expect_exit 0 demo --output demo-out
for t in 1.0 2.0 5.0 10.0; do
  expect_stdout_matches "^ +${t//./\\.} +\[" "demo prints the row t = $t"
done
expect_python "demo table: novel and naive intervals at t = 1 s" "$OUT" '
import re
row = next(l for l in open(path) if re.match(r"^\s+1\.0\s+\[", l))
nums = [float(x) for x in re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?", row)[1:]]
assert len(nums) == 4, row
# Guaranteed: both contain the extreme true trajectories at 1 s, derived by hand:
# theta = 1.5, d = -0.1 from 1: -1/15 + 16/15 e^-1.5; theta = 0.5, d = 0.1 from 1.1: 0.2 + 0.9 e^-0.5.
lo, up = -1 / 15 + 16 / 15 * math.exp(-1.5), 0.2 + 0.9 * math.exp(-0.5)
r = 5e-7  # the table prints 6 significant digits
assert nums[0] <= lo + r and nums[1] >= up - r and nums[0] > lo - 1e-3 and nums[1] < up + 2e-3, nums
assert nums[2] <= nums[0] and nums[3] >= nums[1] and nums[3] - nums[2] > 1.5, nums'
for f in motivating-novel.csv motivating-naive.csv motivating-novel.svg motivating-naive.svg \
         motivating-comparison.svg; do
  expect_file_exists "demo-out/$f" "demo writes $f"
done
expect_stdout_matches 'demo-out/motivating-comparison\.svg' "demo lists the files it wrote"
for f in highway-A-novel highway-A-naive highway-B-novel highway-A-robust highway-E-robust; do
  for g in trajectories.json scene.svg scene.png viewer.html; do
    expect_file_exists "demo-out/$f/$g" "demo writes $f/$g"
  done
done
expect_file_exists demo-out/highway-A-comparison.html "demo writes scenario A side by side"
expect_stdout_matches '^ +highway-E-robust \(dense traffic, target speeds 10-30 m/s\): [0-9]+ collisions?, [0-9]+ of 20$' \
  "demo: E with the robust planner, its collisions and decisions"
expect_stdout_matches '^ +highway-A-novel +[0-9.e+-]+ m +[0-9.e+-]+ m +0 of [0-9]+' "demo: A novel, truth inside every box"
expect_python "demo: A's novel lateral box at 1 s is at least 5 times narrower than the naive one" "$OUT" '
import re
rows = {m.group(1): float(m.group(2)) for m in re.finditer(r"^\s+(highway-A-\w+)\s+([0-9.e+-]+) m", open(path).read(), re.M)}
assert rows["highway-A-naive"] > 4 and rows["highway-A-novel"] * 5 < rows["highway-A-naive"], rows'

if grep -q '<svg' demo-out/motivating-comparison.svg 2>/dev/null; then
  pass "demo comparison plot is an SVG"
else
  fail "demo comparison plot is an SVG"
fi
if [[ "$(head -n 1 demo-out/motivating-novel.csv 2>/dev/null)" == "t,x_lower,x_upper" ]]; then
  pass "demo CSV header is t,x_lower,x_upper"
else
  fail "demo CSV header is t,x_lower,x_upper" "got: $(head -n 1 demo-out/motivating-novel.csv 2>/dev/null)"
fi

# ---------------------------------------------------------------------------------------------
echo "# the example models of the repository"

for model in "$SOURCE_DIR"/examples/models/*.json; do
  [[ -e $model ]] || continue
  expect_exit 0 predict "$model" --integrator euler --output "$WORK/example.json"
  expect_python "$(basename "$model"): finite, ordered bounds" "$WORK/example.json" '
d = json.load(open(path))
assert all(math.isfinite(v) for row in d["lower"] + d["upper"] for v in row)
assert all(l <= u for lr, ur in zip(d["lower"], d["upper"]) for l, u in zip(lr, ur))'
  rm -f "$WORK/example.json"
done

# ---------------------------------------------------------------------------------------------
echo "# certify (Theorem 1, issue 3)"

# A0 = -0.5 with the vertex dA = 1: on [-z, z] the predictor is dz/dt = 0.5 z, no certificate.
cat >not-certifiable.json <<'EOF'
{"format": "lpvbox/1", "name": "not-certifiable", "states": ["x"],
 "dynamics": {"A0": [[-0.5]], "vertices": [[[1.0]]]}, "B": [[1.0]],
 "input": {"lower": [-0.1], "upper": [0.1]}, "x0": {"lower": [1.0], "upper": [1.1]},
 "horizon": 1.0, "dt": 0.01}
EOF
expect_exit 0 certify motivating.json
cp "$OUT" certify-feasible.json
expect_python "certify: the keys of spec/cli.md, margin about 0.077, re-check passes" \
  certify-feasible.json '
d = json.load(open(path))
assert d["feasible"] is True and d["solver"].startswith("CSDP"), d
assert abs(d["margin"] - 0.077) < 1e-3, d["margin"]
names = ["P", "Q", "Q_plus", "Q_minus", "Z_plus", "Z_minus", "Psi_plus", "Psi_minus", "Psi", "Gamma"]
assert sorted(d["certificate"]) == sorted(names), d["certificate"].keys()
assert all(len(d["certificate"][k]) == 2 for k in names)
assert d["check"]["max_eig_upsilon"] < 0 < d["check"]["min_positivity"], d["check"]'
expect_exit 1 certify not-certifiable.json
cp "$OUT" certify-infeasible.json
expect_python "certify: infeasible JSON has feasible false and a diagnosis" certify-infeasible.json '
d = json.load(open(path))
assert d["feasible"] is False and "certificate" not in d, d
assert "symmetric mode" in d["diagnosis"], d["diagnosis"]'
expect_exit 2 certify does-not-exist.json
expect_exit 1 predict not-certifiable.json --integrator euler --require-certificate
expect_stderr_matches 'no Theorem 1 certificate' "predict --require-certificate says why on stderr"
expect_exit 0 predict motivating.json --integrator euler --require-certificate --horizon 0.1
expect_exit 0 demo --output demo-certify
expect_stdout_matches 'Theorem 1 certificate .*found, margin 0\.07' "demo prints the certificate status"

cli_test_finish
