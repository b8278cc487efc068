#!/usr/bin/env bash
# Writes every result of the command line that a refactoring must keep bit for bit into DIR:
#   scripts/snapshot-outputs.sh LPVBOX DIR
# then compare two builds with `diff -r DIR1 DIR2` (or cmp file by file). Covers `predict` on
# every example model (every method, integrator and aggregation, JSON at full precision with the
# tubes), `transform`, `certify`, `validate`, and `lpvbox highway` on the built-in scenarios over
# predictors, planners, lane models, horizons and seeds (trajectories.json: every box of every
# decision). Timings (latency) are removed; exit codes and messages are kept.
set -uo pipefail

lpvbox=$1
out=$2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
python=/usr/bin/python3
mkdir -p "$out"

run() {  # run NAME ARGS...: stdout, stderr and the exit status of one command
  local name=$1
  shift
  "$lpvbox" "$@" >"$out/$name.out" 2>"$out/$name.err"
  echo $? >"$out/$name.status"
  neutral "$out/$name.out" "$out/$name.err"
}

neutral() {  # the paths of the checkout and of DIR, which differ between two snapshots
  sed -i -e "s|$root|ROOT|g" -e "s|$out|OUT|g" "$@"
}

for model in "$root"/examples/models/*.json; do
  m=$(basename "$model" .json)
  run "transform-$m" transform "$model"
  run "certify-$m" certify "$model"
  for integrator in guaranteed euler; do
    for aggregation in sum max max-lemma1; do
      run "predict-$m-novel-$integrator-$aggregation" predict "$model" --method novel \
        --integrator "$integrator" --aggregation "$aggregation"
    done
    run "predict-$m-naive-$integrator" predict "$model" --method naive --integrator "$integrator"
    run "predict-$m-subdivision-$integrator" predict "$model" --method subdivision --split 2 \
      --integrator "$integrator" --horizon 2
  done
  run "validate-$m" validate "$model" --runs 20 --seed 3
done

# trajectories.json without its timings.
strip_timings() {
  "$python" - "$1" <<'EOF'
import json, sys
path = sys.argv[1]
with open(path) as f:
    data = json.load(f)
def strip(node):
    if isinstance(node, dict):
        return {k: strip(v) for k, v in node.items() if not k.startswith("latency") and k != "wall_time"}
    if isinstance(node, list):
        return [strip(v) for v in node]
    return node
with open(path, "w") as f:
    json.dump(strip(data), f, sort_keys=True)
EOF
}

highway() {  # highway NAME ARGS...
  local name=$1
  shift
  local dir="$out/$name.d"
  "$lpvbox" highway "$@" --output "$dir" >"$out/$name.out" 2>"$out/$name.err"
  echo $? >"$out/$name.status"
  # The summary lines carry timings too.
  sed -i -E 's/[0-9.]+ ms/N ms/g' "$out/$name.out"
  neutral "$out/$name.out" "$out/$name.err"
  if [[ -f $dir/trajectories.json ]]; then
    strip_timings "$dir/trajectories.json"
    mv "$dir/trajectories.json" "$out/$name.trajectories.json"
  fi
  rm -rf "$dir"
}

for scenario in "$root"/examples/scenarios/*.json; do
  s=$(basename "$scenario" .json)
  seeds="0 1 2 3"
  [[ $s == D ]] && seeds="0 1 2 3 4 5 6 7 8 9 10 11"  # random traffic: more draws
  for seed in $seeds; do
    for predictor in novel naive; do
      highway "highway-$s-$predictor-script-$seed" "$scenario" --predictor "$predictor" --seed "$seed"
      highway "highway-$s-$predictor-robust-$seed" "$scenario" --predictor "$predictor" \
        --planner robust --seed "$seed"
    done
    highway "highway-$s-subdivision-script-$seed" "$scenario" --predictor subdivision --seed "$seed"
  done
  for lane_model in model right all; do
    highway "highway-$s-lanes-$lane_model" "$scenario" --lane-model "$lane_model" --seed 5
  done
  highway "highway-$s-horizon-3" "$scenario" --horizon 3 --seed 6
  highway "highway-$s-horizon-1.4" "$scenario" --horizon 1.4 --seed 7 --planner robust
done
echo "snapshot-outputs: $(ls "$out" | wc -l) files in $out"
