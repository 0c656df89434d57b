#!/usr/bin/env python3
"""Tests of `modyn singularity`, run by ctest (tools/modyn/CMakeLists.txt).

  singularity_tests.py --modyn EXE --source DIR --work DIR CASE

CASE: singularity_2r (the planar 2R arm of tests/data/yaml/planar_2r.yaml
against the closed form of its position Jacobian, written here: singular
values, manipulability l1 l2 |sin q2|, the singular set q2 = 0, +-pi with the
lost direction along the arm; --q, --states in a permuted joint order, and the
--map CSV and its singular points), singularity_delta (the Delta: none at
home; a map over two motors inside their limits, where it closes everywhere
and holds no type II; the edge of closure beyond them, found here by
bisection on the exit status, reported as type II),
singularity_errors (bad input: a clear message and exit status 1 or 2).
Only the Python standard library is used.
"""
import csv
import json
import math
import os
import xml.etree.ElementTree as ET

from clitest import check, run_case, run_modyn

L1, L2 = 0.7, 0.4


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, ["singularity"] + args, expect_ok)


def write(name, content):
    os.makedirs(ARGS.work, exist_ok=True)
    path = os.path.join(ARGS.work, name)
    with open(path, "w") as f:
        f.write(content if isinstance(content, str) else json.dumps(content))
    return path


def model(rel):
    return os.path.join(ARGS.source, rel)


def closed_form_2r(q1, q2):
    """Singular values of the 2R arm's 2x2 position Jacobian, descending."""
    s1, c1, s12, c12 = math.sin(q1), math.cos(q1), math.sin(q1 + q2), math.cos(q1 + q2)
    a, b, c, d = -L1 * s1 - L2 * s12, -L2 * s12, L1 * c1 + L2 * c12, L2 * c12
    t, det = a * a + b * b + c * c + d * d, a * d - b * c
    root = math.sqrt(max(0.0, t * t - 4 * det * det))
    return math.sqrt((t + root) / 2), math.sqrt(max(0.0, (t - root) / 2))


