#!/usr/bin/env python3
"""Tests of `modyn workspace`, run by ctest (tools/modyn/CMakeLists.txt).

  workspace_tests.py --modyn EXE --source DIR --work DIR CASE

CASE: workspace_2r (the planar 2R arm of tests/data/yaml/workspace_2r.yaml,
links 0.5 and 0.3 m: its area against the annulus 0.6 pi m^2, its bounding box
against the square of side 1.6 m, the same JSON on one and two threads, and the
files of --out: SVG with its axis labels and units, a PNG, a PLY whose cell
centres lie in the annulus), workspace_errors (bad input: a clear message and
exit status 1 or 2, nothing on stdout).
Only the Python standard library is used.
"""
import json
import math
import os
import xml.etree.ElementTree as ET

from clitest import check, run_case, run_modyn


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, ["workspace"] + args, expect_ok)


def arm():
    return os.path.join(ARGS.source, "tests/data/yaml/workspace_2r.yaml")


def case_2r():
    out_dir = os.path.join(ARGS.work, "ws2r")
    p = run([arm(), "--frame", "tip", "--samples", "200000", "--threads", "1", "--out", out_dir])
    j = json.loads(p.stdout)
    area = 0.6 * math.pi
    check(j["dimension"] == 2 and j["volume"] == 0.0, f"planar: {j['dimension']} {j['volume']}")
    check(abs(j["area"] - area) < 0.01 * area, f"area {j['area']} vs {area}")
    check(abs(j["area"] - area) <= j["uncertainty"], f"uncertainty {j['uncertainty']} covers the error")
    check(j["samples"] == 200000 and j["reached"] == 200000 and j["closure_failures"] == 0, "counts")
    for a in range(2):
        check(abs(j["bounding_box"]["min"][a] + 0.8) < 1e-3 and abs(j["bounding_box"]["max"][a] - 0.8) < 1e-3,
              f"box {j['bounding_box']}")
    check(abs(j["manipulability"]["max"] - 0.15) < 1e-3, f"manipulability {j['manipulability']}")
    two = json.loads(run([arm(), "--frame", "tip", "--samples", "200000", "--threads", "2"]).stdout)
    for key in ("area", "uncertainty", "bounding_box", "reached_cells", "manipulability"):
        check(two[key] == j[key], f"{key}: one thread {j[key]}, two {two[key]}")
    names = sorted(os.path.basename(f) for f in j["files"])
    check(names == ["workspace.png", "workspace.svg", "workspace_cells.ply"], f"files {names}")
    texts = [t.text for t in ET.parse(os.path.join(out_dir, "workspace.svg")).iter() if t.tag.endswith("text")]
    for label in ("x [m]", "y [m]", "manipulability"):
        check(label in texts, f"'{label}' in the SVG's texts {texts[:12]}")
    with open(os.path.join(out_dir, "workspace.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "a PNG file")
    with open(os.path.join(out_dir, "workspace_cells.ply")) as f:
        lines = f.read().splitlines()
    end = lines.index("end_header")
    cells = [list(map(float, line.split())) for line in lines[end + 1:]]
    check(len(cells) == j["reached_cells"], f"{len(cells)} cells in the PLY, {j['reached_cells']} reached")
    h = j["cell"]
    radii = [math.hypot(c[0], c[1]) for c in cells]
    check(min(radii) > 0.2 - h and max(radii) < 0.8 + h, f"cells in the annulus: {min(radii)} {max(radii)}")


def case_errors():
    for args, needle, status in [
        (["--frame", "nose"], "has no frame 'nose'", 1),
        (["--frame", "base"], "no joint moves frame 'base'", 1),
        (["--frame", "tip", "--samples", "0"], "--samples must be a positive", 1),
        (["--frame", "tip", "--resolution", "0"], "resolution", 2),
        (["--frame", "tip", "--threads", "-1"], "threads", 2),
    ]:
        p = run([arm()] + args, expect_ok=False)
        check(p.returncode == status, f"{args}: exit {p.returncode}, {p.stderr!r}")
        check(needle in p.stderr, f"{args}: '{needle}' not in {p.stderr!r}")
        check(p.stdout == "", f"{args}: wrote {p.stdout!r}")
    p = run(["no_such_model.yaml", "--frame", "tip"], expect_ok=False)
    check(p.returncode == 1 and "no_such_model.yaml" in p.stderr, f"missing model: {p.stderr!r}")


CASES = {"workspace_2r": case_2r, "workspace_errors": case_errors}

if __name__ == "__main__":
    run_case(CASES, ["--modyn", "--source", "--work"], globals())
