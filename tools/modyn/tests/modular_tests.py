#!/usr/bin/env python3
"""Tests of `modyn assemble` and `modyn info` on assembly files, run by ctest
(tools/modyn/CMakeLists.txt).

  modular_tests.py --modyn EXE --source DIR --work DIR CASE

CASE is one of: assemble, poe, info_text, errors, cycles. `poe` evaluates the POE
parameters that `modyn info --json` prints with its own product of
exponentials (below) and compares the link poses with `modyn compute` on the
assembled model. Only the Python standard library is used.
"""
import argparse
import json
import math
import os
import random
import sys

from clitest import Failure, check, run_modyn


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, args, expect_ok)


def model(name):
    return os.path.join(ARGS.source, "models", name)


def work(name):
    os.makedirs(ARGS.work, exist_ok=True)
    return os.path.join(ARGS.work, name)


def write(name, content):
    path = work(name)
    with open(path, "w") as f:
        f.write(content if isinstance(content, str) else json.dumps(content))
    return path


EXAMPLES = [("modules_catalog.yaml", "modular_6dof_assembly.yaml", "gripper"),
            ("two_branch_catalog.yaml", "two_branch_aim_assembly.yaml", "left_finger.p2")]


def compute(path, frame, joint_names, qs, vs=None, accs=None):
    states = [{"q": q} for q in qs]
    for s, v, a in zip(states, vs or [], accs or []):
        s["v"], s["a"] = v, a
    states = write("states.json", {"joint_names": joint_names, "states": states})
    return json.loads(run(["compute", path, "--frame", frame, "--states", states]).stdout)["states"]


def max_diff(a, b):
    check(len(a) == len(b), f"length {len(a)} != {len(b)}")
    return max(abs(x - y) for x, y in zip(a, b))


def case_assemble():
    rng = random.Random(3)
    for cat, asm, frame in EXAMPLES:
        info = json.loads(run(["info", model(asm), "--json"]).stdout)
        outs = {}
        for ext in ("yaml", "urdf"):
            out = work(asm.replace(".yaml", "." + ext))
            p = run(["assemble", model(cat), model(asm), "--out", out])
            check(f"wrote {out}: model '{info['assembly']}', {info['dof']} dof" in p.stdout, p.stdout)
            check(p.stderr == "", f"{out}: unexpected messages:\n{p.stderr}")
            if ext == "urdf" and cat == "modules_catalog.yaml":
                # The catalogue's drives are written (gear ratio, rotor inertia, friction).
                text = open(out).read()
                check("<mechanicalReduction>100</mechanicalReduction>" in text and
                      "<modyn:rotorInertia>" in text and "<dynamics damping=" in text,
                      f"{out}: the drives are not in the URDF")
            m = json.loads(run(["info", out, "--json"]).stdout)
            if cat == "modules_catalog.yaml":
                # j1 is an RD80: gear {ratio: 100, rotor_inertia: 3.3e-5, viscous: 0.8, coulomb: 1.5}.
                j1 = m["joints"][0]
                check(j1["gear_ratio"] == 100 and abs(j1["armature"] - 100**2 * 3.3e-5) < 1e-15 and
                      j1["damping"] == 0.8 and j1["coulomb"] == 1.5, f"{out}: drive of j1 {j1}")
                check("drives (joints with a gear" in run(["info", out]).stdout, f"{out}: no drives table")
            check(m["dof"] == info["dof"], f"{out}: dof {m['dof']} != {info['dof']}")
            check(m["joint_names"] == info["graph"]["joint_order"], f"{out}: joint order {m['joint_names']}")
            check(abs(m["total_mass"] - info["total_mass"]) < 1e-12, f"{out}: total mass {m['total_mass']}")
            outs[ext] = out
        names = info["graph"]["joint_order"]
        qs, vs, accs = ([[rng.uniform(-1, 1) for _ in names] for _ in range(5)] for _ in range(3))
        a = compute(outs["yaml"], frame, names, qs, vs, accs)
        b = compute(outs["urdf"], frame, names, qs, vs, accs)
        for k, (x, y) in enumerate(zip(a, b)):
            check(max_diff(x["pose"], y["pose"]) < 1e-12, f"{asm}: state {k}: .yaml and .urdf poses differ")
            check(max_diff(x["jacobian"], y["jacobian"]) < 1e-12, f"{asm}: state {k}: Jacobians differ")
            # The same dynamics, drives included.
            for key in ("tau", "mass_matrix"):
                scale = max(1.0, max(abs(t) for t in x[key]))
                check(max_diff(x[key], y[key]) < 1e-12 * scale, f"{asm}: state {k}: {key} differs")
        # compute, simulate and ik accept the assembly file itself: the same model.
        c = compute(model(asm), frame, names, qs, vs, accs)
        for k, (x, y) in enumerate(zip(a, c)):
            for key in ("pose", "jacobian", "tau", "mass_matrix", "qdd"):
                scale = max(1.0, max(abs(t) for t in x[key]))
                check(max_diff(x[key], y[key]) < 1e-12 * scale, f"{asm}: state {k}: {key} of the assembly differs")
        csv = work("assembly_sim.csv")
        p = run(["simulate", model(asm), "--time", "0.01", "--out", csv])
        check(f"simulated 10 steps" in p.stdout and os.path.exists(csv), f"simulate {asm}: {p.stdout}")
        if cat == "modules_catalog.yaml":  # (the random q of the other one can lie outside its limits)
            targets = write("assembly_targets.json", {"targets": [{"pose": c[0]["pose"]}]})
            res = json.loads(run(["ik", model(asm), "--frame", frame, "--targets", targets, "--timeout-ms", "2000"])
                             .stdout)["results"][0]
            check(res["success"] and res["position_error"] < 1e-5, f"ik on {asm}: {res}")


