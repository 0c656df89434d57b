#!/usr/bin/env python3
"""Tests of `modyn ik`, run by ctest (tools/modyn/CMakeLists.txt).

  ik_tests.py --modyn EXE --shared DIR --work DIR CASE

CASE: ik_delta (position targets of the Delta, against a closed form
written here), ik_stewart (poses of the Stewart platform: forward and inverse
kinematics against the leg-length closed form written here), ik_three_rrr
(planar pose targets of the 3-RRR, against a closed form written here; `modyn
compute` of its platform the same way), ik_palletizer (a closed-loop model:
flange poses and positions of
random configurations from `modyn compute`, solved and re-checked through
`modyn compute`), ik_ur5, ik_panda (targets are forward-kinematics poses of random
configurations within the URDF limits, plus an unreachable one; every reported
success is re-checked here: 1e-5 m, 1e-4 rad, within the limits; failures
carry a reason; no NaN anywhere), ik_errors (bad input gives a clear message
and a non-zero exit). The forward kinematics used here is this script's own
(URDF origins and axes, plain Python), independent of modyn.
"""
import argparse
import json
import math
import os
import random
import sys
import xml.etree.ElementTree as ET

from clitest import Failure, check, run_modyn


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, args, expect_ok)


def write(name, content):
    os.makedirs(ARGS.work, exist_ok=True)
    path = os.path.join(ARGS.work, name)
    with open(path, "w") as f:
        f.write(content if isinstance(content, str) else json.dumps(content))
    return path


def urdf(robot):
    return os.path.join(ARGS.shared, "robots", robot + ".urdf")


def joints(robot):
    """URDF joints by child link: (name, type, parent, xyz, rpy, axis, lower, upper)."""
    out = {}
    for j in ET.parse(urdf(robot)).getroot().iter("joint"):
        o = j.find("origin")
        xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
        rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
        a = j.find("axis")
        axis = [float(v) for v in (a.get("xyz") if a is not None else "1 0 0").split()]
        lim = j.find("limit")
        lo, hi = (-math.inf, math.inf)
        if j.get("type") in ("revolute", "prismatic"):
            lo, hi = float(lim.get("lower")), float(lim.get("upper"))
        out[j.find("child").get("link")] = (j.get("name"), j.get("type"), j.find("parent").get("link"),
                                            xyz, rpy, axis, lo, hi)
    return out


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def transform(R, p):
    return [R[0] + [p[0]], R[1] + [p[1]], R[2] + [p[2]], [0.0, 0.0, 0.0, 1.0]]


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def axis_rotation(a, t):
    n = math.sqrt(sum(x * x for x in a))
    x, y, z = (v / n for v in a)
    c, s, C = math.cos(t), math.sin(t), 1 - math.cos(t)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def chain(robot, tip):
    """Joints from the root to link `tip`, root first."""
    js, out, link = joints(robot), [], tip
    while link in js:
        out.append(js[link])
        link = js[link][2]
    return out[::-1]


def fk(robot, tip, names, q):
    """world_T_tip as 16 row-major numbers; q in `names` order."""
    value = dict(zip(names, q))
    T = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    for name, typ, _, xyz, rpy, axis, _, _ in chain(robot, tip):
        T = matmul(T, transform(rpy_matrix(*rpy), xyz))
        if typ in ("revolute", "continuous"):
            T = matmul(T, transform(axis_rotation(axis, value[name]), [0, 0, 0]))
        elif typ == "prismatic":
            d = value[name]
            n = math.sqrt(sum(v * v for v in axis))
            T = matmul(T, transform(axis_rotation([1, 0, 0], 0.0), [d * v / n for v in axis]))
    return [T[r][c] for r in range(4) for c in range(4)]


def rotation_angle(a, b):
    """Angle of Ra Rb^T for two 4x4 row-major poses."""
    Ra = [[a[4 * r + c] for c in range(3)] for r in range(3)]
    Rb = [[b[4 * r + c] for c in range(3)] for r in range(3)]
    tr = sum(Ra[i][k] * Rb[i][k] for i in range(3) for k in range(3))  # trace(Ra Rb^T)
    return math.acos(max(-1.0, min(1.0, (tr - 1.0) / 2.0)))


def finite(x):
    if isinstance(x, list):
        return all(finite(v) for v in x)
    return isinstance(x, (int, float)) and math.isfinite(x)


