#!/usr/bin/env bash
# scripts/view_open_time.sh FILE.html [RUNS]: the page's own open time of a zopp view file
# (performance.now() when the first frame is drawn, #zopp-status data-open-ms; and when the
# parser has reached the last frame's blocks, data-parsed-ms) in headless chromium, per run
# (docs/viewer.md). Needs Debian's chromium.
f=$(readlink -f "$1"); runs=${2:-3}
for i in $(seq "$runs"); do
  p=$(mktemp -d)
  start=$(date +%s.%N)
  out=$(timeout 300 chromium --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader \
    --disable-background-networking --disable-component-update --disable-sync --no-first-run \
    --user-data-dir=$p --window-size=1280,800 --dump-dom "file://$f" 2>/dev/null |
    grep -o '<div id="zopp-status"[^>]*>')
  end=$(date +%s.%N)
  echo "open_ms=$(echo "$out" | grep -o 'data-open-ms="[0-9]*"' | grep -o '[0-9]*') parsed_ms=$(echo "$out" | grep -o 'data-parsed-ms="[0-9]*"' | grep -o '[0-9]*') errors=$(echo "$out" | grep -o 'data-errors="[0-9]*"') chromium_wall_s=$(echo "$end - $start" | bc)"
  rm -rf "$p"
done
