"""Shared helpers of the modyn CLI test scripts (cli_tests.py, ik_tests.py, modular_tests.py)."""
import subprocess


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
