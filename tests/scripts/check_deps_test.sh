#!/usr/bin/env bash
# scripts/check_deps.sh must pass on a file from a package setup.sh installs, and fail, naming the
# package, on a file from an installed package that setup.sh does not list (valgrind: on the
# machine image, never a dependency of a -dev package we list).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
write_cache() {  # DIR ENTRY...
  local dir=$1; shift
  mkdir -p "$dir"
  printf 'CMAKE_HOME_DIRECTORY:INTERNAL=%s\n' "$repo" >"$dir/CMakeCache.txt"
  printf '%s\n' "$@" >>"$dir/CMakeCache.txt"
}
zlib=$(dpkg -L zlib1g-dev | grep -m1 '/libz\.so$')
write_cache "$work/listed" "ZLIB_LIBRARY_RELEASE:FILEPATH=$zlib" "zopp_SOURCE_DIR:STATIC=$repo"
bash "$repo/scripts/check_deps.sh" "$work/listed" >/dev/null
echo "ok: a file of listed zlib1g-dev passes"
if ! dpkg-query -W -f='${Status}' valgrind 2>/dev/null | grep -q 'ok installed'; then
  echo "skip: valgrind is not installed, so there is no unlisted package to try"
  exit 0
fi
write_cache "$work/unlisted" "VALGRIND_EXECUTABLE:FILEPATH=$(command -v valgrind)"
if out=$(bash "$repo/scripts/check_deps.sh" "$work/unlisted" 2>&1); then
  echo "FAIL: check_deps.sh accepted a file from valgrind, which setup.sh does not install" >&2
  exit 1
fi
grep -q 'from package valgrind' <<<"$out" || { echo "FAIL: no package named: $out" >&2; exit 1; }
echo "ok: a file of unlisted valgrind fails: $out" | head -1
