#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Instructions per camera image of zopp's own per-image work in vision.backend=torch (the issue's
# list: decode, letterbox, detection selection, tracker step, mask upsampling; no network), from
# valgrind's callgrind: BM_PerImage20 runs per_image_step exactly 20 times (two detection
# frames) on Waymo's real 1920 x 1280 FRONT JPEG where ../shared/data has it. Unlike a time,
# the count does not move with the host's speed (it is exact up to the JPEG used, the compiler
# and the flags), so it is the figure to compare across machines, moments and commits.
#
#   bash bench/vision_instructions.sh [BUILD_DIR]     (default: build)
set -euo pipefail
build=${1:-build}
bench="$build/bin/vision_torch_bench"
[[ -x "$bench" ]] || { echo "error: $bench not built (cmake --build $build --target vision_torch_bench)" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "error: valgrind is not installed (scripts/setup.sh installs it)" >&2; exit 1; }
work=$(mktemp -d /tmp/zopp-vision-instructions.XXXXXX)
keep=${ZOPP_KEEP_CALLGRIND:-}  # a folder: keep callgrind.out there
trap '[[ -n "$keep" ]] && cp "$work/callgrind.out" "$keep/"; rm -rf "$work"' EXIT
valgrind --tool=callgrind --toggle-collect='*per_image_step*' \
    --callgrind-out-file="$work/callgrind.out" \
    "$bench" --benchmark_filter='^BM_PerImage20' >"$work/bench.log" 2>"$work/valgrind.log" ||
    { cat "$work/valgrind.log" >&2; exit 1; }
total=$(callgrind_annotate "$work/callgrind.out" | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
[[ -n "$total" ]] || { echo "error: no instruction total in callgrind's output" >&2; exit 1; }
label=$(grep -o 'Waymo FRONT\|synthetic' "$work/bench.log" | head -1 || true)
echo "per_image_step: $total instructions for 20 images, $((total / 20)) per image (${label:-camera JPEG})"
callgrind_annotate --inclusive=yes "$work/callgrind.out" 2>/dev/null |
    grep -E 'read_image8|fill_input|select_detections|step\(|render_instances' | head -8
