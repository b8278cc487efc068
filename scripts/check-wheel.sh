#!/usr/bin/env bash
# The Python wheel end to end (issue 22; .ci/run runs it on the fresh clone):
#   1. builds it offline from this source tree (README, "Python"):
#        /usr/bin/python3 -m pip wheel --no-build-isolation --no-deps --no-index . -w WORK/dist
#   2. checks its contents (python/tools/check_wheel.py: module, package files, the lpvbox
#      script, METADATA version/summary/license, license files);
#   3. installs it with pip --no-index into a fresh venv (--system-site-packages: Debian's NumPy
#      and pytest) and, from outside the source tree, checks the import, lpvbox --version,
#      lpvbox.__version__ and pip show against project() of CMakeLists.txt;
#   4. runs python/tests against the installed copy (LPVBOX_CLI = the venv's lpvbox); any
#      non-zero pytest status fails, 5 (no test collected) included;
#   5. fakes a machine without pybind11-dev through pip itself (on a copy of the tree) and
#      expects the refusal naming scripts/setup-debian.sh.
# Usage: scripts/check-wheel.sh [WORK_DIR]   (default: a temporary directory, removed on success)
# The build honours CMAKE_ARGS (e.g. -DLPVBOX_WARNINGS_AS_ERRORS=ON) and, like any CMake
# configure, the CMAKE_CXX_COMPILER_LAUNCHER environment variable (ccache: .ci/run sets it).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
repo=$(pwd)
work=${1:-$(mktemp -d)}
mkdir -p "$work"
work=$(cd "$work" && pwd)
python=/usr/bin/python3
start=$(date +%s)
step() { echo; echo "=== check-wheel: $* (at $(($(date +%s) - start)) s)"; }
fail() { echo "check-wheel: FAIL: $*" >&2; exit 1; }

version=$(sed -nE 's/^project\(lpvbox VERSION ([0-9.]+).*/\1/p' CMakeLists.txt)
[[ -n $version ]] || fail "no 'project(lpvbox VERSION X.Y.Z' in CMakeLists.txt"

step "build the wheel (pip wheel --no-build-isolation --no-deps --no-index . -w $work/dist)"
rm -rf "$work/dist"
wheel_start=$(date +%s)
"$python" -m pip wheel --no-build-isolation --no-deps --no-index . -w "$work/dist"
echo "check-wheel: the wheel took $(($(date +%s) - wheel_start)) s to build"
shopt -s nullglob
wheels=("$work"/dist/lpvbox-"$version"-*.whl)
[[ ${#wheels[@]} -eq 1 ]] || fail "expected one dist/lpvbox-$version-*.whl, got: ${wheels[*]:-none}"
wheel=${wheels[0]}

step "contents of $(basename "$wheel")"
unzip -l "$wheel"
"$python" python/tools/check_wheel.py "$wheel" "$repo"

step "install into a fresh venv ($work/venv) and use it from outside the source tree"
rm -rf "$work/venv"
"$python" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/python" -m pip install --no-index "$wheel"
cd "$work"
"$work/venv/bin/python" - "$version" <<'PY'
import sys
import lpvbox
assert lpvbox.__file__.startswith(sys.prefix), f"lpvbox imported from {lpvbox.__file__}, not the venv"
assert lpvbox.__version__ == sys.argv[1], f"lpvbox.__version__ {lpvbox.__version__} != {sys.argv[1]}"
p = lpvbox.predict(lpvbox.motivating_example(), dt=0.01, horizon=1.0)
print(f"import lpvbox: {lpvbox.__file__}, version {lpvbox.__version__}, "
      f"upper bound at 1 s {p.upper[p.index_at(1.0), 0]:.6f}")
PY
cli="$work/venv/bin/lpvbox"
[[ -x $cli ]] || fail "no executable $cli"
"$cli" --version | tee "$work/version.txt"
[[ $(head -n 1 "$work/version.txt") == "lpvbox $version" ]] || fail "lpvbox --version's first line is not 'lpvbox $version'"
"$work/venv/bin/python" -m pip show lpvbox | tee "$work/pip-show.txt"
grep -qx "Version: $version" "$work/pip-show.txt" || fail "pip show: no 'Version: $version'"
grep -q "^Summary: ." "$work/pip-show.txt" || fail "pip show: no summary"
grep -qx "License: BSD-3-Clause" "$work/pip-show.txt" || fail "pip show: no 'License: BSD-3-Clause'"
PATH="$work/venv/bin:$PATH" command -v lpvbox | grep -qx "$cli" || fail "lpvbox is not on the venv's PATH"

step "pytest python/tests against the installed copy (from $work)"
status=0
LPVBOX_CLI="$cli" MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1 \
  "$work/venv/bin/python" -m pytest -p no:cacheprovider -q "$repo/python/tests" || status=$?
[[ $status -eq 0 ]] || fail "pytest on the installed wheel: status $status (5 means no test was collected)"
cd "$repo"

step "a machine without pybind11-dev (faked through pip: CMAKE_DISABLE_FIND_PACKAGE_pybind11=ON)"
rm -rf "$work/no-pybind11"
mkdir -p "$work/no-pybind11/src"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then  # the sources, without build trees
  git ls-files -z --cached --others --exclude-standard |
    xargs -0 cp --parents -t "$work/no-pybind11/src" 2>/dev/null || true  # a deleted file: skipped
else
  tar --exclude=./build --exclude=./_skbuild --exclude=./dist -cf - . | tar -xf - -C "$work/no-pybind11/src"
fi
status=0
CMAKE_ARGS="-DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON" \
  "$python" -m pip wheel --no-build-isolation --no-deps --no-index "$work/no-pybind11/src" \
  -w "$work/no-pybind11/dist" >"$work/no-pybind11/log" 2>&1 || status=$?
[[ $status -ne 0 ]] || fail "the wheel was built without pybind11"
grep -q "pybind11-dev" "$work/no-pybind11/log" && grep -q "scripts/setup-debian.sh" "$work/no-pybind11/log" || {
  cat "$work/no-pybind11/log"; fail "the refusal does not name pybind11-dev and scripts/setup-debian.sh"; }
grep -A6 "the Python wheel cannot be built" "$work/no-pybind11/log"

step "done: the wheel, its contents, the installed copy and its tests pass"
if [[ $# -eq 0 ]]; then rm -rf "$work"; fi