def case_2r():
    arm = model("tests/data/yaml/planar_2r.yaml")
    for q1, q2 in [(0.3, 1.0), (-1.2, 2.5), (2.0, -0.4)]:
        out = json.loads(run([arm, "--frame", "tip", "--space", "position", "--q", f"{q1},{q2}"]).stdout)
        s = out["states"][0]
        ref = closed_form_2r(q1, q2)
        check(out["generic_rank"] == 2 and out["task_dimension"] == 2 and out["signed_serial_distance"],
              f"rank, dimension, sign: {out}")
        check(all(abs(x - y) < 1e-9 for x, y in zip(s["singular_values"], ref)), f"{s} vs {ref}")
        check(abs(s["manipulability"] - L1 * L2 * abs(math.sin(q2))) < 1e-12, "manipulability")
        check(abs(s["condition"] - ref[0] / ref[1]) < 1e-6 * ref[0] / ref[1], "condition")
        check(s["type"] == "none" and s["lost_directions"] == [] and s["null_motions"] == [], f"{s}")
    # Stretched: singular, condition null, the lost direction radial.
    out = json.loads(run([arm, "--frame", "tip", "--space", "position", "--q", "0.6,0"]).stdout)
    s = out["states"][0]
    check(s["type"] == "serial" and s["condition"] is None, f"stretched: {s}")
    u = s["lost_directions"][0]
    check(abs(abs(u[0] * math.cos(0.6) + u[1] * math.sin(0.6)) - 1) < 1e-12, f"radial: {u}")
    # A states file in the permuted order: null motions in the file's order.
    states = write("states_2r.json", {"joint_names": ["j2", "j1"], "states": [{"q": [math.pi, 0.6]}, {"q": [1.0, 0.3]}]})
    out = json.loads(run([arm, "--frame", "tip", "--space", "position", "--states", states, "--pretty"]).stdout)
    check(out["joint_names"] == ["j2", "j1"], f"joint order {out['joint_names']}")
    s0, s1 = out["states"]
    check(s0["type"] == "serial" and s1["type"] == "none", f"types {s0['type']} {s1['type']}")
    n = s0["null_motions"][0]  # [w2, w1]: l2 w1 + (l1 - l2) w2 ... along the tangent
    ref = [L1 - L2, L2]
    norm = math.hypot(*ref)
    check(abs(abs((n[0] * ref[0] + n[1] * ref[1]) / norm) - 1) < 1e-12, f"folded null motion {n}")
    # The map: N x N rows; the sign of the serial distance follows sin q2;
    # the singular points lie on q2 = 0, +-pi.
    out_dir = os.path.join(ARGS.work, "map_2r")
    out = json.loads(run([arm, "--frame", "tip", "--space", "position", "--map", "j1,j2", "--grid", "12",
                          "--out", out_dir]).stdout)
    mp = out["map"]
    check(mp["j1"] == "j1" and mp["j2"] == "j2" and mp["grid"] == 12, f"map head {mp}")
    with open(os.path.join(out_dir, "singularity_map.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == 144, f"{len(rows)} rows")
    check(set(rows[0].keys()) == {"j1", "j2", "serial_distance", "parallel_distance", "closes"}, f"{rows[0].keys()}")
    signs = set()
    for r in rows:
        q1, q2, sd = float(r["j1"]), float(r["j2"]), float(r["serial_distance"])
        check(-math.pi - 1e-9 <= q1 <= math.pi + 1e-9 and r["closes"] == "1", f"row {r}")
        ref = closed_form_2r(q1, q2)
        check(abs(abs(sd) - ref[1] / ref[0]) < 1e-9, f"row {r}: {ref}")
        if abs(math.sin(q2)) > 1e-3:
            signs.add((sd > 0) == (math.sin(q2) > 0))
    check(len(signs) == 1, "the serial distance's sign follows sin q2")
    pts = mp["singular_points"]
    check(len(pts) >= 12, f"{len(pts)} singular points")
    for p in pts:
        off = abs(p["j2"] - math.pi * round(p["j2"] / math.pi))
        check(off < 1e-9 and p["type"] == "serial", f"point {p}")
    # The picture: the grid as cells coloured by the serial distance, with
    # its axes (the joints, rad), the colour bar and a marker per point.
    names = sorted(os.path.basename(f) for f in mp["files"])
    check(names == ["singularity_map.png", "singularity_map.svg"], f"files {names}")
    svg = ET.parse(os.path.join(out_dir, "singularity_map.svg")).getroot()
    texts = [t.text for t in svg.iter() if t.tag.endswith("text")]
    for label in ("j1 [rad]", "j2 [rad]"):
        check(label in texts, f"'{label}' in the SVG's texts {texts[:12]}")
    check(any(t and t.startswith("serial distance") for t in texts), "the colour bar's label")
    check(texts.count("serial") >= len(pts), f"{texts.count('serial')} markers labelled for {len(pts)} points")
    with open(os.path.join(out_dir, "singularity_map.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "a PNG file")


def case_delta():
    delta = model("models/delta.yaml")
    out = json.loads(run([delta, "--frame", "platform", "--q", "0.3,0.3,0.3"]).stdout)
    s = out["states"][0]
    # Far from tolerance (1e-6); small in itself, as the parallelograms hold
    # the platform's turns through 0.08 m levers over 0.8 m rods.
    check(s["type"] == "none" and abs(s["parallel_distance"]) > 0.01, f"home {s}")
    check(len(s["singular_values"]) == 3, f"{s['singular_values']}")
    # The map over the motors' limit box: it lies inside the actuated domain
    # (every point closes) and holds no type II (one sign of the distance).
    out_dir = os.path.join(ARGS.work, "map_delta")
    out = json.loads(run([delta, "--frame", "platform", "--q", "0.3,0.3,0.3", "--map", "motor1,motor2",
                          "--grid", "8", "--out", out_dir]).stdout)
    check(out["map"]["range_j1"] == [-1.2, 1.6], f"the motor limits: {out['map']['range_j1']}")
    with open(os.path.join(out_dir, "singularity_map.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == 64 and all(r["closes"] == "1" for r in rows), "every map point closes")
    signs = {float(r["parallel_distance"]) > 0 for r in rows}
    check(len(signs) == 1, "no sign change of the parallel distance inside the limits")
    check(all(p["type"] != "parallel" for p in out["map"]["singular_points"]), "no type II inside")
    # Beyond the limits: the edge of closure on the way from home to
    # (-2.5, 1.5, 1.5), bisected here by the exit status, is a type II.
    qa, qb = [0.3, 0.3, 0.3], [-2.5, 1.5, 1.5]
    lo, hi = 0.0, 1.0
    at = lambda t: ",".join(repr(a + t * (b - a)) for a, b in zip(qa, qb))
    check(run([delta, "--frame", "platform", "--q", at(hi)], expect_ok=False).returncode == 1, "beyond closes")
    for _ in range(34):
        mid = 0.5 * (lo + hi)
        if run([delta, "--frame", "platform", "--q", at(mid)], expect_ok=False).returncode == 0:
            lo = mid
        else:
            hi = mid
    s = json.loads(run([delta, "--frame", "platform", "--q", at(lo)]).stdout)["states"][0]
    check(s["type"] == "parallel" and abs(s["parallel_distance"]) < 1e-6, f"edge: {s}")
    check(s["singular_values"] == [] and s["condition"] is None and s["manipulability"] == 0.0, f"edge: {s}")
    check(s["null_motion_coordinates"] == "dependent" and len(s["null_motions"]) == 1, f"edge: {s}")
    for k in ("serial_distance", "parallel_distance", "manipulability"):
        check(math.isfinite(s[k]), f"{k} finite")


def case_errors():
    arm = model("tests/data/yaml/planar_2r.yaml")
    cases = [
        (["--frame", "nose", "--q", "0,0"], "has no frame 'nose'"),
        (["--frame", "tip"], "give exactly one of --q and --states"),
        (["--frame", "tip", "--q", "0,0,0"], "--q needs 2"),
        (["--frame", "tip", "--q", "0,x"], "'x' is not a number"),
        (["--frame", "tip", "--q", "0,0", "--space", "joint"], "--space must be"),
        (["--frame", "base", "--q", "0,0"], "no independent joint moves it"),
        (["--frame", "tip", "--q", "0,0", "--tolerance", "0"], "tolerance"),
        (["--frame", "tip", "--q", "0,0", "--map", "j1,j2"], "give --out DIR"),
        (["--frame", "tip", "--q", "0,0", "--map", "j1", "--out", ARGS.work], "two different joint names"),
        (["--frame", "tip", "--q", "0,0", "--map", "j1,elbow", "--out", ARGS.work], "elbow"),
        (["--frame", "tip", "--q", "0,0", "--map", "j1,j2", "--grid", "1", "--out", ARGS.work], "--grid"),
        (["--frame", "tip", "--states", os.path.join(ARGS.work, "missing.json")], "states file"),
    ]
    for args, needle in cases:
        p = run([arm] + args, expect_ok=False)
        check(p.returncode == 1, f"{args}: exit {p.returncode}")
        check(needle in p.stderr, f"{args}: '{needle}' not in {p.stderr!r}")
        check(p.stdout == "", f"{args}: wrote {p.stdout!r}")
    # A Delta state where the loops cannot close names the state.
    states = write("delta_open.json", {"states": [{"q": [0.3, 0.3, 0.3]}, {"q": [-2.5, 1.5, 1.5]}]})
    p = run([model("models/delta.yaml"), "--frame", "platform", "--states", states], expect_ok=False)
    check(p.returncode == 1 and "state 1" in p.stderr, f"open loop: {p.returncode} {p.stderr!r}")


CASES = {"singularity_2r": case_2r, "singularity_delta": case_delta, "singularity_errors": case_errors}

if __name__ == "__main__":
    run_case(CASES, ["--modyn", "--source", "--work"], globals())