def ik_case(robot, frame, solver_expected):
    moving = [j for j in chain(robot, frame) if j[1] != "fixed"]
    lim = {j[0]: (j[6], j[7]) for j in moving}
    rng = random.Random(7)
    names = json.loads(run(["info", urdf(robot), "--json"]).stdout)["joint_names"]
    check(sorted(names) == sorted(lim), f"joint names {names} vs URDF chain {sorted(lim)}")
    qs = [[rng.uniform(*lim[n]) for n in names] for _ in range(40)]
    middle = [0.5 * (lim[n][0] + lim[n][1]) for n in names]  # the default q0
    targets = [fk(robot, frame, names, q) for q in qs]
    entries = [{"pose": p} for p in targets]
    entries[3]["q0"] = qs[3]  # an exact initial guess
    # Generous budget: on a loaded machine a solve can be descheduled for tens of ms.
    far = [1, 0, 0, 5.0, 0, 1, 0, 0.0, 0, 0, 1, 0.3, 0, 0, 0, 1]  # out of reach
    entries.append({"pose": far})
    tfile = write(f"{robot}_targets.json", {"targets": entries})
    for solver in ("auto", "numerical"):
        p = run(["ik", urdf(robot), "--frame", frame, "--targets", tfile, "--timeout-ms", "1000", "--seed", "3",
                 "--solver", solver])
        out = json.loads(p.stdout)
        check(out["joint_names"] == names, f"joint_names {out['joint_names']}")
        check(out["solver"] == (solver_expected if solver == "auto" else "numerical"), f"solver {out['solver']}")
        res = out["results"]
        check(len(res) == len(entries), f"{len(res)} results for {len(entries)} targets")
        for k, r in enumerate(res):
            for key in ("success", "q", "position_error", "orientation_error", "iterations", "time_us"):
                check(key in r, f"result {k}: missing '{key}'")
            check(finite(r["q"]) and finite(r["position_error"]) and finite(r["orientation_error"])
                  and finite(r["time_us"]), f"result {k}: non-finite output {r}")
            check(len(r["q"]) == len(names), f"result {k}: q has {len(r['q'])} entries")
        solved = [r for r in res[:-1] if r["success"]]
        check(len(solved) == len(entries) - 1, f"{solver}: {len(solved)} of {len(entries) - 1} reachable targets solved")
        check(not res[-1]["success"] and "unreachable" in res[-1].get("reason", ""),
              f"unreachable target: {res[-1]}")
        # Independent re-check of every success through `modyn compute`.
        for k, (r, t) in enumerate(zip(res[:-1], targets)):
            g = fk(robot, frame, names, r["q"])
            dp = math.dist([g[3], g[7], g[11]], [t[3], t[7], t[11]])
            da = rotation_angle(g, t)
            check(dp <= 1e-5 and da <= 1e-4, f"{solver}: target {k}: FK of q misses by {dp:.2e} m, {da:.2e} rad")
            for n, x in zip(names, r["q"]):
                check(lim[n][0] <= x <= lim[n][1], f"{solver}: target {k}: {n} = {x} outside {lim[n]}")
            check(abs(r["position_error"] - dp) < 1e-8, f"reported position_error {r['position_error']} vs {dp}")
        # On failure q is the best configuration found (docs/ik.md), for the closed
        # form too: nearer the target than the start, its error reported truly.
        g = fk(robot, frame, names, res[-1]["q"])
        dp = math.dist([g[3], g[7], g[11]], [far[3], far[7], far[11]])
        start = fk(robot, frame, names, middle)
        d0 = math.dist([start[3], start[7], start[11]], [far[3], far[7], far[11]])
        check(abs(res[-1]["position_error"] - dp) < 1e-8, f"unreachable: position_error {res[-1]['position_error']} vs {dp}")
        check(dp < d0 - 0.1, f"{solver}: unreachable target: q {res[-1]['q']} is {dp} m away, the start {d0} m")
        print(f"{robot} {solver}: {len(solved)}/{len(entries) - 1} solved, unreachable one reported: "
              f"{res[-1]['reason']}; best q {dp:.3f} m from it (start {d0:.3f} m)")


