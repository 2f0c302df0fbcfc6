#!/usr/bin/env bash
# scripts/check_deps.sh must pass on a file from a package setup.sh installs, and fail, naming the
# package, on a file from an installed package that setup.sh does not list (the first of strace,
# gdb, hyperfine that is installed and unlisted: tools on the machine image, never a dependency
# of a -dev package we list; valgrind was the example until setup.sh listed it).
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
pkg=""
for candidate in strace gdb hyperfine; do
  if dpkg-query -W -f='${Status}' "$candidate" 2>/dev/null | grep -q 'ok installed' &&
    ! grep -Eq "^[^#]*[[:space:]]$candidate([[:space:]]|$)" "$repo/scripts/setup.sh"; then
    pkg=$candidate
    break
  fi
done
if [[ -z "$pkg" ]]; then
  echo "skip: none of strace, gdb, hyperfine is installed and unlisted: no unlisted package to try"
  exit 0
fi
write_cache "$work/unlisted" "UNLISTED_EXECUTABLE:FILEPATH=$(command -v "$pkg")"
if out=$(bash "$repo/scripts/check_deps.sh" "$work/unlisted" 2>&1); then
  echo "FAIL: check_deps.sh accepted a file from $pkg, which setup.sh does not install" >&2
  exit 1
fi
grep -q "from package $pkg" <<<"$out" || { echo "FAIL: no package named: $out" >&2; exit 1; }
echo "ok: a file of unlisted $pkg fails: $out" | head -1
