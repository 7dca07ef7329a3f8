#!/usr/bin/env bash
# Browser test of the built manual (label browser): opens its index and the profile-key reference in
# headless Chromium from the file system and fails on any console message (a missing stylesheet or
# script, a JavaScript error), or when the page's DOM lacks what it must show (the manual's title;
# the reference's first key).
# Usage: tests/manual_browser.sh HTML_DIR SCRATCH_DIR
set -euo pipefail
html=$(cd "$1" && pwd)
work="$2"
rm -rf "$work"
mkdir -p "$work"
browser=(chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --enable-logging=stderr --v=0)
check() {  # page, text its DOM must hold
  local page="$html/$1" name
  name=$(basename "$1" .html)
  [ -s "$page" ] || { echo "manual_browser: no page $page (build the manual first)"; exit 1; }
  timeout 120 "${browser[@]}" --dump-dom "file://$page" >"$work/$name.dom.html" 2>"$work/$name.console.log"
  if grep -q ":CONSOLE" "$work/$name.console.log"; then
    echo "console messages while loading $1:"; grep ":CONSOLE" "$work/$name.console.log"; exit 1
  fi
  grep -q -- "$2" "$work/$name.dom.html" || { echo "manual_browser: $1 does not show '$2'"; exit 1; }
  # every stylesheet and script the page names is there (file:// fails quietly for some)
  grep -o '\(href\|src\)="[^"#?]*\.\(css\|js\)' "$page" | sed 's/.*="//' | while read -r asset; do
    [ -s "$(dirname "$page")/$asset" ] || { echo "manual_browser: $1 names $asset, which is missing"; exit 1; }
  done
}
check index.html "dem2d manual"
check reference/generated/profile.html "scene.type"
echo "manual: index and profile reference load with no console message, their assets present"
