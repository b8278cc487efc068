#!/usr/bin/env bash
# viewer.html of `lpvbox highway` in headless Chromium (Debian's /usr/bin/chromium): the page
# loads without errors, draws the road, vehicles and boxes, the slider changes the picture
# (#selftest), and two times (#t=...) give two different pictures. With a planner
# (planner_fixture.json, next to FIXTURE.json, from make_scene_fixture.py): the plan panel shows
# the decision in force (its sequence, the value of every first action, the actions ruled out),
# the ego's planned path and the constraint boxes are drawn, and a screenshot has red pixels
# (the constraint colour) that the scripted episode's screenshot has none of.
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
PLANNER_FIXTURE="$(dirname "$FIXTURE")/planner_fixture.json"
PY=/usr/bin/python3
CHROMIUM=${LPVBOX_CHROMIUM:-/usr/bin/chromium}

if [[ ! -x $CHROMIUM ]]; then
  echo "SKIP - $CHROMIUM is absent (Debian package chromium, see scripts/setup-debian.sh)"
  exit 77
fi

rm -rf "$WORK"
mkdir -p "$WORK/profile"
"$RENDER" "$FIXTURE" "$WORK" || { echo "FAIL - render_scene"; exit 1; }
"$RENDER" "$PLANNER_FIXTURE" "$WORK/planner" || { echo "FAIL - render_scene on $PLANNER_FIXTURE"; exit 1; }
scripted_page="file://$(cd "$WORK" && pwd)/viewer.html"
planner_page="file://$(cd "$WORK" && pwd)/planner/viewer.html"
page=$scripted_page

passed=0
failed=0
ok() { echo "ok - $1"; passed=$((passed + 1)); }
not_ok() { echo "FAIL - $1"; failed=$((failed + 1)); }

# Chromium on "$page#FRAGMENT" with a fresh profile, no first-run dialogs; HOME too, so that
# nothing lands in the user's. Extra arguments go to Chromium.
chromium_on() {
  local fragment=$1
  shift
  HOME="$WORK/profile" timeout 60 "$CHROMIUM" --headless=new --no-sandbox --disable-gpu \
    --user-data-dir="$WORK/profile" --no-first-run --no-default-browser-check \
    --disable-extensions --disable-background-networking --virtual-time-budget=2000 \
    --window-size=1200,700 --hide-scrollbars "$@" "$page#$fragment"
}

# The <body ...> start tag of the page after it ran, from Chromium's --dump-dom; the whole DOM
# stays in $WORK/dom-[PREFIX]FRAGMENT.html (FRAGMENT with every character outside a-z0-9 as _).
dump() {
  local fragment=$1 out="$WORK/dom-${DUMP_PREFIX:-}${1//[^a-z0-9]/_}.html"
  chromium_on "$fragment" --dump-dom >"$out" 2>"$out.log" || {
    echo "chromium failed on #$fragment:" >&2
    tail -20 "$out.log" >&2
  }
  grep -o '<body[^>]*>' "$out" | head -1
}

# dom_text FILE ID: the text content of the element with that id in a dumped DOM ("" if none).
dom_text() {
  "$PY" - "$1" "$2" <<'PYTHON'
import html.parser, sys
class Text(html.parser.HTMLParser):
    def __init__(self, wanted):
        super().__init__()
        self.wanted, self.depth, self.parts = wanted, 0, []
    def handle_starttag(self, tag, attrs):
        if self.depth:
            self.depth += 1
        elif dict(attrs).get("id") == self.wanted:
            self.depth = 1
    def handle_endtag(self, tag):
        if self.depth:
            self.depth -= 1
            if self.depth == 0:
                self.parts.append("\n")
    def handle_data(self, data):
        if self.depth:
            self.parts.append(data)
parser = Text(sys.argv[2])
parser.feed(open(sys.argv[1], encoding="utf-8").read())
print("".join(parser.parts).strip())
PYTHON
}

