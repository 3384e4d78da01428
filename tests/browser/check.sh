#!/usr/bin/env bash
# Opens the animation page of tasks in headless Chromium and checks it: screenshots at t = 0 and
# at half time that are not blank and differ, no script or console error on the page, the page's
# own kinematics matching the solved end-effector trace, the page at the time asked for, every
# link shape in the data drawn, and the world's up the view stands the model by.
#
#   tests/browser/check.sh [TASK.yaml[=UP] ...]
#
# UP is the up the page must choose: x, y, z, -x, -y, -z or three numbers `0,0.6,0.8`. The
# default tasks cover a y-up model (the generated astronauts in microgravity: up from the robot
# file's hint) and z-up ones (the torsos under gravity; the free satellite without gravity, up
# from its shape): tasks/spartan_circle.yaml=y, tasks/twin_arm_reach.yaml=z,
# tasks/two_hand_box.yaml=z, tasks/two_hand_spartan.yaml=y, tasks/handrail_tool_move.yaml=y (its
# contact arrow drawn), tasks/satellite_arm7_free.yaml=z.
#
# Screenshots go to $EVASOLVE_SCREENSHOTS (default target/browser-check/). Chromium is Debian's
# `chromium` package; when it is missing the script installs it with apt-get if it can, and
# otherwise says that it skipped and exits 0. Exit 1 when a check fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
here=tests/browser
out=${EVASOLVE_SCREENSHOTS:-target/browser-check}
mkdir -p "$out"

skip() { echo "browser check SKIPPED: $*"; exit 0; }

find_browser() {
  for b in chromium chromium-browser google-chrome; do
    if command -v "$b" >/dev/null 2>&1; then echo "$b"; return 0; fi
  done
  return 1
}
browser=$(find_browser || true)
if [ -z "$browser" ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "installing Debian's chromium package"
    { timeout 120 apt-get update -qq && DEBIAN_FRONTEND=noninteractive timeout 400 apt-get install -y -qq chromium; } \
      >"$out/apt.log" 2>&1 || true
  fi
  browser=$(find_browser || true)
  [ -n "$browser" ] || skip "no Chromium, and it could not be installed (see $out/apt.log)"
fi
command -v python3 >/dev/null 2>&1 || skip "python3 is needed to compare the screenshots"

cargo build --release --quiet
bin=target/release/evasolve
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT

# Chromium, headless, at a fixed size, given time for the page's scripts to run.
run_browser() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$profile" --window-size=1400,860 --virtual-time-budget=4000 "$@" 2>>"$out/chromium.log"
}

# What the page says about itself in the DOM file $1 at time $2: ready, at that time, no errors,
# its kinematics as solved. Prints the problems, nothing when there are none.
page_verdict() {
  python3 - "$1" "$2" "${3:-}" <<'PY'
import html, json, re, sys
dom = open(sys.argv[1], encoding='utf-8').read()
errors = re.search(r'<pre id="evasolve-errors"[^>]*>(.*?)</pre>', dom, re.S)
status = re.search(r'<pre id="evasolve-status"[^>]*>(.*?)</pre>', dom, re.S)
bad = []
if errors is None or status is None:
    bad.append('the page did not load (no status block)')
else:
    if errors.group(1).strip():
        bad.append('page errors: ' + html.unescape(errors.group(1)).strip().replace('\n', ' | '))
    try:
        s = json.loads(html.unescape(status.group(1)))
    except ValueError:
        s = None
    if not s or not s.get('ready'):
        bad.append('the page never finished drawing')
    else:
        if abs(s['time'] - float(sys.argv[2])) > 1e-6 + 0.51 / max(1, s['samples']):
            bad.append('the page shows t = %s, not %s' % (s['time'], sys.argv[2]))
        if not s['fk_max_error'] < 1e-4:
            bad.append('the page poses the end-effector %.3g m from the solved trace' % s['fk_max_error'])
        if s['errors']:
            bad.append('%d errors logged' % s['errors'])
        block = re.search(r'<script type="application/json" id="evasolve-data">(.*?)</script>', dom, re.S)
        if block and '"grasp_payload"' in block.group(1) and not s.get('grasp_payload'):
            bad.append('the page has a grasped payload but did not draw it')
        if block:
            data = json.loads(block.group(1))
            want_shapes = len(data.get('shapes', []))
            if s.get('shapes') != want_shapes:
                bad.append('the page drew %s of its %d link shapes' % (s.get('shapes'), want_shapes))
            want_contacts = len(data.get('optional', {}).get('contacts', []))
            if want_contacts and s.get('contacts') != want_contacts:
                bad.append('the page drew %s of its %d contact arrows' % (s.get('contacts'), want_contacts))
        if sys.argv[3]:
            axes = {'x': [1, 0, 0], 'y': [0, 1, 0], 'z': [0, 0, 1]}
            w = sys.argv[3]
            want = [-c for c in axes[w[1:]]] if w[1:] in axes and w[0] == '-' else axes.get(w) or [float(c) for c in w.split(',')]
            n = sum(c * c for c in want) ** 0.5
            got = s.get('up') or [0, 0, 0]
            if max(abs(g - c / n) for g, c in zip(got, want)) > 1e-9:
                bad.append('the page stands the model with %s up (from %s), not %s' % (got, s.get('up_source'), w))
print('; '.join(bad))
PY
}

