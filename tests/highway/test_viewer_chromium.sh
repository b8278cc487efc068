#!/usr/bin/env bash
# viewer.html of `lpvbox highway` in headless Chromium (Debian's /usr/bin/chromium): the page
# loads without errors, draws the road, vehicles and boxes, the slider changes the picture
# (#selftest), and two times (#t=...) give two different pictures.
#
# Usage: bash test_viewer_chromium.sh RENDER_SCENE FIXTURE.json WORK_DIR
# Exit 77 (ctest SKIP_RETURN_CODE) only when /usr/bin/chromium is absent.
set -euo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: bash test_viewer_chromium.sh RENDER_SCENE FIXTURE.json WORK_DIR" >&2
  exit 2
fi
RENDER=$1
FIXTURE=$2
WORK=$3
CHROMIUM=${LPVBOX_CHROMIUM:-/usr/bin/chromium}

if [[ ! -x $CHROMIUM ]]; then
  echo "SKIP - $CHROMIUM is absent (Debian package chromium, see scripts/setup-debian.sh)"
  exit 77
fi

rm -rf "$WORK"
mkdir -p "$WORK/profile"
"$RENDER" "$FIXTURE" "$WORK" || { echo "FAIL - render_scene"; exit 1; }
page="file://$(cd "$WORK" && pwd)/viewer.html"

passed=0
failed=0
ok() { echo "ok - $1"; passed=$((passed + 1)); }
not_ok() { echo "FAIL - $1"; failed=$((failed + 1)); }

# The <body ...> start tag of the page after it ran, from Chromium's --dump-dom.
dump() {
  local fragment=$1 out="$WORK/dom-${1//[^a-z0-9]/_}.html"
  # A fresh profile, no first-run dialogs; HOME too, so nothing lands in the user's.
  HOME="$WORK/profile" timeout 60 "$CHROMIUM" --headless=new --no-sandbox --disable-gpu \
    --user-data-dir="$WORK/profile" --no-first-run --no-default-browser-check \
    --disable-extensions --disable-background-networking --virtual-time-budget=2000 \
    --window-size=1200,700 --dump-dom "$page#$fragment" >"$out" 2>"$out.log" || {
    echo "chromium failed on #$fragment:" >&2
    tail -20 "$out.log" >&2
  }
  grep -o '<body[^>]*>' "$out" | head -1
}

attribute() {  # attribute NAME BODY_TAG
  sed -n "s/.* $1=\"\\([^\"]*\\)\".*/\\1/p" <<<"$2"
}

check_page() {  # check_page LABEL BODY_TAG
  local label=$1 body=$2
  [[ -n $body ]] || { not_ok "$label: no <body> in the dumped DOM"; return; }
  local errors vehicles boxes ready
  errors=$(attribute data-errors "$body")
  vehicles=$(attribute data-vehicles-drawn "$body")
  boxes=$(attribute data-boxes-drawn "$body")
  ready=$(attribute data-ready "$body")
  if [[ $errors == 0 ]]; then ok "$label: no script errors"; else
    not_ok "$label: data-errors=$errors ($(attribute data-last-error "$body"))"; fi
  if [[ $ready == 1 ]]; then ok "$label: the page finished its setup"; else not_ok "$label: data-ready=$ready"; fi
  if [[ ${vehicles:-0} -gt 0 ]]; then ok "$label: $vehicles vehicles drawn"; else not_ok "$label: data-vehicles-drawn=$vehicles"; fi
  if [[ ${boxes:-0} -gt 0 ]]; then ok "$label: $boxes boxes drawn"; else not_ok "$label: data-boxes-drawn=$boxes"; fi
}

body_t1=$(dump "t=1")
check_page "#t=1" "$body_t1"
time_t1=$(attribute data-time "$body_t1")
[[ $time_t1 == 1.0000 ]] && ok "#t=1: data-time=$time_t1" || not_ok "#t=1: data-time=$time_t1, expected 1.0000"
t0_t1=$(attribute data-prediction-t0 "$body_t1")
[[ $t0_t1 == 1 ]] && ok "#t=1: boxes of the decision at 1 s" || not_ok "#t=1: data-prediction-t0=$t0_t1, expected 1"

body_t25=$(dump "t=2.5")
check_page "#t=2.5" "$body_t25"
hash_t1=$(attribute data-canvas-hash "$body_t1")
hash_t25=$(attribute data-canvas-hash "$body_t25")
if [[ -n $hash_t1 && -n $hash_t25 && $hash_t1 != "$hash_t25" ]]; then
  ok "different times draw different pictures ($hash_t1, $hash_t25)"
else
  not_ok "canvas hashes at t=1 and t=2.5: '$hash_t1' and '$hash_t25'"
fi

body_self=$(dump "selftest")
check_page "#selftest" "$body_self"
selftest=$(attribute data-selftest "$body_self")
if [[ $selftest == pass ]]; then
  ok "#selftest: moving the slider changes the picture ($(attribute data-selftest-hashes "$body_self"))"
else
  not_ok "#selftest: data-selftest=$selftest ($(attribute data-selftest-hashes "$body_self"))"
fi

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
