#!/usr/bin/env bash
# Byte-identity of the demo's run artefacts: runs `zopp demo` into a fresh folder and compares the
# sha256 of every file it wrote (drive, run, report) with a saved list. For refactors and speed
# work that must change no output; a change that is meant to change outputs records a new list.
#
#   bash scripts/check_outputs.sh record LIST [options]   # run the demo, save the checksums
#   bash scripts/check_outputs.sh check LIST [options]    # run the demo, compare (exit 1 if not)
#   bash scripts/check_outputs.sh print [options]         # run the demo, print the checksums
# options:
#   --zopp BIN        the binary (default build/bin/zopp)
#   --frames N        frames of the drive (default: the scenario's, 50 for the default)
#   --scenario S      a built-in scenario or a YAML file (default: default)
#   --reuse DIR       checksum an existing demo folder instead of running the demo
#   --keep DIR        run into DIR and keep it (default: a temporary folder, removed after)
#
# Two files carry what legitimately differs between two identical runs, and are compared without
# it: run/run.json without the stages' "seconds" and "frame_seconds" and the sequence's absolute
# "path", and report/index.html without the seconds column of its stage table and the per-frame
# timing chart. Every other file is compared
# byte for byte.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[[ $# -ge 1 ]] || usage
mode="$1"; shift
list=""
case "$mode" in
  record|check) [[ $# -ge 1 ]] || usage; list="$1"; shift ;;
  print) ;;
  *) usage ;;
esac
zopp="build/bin/zopp"; frames=""; scenario=""; reuse=""; keep=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --zopp) zopp="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --reuse) reuse="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    *) echo "check_outputs: unknown option '$1'" >&2; usage ;;
  esac
done
for tool in jq sha256sum; do
  command -v "$tool" >/dev/null || { echo "check_outputs: needs $tool" >&2; exit 2; }
done

if [[ -n "$reuse" ]]; then
  out="$reuse"
  [[ -d "$out/run" ]] || { echo "check_outputs: $out: no demo folder (no run/)" >&2; exit 2; }
else
  [[ -x "$zopp" ]] || { echo "check_outputs: $zopp: no such binary (build first)" >&2; exit 2; }
  if [[ -n "$keep" ]]; then
    out="$keep"
    [[ ! -e "$out" ]] || { echo "check_outputs: $out exists: give a new folder" >&2; exit 2; }
  else
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    out="$tmp/demo"
  fi
  args=(demo --out "$out")
  [[ -n "$frames" ]] && args+=(--frames "$frames")
  [[ -n "$scenario" ]] && args+=(--scenario "$scenario")
  "$zopp" "${args[@]}" >"$out.log" 2>&1 || {
    echo "check_outputs: zopp demo failed:" >&2; tail -n 20 "$out.log" >&2; exit 1; }
fi

# One line per file, sorted by path: "sha256  path".
checksums() {
  (cd "$out" && find . -type f -printf '%P\n' | LC_ALL=C sort) | while IFS= read -r path; do
    case "$path" in
      run/run.json)
        sum=$(jq -S 'del(.. | .seconds?) | del(.. | .frame_seconds?) | del(.sequence.path)' \
                "$out/$path" | sha256sum) ;;
      report/index.html)
        # The per-frame timing chart is measured time too: it goes with the seconds column.
        sum=$(sed -E 's#(<tr><td>[a-z_]+</td><td>)[0-9.e+-]+(</td>)#\1-\2#g' "$out/$path" |
              perl -0pe 's#<svg(?:(?!</svg>).)*?seconds per frame, per stage.*?</svg>##gs' |
              sha256sum) ;;
      *) sum=$(sha256sum <"$out/$path") ;;
    esac
    echo "${sum%% *}  $path"
  done
}

current=$(checksums)
case "$mode" in
  print) echo "$current" ;;
  record)
    echo "$current" >"$list"
    echo "check_outputs: $(wc -l <"$list") checksums recorded in $list" ;;
  check)
    [[ -f "$list" ]] || { echo "check_outputs: $list: no such list" >&2; exit 2; }
    if diff <(cat "$list") <(echo "$current") >"${TMPDIR:-/tmp}/check_outputs.$$.diff"; then
      echo "check_outputs: all $(wc -l <"$list") files byte-identical to $list"
      rm -f "${TMPDIR:-/tmp}/check_outputs.$$.diff"
    else
      echo "check_outputs: the outputs differ from $list (< saved, > now):" >&2
      grep '^[<>]' "${TMPDIR:-/tmp}/check_outputs.$$.diff" | head -n 40 >&2
      rm -f "${TMPDIR:-/tmp}/check_outputs.$$.diff"
      echo "check_outputs: if the change is meant to change outputs, record a new list:" >&2
      echo "  bash scripts/check_outputs.sh record $list (same options)" >&2
      exit 1
    fi ;;
esac
