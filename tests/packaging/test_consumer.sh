#!/usr/bin/env bash
# Packaging test: installs an already-built lpvbox into a prefix, then configures, builds and
# runs a consumer project that uses find_package(lpvbox 0.1) and lpvbox::lpvbox.
#
# Usage: bash test_consumer.sh BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR

set -euo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: bash test_consumer.sh BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR" >&2
  exit 2
fi
BUILD_DIR=$1
CONSUMER_DIR=$2
WORK=$3
PREFIX="$WORK/prefix"

rm -rf "$WORK"
mkdir -p "$WORK"

step() { echo "== $*"; }
failed() { echo "FAIL - $1"; echo "0 passed, 1 failed"; exit 1; }

# The generator and compiler of the build being tested (the consumer uses the same ones).
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD_DIR/CMakeCache.txt"; }
GENERATOR=$(cache_value CMAKE_GENERATOR)
CXX_COMPILER=$(cache_value CMAKE_CXX_COMPILER)
BUILD_TYPE=$(cache_value CMAKE_BUILD_TYPE)

step "install $BUILD_DIR into $PREFIX"
cmake --install "$BUILD_DIR" --prefix "$PREFIX" >"$WORK/install.log" 2>&1 ||
  { cat "$WORK/install.log"; failed "cmake --install"; }
for f in include/lpvbox/prediction.hpp include/lpvbox/version.hpp \
         include/lpvbox/model/lpv_system.hpp include/lpvbox/transform/metzler_transform.hpp; do
  [[ -f "$PREFIX/$f" ]] || failed "installed header $f is missing"
done
config=$(find "$PREFIX" -name lpvboxConfig.cmake -print -quit)
[[ -n $config ]] || failed "lpvboxConfig.cmake is not installed"
[[ -f "$(dirname "$config")/lpvboxConfigVersion.cmake" ]] || failed "lpvboxConfigVersion.cmake is not installed"
[[ -f "$(dirname "$config")/lpvboxTargets.cmake" ]] || failed "lpvboxTargets.cmake is not installed"
if find "$PREFIX" -name 'version.hpp.in' | grep -q .; then failed "version.hpp.in was installed"; fi

step "configure the consumer against $PREFIX"
cmake -S "$CONSUMER_DIR" -B "$WORK/build" ${GENERATOR:+-G "$GENERATOR"} \
      ${CXX_COMPILER:+-DCMAKE_CXX_COMPILER="$CXX_COMPILER"} -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
      -DCMAKE_PREFIX_PATH="$PREFIX" >"$WORK/configure.log" 2>&1 ||
  { cat "$WORK/configure.log"; failed "configure the consumer"; }
# It must have used the installed copy, not the build tree.
grep -q "^lpvbox_DIR:PATH=$PREFIX" "$WORK/build/CMakeCache.txt" ||
  failed "find_package(lpvbox) did not use the installed copy: $(grep '^lpvbox_DIR' "$WORK/build/CMakeCache.txt")"

step "build the consumer"
cmake --build "$WORK/build" >"$WORK/build.log" 2>&1 ||
  { cat "$WORK/build.log"; failed "build the consumer"; }

step "run the consumer"
"$WORK/build/consumer" || failed "the consumer's prediction"

echo "1 passed, 0 failed"