def expect_error(args, needle):
    p = run(args, expect_ok=False)
    check(p.returncode != 0, f"modyn {' '.join(args)} succeeded, expected an error")
    check(needle in p.stderr, f"modyn {' '.join(args)}: stderr lacks '{needle}':\n{p.stderr}")
    check("Traceback" not in p.stderr and "terminate" not in p.stderr, f"crash: {p.stderr}")


def case_errors():
    ur5 = urdf("ur5")
    good = [1, 0, 0, 0.3, 0, 1, 0, 0.1, 0, 0, 1, 0.4, 0, 0, 0, 1]
    ok = write("ok.json", {"targets": [{"pose": good}]})
    expect_error(["ik", ur5, "--frame", "nope", "--targets", ok], "nope")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", "/nonexistent.json"], "cannot open targets file")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", write("bad.json", "{\"targets\": [")], "malformed JSON")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", write("nokey.json", {"poses": []})], "missing key 'targets'")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", write("short.json", {"targets": [{"pose": [1, 2]}]})],
                 "target 0: 'pose' has 2 entries, expected 16")
    skew = list(good)
    skew[0] = 2.0
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", write("skew.json", {"targets": [{"pose": skew}]})],
                 "not a rotation matrix")
    row = list(good)
    row[15] = 2.0
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", write("row.json", {"targets": [{"pose": row}]})],
                 "bottom row")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets",
                  write("q0.json", {"targets": [{"pose": good, "q0": [0, 0]}]})], "'q0' has 2 entries, expected 6")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets",
                  write("q0s.json", {"targets": [{"pose": good, "q0": [0, 0, 0, "x", 0, 0]}]})], "q0[3] must be a number")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", ok, "--timeout-ms", "0"], "--timeout-ms must be a positive")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", ok, "--solver", "magic"], "--solver must be")
    expect_error(["ik", urdf("panda"), "--frame", "panda_hand_tcp", "--targets", ok, "--solver", "analytic"],
                 "no closed-form solver")
    # Targets out of any reach or beyond a double, and budgets the clock cannot hold.
    def pose_at(x):
        return [1, 0, 0, x, 0, 1, 0, 0.1, 0, 0, 1, 0.4, 0, 0, 0, 1]
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", write("far.json", {"targets": [{"pose": pose_at(1e300)}]})],
                 "target 0: 'pose' position is 1e+300 m from the origin; at most 1e6 m")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets", write("inf.json", '{"targets": [{"pose": [1, 0, 0, 1e400, '
                                                                             '0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}]}')],
                 "inf.json: the number 1e400 is out of the range of a double")
    for t in ("9.3e12", "1e300", "inf", "nan", "-1"):
        expect_error(["ik", ur5, "--frame", "tool0", "--targets", ok, "--timeout-ms", t], "--timeout-ms must be")
    # The largest budget accepted still solves a reachable target (the deadline does not overflow).
    reach = write("reach.json", {"targets": [{"pose": fk("ur5", "tool0", [j[0] for j in chain("ur5", "tool0")
                                                                          if j[1] != "fixed"], [0.3, -1, 1.2, -0.5, 0.8, 0.1])}]})
    r = json.loads(run(["ik", ur5, "--frame", "tool0", "--targets", reach, "--solver", "numerical",
                        "--timeout-ms", "86400000"]).stdout)["results"][0]
    check(r["success"] and r["iterations"] > 0, f"one-day budget: {r}")
    # A far (but accepted) target: the error is the true distance, never -1.
    r = json.loads(run(["ik", ur5, "--frame", "tool0", "--targets",
                        write("far_ok.json", {"targets": [{"pose": pose_at(9e5)}]})]).stdout)["results"][0]
    check(not r["success"] and abs(r["position_error"] - 9e5) < 10, f"far target: {r}")
    # Position targets: three numbers, and not together with a pose.
    expect_error(["ik", ur5, "--frame", "tool0", "--targets",
                  write("pos2.json", {"targets": [{"position": [0.3, 0.1]}]})],
                 "target 0: 'position' has 2 entries, expected 3")
    expect_error(["ik", ur5, "--frame", "tool0", "--targets",
                  write("both.json", {"targets": [{"pose": good, "position": [0.3, 0.1, 0.4]}]})],
                 "give 'pose' or 'position', not both")
    # An empty list is valid.
    out = json.loads(run(["ik", ur5, "--frame", "tool0", "--targets", write("none.json", {"targets": []})]).stdout)
    check(out["results"] == [], f"empty targets: {out}")


