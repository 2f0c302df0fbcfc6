#!/usr/bin/env bash
# Fails when the build found a file that a fresh machine would not have: every file CMake
# resolved (the *_DIR, *_LIBRARY, *_INCLUDE_DIR, *_EXECUTABLE, ... entries of CMakeCache.txt) must
# belong to a Debian package that scripts/setup.sh installs, directly or as a dependency.
#
#   bash scripts/check_deps.sh [BUILD_DIR ...]      # default: build/
#
# Why: a package installed by hand on the CI machine makes a green CI that a new user's first
# command then breaks (the spdlog find_package of issue 15). .ci/run calls this after the build.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
BUILD_DIRS=("$@")
[[ ${#BUILD_DIRS[@]} -gt 0 ]] || BUILD_DIRS=(build)

# setup.sh's list: the lines between `PACKAGES=(` and `)`, comments dropped.
mapfile -t listed < <(sed -n '/^PACKAGES=(/,/^)/p' scripts/setup.sh | sed 's/#.*//' |
  tr -s ' \t' '\n' | grep -Ev '^(PACKAGES=\(|\)|)$')
[[ ${#listed[@]} -gt 0 ]] || { echo "check_deps: no PACKAGES list in scripts/setup.sh" >&2; exit 1; }

# Their closure: what apt installs with them (Depends and PreDepends, recursively).
closure_file=$(mktemp)
trap 'rm -f "$closure_file"' EXIT
apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
  --no-replaces --no-enhances "${listed[@]}" 2>/dev/null | grep -Ev '^ |<' | sed 's/:.*//' |
  sort -u >"$closure_file"
# The base system is on every machine (essential and required packages need no listing).
dpkg-query -W -f='${Package} ${Essential} ${Priority}\n' |
  awk '$2 == "yes" || $3 == "required" {print $1}' >>"$closure_file"
sort -u -o "$closure_file" "$closure_file"

# The package that owns PATH, trying the merged-/usr twin (/lib <-> /usr/lib) and the resolved
# symlink; prints nothing when no package owns it.
owners_of() {
  local path=$1 candidates=("$1")
  case "$path" in
    /usr/lib/* | /usr/bin/* | /usr/sbin/*) candidates+=("${path#/usr}") ;;
    /lib/* | /bin/* | /sbin/*) candidates+=("/usr${path}") ;;
  esac
  candidates+=("$(readlink -f "$path")")
  local candidate
  for candidate in "${candidates[@]}"; do
    local out
    if out=$(dpkg -S "$candidate" 2>/dev/null); then
      # "pkg1:amd64, pkg2: /path" -> one package per line
      sed 's/: \/.*//' <<<"$out" | tr ',' '\n' | sed 's/^ *//; s/:.*//' | sort -u
      return
    fi
  done
}

failures=0
for build in "${BUILD_DIRS[@]}"; do
  cache="$build/CMakeCache.txt"
  [[ -f "$cache" ]] || { echo "check_deps: $cache: not found (build first)" >&2; exit 1; }
  source_dir=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$cache")
  build_dir=$(cd "$build" && pwd)
  while IFS='=' read -r key path; do
    [[ -e "$path" ]] || continue
    case "$path" in "$source_dir" | "$source_dir"/* | "$build_dir" | "$build_dir"/*) continue ;; esac  # our own
    mapfile -t owners < <(owners_of "$path")
    if [[ ${#owners[@]} -eq 0 ]]; then
      echo "check_deps: ${key%%:*} = $path: no Debian package owns this file (installed by hand?)" >&2
      failures=$((failures + 1))
      continue
    fi
    ok=0
    for owner in "${owners[@]}"; do
      if grep -qx "$owner" "$closure_file"; then ok=1; break; fi
    done
    if [[ $ok -eq 0 ]]; then
      echo "check_deps: ${key%%:*} = $path: from package ${owners[*]}, which scripts/setup.sh" \
        "does not install (add it to PACKAGES)" >&2
      failures=$((failures + 1))
    fi
  done < <(grep -E '^[A-Za-z0-9_]+(_DIR|_LIBRARY|_LIBRARY_RELEASE|_LIBRARY_DEBUG|_INCLUDE_DIR|_EXECUTABLE|_PROGRAM):[A-Z]+=/' "$cache")
done
if [[ $failures -gt 0 ]]; then
  echo "check_deps: $failures file(s) the build uses come from packages setup.sh does not install" >&2
  exit 1
fi
echo "check_deps: every file the build resolved comes from a package setup.sh installs (${#listed[@]} listed)"
