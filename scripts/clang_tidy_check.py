#!/usr/bin/env python3
"""Run clang-tidy (the repository's .clang-tidy) on translation units and fail
on findings that are not in the recorded baseline.

  clang_tidy_check.py -p BUILD_DIR [-j N] [--baseline FILE] [--write-baseline] FILE...

A finding is keyed by its file (relative to the repository), its message and its
check name, without the line number, so that edits elsewhere in a file do not
turn old findings into new ones; a header's finding reached from several
translation units counts once per line. A key found more often than the
baseline records is new. --write-baseline records the findings of this run
instead (run it on every file: scripts/check_style.sh --write-tidy-baseline).
"""
import argparse
import collections
import concurrent.futures
import os
import re
import subprocess
import sys

FINDING = re.compile(r"^(?P<path>/[^:]+):(?P<line>\d+):(?P<col>\d+): (?:warning|error): "
                     r"(?P<message>.*) \[(?P<check>[^\]]+)\]$")


def run_one(build, path):
    proc = subprocess.run(["clang-tidy", "-p", build, "--quiet", path],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return path, proc.returncode, proc.stdout


def write_baseline(path, located, done, total):
    counts = collections.Counter((k[0], k[3], k[4]) for k in located)
    with open(path, "w") as f:
        f.write("# clang-tidy findings accepted for now: count<TAB>file<TAB>check<TAB>message\n"
                "# (scripts/check_style.sh fails on any finding not counted here)\n"
                f"# from {done} of {total} translation units\n")
        for (rel, message, check), n in sorted(counts.items()):
            f.write(f"{n}\t{rel}\t{check}\t{message}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-p", dest="build", required=True, help="directory with compile_commands.json")
    ap.add_argument("-j", dest="jobs", type=int, default=2)
    ap.add_argument("--baseline", default=os.path.join(os.path.dirname(__file__),
                                                       "clang-tidy-baseline.txt"))
    ap.add_argument("--write-baseline", action="store_true")
    ap.add_argument("files", nargs="*")
    args = ap.parse_args()
    root = os.path.realpath(os.path.join(os.path.dirname(__file__), ".."))

    located = {}  # (path, line, col, message, check) -> full text, deduplicated across units
    failed = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for done, (path, rc, out) in enumerate(pool.map(lambda f: run_one(args.build, f), args.files)):
            lines = out.splitlines()
            for i, line in enumerate(lines):
                m = FINDING.match(line)
                if not m:
                    continue
                rel = os.path.relpath(os.path.realpath(m["path"]), root)
                key = (rel, m["line"], m["col"], m["message"], m["check"])
                located.setdefault(key, "\n".join(lines[i:i + 3]))
            if rc != 0 and not any(FINDING.match(l) for l in lines):
                failed.append((path, out))
            if args.write_baseline:  # after each unit: an interrupted run still leaves its part
                write_baseline(args.baseline, located, done + 1, len(args.files))
    for path, out in failed:  # clang-tidy itself failed (e.g. a compile error)
        print(f"clang-tidy failed on {path}:\n{out}", file=sys.stderr)

    counts = collections.Counter((k[0], k[3], k[4]) for k in located)
    if args.write_baseline:
        print(f"clang-tidy: {sum(counts.values())} findings written to {args.baseline}")
        return 1 if failed else 0

    baseline = collections.Counter()
    if os.path.exists(args.baseline):
        with open(args.baseline) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                n, rel, check, message = line.rstrip("\n").split("\t", 3)
                baseline[(rel, message, check)] = int(n)
    new = {key for key, n in counts.items() if n > baseline[key]}
    for key in sorted(located):
        if (key[0], key[3], key[4]) in new:
            print(located[key])
    known = sum(min(n, baseline[k]) for k, n in counts.items())
    print(f"clang-tidy: {len(args.files)} files, {sum(counts.values())} findings, {known} of them "
          f"in the baseline, {sum(counts[k] - baseline[k] for k in new)} new")
    return 1 if new or failed else 0


if __name__ == "__main__":
    sys.exit(main())
