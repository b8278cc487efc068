# Shared helpers of the command-line test scripts (test_*_cli.sh), sourced by each:
#
#   source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
#   cli_test_init test_foo_cli.sh "$@"    # LPVBOX_BINARY SOURCE_DIR WORK_DIR
#   expect_exit 0 predict model.json ...
#   cli_test_finish
#
# Each check prints one line ("ok" or "FAIL", with the captured output of the last command on a
# failure); cli_test_finish prints "N passed, M failed" and returns 1 when any check failed.

# cli_test_init SCRIPT_NAME LPVBOX_BINARY SOURCE_DIR WORK_DIR: sets LPVBOX, SOURCE_DIR, WORK and PY,
# empties WORK and enters it.
cli_test_init() {
  local script=$1
  shift
  if [[ $# -ne 3 ]]; then
    echo "usage: bash $script LPVBOX_BINARY SOURCE_DIR WORK_DIR" >&2
    exit 2
  fi
  LPVBOX=$1
  SOURCE_DIR=$2
  WORK=$3
  PY=/usr/bin/python3  # Debian's interpreter (the first python3 on PATH may be another one)
  rm -rf "$WORK"
  mkdir -p "$WORK"
  cd "$WORK" || exit 2
  PASSED=0
  FAILED=0
  OUT="$WORK/stdout.txt"
  ERR="$WORK/stderr.txt"
  RC=0
}

cli_test_finish() {
  echo "$PASSED passed, $FAILED failed"
  [[ $FAILED -eq 0 ]]
}

pass() { PASSED=$((PASSED + 1)); echo "ok   - $1"; }
# fail DESCRIPTION [DETAIL...]: the details are printed indented.
fail() {
  FAILED=$((FAILED + 1))
  echo "FAIL - $1"
  shift
  if [[ $# -gt 0 ]]; then printf '%s\n' "$@" | sed 's/^/       /'; fi
}
# check CONDITION_STATUS DESCRIPTION [DETAIL...]: pass when the status is 0.
check() {
  local status=$1
  shift
  if [[ $status -eq 0 ]]; then pass "$1"; else fail "$@"; fi
}

# The captured output of the last command, for a failure report.
last_output() {
  echo "exit status: $RC"
  echo "stdout: $(head -c 600 "$OUT" | tr '\n' ' ')"
  echo "stderr: $(head -c 600 "$ERR" | tr '\n' ' ')"
}

# run ARGS...: runs lpvbox with ARGS, capturing stdout, stderr and the exit status.
run() {
  "$LPVBOX" "$@" >"$OUT" 2>"$ERR"
  RC=$?
}

# expect_exit CODE ARGS...: runs lpvbox ARGS and checks its exit status.
expect_exit() {
  local code=$1
  shift
  run "$@"
  if [[ $RC -eq $code ]]; then
    pass "lpvbox ${*:-(no arguments)} exits $code"
  else
    fail "lpvbox ${*:-(no arguments)} exits $code" "$(last_output)"
  fi
}

# expect_stdout_matches / expect_stderr_matches REGEX [DESCRIPTION]: extended regex on the last
# command's output.
expect_stdout_matches() {
  grep -Eq -- "$1" "$OUT"
  check $? "${2:-stdout matches /$1/}" "$(last_output)"
}
expect_stderr_matches() {
  grep -Eq -- "$1" "$ERR"
  check $? "${2:-stderr matches /$1/}" "$(last_output)"
}

# expect_fixed_in_stdout / expect_fixed_in_stderr TEXT [DESCRIPTION]: literal text (file names
# contain regex characters).
expect_fixed_in_stdout() {
  grep -Fq -- "$1" "$OUT"
  check $? "${2:-stdout contains '$1'}" "$(last_output)"
}
expect_fixed_in_stderr() {
  grep -Fq -- "$1" "$ERR"
  check $? "${2:-stderr contains '$1'}" "$(last_output)"
}

expect_stdout_empty() {
  [[ ! -s "$OUT" ]]
  check $? "${1:-nothing on stdout}" "$(last_output)"
}
expect_stderr_empty() {
  [[ ! -s "$ERR" ]]
  check $? "${1:-nothing on stderr}" "$(last_output)"
}

# expect_file_exists FILE [DESCRIPTION]: FILE exists and is not empty.
expect_file_exists() {
  [[ -s "$1" ]]
  check $? "${2:-$1 written}" "missing or empty"
}
# expect_file_absent PATH [DESCRIPTION]: nothing at PATH (a failed run wrote nothing).
expect_file_absent() {
  if [[ ! -e "$1" ]]; then
    pass "${2:-$1 not written}"
  else
    fail "${2:-$1 not written}" "it exists: $(ls -ld "$1")"
  fi
}

# Python checks (Debian's interpreter, with json, sys and math imported); the code must exit 0,
# a failing assert or an exception prints why (its last lines).
#   expect_python DESCRIPTION FILE CODE        `path` = FILE
#   expect_json DESCRIPTION FILE CODE          `path` = FILE and `d` = its JSON
#   expect_python_files DESCRIPTION CODE FILES...   `paths` = FILES
python_check() {
  local description=$1 code=$2 message
  shift 2
  if message=$("$PY" -c "import json, sys, math
$code" "$@" 2>&1); then
    pass "$description"
  else
    fail "$description" "$(echo "$message" | tail -n 3 | tr '\n' ' ')"
  fi
}
expect_python() {
  python_check "$1" "path = sys.argv[1]
$3" "$2"
}
expect_json() {
  python_check "$1" "path = sys.argv[1]
d = json.load(open(path))
$3" "$2"
}
expect_python_files() {
  local description=$1 code=$2
  shift 2
  python_check "$description" "paths = sys.argv[1:]
$code" "$@"
}