# Screenshot and DOM of page $1 at time $2, saved as $out/$3.png and .html, its up checked
# against $4 when given; problems appended to the array `problems`.
shoot() {
  run_browser --screenshot="$out/$3.png" "$1#t=$2" >/dev/null
  run_browser --dump-dom "$1#t=$2" >"$out/$3.html"
  local verdict
  verdict=$(page_verdict "$out/$3.html" "$2" "${4:-}")
  [ -z "$verdict" ] || problems+=("$3: $verdict")
}

# Two screenshots that must both be drawn and must differ; their statistics go into `images`.
compare() {
  if ! images=$(python3 "$here/png_stats.py" "$out/$1.png" "$out/$2.png" 2>&1); then
    problems+=("screenshots: $images")
  fi
}

report() {
  if [ ${#problems[@]} -eq 0 ]; then
    echo "ok   $1 ($2)"
    passed=$((passed + 1))
  else
    printf 'FAIL %s: %s\n' "$1" "${problems[*]}"
    failed=$((failed + 1))
  fi
}

if [ $# -eq 0 ]; then
  set -- tasks/spartan_circle.yaml=y tasks/twin_arm_reach.yaml=z tasks/two_hand_box.yaml=z tasks/two_hand_spartan.yaml=y \
    tasks/handrail_tool_move.yaml=y \
    tasks/satellite_arm7_free.yaml=z
fi
failed=0
passed=0
first=
for spec in "$@"; do
  task=${spec%%=*}
  up=
  [ "$task" = "$spec" ] || up=${spec#*=}
  name=$(basename "$task" .yaml)
  dir="$out/$name"
  "$bin" solve "$task" -o "$dir" >/dev/null
  half=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['duration'] / 2)" "$dir/summary.json")
  page="file://$(cd "$dir" && pwd)/animation.html"
  problems=()
  shoot "$page" 0 "$name-t0" "$up"
  shoot "$page" "$half" "$name-t$half" "$up"
  compare "$name-t0" "$name-t$half"
  report "$name: t = 0 and t = $half s${up:+, $up up}" "$images"
  [ -n "$first" ] || first="$name $half"
done

# The optional series a page draws when present (a base force, asymmetric capacities), added to
# the first task's page: drawn without error, and a different picture from the plain page.
set -- $first
problems=()
python3 "$here/add_optional.py" "$out/$1/animation.html" "$out/$1/optional.html"
shoot "file://$(cd "$out/$1" && pwd)/optional.html" "$2" "$1-optional-t$2"
compare "$1-t$2" "$1-optional-t$2"
report "$1 with a base force and capacities" "$images"

echo "screenshots and page dumps in $out"
echo "browser: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