def case_palletizer():
    model = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "models",
                         "palletizer.yaml")
    rng = random.Random(5)
    qs = [[rng.uniform(-3.1, 3.1), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-6, 6)]
          for _ in range(30)]

    def poses(q_list):
        states = write("pal_states.json", {"states": [{"q": q} for q in q_list]})
        out = json.loads(run(["compute", model, "--frame", "flange", "--states", states]).stdout)
        for s in out["states"]:  # the rods' forces come with every state of a loop model
            f = s.get("constraint_forces", {})
            check(sorted(f) == ["lower_rod", "upper_rod"] and finite(list(f.values())),
                  f"constraint_forces {f}")
        return [s["pose"] for s in out["states"]]

    targets = poses(qs)
    entries = [{"pose": t} if k % 2 == 0 else {"position": [t[3], t[7], t[11]]}
               for k, t in enumerate(targets)]
    targets_path = write("pal_targets.json", {"targets": entries})
    # --solver auto finds the closed form (the pose targets; position targets
    # go to the numerical solver); --solver numerical must still solve them all.
    for solver, name in (("auto", "analytic:palletizer"), ("numerical", "numerical")):
        out = json.loads(run(["ik", model, "--frame", "flange", "--targets", targets_path,
                              "--timeout-ms", "1000", "--solver", solver]).stdout)
        check(out["solver"] == name, f"--solver {solver}: solver {out['solver']}, expected {name}")
        check(out["joint_names"] == ["R1", "R2", "R3", "R5"], f"joint_names {out['joint_names']}")
        res = out["results"]
        check(all(r["success"] for r in res), f"unsolved: {[r for r in res if not r['success']]}")
        for k, (r, g) in enumerate(zip(res, poses([r["q"] for r in res]))):
            t = targets[k]
            dp = math.dist([g[3], g[7], g[11]], [t[3], t[7], t[11]])
            check(dp <= 1e-5, f"target {k}: FK of q misses by {dp:.2e} m")
            if k % 2 == 0:
                check(rotation_angle(g, t) <= 1e-4, f"target {k}: orientation off by {rotation_angle(g, t)}")
                if solver == "auto":
                    check(r["iterations"] == 0, f"target {k}: not the closed form's answer: {r}")
            else:
                check(r["orientation_error"] is None, f"position target {k}: orientation_error {r}")
        print(f"palletizer ({out['solver']}): {len(res)}/{len(res)} flange targets solved through the loops")


def case_delta():
    """models/delta.yaml: position targets within 0.25 m of home (every motor at
    0.3 rad), solved through the loops; the angles against this script's own
    closed-form inverse kinematics of the stated geometry (elbows out)."""
    model = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "models", "delta.yaml")
    R, L1, L2, r = 0.20, 0.30, 0.80, 0.05

    def radial(i):
        phi = 2 * math.pi * i / 3
        return (math.cos(phi), math.sin(phi), 0.0)

    def inverse(p):
        out = []
        for i in range(3):
            u = radial(i)
            c = [p[k] + (r - R) * u[k] for k in range(3)]
            A, B = sum(u[k] * c[k] for k in range(3)), -c[2]
            C = (L1 * L1 + sum(x * x for x in c) - L2 * L2) / (2 * L1)
            out.append(math.remainder(math.atan2(B, A) - math.acos(C / math.hypot(A, B)), 2 * math.pi))
        return out

    # Home from modyn compute at 0.3 rad, checked against the closed form.
    states = write("delta_home.json", {"states": [{"q": [0.3, 0.3, 0.3]}]})
    pose = json.loads(run(["compute", model, "--frame", "platform", "--states", states]).stdout)["states"][0]["pose"]
    home = [pose[3], pose[7], pose[11]]
    check(max(abs(t - 0.3) for t in inverse(home)) < 1e-9, f"home {home}: closed form {inverse(home)}")
    rng = random.Random(4)
    targets = []
    while len(targets) < 40:
        d = [rng.uniform(-0.25, 0.25) for _ in range(3)]
        if math.sqrt(sum(x * x for x in d)) <= 0.25:
            targets.append([home[k] + d[k] for k in range(3)])
    out = json.loads(run(["ik", model, "--frame", "platform", "--targets",
                          write("delta_targets.json", {"targets": [{"position": p} for p in targets]}),
                          "--timeout-ms", "2000"]).stdout)
    check(out["joint_names"] == ["motor1", "motor2", "motor3"], f"joint_names {out['joint_names']}")
    for k, (res, p) in enumerate(zip(out["results"], targets)):
        check(res["success"], f"target {k} {p}: {res}")
        dq = max(abs(a - b) for a, b in zip(res["q"], inverse(p)))
        check(dq <= 1e-6, f"target {k}: q {res['q']} vs closed form {inverse(p)}")
    print(f"delta: {len(targets)}/{len(targets)} platform positions solved, angles as the closed form's")


