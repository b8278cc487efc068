#!/usr/bin/env bash
# Builds bench_predictor_step in build-bench (Release), runs it as docs/benchmarks.md records,
# and prints the Markdown tables. Usage: bench/run_benchmarks.sh [extra benchmark flags]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LPVBOX_BENCH_BUILD_DIR:-$root/build-bench}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLPVBOX_BUILD_TESTS=OFF \
      -DLPVBOX_BUILD_APPS=OFF -DLPVBOX_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build" -j2 --target bench_predictor_step
"$build/bench/bench_predictor_step" --benchmark_min_time=0.1 --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_enable_random_interleaving=true \
    --benchmark_out="$build/bench_predictor_step.json" --benchmark_out_format=json "$@" \
    | tee "$build/bench_predictor_step.txt"
python3 "$root/bench/summarize_benchmarks.py" "$build/bench_predictor_step.json"
