#!/usr/bin/python3
"""Sorts ThreadSanitizer reports (TSan log files) by what the two racing accesses touch.

    /usr/bin/python3 scripts/tsan_report.py build-tsan/tsan-logs/*

Debian's libtbb.so is not instrumented, so TSan cannot see a task pass from one thread to
another; docs/reliability.md explains the kinds:
  tbb         both accesses' top frames (std:: wrappers skipped) are oneTBB's own code
  fork/join   one access is outside every TBB task (its stack has no oneTBB frame): the thread
              that called parallel_for, before it or after it returned
  one stack   TSan kept only one of the two stacks; listed by the one kept
  zopp        both accesses inside TBB tasks, on zopp's data: each one is listed, to be read
"""
import collections
import re
import sys


def is_tbb(frame):
    return "oneapi/tbb" in frame or "libtbb" in frame


def owner(stack):
    """The first frame that is not libstdc++'s (std::atomic, std::vector): whose data it is."""
    for frame in stack:
        if "/usr/include/c++/" not in frame:
            return frame
    return stack[0]


def access_stacks(report):
    """The frames of each access (Write / Read / Previous ... / Atomic) of one report."""
    stacks, current = [], None
    for line in report.split("\n"):
        if line.startswith(("  Write", "  Read", "  Previous", "  Atomic")):
            current = []
            stacks.append(current)
        elif line.startswith("  ") and not line.startswith("    "):
            current = None
        elif current is not None and line.strip().startswith("#"):
            current.append(re.sub(r" \(\S+\+0x[0-9a-f]+\)$", "", line.strip().split(" ", 1)[1]))
    return stacks


def kind_of(stacks):
    known = [s for s in stacks if s]
    if len(known) < 2:
        return "one stack", (owner(known[0]) if known else "(none)")
    if all(is_tbb(owner(s)) for s in known):
        return "tbb", None
    if any(not any(is_tbb(f) for f in s) for s in known):
        return "fork/join", " || ".join(owner(s) for s in known)
    return "zopp", " || ".join(owner(s) for s in known)


def main(paths):
    for path in paths:
        reports = open(path, errors="replace").read().split("WARNING: ThreadSanitizer: ")[1:]
        kinds = collections.Counter()
        sites = collections.Counter()
        for report in reports:
            kind, site = kind_of(access_stacks(report))
            kinds[kind] += 1
            if site and kind != "fork/join":
                sites["%s: %s" % (kind, site[:200])] += 1
        print("%s: %d reports: %s" % (path, len(reports), dict(kinds)))
        for site, n in sites.most_common():
            print("  %4d  %s" % (n, site))


if __name__ == "__main__":
    main(sys.argv[1:])
