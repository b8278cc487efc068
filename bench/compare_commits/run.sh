#!/bin/bash
# Issue 23's cost target in time: the 29 n = 4 systems of measure_generic's family predicted by a
# past commit (with Coordinates::single, the default before issue 23) and by this tree, both
# loaded into one process and alternated block by block (compare_builds.cpp), so that the load
# of a shared box falls on both alike. Separate processes gave ratios from 1.5x to 5x on the same
# code; here the 10th-90th percentiles of a run are within about +-8 %.
#
#   bench/compare_commits/run.sh BASE_REV [ROUNDS]     (after cmake --build build/release)
#
# Builds BASE_REV's library in a git worktree under ${TMPDIR:-/tmp} (about 8 minutes on two
# cores), then prints, with a PredictionCache and without, each build's median pass and its
# ratio to the base's (p10, p90 over the rounds). docs/benchmarks.md quotes its output.
set -euo pipefail
base=${1:?usage: run.sh BASE_REV [ROUNDS]}
rounds=${2:-61}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${TMPDIR:-/tmp}/lpvbox-compare-$(git -C "$root" rev-parse --short "$base")
if [ ! -f "$work/build/release/src/liblpvbox.a" ]; then
  git -C "$root" worktree add -f "$work" "$base" > /dev/null
  (cd "$work" && cmake --preset release > /dev/null && cmake --build build/release -j2 --target lpvbox > /dev/null)
fi
[ -f "$root/build/release/src/liblpvbox.a" ] || { echo "run.sh: build this tree first (cmake --build build/release)" >&2; exit 1; }
shim() {  # shim SOURCE_ROOT OUT: the family's predictions against that tree's library
  g++ -O2 -DNDEBUG -std=c++20 -shared -fPIC "$here/family_shim.cpp" -I"$1/include" -I/usr/include/eigen3 -o "$2" \
    -Wl,--start-group "$1"/build/release/src/liblpvbox.a -Wl,--end-group \
    -Wl,--version-script="$here/family_shim.map" -Wl,-Bsymbolic
}
out=$(mktemp -d)
shim "$work" "$out/base.so"
shim "$root" "$out/this.so"
g++ -O2 -std=c++20 "$here/compare_builds.cpp" -o "$out/compare_builds" -ldl
echo "$(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg), base $(git -C "$root" rev-parse --short "$base"), this $(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet || echo '+changes')"
for cached in 1 0; do "$out/compare_builds" "$rounds" -1 "$cached" 3 "$out/base.so" "$out/this.so"; done
rm -rf "$out"
