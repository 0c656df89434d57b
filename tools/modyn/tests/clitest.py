"""Shared helpers of the modyn CLI test scripts."""
import argparse
import os
import subprocess
import sys


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def run_modyn(exe, args, expect_ok=True):
    """Run `exe args`; fail if it was killed, or (expect_ok) if it exited non-zero."""
    p = subprocess.run([exe] + args, capture_output=True, text=True, timeout=300)
    check(p.returncode >= 0, f"modyn {' '.join(args)} was killed by signal {-p.returncode}\n{p.stderr}")
    if expect_ok:
        check(p.returncode == 0, f"modyn {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
    return p


def run_case(cases, options, scope):
    """A test script's __main__: parse the required `options` (--modyn, --work, ...) and
    the case name, set scope["ARGS"] for the cases, create --work, and run the case;
    exit 1 with "FAIL case: why" when it fails."""
    parser = argparse.ArgumentParser()
    for o in options:
        parser.add_argument(o, required=True)
    parser.add_argument("case", choices=sorted(cases))
    args = parser.parse_args()
    scope["ARGS"] = args
    os.makedirs(args.work, exist_ok=True)
    try:
        cases[args.case]()
    except Failure as e:
        print(f"FAIL {args.case}: {e}", file=sys.stderr)
        sys.exit(1)
    print(f"{args.case}: passed")
