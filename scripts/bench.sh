#!/usr/bin/env bash
# Runs every Google Benchmark of zopp with 5 repetitions and prints the medians, the figures
# docs/benchmarks.md quotes. Build first (bash scripts/setup.sh). Heavy: a few minutes, and
# eval_run_bench writes a 1.1 GB fixture under /tmp once.
#   bash scripts/bench.sh [FILTER]     e.g. bash scripts/bench.sh BM_Detection
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
BIN="${ZOPP_BUILD_DIR:-build}/bin"
FILTER="${1:-.}"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for bench in "$BIN"/*_bench; do
  echo "== $(basename "$bench")"
  "$bench" --benchmark_filter="$FILTER" --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true 2>/dev/null | grep '_median' || true
done
