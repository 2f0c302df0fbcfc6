#!/usr/bin/python3
"""Room sizes of src/ (issue 16's standard): files over 400 lines, the median file's code lines,
and, with --functions, every function over 80 lines (clang-tidy's readability-function-size on
the build's compile_commands.json; slow: a minute or more per 20 files on 2 cores).

  scripts/check_sizes.py [--functions BUILD_DIR] [--max-file 400] [--max-median 80] [--max-function 80]

Code lines are the lines that are neither blank nor comment-only. Exit status 1 when a limit is
exceeded, so the script can gate once the tree meets it."""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sources():
    for base, _, files in os.walk(os.path.join(ROOT, 'src')):
        for f in sorted(files):
            if f.endswith(('.cpp', '.hpp')):
                yield os.path.join(base, f)


def code_lines(path):
    n = 0
    in_block = False
    for line in open(path, encoding='utf-8', errors='replace'):
        s = line.strip()
        if in_block:
            if '*/' in s:
                in_block = False
            continue
        if not s or s.startswith('//'):
            continue
        if s.startswith('/*'):
            in_block = '*/' not in s
            continue
        n += 1
    return n


def long_functions(build, files, limit):
    db = {os.path.realpath(e['file']) for e in json.load(open(os.path.join(build, 'compile_commands.json')))}
    cpps = [f for f in files if f.endswith('.cpp') and os.path.realpath(f) in db]
    pattern = re.compile(r"^(.*):(\d+):\d+: warning: function '([^']+)' exceeds")
    size = re.compile(r'note: (\d+) lines including')

    def one(path):
        cfg = '{CheckOptions: [{key: readability-function-size.LineThreshold, value: %d}]}' % limit
        out = subprocess.run(['clang-tidy', '-p', build, '--quiet', '-checks=-*,readability-function-size',
                              '-config=' + cfg, path], capture_output=True, text=True).stdout
        found, last = [], None
        for line in out.splitlines():
            m = pattern.match(line)
            if m and os.path.realpath(m.group(1)) == os.path.realpath(path):
                last = [os.path.relpath(m.group(1), ROOT), int(m.group(2)), m.group(3), 0]
                found.append(last)
            m = size.search(line)
            if m and last is not None and last[3] == 0:
                last[3] = int(m.group(1))
        return found

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        return [f for found in pool.map(one, cpps) for f in found]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--functions', metavar='BUILD_DIR')
    ap.add_argument('--max-file', type=int, default=400)
    ap.add_argument('--max-median', type=int, default=80)
    ap.add_argument('--max-function', type=int, default=80)
    args = ap.parse_args()
    files = list(sources())
    lines = {f: sum(1 for _ in open(f, encoding='utf-8', errors='replace')) for f in files}
    code = [code_lines(f) for f in files]
    big = sorted(((n, f) for f, n in lines.items() if n > args.max_file), reverse=True)
    median = statistics.median(code)
    failed = False
    print(f'{len(files)} files in src/, median {median:g} code lines (limit {args.max_median})')
    failed |= median > args.max_median
    print(f'{len(big)} files over {args.max_file} lines')
    for n, f in big:
        print(f'  {n:5d}  {os.path.relpath(f, ROOT)}')
    failed |= bool(big)
    if args.functions:
        funcs = sorted(long_functions(args.functions, files, args.max_function), key=lambda x: -x[3])
        print(f'{len(funcs)} functions over {args.max_function} lines')
        for path, line, name, n in funcs:
            print(f'  {n:5d}  {path}:{line}  {name}')
        failed |= bool(funcs)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