# 4x4 matrices as lists of rows.
def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def exp_twist(s, q):
    """exp([v; w] q) for a unit rotation (|w| = 1) or a translation (w = 0)."""
    v, w = s[:3], s[3:]
    if max(abs(x) for x in w) == 0.0:
        return [[1, 0, 0, v[0] * q], [0, 1, 0, v[1] * q], [0, 0, 1, v[2] * q], [0, 0, 0, 1]]
    c, sn = math.cos(q), math.sin(q)
    W = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    W2 = [[sum(W[i][k] * W[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    R = [[(i == j) + sn * W[i][j] + (1 - c) * W2[i][j] for j in range(3)] for i in range(3)]
    # p = (I q + (1 - cos q) W + (q - sin q) W^2) v
    G = [[(i == j) * q + (1 - c) * W[i][j] + (q - sn) * W2[i][j] for j in range(3)] for i in range(3)]
    p = [sum(G[i][k] * v[k] for k in range(3)) for i in range(3)]
    return [R[0] + [p[0]], R[1] + [p[1]], R[2] + [p[2]], [0, 0, 0, 1]]


def case_poe():
    rng = random.Random(5)
    for cat, asm, _ in EXAMPLES:
        info = json.loads(run(["info", model(asm), "--json"]).stdout)
        out = work(asm.replace(".yaml", "_poe.yaml"))
        run(["assemble", model(cat), model(asm), "--out", out])
        joints = info["poe"]["joints"]
        names = [j["joint"] for j in joints]
        check(names == info["graph"]["joint_order"], f"{asm}: POE joints {names}")
        base = [info["poe"]["base"][4 * i:4 * i + 4] for i in range(4)]
        qs = [[rng.uniform(-1, 1) for _ in names] for _ in range(4)]
        for j in joints:
            got = compute(out, j["link_frame"], names, qs)
            for k, q in enumerate(qs):
                # T_0i = T_0p(i) T_{p(i),i}(0) exp(s_i q_i), up the chain of parents.
                poses = {}
                for i, jj in enumerate(joints):
                    parent = base if jj["parent"] is None else poses[jj["parent"]]
                    T0 = [jj["T0"][4 * r:4 * r + 4] for r in range(4)]
                    poses[jj["joint"]] = mul(mul(parent, T0), exp_twist(jj["twist"], q[i]))
                mine = [x for row in poses[j["joint"]] for x in row]
                d = max_diff(mine, got[k]["pose"])
                check(d < 1e-12, f"{asm}: state {k}: frame {j['link_frame']}: POE pose differs by {d:.3g}")


def case_info_text():
    out = run(["info", model("modular_6dof_assembly.yaml")]).stdout
    for needle in ["assembly: modular_6dof  (catalogue 'modkit'",
                   "dof: 6  (7 link modules, 6 joint modules, base 'plate')",
                   "AIM (entry:", "kinematic graph", "local POE parameters",
                   "port 5 -> j2 (RD80, revolute) -> port 1 of upper_arm (OFFSET300)"]:
        check(needle in out, f"'{needle}' not in the output:\n{out}")
    rows = [line.split() for line in out.splitlines() if line.startswith("  cube ")]
    check(rows and rows[0][1:] == ["1", "5", "0", "0", "0", "0"], f"AIM row of 'cube': {rows}")
    # --catalog overrides the file's catalogue, and the JSON has the file's AIM.
    j = json.loads(run(["info", model("two_branch_aim_assembly.yaml"), "--catalog",
                        model("two_branch_catalog.yaml"), "--json"]).stdout)
    check(j["aim"][1] == [1, 2, 0, 0, 3, 0, 0], f"AIM row of the torso: {j['aim'][1]}")
    check(j["dof"] == 7 and j["base"] == "base", f"dof {j['dof']}, base {j['base']}")
    # Accessibility: the right branch (joints 4-6) does not see the left (1-3).
    acc = j["graph"]["accessibility"]
    check(acc[6] == [1, 0, 0, 0, 1, 1, 1] and acc[3] == [1, 1, 1, 1, 0, 0, 0], f"accessibility {acc}")
    check("accessibility matrix" in out, "no accessibility matrix in the text output")
    check(not any(e["reversed"] for e in j["graph"]["edges"]), "a joint of the two-branch tree is reversed")
    # A joint module mounted the other way round (a negative entry on the base side).
    with open(model("modular_6dof_assembly.yaml")) as f:
        text = f.read().replace("  - [1, 5, 0, 0, 0, 0]   # cube", "  - [1, -5, 0, 0, 0, 0]   # cube")
    rev = write("reversed_assembly.yaml", text.replace("catalog: modules_catalog.yaml",
                                                        "catalog: " + model("modules_catalog.yaml")))
    out = run(["info", rev]).stdout
    check("port 5 -> j2 (RD80, revolute, reversed) -> port 1 of upper_arm" in out, out)
    j = json.loads(run(["info", rev, "--json"]).stdout)
    check([e["reversed"] for e in j["graph"]["edges"]] == [False, True, False, False, False, False],
          f"reversed flags {j['graph']['edges']}")
    # A module turned about its port: shown as written, with the turns in the JSON.
    turned = write("turned_assembly.yaml", text.replace("  - [1, -5, 0, 0, 0, 0]   # cube",
                                                        "  - [1, [5, 90], 0, 0, 0, 0]   # cube")
                   .replace("catalog: modules_catalog.yaml", "catalog: " + model("modules_catalog.yaml")))
    rows = [line.split(None, 1) for line in run(["info", turned]).stdout.splitlines()
            if line.startswith("  cube ")]
    check(rows and rows[0][1].split()[:3] == ["1", "[5,", "90]"], f"AIM row of 'cube': {rows}")
    j = json.loads(run(["info", turned, "--json"]).stdout)
    check(j["aim"][1][1] == 5 and j["aim_turns_deg"][1] == [0, 90, 0, 0, 0, 0], f"turns {j['aim_turns_deg']}")


def case_cycles():
    """modyn info and assemble on the assembly with a cycle (models/seven_r_loop_aim_assembly.yaml)."""
    asm, cat = model("seven_r_loop_aim_assembly.yaml"), model("seven_r_loop_catalog.yaml")
    out = run(["info", asm]).stdout
    for needle in ["dof: 1  (7 link modules, 7 joint modules, base 'plate')",
                   "port 2 -> j7 (RJ, revolute, dependent) -> port 2 of l6 (BENT6): closes a cycle, cut 'j7_cut'",
                   "port 2 -> j2 (RJ, revolute, dependent) -> port 1 of l2 (BENT2)",
                   "cycles (closed loops",
                   "plate -j1- l1 -j2- l2 -j3- l3 -j4- l4 -j5- l5 -j6- l6 -j7- plate",
                   "j7_cut (rigid)", "j7_output.cut = l6.p2", "j2, j3, j4, j5, j6, j7"]:
        check(needle in out, f"'{needle}' not in the output:\n{out}")
    check("local POE parameters (T_" not in out and "accessibility matrix (row" not in out,
          f"POE parameters printed for a loop:\n{out}")
    rows = [line.split() for line in out.splitlines() if line.startswith("  7 ") or line.startswith("  1 ")]
    check(["7", "j7", "RJ", "revolute", "dependent"] in rows and ["1", "j1", "RJ", "revolute", "driven"] in rows,
          f"joint module rows {rows}")
    j = json.loads(run(["info", asm, "--json"]).stdout)
    check(j["dof"] == 1, f"dof {j['dof']}")
    check([x["mode"] for x in j["joints"]] == ["driven"] + ["dependent"] * 6, f"modes {j['joints']}")
    cycles = j["graph"]["cycles"]
    check(len(cycles) == 1, f"cycles {cycles}")
    c = cycles[0]
    check(c["links"] == ["plate", "l1", "l2", "l3", "l4", "l5", "l6"], f"cycle links {c['links']}")
    check(c["joints"] == ["j1", "j2", "j3", "j4", "j5", "j6", "j7"] and c["chord"] == "j7", f"cycle {c}")
    check(c["dependent"] == ["j2", "j3", "j4", "j5", "j6", "j7"], f"dependent {c['dependent']}")
    check(c["cut"] == {"name": "j7_cut", "kind": "rigid", "frame_a1": "j7_output.cut", "frame_a2": "l6.p2"},
          f"cut {c['cut']}")
    check(j["poe"] is None and j["graph"]["accessibility"] is None, "POE or accessibility given for a loop")
    check([e["joint"] for e in j["graph"]["edges"]] == ["j1", "j2", "j3", "j4", "j5", "j6"],
          f"tree edges {j['graph']['edges']}")
    # A tree has no cycles, and its joints are driven.
    t = json.loads(run(["info", model("modular_6dof_assembly.yaml"), "--json"]).stdout)
    check(t["graph"]["cycles"] == [] and all(x["mode"] == "driven" for x in t["joints"]), "tree cycles/modes")
    # The assembled model has the cut as its loop; URDF refuses it.
    out_yaml = work("seven_r.yaml")
    p = run(["assemble", cat, asm, "--out", out_yaml])
    check(f"wrote {out_yaml}: model 'seven_r_loop', 1 dof" in p.stdout, p.stdout)
    m = json.loads(run(["info", out_yaml, "--json"]).stdout)
    check([l["rod"] for l in m["loops"]] == ["j7_cut"], f"loops {m['loops']}")
    check(m["joint_names"] == ["j1"], f"joint names {m['joint_names']}")
    expect_error(["assemble", cat, asm, "--out", work("seven_r.urdf")],
                 "has 1 closed loop (closed by rigid cut joint 'j7_cut'), which URDF cannot express")
    check(not os.path.exists(work("seven_r.urdf")), "a URDF was written for a loop")
    # A cycle without dependent joints: at the chord's line, naming the cycle.
    with open(asm) as f:
        text = f.read()
    for k in range(2, 8):
        text = text.replace(f"{{name: j{k}, module: RJ, mode: dependent, assembly: 0}}", f"{{name: j{k}, module: RJ}}")
    bad = write("rigid_loop_assembly.yaml", text.replace("catalog: seven_r_loop_catalog.yaml", "catalog: " + os.path.abspath(cat)))
    line = text.splitlines().index("  - {name: j7, module: RJ}") + 1
    expect_error(["info", bad], f"rigid_loop_assembly.yaml:{line}: the assembly has a cycle: plate -j1- l1",
                 "none of its joint modules is dependent")


def expect_error(args, *needles, code=1):
    p = run(args, expect_ok=False)
    check(p.returncode == code, f"modyn {' '.join(args)}: exit {p.returncode}, expected {code}\n{p.stderr}")
    for n in needles:
        check(n in p.stderr, f"modyn {' '.join(args)}: '{n}' not in stderr:\n{p.stderr}")
    check(p.stdout == "", f"modyn {' '.join(args)}: output on failure:\n{p.stdout}")


def case_errors():
    cat, asm = model("modules_catalog.yaml"), model("modular_6dof_assembly.yaml")
    expect_error(["assemble", cat, asm], "--out", code=2)
    for flag in ("--floating-base", "--strict-inertia"):
        expect_error(["info", asm, flag], f"{flag} is for model files; '{asm}' is an assembly file")
    expect_error(["assemble", cat, asm, "--out", work("x.sdf")], "extension must be .yaml, .yml or .urdf")
    expect_error(["assemble", cat, "/nonexistent/a.yaml", "--out", work("x.yaml")],
                 "cannot open assembly file '/nonexistent/a.yaml'")
    expect_error(["assemble", "/nonexistent/c.yaml", asm, "--out", work("x.yaml")],
                 "cannot open catalogue file '/nonexistent/c.yaml'")
    with open(asm) as f:
        text = f.read()
    # The cube's port 5 taken twice: by j2 and by j3.
    bad = text.replace("  - [0, 1, 2, 0, 0, 0]   # upper_arm", "  - [0, 1, 0, 0, 0, 0]   # upper_arm").replace(
        "  - [1, 5, 0, 0, 0, 0]   # cube", "  - [1, 5, 5, 0, 0, 0]   # cube")
    check(bad != text, "the test's edit of the assembly did not apply")
    path = write("bad_aim_assembly.yaml", bad)
    line = bad.splitlines().index("  - [1, 5, 5, 0, 0, 0]   # cube") + 1
    expect_error(["assemble", cat, path, "--out", work("x.yaml")],
                 f"bad_aim_assembly.yaml:{line}: port 5 of link module 'cube' (row 2) is used twice")
    expect_error(["info", path, "--catalog", cat], f"bad_aim_assembly.yaml:{line}:")
    # No catalogue: neither in the file nor given.
    nocat = write("nocat_assembly.yaml", text.replace("catalog: modules_catalog.yaml\n", ""))
    expect_error(["info", nocat], "names no catalogue", "--catalog FILE")
    expect_error(["compute", nocat, "--frame", "gripper", "--states", write("s.json", {"states": []})],
                 "names no catalogue")
    for cmd in (["compute", asm, "--frame", "gripper", "--states", write("s.json", {"states": []})],
                ["simulate", asm, "--time", "1", "--out", work("x.csv")]):
        expect_error(cmd + ["--floating-base"], f"--floating-base is for model files; '{asm}' is an assembly file")
    expect_error(["info", model("ur5.yaml"), "--catalog", cat], "--catalog is for assembly files")
    check(not os.path.exists(work("x.yaml")), "a model file was written despite the errors")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--modyn", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case", choices=["assemble", "poe", "info_text", "errors", "cycles"])
    ARGS = ap.parse_args()
    # One work directory per case: ctest runs the cases in parallel.
    ARGS.work = os.path.join(ARGS.work, ARGS.case)
    try:
        globals()["case_" + ARGS.case]()
    except Failure as e:
        print(f"FAIL {ARGS.case}: {e}")
        return 1
    print(f"ok {ARGS.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
