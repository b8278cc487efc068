#!/usr/bin/env bash
# A wheel build on a machine without the Debian packages must stop with a message naming the
# missing package and scripts/setup-debian.sh (cmake/LpvboxWheel.cmake, setup.py; issue 22).
# The absence is faked: CMAKE_DISABLE_FIND_PACKAGE_<Name>=ON hides a package from CMake, and a
# PATH without cmake hides the tool from setup.py. Configure-only: a few seconds (ctest
# wheel_missing_dependency; scripts/check-wheel.sh also fakes it through pip).
#   test_missing_dependency.sh SOURCE_DIR WORK_DIR
set -uo pipefail
source_dir=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
failures=0
expect_refusal() {  # expect_refusal WHAT LOG STATUS PATTERN...
  local what=$1 log=$2 status=$3
  shift 3
  if [[ $status -eq 0 ]]; then
    echo "FAIL $what: succeeded"; failures=$((failures + 1)); return
  fi
  for pattern in "$@"; do
    if ! grep -q -- "$pattern" "$log"; then
      echo "FAIL $what: the output does not name '$pattern':"; sed 's/^/  | /' "$log"
      failures=$((failures + 1)); return
    fi
  done
  echo "ok   $what: refused (status $status), naming $*"
}

# The control: with every package present, the wheel's configure passes the check.
log=$work/control.log
if cmake -S "$source_dir" -B "$work/build" -G Ninja -DLPVBOX_WHEEL=ON -DLPVBOX_BUILD_TESTS=OFF \
      -DLPVBOX_BUILD_BENCHMARKS=OFF -DLPVBOX_BUILD_EXAMPLES=OFF \
      -DPython_EXECUTABLE=/usr/bin/python3 >"$log" 2>&1; then
  echo "ok   CMake with every package: configured"
else
  echo "FAIL CMake with every package: refused:"; sed 's/^/  | /' "$log"; failures=$((failures + 1))
fi

# name in CMake -> the Debian package the message must name
for case in "pybind11 pybind11-dev" "CSDP libsdp-dev" "Eigen3 libeigen3-dev" "PNG libpng-dev" \
            "CLI11 libcli11-dev" "nlohmann_json nlohmann-json3-dev" "Python python3-dev"; do
  read -r name package <<<"$case"
  log=$work/$name.log
  # One build directory (the compiler checked once); -U forgets the previous case's absence.
  cmake -S "$source_dir" -B "$work/build" -G Ninja -DLPVBOX_WHEEL=ON -DLPVBOX_BUILD_TESTS=OFF \
        -DLPVBOX_BUILD_BENCHMARKS=OFF -DLPVBOX_BUILD_EXAMPLES=OFF \
        -DPython_EXECUTABLE=/usr/bin/python3 -U 'CMAKE_DISABLE_FIND_PACKAGE_*' \
        "-DCMAKE_DISABLE_FIND_PACKAGE_$name=ON" >"$log" 2>&1
  expect_refusal "CMake without $name" "$log" $? "$package" "scripts/setup-debian.sh"
done

# setup.py before scikit-build: no cmake on PATH (python3 itself by its absolute path).
log=$work/setup-py-no-cmake.log
(cd "$source_dir" && env PATH=/nonexistent /usr/bin/python3 setup.py --version) >"$log" 2>&1
expect_refusal "setup.py without cmake on PATH" "$log" $? "cmake" "scripts/setup-debian.sh"

if [[ $failures -ne 0 ]]; then
  echo "test_missing_dependency.sh: $failures failure(s)"
  exit 1
fi
rm -rf "$work"