def case_stewart():
    """models/stewart.yaml: `modyn compute --frame platform` from leg lengths gives
    the pose whose leg lengths |p + R b_k - a_k| (this script's own closed form
    of the stated geometry) are those lengths; `modyn ik` on random poses within
    0.08 m and 10 degrees of home gives them back, with the closed-form solver
    and the numerical one."""
    model = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "models", "stewart.yaml")
    a = [(0.5 * math.cos(math.radians(t)), 0.5 * math.sin(math.radians(t)), 0.0)
         for t in (-12, 12, 108, 132, 228, 252)]
    b = [(0.3 * math.cos(math.radians(t)), 0.3 * math.sin(math.radians(t)), 0.0)
         for t in (-48, 48, 72, 168, 192, 288)]

    def legs(T):  # T: 16 entries, row-major
        out = []
        for k in range(6):
            w = [sum(T[4 * i + j] * b[k][j] for j in range(3)) + T[4 * i + 3] for i in range(3)]
            out.append(math.dist(w, a[k]))
        return out

    def rotation(axis, angle):
        n = math.sqrt(sum(x * x for x in axis))
        x, y, z = (c / n for c in axis)
        c, s, C = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
        return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]

    rng = random.Random(11)
    poses = []
    for _ in range(40):
        R = rotation([rng.uniform(-1, 1) for _ in range(3)], math.radians(rng.uniform(-10, 10)))
        p = [rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08), 0.8 + rng.uniform(-0.08, 0.08)]
        poses.append([R[0][0], R[0][1], R[0][2], p[0], R[1][0], R[1][1], R[1][2], p[1],
                      R[2][0], R[2][1], R[2][2], p[2], 0, 0, 0, 1])
    # Forward: the pose modyn computes from the closed form's leg lengths has those lengths.
    states = write("stewart_states.json", {"states": [{"q": legs(T)} for T in poses]})
    out = json.loads(run(["compute", model, "--frame", "platform", "--states", states]).stdout)
    for k, (s, T) in enumerate(zip(out["states"], poses)):
        dl = max(abs(x - y) for x, y in zip(legs(s["pose"]), legs(T)))
        dp = max(abs(x - y) for x, y in zip(s["pose"], T))
        check(dl <= 1e-9 and dp <= 1e-9, f"pose {k}: legs off by {dl:.2e} m, pose by {dp:.2e}")
    targets = write("stewart_targets.json", {"targets": [{"pose": T} for T in poses]})
    for solver, name in (("auto", "analytic:stewart"), ("numerical", "numerical")):
        res = json.loads(run(["ik", model, "--frame", "platform", "--targets", targets, "--solver", solver,
                              "--timeout-ms", "2000"]).stdout)
        check(res["solver"] == name, f"solver {res['solver']}, expected {name}")
        check(res["joint_names"] == [f"leg{k}" for k in range(1, 7)], f"joint_names {res['joint_names']}")
        for k, (r, T) in enumerate(zip(res["results"], poses)):
            check(r["success"], f"{solver}: pose {k}: {r}")
            dq = max(abs(x - y) for x, y in zip(r["q"], legs(T)))
            check(dq <= 1e-6, f"{solver}: pose {k}: q {r['q']} vs closed form {legs(T)}")
    print(f"stewart: {len(poses)}/{len(poses)} poses: forward kinematics as the closed form's, "
          "leg lengths solved by both solvers")