# red_pixels PNG: pixels with R >= 200, G <= 64, B <= 64 (the constraint colour) in a
# screenshot, decoded here with zlib (8-bit RGB or RGBA, not interlaced: Chromium's screenshots).
red_pixels() {
  "$PY" - "$1" <<'PYTHON'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, header = 8, b"", None
while pos < len(data):
    length, kind = struct.unpack(">I4s", data[pos:pos + 8])
    chunk = data[pos + 8:pos + 8 + length]
    if kind == b"IHDR":
        header = struct.unpack(">IIBBBBB", chunk)
    elif kind == b"IDAT":
        idat += chunk
    pos += 12 + length
width, height, depth, colour, _, _, interlace = header
assert depth == 8 and colour in (2, 6) and interlace == 0, header
bpp = 3 if colour == 2 else 4
raw = zlib.decompress(idat)
stride = width * bpp
previous = bytearray(stride)
red = 0
for y in range(height):
    start = y * (stride + 1)
    kind, row = raw[start], bytearray(raw[start + 1:start + 1 + stride])
    for i in range(stride):
        a = row[i - bpp] if i >= bpp else 0
        b = previous[i]
        c = previous[i - bpp] if i >= bpp else 0
        if kind == 1:
            row[i] = (row[i] + a) & 255
        elif kind == 2:
            row[i] = (row[i] + b) & 255
        elif kind == 3:
            row[i] = (row[i] + (a + b) // 2) & 255
        elif kind == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    for i in range(0, stride, bpp):
        if row[i] >= 200 and row[i + 1] <= 64 and row[i + 2] <= 64:
            red += 1
    previous = row
print(red)
PYTHON
}

# screenshot FRAGMENT PNG
screenshot() {
  chromium_on "$1" --screenshot="$2" >"$2.log" 2>&1 || { echo "chromium --screenshot failed on #$1:" >&2; tail -20 "$2.log" >&2; }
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

# ---- the scripted episode shows no planner ----
if [[ $(attribute data-plan "$body_t1") == none && $(attribute data-constraints-drawn "$body_t1") == 0 &&
      $(attribute data-constraint-pixels "$body_t1") == 0 ]]; then
  ok "scripted #t=1: no plan, no constraint box, no pixel of the constraint colour"
else
  not_ok "scripted #t=1: data-plan=$(attribute data-plan "$body_t1") data-constraints-drawn=$(attribute data-constraints-drawn "$body_t1") data-constraint-pixels=$(attribute data-constraint-pixels "$body_t1")"
fi
if grep -Eq '<section id="plan"[^>]*style="display: none;"' "$WORK/dom-t_1.html"; then
  ok "scripted #t=1: the plan panel is hidden"
else
  not_ok "scripted #t=1: the plan panel is not hidden ($(grep -o '<section id="plan"[^>]*>' "$WORK/dom-t_1.html"))"
fi
screenshot "t=1" "$WORK/scripted-t1.png"
scripted_red=$(red_pixels "$WORK/scripted-t1.png" 2>&1)
[[ $scripted_red == 0 ]] && ok "scripted #t=1 screenshot: no red pixel" || not_ok "scripted #t=1 screenshot: red pixels: $scripted_red"

# ---- the planner's episode (make_scene_fixture.py: plans at t0 = 0 and 1) ----
page=$planner_page
DUMP_PREFIX=planner-

body_p1=$(dump "t=1")
dom_p1="$WORK/dom-planner-t_1.html"
check_page "planner #t=1" "$body_p1"
expect_attribute() {  # expect_attribute LABEL BODY NAME VALUE
  local got
  got=$(attribute "$3" "$2")
  [[ $got == "$4" ]] && ok "$1: $3=$got" || not_ok "$1: $3='$got', expected '$4'"
}
expect_attribute "planner #t=1" "$body_p1" data-plan 1
expect_attribute "planner #t=1" "$body_p1" data-plan-action IDLE
expect_attribute "planner #t=1" "$body_p1" data-plan-sequence "IDLE IDLE IDLE"
expect_attribute "planner #t=1" "$body_p1" data-plan-path-drawn 46   # 3 s of 1/15 s, k = 0..45
expect_attribute "planner #t=1" "$body_p1" data-constraints-drawn 2
pixels=$(attribute data-constraint-pixels "$body_p1")
[[ ${pixels:-0} -gt 50 ]] && ok "planner #t=1: $pixels canvas pixels of the constraint colour" ||
  not_ok "planner #t=1: data-constraint-pixels=$pixels"
expect_text() {  # expect_text LABEL DOM ID TEXT: the element's text contains TEXT
  local text
  text=$(dom_text "$2" "$3")
  if grep -Fq -- "$4" <<<"$text"; then ok "$1: #$3 says '$4'"; else
    not_ok "$1: #$3 does not say '$4': '$(tr '\n' ' ' <<<"$text")'"; fi
}
expect_text "planner #t=1" "$dom_p1" plan-title "planner decision at t0 = 1.00 s: IDLE (safe, worst-case value 2.000, 28 of 55 distinct plans predicted, 6.0 ms)"
expect_text "planner #t=1" "$dom_p1" plan-sequence "IDLE → IDLE → IDLE"
expect_text "planner #t=1" "$dom_p1" plan-values "LANE_LEFT-0.800ruled out by vehicle 2 at t = 2.33 s"
expect_text "planner #t=1" "$dom_p1" plan-values "IDLE2.000chosen"
expect_text "planner #t=1" "$dom_p1" plan-values "LANE_RIGHT-1.000ruled out by vehicle 1 at t = 1.00 s"
expect_text "planner #t=1" "$dom_p1" plan-values "FASTER—"   # null: not evaluated
expect_text "planner #t=1" "$dom_p1" plan-values "SLOWER1.750"
expect_text "planner #t=1" "$dom_p1" plan-metrics "no collision, no overtake, average speed 25.0 m/s, decision latency median 5.0 ms, max 6.0 ms"

body_p05=$(dump "t=0.5")
dom_p05="$WORK/dom-planner-t_0_5.html"
check_page "planner #t=0.5" "$body_p05"
expect_attribute "planner #t=0.5" "$body_p05" data-plan 0
expect_attribute "planner #t=0.5" "$body_p05" data-plan-sequence "IDLE IDLE LANE_LEFT"
expect_attribute "planner #t=0.5" "$body_p05" data-constraints-drawn 2   # FASTER and SLOWER share a box
expect_text "planner #t=0.5" "$dom_p05" plan-sequence "IDLE → IDLE → LANE_LEFT"
expect_text "planner #t=0.5" "$dom_p05" plan-values "FASTER-0.600ruled out by vehicle 1 at t = 2.00 s"
expect_text "planner #t=0.5" "$dom_p05" plan-values "SLOWER-0.500ruled out by vehicle 1 at t = 2.00 s"
hash_p1=$(attribute data-canvas-hash "$body_p1")
hash_p05=$(attribute data-canvas-hash "$body_p05")
[[ -n $hash_p1 && $hash_p1 != "$hash_p05" ]] && ok "planner: t=0.5 and t=1 draw different pictures" ||
  not_ok "planner: canvas hashes at t=0.5 and t=1: '$hash_p05' and '$hash_p1'"

screenshot "t=1" "$WORK/planner-t1.png"
planner_red=$(red_pixels "$WORK/planner-t1.png" 2>&1)
[[ $planner_red =~ ^[0-9]+$ && $planner_red -gt 50 ]] && ok "planner #t=1 screenshot: $planner_red red pixels (constraint boxes drawn)" ||
  not_ok "planner #t=1 screenshot: red pixels: $planner_red"

body_pself=$(dump "selftest")
check_page "planner #selftest" "$body_pself"
[[ $(attribute data-selftest "$body_pself") == pass ]] && ok "planner #selftest passes" ||
  not_ok "planner #selftest: $(attribute data-selftest "$body_pself")"

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
