#!/usr/bin/env python3
"""Compare two builds of bench/modyn_bench benchmark by benchmark.

  bench_compare.py OLD_BENCH NEW_BENCH [--filter REGEX] [--rounds N] [--cpu K]

Each benchmark matching the filter runs alternately in the old and the new
binary, N rounds of each (--benchmark_min_time=0.2, pinned to CPU K with
taskset), and the table gives the fastest time of each and their ratio. The
alternation matters on a virtual machine: its speed drifts by up to 30 % over
minutes, so two whole runs one after the other compare the machine, not the
code. Each binary runs in its own source tree's directory (the benchmarks read
../shared relative to it): the parent of its build directory.

Typical use, against the main before a change:
  git worktree add /tmp/old <commit> && cmake -S /tmp/old -B /tmp/old/build -G Ninja \\
    -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/old/build --target modyn_bench
  scripts/bench_compare.py /tmp/old/build/bench/modyn_bench build/bench/modyn_bench
"""
import argparse
import csv
import io
import os
import re
import shutil
import subprocess
import sys


def source_dir(exe):
    # <source>/<build>/bench/modyn_bench -> <source>
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(exe))))


def run(exe, name, cpu):
    cmd = [exe, "--benchmark_filter=^" + re.escape(name) + "$", "--benchmark_min_time=0.2",
           "--benchmark_format=csv"]
    if cpu is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(cpu)] + cmd
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=source_dir(exe)).stdout
    for row in csv.reader(io.StringIO(out)):
        if row and row[0].strip('"') == name:
            return float(row[3])  # real_time, in the benchmark's unit (ns)
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--filter", default=r"/modyn_|Loops_")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--cpu", type=int, default=1)
    args = ap.parse_args()
    listing = subprocess.run([args.new, "--benchmark_list_tests"], capture_output=True, text=True,
                             cwd=source_dir(args.new)).stdout.splitlines()
    names = [n for n in listing if re.search(args.filter, n) and "/" in n]
    if not names:
        print(f"bench_compare: no benchmark matches {args.filter!r}", file=sys.stderr)
        return 2
    print(f"{'benchmark (fastest of ' + str(args.rounds) + ' alternating runs, ns)':60s} "
          f"{'old':>9s} {'new':>9s} {'new/old':>7s}")
    for name in names:
        old, new = [], []
        for _ in range(args.rounds):
            old.append(run(args.old, name, args.cpu))
            new.append(run(args.new, name, args.cpu))
        old = [t for t in old if t is not None]
        new = [t for t in new if t is not None]
        if not old or not new:
            print(f"{name:60s} {'(missing in one build)':>27s}")
            continue
        print(f"{name:60s} {min(old):9.1f} {min(new):9.1f} {min(new) / min(old):7.3f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
