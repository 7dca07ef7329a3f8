#!/usr/bin/env bash
# Browser test of the benchmark dashboard (label browser): builds the page from the committed
# JSON files, opens it in headless Chromium and checks that it loads with no console message,
# that every panel renders (its screenshot region is not blank), that the summary row's numbers
# equal those computed here from the JSON, and that a malformed or foreign JSON is refused.
# Usage: tests/dashboard_browser.sh SOURCE_DIR SCRATCH_DIR
set -euo pipefail
src="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
py=/usr/bin/python3
(cd "$src" && PYTHONPATH="$src/python" $py -m dem2d.dashboard --out "$work/out" >/dev/null)
page="$work/out/dashboard/index.html"
browser=(chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --enable-logging=stderr --v=0)
timeout 120 "${browser[@]}" --dump-dom "file://$page" >"$work/dom.html" 2>"$work/console.log"
if grep -q ":CONSOLE" "$work/console.log"; then
  echo "console messages while loading the page:"; grep ":CONSOLE" "$work/console.log"; exit 1
fi
height=$($py -c "import json,re,sys; d=json.loads(re.search(r'<pre id=\"layout\" hidden=\"\">(.*?)</pre>', open(sys.argv[1]).read()).group(1)); print(int(max(v[1]+v[3] for v in d.values()))+50)" "$work/dom.html")
timeout 120 "${browser[@]}" --window-size=1200,"$height" --screenshot="$work/shot.png" "file://$page" \
  >/dev/null 2>"$work/console-shot.log"
$py "$src/tests/dashboard_check.py" "$src" "$work/dom.html" "$work/shot.png"

# refusals: a malformed JSON and a foreign one, each named, exit code 2, nothing written
for case in malformed foreign; do
  mkdir -p "$work/$case"
  cp "$src"/bench/results/*.json "$work/$case/"
  if [ $case = malformed ]; then echo '{"context": ' >"$work/$case/bench_step-broken.json"; expected="not valid JSON"
  else echo '{"context": {"date": "2026-01-01"}, "benchmarks": []}' >"$work/$case/bench_step-other.json"; expected="not a dem2d benchmark run"; fi
  set +e
  message=$(cd "$src" && PYTHONPATH="$src/python" $py -m dem2d.dashboard --results "$work/$case" --out "$work/$case-out" 2>&1)
  code=$?
  set -e
  if [ $code -ne 2 ] || ! grep -q "$expected" <<<"$message" || [ -e "$work/$case-out/dashboard/index.html" ]; then
    echo "$case JSON: expected exit 2 with '$expected' and no page, got $code: $message"; exit 1
  fi
done
echo "dashboard: page loads clean, panels render, summary matches the JSON, bad JSON refused"