def case_three_rrr():
    """models/three_rrr.yaml: planar platform poses (x, y within 0.05 m of home,
    the angle within 0.2 rad) as full pose targets, solved through the loops;
    the cranks against this script's own closed-form inverse kinematics of the
    stated geometry (per leg, the elbow where the crank's circle meets the
    distal link's, on the left of pivot -> platform joint). `modyn compute`
    of crank angles gives the pose the closed form maps back to them."""
    model = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "models",
                         "three_rrr.yaml")
    Rb, L1, L2, rp = 0.30, 0.20, 0.20, 0.15
    d0 = Rb - rp  # home: the platform centred, not turned
    a0 = (L1 * L1 - L2 * L2 + d0 * d0) / (2 * d0)
    beta = math.atan2(math.sqrt(L1 * L1 - a0 * a0), a0)  # the crank at 0, from pivot -> centre

    def inverse(x, y, phi):
        out = []
        for k in range(3):
            a = math.pi / 2 + 2 * math.pi * k / 3
            A = (Rb * math.cos(a), Rb * math.sin(a))
            C = (x + rp * math.cos(a + phi), y + rp * math.sin(a + phi))
            d = math.dist(A, C)
            e = ((C[0] - A[0]) / d, (C[1] - A[1]) / d)
            m = (L1 * L1 - L2 * L2 + d * d) / (2 * d)
            h = math.sqrt(L1 * L1 - m * m)
            B = (A[0] + m * e[0] - h * e[1], A[1] + m * e[1] + h * e[0])
            zero = a + math.pi + beta  # the crank at 0
            out.append(math.remainder(math.atan2(B[1] - A[1], B[0] - A[0]) - zero, 2 * math.pi))
        return out

    def pose_matrix(x, y, phi):
        c, s = math.cos(phi), math.sin(phi)
        return [c, -s, 0, x, s, c, 0, y, 0, 0, 1, 0, 0, 0, 0, 1]

    # Forward: modyn compute of crank angles near home, back through the closed form.
    rng = random.Random(6)
    cranks = [[rng.uniform(-0.25, 0.25) for _ in range(3)] for _ in range(10)]
    out = json.loads(run(["compute", model, "--frame", "platform", "--states",
                          write("rrr_states.json", {"states": [{"q": q} for q in cranks]})]).stdout)
    for q, st in zip(cranks, out["states"]):
        T = st["pose"]
        check(abs(T[11]) < 1e-12 and abs(T[10] - 1) < 1e-12, f"platform out of its plane: {T}")
        back = inverse(T[3], T[7], math.atan2(T[4], T[0]))
        check(max(abs(a - b) for a, b in zip(back, q)) < 1e-9, f"cranks {q}: closed form {back}")
        f = st.get("constraint_forces", {})
        check(sorted(f) == ["distal1", "distal2", "distal3"] and finite(list(f.values())),
              f"constraint_forces {f}")
    # Inverse: platform poses near home.
    poses = []
    while len(poses) < 40:
        x, y = rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)
        if math.hypot(x, y) <= 0.05:
            poses.append((x, y, rng.uniform(-0.2, 0.2)))
    out = json.loads(run(["ik", model, "--frame", "platform", "--targets",
                          write("rrr_targets.json", {"targets": [{"pose": pose_matrix(*p)} for p in poses]}),
                          "--timeout-ms", "2000"]).stdout)
    check(out["joint_names"] == ["crank1", "crank2", "crank3"], f"joint_names {out['joint_names']}")
    for k, (res, p) in enumerate(zip(out["results"], poses)):
        check(res["success"], f"target {k} {p}: {res}")
        dq = max(abs(a - b) for a, b in zip(res["q"], inverse(*p)))
        check(dq <= 1e-6, f"target {k}: q {res['q']} vs closed form {inverse(*p)}")
    print(f"three_rrr: {len(poses)}/{len(poses)} platform poses solved, cranks as the closed form's")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--modyn", required=True)
    ap.add_argument("--shared", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case")
    ARGS = ap.parse_args()
    # One work directory per test case: ctest runs cases in parallel.
    ARGS.work = os.path.join(ARGS.work, ARGS.case)
    os.makedirs(ARGS.work, exist_ok=True)
    cases = {"ik_palletizer": case_palletizer,
             "ik_delta": case_delta,
             "ik_stewart": case_stewart,
             "ik_three_rrr": case_three_rrr,
             "ik_ur5": lambda: ik_case("ur5", "tool0", "analytic:ur"),
             "ik_panda": lambda: ik_case("panda", "panda_hand_tcp", "numerical"),
             "ik_errors": case_errors}
    try:
        cases[ARGS.case]()
    except Failure as e:
        print(f"FAIL: {e}", file=sys.stderr)
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
