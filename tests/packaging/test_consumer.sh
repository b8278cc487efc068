#!/usr/bin/env bash
# Packaging test: installs an already-built lpvbox into a prefix, then configures, builds and
# runs two consumer projects: CONSUMERS_DIR/consumer (find_package(lpvbox 0.1), lpvbox::lpvbox;
# configured with libpng made unfindable and linked without it: the core needs none of the
# highway's dependencies) and CONSUMERS_DIR/highway_consumer (COMPONENTS highway, lpvbox::highway).
#
# Usage: bash test_consumer.sh BUILD_DIR CONSUMERS_DIR WORK_DIR

set -euo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: bash test_consumer.sh BUILD_DIR CONSUMERS_DIR WORK_DIR" >&2
  exit 2
fi
BUILD_DIR=$1
CONSUMERS_DIR=$2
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

# consumer NAME [CMAKE ARGS...]: configure, build and run CONSUMERS_DIR/NAME against the prefix.
consumer() {
  local name=$1
  shift
  local build="$WORK/$name"
  step "configure $name against $PREFIX"
  cmake -S "$CONSUMERS_DIR/$name" -B "$build" ${GENERATOR:+-G "$GENERATOR"} \
        ${CXX_COMPILER:+-DCMAKE_CXX_COMPILER="$CXX_COMPILER"} -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
        -DCMAKE_PREFIX_PATH="$PREFIX" "$@" >"$WORK/$name-configure.log" 2>&1 ||
    { cat "$WORK/$name-configure.log"; failed "configure $name"; }
  # It must have used the installed copy, not the build tree.
  grep -q "^lpvbox_DIR:PATH=$PREFIX" "$build/CMakeCache.txt" ||
    failed "$name: find_package(lpvbox) did not use the installed copy: $(grep '^lpvbox_DIR' "$build/CMakeCache.txt")"
  step "build $name"
  cmake --build "$build" >"$WORK/$name-build.log" 2>&1 ||
    { cat "$WORK/$name-build.log"; failed "build $name"; }
  step "run $name"
  "$build/consumer" || failed "$name's result"
}

# The core: libpng cannot be found, and nothing of the highway is linked.
consumer consumer -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON
if grep -rqE 'png|lpvbox_highway' "$WORK/consumer/build.ninja" "$WORK/consumer/CMakeFiles" --include='*.ninja' --include='link.txt' 2>/dev/null; then
  failed "the core consumer links libpng or the highway library"
fi
consumer highway_consumer

echo "2 passed, 0 failed"
