#!/usr/bin/env python3
"""Tests of the `modyn` command-line tool, run by ctest (tools/modyn/CMakeLists.txt).

  cli_tests.py --modyn EXE --shared DIR --source DIR --work DIR CASE [ROBOT]

CASE is one of: info_json, info_text, info_yaml, errors, compute_reference ROBOT.
compute_reference checks `modyn compute` on ../shared/robots/ROBOT.urdf (or on
--model FILE, e.g. a YAML model of the same robot) against
../shared/robots/reference/ROBOT.json (Pinocchio values) to 1e-9, in the file's
joint order, in a permuted order and in the model's order. Only the Python
standard library is used.
"""
import argparse
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

from clitest import Failure, check, run_modyn

TOL = 1e-9


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, args, expect_ok)


def robot_path(robot):
    return os.path.join(ARGS.shared, "robots", robot + ".urdf")


def reference(robot):
    with open(os.path.join(ARGS.shared, "robots", "reference", robot + ".json")) as f:
        return json.load(f)


def write(name, content):
    os.makedirs(ARGS.work, exist_ok=True)
    path = os.path.join(ARGS.work, name)
    with open(path, "w") as f:
        f.write(content if isinstance(content, str) else json.dumps(content))
    return path


def max_diff(a, b):
    check(len(a) == len(b), f"length {len(a)} != {len(b)}")
    return max((abs(x - y) for x, y in zip(a, b)), default=0.0)


def compute(robot, frame, states_file):
    p = run(["compute", ARGS.model or robot_path(robot), "--frame", frame, "--states", states_file])
    return json.loads(p.stdout)


def compare_states(out, ref_states, perm, label, dynamics=True):
    """out's states vs reference states; perm[i] = reference column of output column i."""
    check(len(out["states"]) == len(ref_states), f"{label}: {len(out['states'])} states, expected {len(ref_states)}")
    n = len(perm)
    worst_pose = worst_jac = 0.0
    for k, (o, r) in enumerate(zip(out["states"], ref_states)):
        check(len(o["pose"]) == 16, f"{label}: state {k}: pose has {len(o['pose'])} numbers")
        check(len(o["jacobian"]) == 6 * n, f"{label}: state {k}: jacobian has {len(o['jacobian'])} numbers")
        dp = max_diff(o["pose"], r["ee_pose"])
        jref = [r["ee_jacobian"][row * n + perm[c]] for row in range(6) for c in range(n)]
        dj = max_diff(o["jacobian"], jref)
        check(dp <= TOL, f"{label}: state {k}: pose differs from the reference by {dp:.3g}")
        check(dj <= TOL, f"{label}: state {k}: jacobian differs from the reference by {dj:.3g}")
        worst_pose, worst_jac = max(worst_pose, dp), max(worst_jac, dj)
        # Dynamics, 1e-8 relative to the largest reference entry (the issue's tolerance).
        for key, ref_key, ref_values in () if not dynamics else (
                ("tau", "tau_rnea", [r["tau_rnea"][perm[c]] for c in range(n)]),
                ("qdd", "aba_ddq", [r["aba_ddq"][perm[c]] for c in range(n)]),
                ("mass_matrix", "mass_matrix",
                 [r["mass_matrix"][perm[i] * n + perm[j]] for i in range(n) for j in range(n)])):
            check(key in o, f"{label}: state {k}: no '{key}' in the output")
            scale = 1.0 + max(abs(x) for x in ref_values)
            d = max_diff(o[key], ref_values) / scale
            check(d <= 1e-8, f"{label}: state {k}: {key} differs from {ref_key} by {d:.3g} (relative)")
    print(f"{label}: {len(ref_states)} states, max |pose diff| {worst_pose:.2e}, max |jacobian diff| {worst_jac:.2e}")


def case_compute_reference(robot):
    ref = reference(robot)
    names = ref["joint_names"]
    n = len(names)
    frame = ref["end_effector_link"]
    ref_path = os.path.join(ARGS.shared, "robots", "reference", robot + ".json")

    # 1. The reference file itself (extra keys ignored; joint_names given).
    out = compute(robot, frame, ref_path)
    check(out["joint_names"] == names, f"output joint_names {out['joint_names']} != {names}")
    check(out["frame"] == frame, f"output frame {out['frame']!r} != {frame!r}")
    compare_states(out, ref["states"], list(range(n)), f"{robot} (reference order)")

    # 2. A permuted joint order: inputs and Jacobian columns follow it.
    perm = list(reversed(range(n)))
    if n > 2:
        perm = perm[1:] + perm[:1]
    states = [{"q": [s["q"][i] for i in perm], "v": [s["v"][i] for i in perm],
               "a": [s["a"][i] for i in perm]} for s in ref["states"][:5]]
    out = compute(robot, frame, write(f"{robot}_permuted.json",
                                      {"joint_names": [names[i] for i in perm], "states": states}))
    check(out["joint_names"] == [names[i] for i in perm], "permuted joint_names not repeated in output")
    compare_states(out, ref["states"][:5], perm, f"{robot} (permuted order)")

    # 3. No joint_names: the model's order, which by the URDF loader's rule is
    #    Pinocchio's depth-first order; q only (v and a are optional).
    out = compute(robot, frame, write(f"{robot}_model_order.json",
                                      {"states": [{"q": s["q"]} for s in ref["states"][:5]]}))
    check(out["joint_names"] == names, f"model order {out['joint_names']} != reference order {names}")
    compare_states(out, ref["states"][:5], list(range(n)), f"{robot} (model order, q only)", dynamics=False)


def urdf_total_mass(path):
    return sum(float(m.get("value")) for m in ET.parse(path).getroot().iter("mass"))


def case_info_json():
    for robot in ["ur5", "panda", "iiwa14", "solo12", "romeo_small"]:
        ref = reference(robot)
        p = run(["info", robot_path(robot), "--json"])
        info = json.loads(p.stdout)
        for key in ["dof", "joint_names", "frames", "bodies", "total_mass", "warnings"]:
            check(key in info, f"{robot}: info --json has no key '{key}'")
        check(info["dof"] == ref["dof"], f"{robot}: dof {info['dof']} != {ref['dof']}")
        check(info["joint_names"] == ref["joint_names"], f"{robot}: joint_names {info['joint_names']}")
        check(all(isinstance(f, str) for f in info["frames"]), f"{robot}: frames must be names")
        check(ref["end_effector_link"] in info["frames"], f"{robot}: no frame {ref['end_effector_link']}")
        mass = urdf_total_mass(robot_path(robot))
        check(abs(info["total_mass"] - mass) <= 1e-9 * max(1.0, mass),
              f"{robot}: total_mass {info['total_mass']} != sum of URDF masses {mass}")
        check(abs(sum(b["mass"] for b in info["bodies"]) - mass) <= 1e-9 * max(1.0, mass),
              f"{robot}: body masses do not add up to {mass}")
        if robot == "romeo_small":
            # Two arm links break the triangle inequality: loaded with warnings,
            # listed in the JSON and repeated on stderr.
            check(len(info["warnings"]) > 0, "romeo_small: expected inertia warnings")
            check("warning" in p.stderr, "romeo_small: warnings not printed on stderr")
        else:
            check(info["warnings"] == [], f"{robot}: unexpected warnings {info['warnings']}")
        print(f"{robot}: dof {info['dof']}, {len(info['frames'])} frames, "
              f"{len(info['bodies'])} bodies, total mass {info['total_mass']:.6g} kg")


def case_info_text():
    ref = reference("ur5")
    out = run(["info", robot_path("ur5")]).stdout
    for needle in ["dof: 6", "total mass:", "tree:", "frames", "bodies"] + ref["joint_names"]:
        check(needle in out, f"info text has no {needle!r}:\n{out}")
    # The tree is indented by depth: tool0's body is deeper than shoulder_link.
    lines = out.splitlines()
    tree = lines[lines.index("tree:") + 1:]
    depth = {l.strip().split()[0]: len(l) - len(l.lstrip()) for l in tree if l.startswith("  ")}
    check(depth.get("shoulder_link", 0) < depth.get("wrist_3_link", 0), f"tree not indented:\n{out}")
    print(out)


def case_info_yaml():
    """A YAML model with two branches (models/two_branch_tree.yaml)."""
    path = os.path.join(ARGS.source, "models", "two_branch_tree.yaml")
    info = json.loads(run(["info", path, "--json"]).stdout)
    check(info["dof"] == len(info["joint_names"]) == info["nv"], f"dof {info['dof']} vs joints {info['joint_names']}")
    check(abs(sum(b["mass"] for b in info["bodies"]) - info["total_mass"]) <= 1e-12, "body masses vs total_mass")
    check(set(info["joint_names"]) <= set(info["frames"]), "every joint is a frame")
    parents = [b["parent"] for b in info["bodies"]]
    branch_points = [p for p in set(parents) if p is not None and parents.count(p) >= 2]
    check(branch_points, f"no body with two children: {parents}")
    check(info["warnings"] == [], f"unexpected warnings {info['warnings']}")
    print(f"two_branch_tree: dof {info['dof']}, branches at {branch_points}, joints {info['joint_names']}")
    # A ball joint: its kind is named "spherical", with 4 entries in q and 3 in v.
    ball = write("ball.yaml", """name: ball
components:
  - {name: base, type: base}
  - {name: ball, type: spherical}
  - {name: bob, type: link, mass: 1, com: [0, 0, -0.5], inertia: {ixx: 0.1, iyy: 0.1, izz: 0.01}}
connect:
  - [base, ball, bob]
""")
    info = json.loads(run(["info", ball, "--json"]).stdout)
    j = info["joints"][0]
    check(j["type"] == "spherical" and j["nq"] == 4 and j["nv"] == 3, f"ball joint {j}")
    check(info["nq"] == 4 and info["nv"] == 3 and info["joint_names"] == ["ball"], f"ball model {info}")
    text = run(["info", ball]).stdout
    check("<- ball (spherical)" in text, f"info text of the ball joint:\n{text}")
    print(f"ball: {j['type']}, nq {j['nq']}, nv {j['nv']}")


def case_closed_loop():
    """A closed loop (tests/data/yaml/slider_crank.yaml): info lists it, compute runs over the crank only."""
    path = os.path.join(ARGS.source, "tests", "data", "yaml", "slider_crank.yaml")
    info = json.loads(run(["info", path, "--json"]).stdout)
    check(info["joint_names"] == ["crank_joint"], f"joint_names {info['joint_names']}")
    check(info["nq"] == 1 and info["nq_tree"] == 2, f"nq {info['nq']} nq_tree {info['nq_tree']}")
    loops = info["loops"]
    check(len(loops) == 1 and loops[0]["rod"] == "rod" and loops[0]["dependent_joint"] == "slider_joint",
          f"loops {loops}")
    check(abs(loops[0]["length"] - 0.3) < 1e-15, f"rod length {loops[0]['length']}")
    check(set(loops[0]["joints"]) == {"crank_joint", "slider_joint"}, f"loop joints {loops[0]['joints']}")
    text = run(["info", path]).stdout
    check("closed loops (solved in this order):" in text and "gives slider_joint" in text, text)
    t = 0.7
    states = write("slider_states.json", {"joint_names": ["crank_joint"], "states": [{"q": [t], "v": [0.5], "a": [0.1]}]})
    out = json.loads(run(["compute", path, "--frame", "slider", "--states", states]).stdout)
    pose = out["states"][0]["pose"]
    s = 0.1 * math.cos(t) - math.sqrt(0.09 - 0.01 * math.sin(t) ** 2)
    check(abs(pose[3] - s) < 1e-12, f"slider x {pose[3]} vs closed form {s}")
    check(len(out["states"][0]["jacobian"]) == 6, "jacobian over the one independent joint")
    check(len(out["states"][0]["mass_matrix"]) == 1, "1 x 1 mass matrix")
    print(f"slider_crank: slider at {pose[3]:.6f} m for crank {t} rad, loop {loops[0]}")
    # A multi-coordinate dependent joint (the Delta's free-flyer platform): its
    # whole assembled value, [x y z qx qy qz qw], the neutral pose (the home of
    # models/delta.yaml), in the JSON and in the text.
    delta = os.path.join(ARGS.source, "models", "delta.yaml")
    loops = json.loads(run(["info", delta, "--json"]).stdout)["loops"]
    check(len(loops) == 6, f"delta loops {loops}")
    for l in loops:
        a = l["assembly_value"]
        check(l["dependent_joint"] == "platform_joint" and isinstance(a, list) and len(a) == 7 and
              max(abs(x - y) for x, y in zip(a, [0, 0, 0, 0, 0, 0, 1])) < 1e-12, f"delta loop {l}")
    text = run(["info", delta]).stdout
    lines = [ln for ln in text.splitlines() if "gives platform_joint" in ln]
    check(len(lines) == 6, text)
    for ln in lines:
        value = ln.split("assembled at [", 1)[1].split("]", 1)[0].split(", ")
        check(len(value) == 7 and abs(float(value[6]) - 1) < 1e-12 and
              max(abs(float(x)) for x in value[:6]) < 1e-12, ln)
    # One-coordinate dependent joints stay numbers.
    rrr = json.loads(run(["info", os.path.join(ARGS.source, "models", "three_rrr.yaml"), "--json"]).stdout)
    check(sorted(l["dependent_joint"] for l in rrr["loops"]) == ["platform_rz", "platform_x", "platform_y"] and
          all(isinstance(l["assembly_value"], float) and abs(l["assembly_value"]) < 1e-12 for l in rrr["loops"]),
          f"three_rrr loops {rrr['loops']}")
    print(f"delta: assembled at {lines[0].split('assembled at ', 1)[1].split(')', 1)[0]}")


def expect_error(args, *needles, code=1):
    p = run(args, expect_ok=False)
    check(p.returncode == code, f"modyn {' '.join(args)}: exit {p.returncode}, expected {code}\n{p.stderr}")
    check(p.stdout == "", f"modyn {' '.join(args)}: printed to stdout on error: {p.stdout[:200]}")
    for n in needles:
        check(n in p.stderr, f"modyn {' '.join(args)}: message lacks {n!r}: {p.stderr!r}")
    print(f"ok ({p.returncode}): {p.stderr.strip()[:160]}")


def case_errors():
    ur5 = robot_path("ur5")
    ref = reference("ur5")
    ref_path = os.path.join(ARGS.shared, "robots", "reference", "ur5.json")
    q = ref["states"][0]["q"]
    # Usage errors.
    expect_error([], "subcommand", code=2)
    expect_error(["compute", ur5, "--states", ref_path], "--frame", code=2)
    expect_error(["info"], "model", code=2)
    # Files.
    expect_error(["info", "/nonexistent/robot.urdf"], "cannot open model file", "/nonexistent/robot.urdf")
    expect_error(["info", write("model.txt", "x")], "model.txt", "expected .urdf, .yaml or .yml")
    expect_error(["compute", ur5, "--frame", "tool0", "--states", "/nonexistent/s.json"],
                 "cannot open states file", "/nonexistent/s.json")
    bad_urdf = write("broken.urdf", "<robot name='x'><link name='a'></robot>")
    expect_error(["info", bad_urdf], "broken.urdf")
    bad_yaml = write("broken.yaml", "name: x\ncomponents:\n  - {name: base, type: base}\n  - {name: j, type: hinge}\n")
    expect_error(["info", bad_yaml], "broken.yaml:4")
    # Unknown frame.
    expect_error(["compute", ur5, "--frame", "nope", "--states", ref_path], "no frame 'nope'", "tool0")
    # Malformed JSON, with the byte position.
    f = write("malformed.json", '{"states": [{"q": [0, 1,]}]}')
    expect_error(["compute", ur5, "--frame", "tool0", "--states", f], "malformed.json", "malformed JSON at byte 25", "line 1, column 25")
    expect_error(["compute", ur5, "--frame", "tool0", "--states", write("empty.json", "")], "malformed JSON")
    # Structure.
    def states_err(doc, *needles):
        expect_error(["compute", ur5, "--frame", "tool0", "--states", write("bad_states.json", doc)],
                     "bad_states.json", *needles)
    states_err([1, 2], "expected a JSON object")
    states_err({"joint_names": ref["joint_names"]}, "missing key 'states'")
    states_err({"states": {"q": q}}, "'states' must be an array")
    states_err({"states": [{"q": q}, 3]}, "state 1 must be an object")
    states_err({"states": [{"q": q}, {"q": q}, {"q": q[:5]}]}, "state 2: 'q' has 5 entries, expected 6")
    states_err({"states": [{"q": q, "v": [0] * 7}]}, "state 0: 'v' has 7 entries, expected 6")
    states_err({"states": [{"q": q, "a": [0] * 5}]}, "state 0: 'a' has 5 entries, expected 6")
    states_err({"states": [{"v": [0] * 6}]}, "state 0: missing key 'q'")
    states_err({"states": [{"q": q[:3] + ["x"] + q[4:]}]}, "state 0: q[3] must be a number")
    states_err({"states": [{"q": 1.0}]}, "'q' must be an array")
    # joint_names.
    names = ref["joint_names"]
    states_err({"joint_names": names[:5] + ["elbow"], "states": [{"q": q}]}, "no joint 'elbow'")
    states_err({"joint_names": names[:5], "states": [{"q": q[:5]}]}, "missing joint(s) 'wrist_3_joint'")
    states_err({"joint_names": names + names[:1], "states": [{"q": q}]}, "'shoulder_pan_joint' is listed twice")
    states_err({"joint_names": "shoulder_pan_joint", "states": []}, "'joint_names' must be an array")
    states_err({"joint_names": names[:5] + [3], "states": []}, "joint_names[5] must be a string")
    # The strict option rejects romeo_small's non-physical inertias.
    # The reader places it at its line, and the file is named once.
    romeo = robot_path("romeo_small")
    expect_error(["info", romeo, "--strict-inertia"], f"modyn: error: {romeo}:392: link 'RShoulderYawLink'",
                 "triangle inequality")
    p = run(["info", romeo, "--strict-inertia"], expect_ok=False)
    check(p.stderr.count("romeo_small.urdf") == 1, f"the file is named more than once: {p.stderr!r}")
    # An empty list of states is valid.
    out = json.loads(run(["compute", ur5, "--frame", "tool0", "--states", write("none.json", {"states": []})]).stdout)
    check(out == {"joint_names": names, "frame": "tool0", "states": []}, f"empty states: {out}")


def case_compute_messages():
    ur5 = robot_path("ur5")
    def states_err(text, *needles):
        path = write("messages.json", text)
        expect_error(["compute", ur5, "--frame", "tool0", "--states", path], "messages.json", *needles)
        p = run(["compute", ur5, "--frame", "tool0", "--states", path], expect_ok=False)
        check("json.exception" not in p.stderr and "internal" not in p.stderr, f"raw message: {p.stderr!r}")
    # Numbers beyond a double: the file and what is wrong, not nlohmann's exception text.
    states_err('{"states": [{"q": [1e400, 0, 0, 0, 0, 0]}]}', "the number 1e400 is out of the range of a double")
    states_err('{"states": [{"q": [0, 0, 0, 0, 0, -2e308]}]}', "the number -2e308 is out of the range")
    # A result that is not finite: the file, the state and the quantity.
    states_err(json.dumps({"states": [{"q": [0] * 6}, {"q": [0] * 6, "v": [1e300] * 6}]}),
               "state 1: the result 'tau' is not finite")
    # Out of memory is a message, not "std::bad_alloc" or a terminate. The limit
    # is on the address space (RLIMIT_AS); skipped where the tool cannot run
    # small inputs under it (sanitizer builds reserve terabytes of it).
    import resource
    limit = 100 * 2**20
    def limited():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    import subprocess
    small = write("small.json", {"states": [{"q": [0] * 6}]})
    cmd = [ARGS.modyn, "compute", ur5, "--frame", "tool0", "--states"]
    p = subprocess.run(cmd + [small], capture_output=True, text=True, preexec_fn=limited)
    if p.returncode != 0:
        print(f"skipped the out-of-memory check: a small input fails under a {limit >> 20} MB limit: {p.stderr[:200]}")
        return
    big = write("big.json", {"states": [{"q": [0.5] * 6, "v": [0.1] * 6, "a": [0.2] * 6}] * 400000})
    p = subprocess.run(cmd + [big], capture_output=True, text=True, preexec_fn=limited)
    check(p.returncode == 1 and p.stdout == "", f"out of memory: exit {p.returncode}, stdout {p.stdout[:100]!r}")
    check(p.stderr == "modyn: error: out of memory: the input is too large for the memory available\n",
          f"out of memory: {p.stderr!r}")
    print("ok (1): " + p.stderr.strip())


def case_compute_stream():
    # The output is written state by state; it must be what one JSON document
    # of all states would be: the same values, compact or indented like
    # Python's json.dumps(indent=2) (same separators), empty lists as [].
    ur5 = robot_path("ur5")
    ref_path = os.path.join(ARGS.shared, "robots", "reference", "ur5.json")
    compact = run(["compute", ur5, "--frame", "tool0", "--states", ref_path]).stdout
    pretty = run(["compute", ur5, "--frame", "tool0", "--states", ref_path, "--pretty"]).stdout
    doc = json.loads(compact)
    check(json.loads(pretty) == doc and len(doc["states"]) == len(reference("ur5")["states"]), "pretty != compact")
    check(compact.count("\n") == 1 and compact.endswith("}\n"), "compact output is not one line")
    import re
    number = re.compile(r"-?\d+(\.\d+)?([eE][-+]?\d+)?")
    check(number.sub("N", pretty) == number.sub("N", json.dumps(doc, indent=2) + "\n"), "pretty layout differs")
    empty = write("empty.json", {"states": []})
    for flag in ([], ["--pretty"]):
        out = run(["compute", ur5, "--frame", "tool0", "--states", empty] + flag).stdout
        check(json.loads(out)["states"] == [], f"empty states: {out!r}")
    check(run(["compute", ur5, "--frame", "tool0", "--states", empty, "--pretty"]).stdout ==
          json.dumps(json.loads(out), indent=2) + "\n", "empty pretty layout")
    # A failing state anywhere means no output at all.
    states = [{"q": [0.1] * 6}] * 50 + [{"q": [0] * 6, "v": [1e300] * 6}]
    expect_error(["compute", ur5, "--frame", "tool0", "--states", write("late.json", {"states": states})],
                 "state 50: the result")


def case_simulate():
    ur5 = robot_path("ur5")
    csv_path = os.path.join(ARGS.work, "ur5_sim.csv")
    p = run(["simulate", ur5, "--time", "0.5", "--dt", "0.001", "--out", csv_path,
             "--q0", "0.3,-1.0,1.2,-0.5,0.8,0.1"])
    with open(csv_path) as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    header, rows = rows[0], rows[1:]
    check(header[0] == "t" and header[1] == "q_shoulder_pan_joint", f"csv header {header[:3]}")
    check(len(header) == 1 + 4 * 6, f"csv has {len(header)} columns")
    check(len(rows) == 500, f"csv has {len(rows)} rows, expected 500")
    check(abs(float(rows[-1][0]) - 0.5) < 1e-9, f"last time {rows[-1][0]}")
    # The arm falls (q changes) and, passive and undamped, keeps its energy.
    check(abs(float(rows[-1][2]) - (-1.0)) > 1e-3, "shoulder_lift did not move under gravity")
    words = p.stdout.split()
    e0, e1 = float(words[words.index("energy") + 1]), float(words[words.index("->") + 1])
    check(abs(e1 - e0) < 1e-6 * (1 + abs(e0)), f"energy {e0} -> {e1}")
    print(p.stdout.strip())
    expect_error(["simulate", ur5, "--time", "1", "--dt", "0", "--out", csv_path], "--dt must be a positive")
    # A step count that is not representable or not sane is refused before anything runs.
    expect_error(["simulate", ur5, "--time", "1", "--dt", "1e-300", "--out", csv_path],
                 "would take 1e+300 steps; at most 1e+08")
    expect_error(["simulate", ur5, "--time", "2e9", "--out", csv_path], "at most 1e+08")
    expect_error(["simulate", ur5, "--time", "1", "--dt", "2", "--out", csv_path], "at most --time")
    expect_error(["simulate", ur5, "--time", "-1", "--out", csv_path], "--time must be a positive, finite")
    for bad in ("inf", "nan"):
        expect_error(["simulate", ur5, "--time", bad, "--out", csv_path], "--time must be a positive, finite")
        expect_error(["simulate", ur5, "--time", "1", "--dt", bad, "--out", csv_path], "--dt must be a positive, finite")
    expect_error(["simulate", ur5, "--time", "1", "--out", csv_path, "--q0", "1,2"], "--q0 needs 6")
    expect_error(["simulate", ur5, "--time", "1", "--out", csv_path, "--integrator", "leapfrog"], "rk4 or euler")
    expect_error(["simulate", ur5, "--time", "1", "--out", "/nonexistent/x.csv"], "cannot write")


def csv_rows(path):
    with open(path) as f:
        return [line.rstrip("\n").split(",") for line in f][1:]


def case_simulate_limits():
    ur5 = robot_path("ur5")
    q0 = "0.3,-1.0,1.2,-0.5,0.8,0.1"
    # --dt that does not divide --time: one shorter last step lands on --time.
    out = os.path.join(ARGS.work, "short_last.csv")
    p = run(["simulate", ur5, "--time", "0.1", "--dt", "0.03", "--out", out, "--q0", q0])
    times = [float(r[0]) for r in csv_rows(out)]
    check(len(times) == 4, f"{len(times)} rows, expected 4 (0.03, 0.06, 0.09, 0.1)")
    check(max(abs(t - e) for t, e in zip(times, [0.03, 0.06, 0.09, 0.1])) < 1e-15, f"step times {times}")
    check(times[-1] == 0.1, f"last time {times[-1]!r}, expected exactly 0.1")
    check("simulated 4 steps of 0.03 s (the last one 0.01 s)" in p.stdout and "to t = 0.1 s" in p.stdout, p.stdout)
    # Equal steps: one row per step, the last at --time.
    out = os.path.join(ARGS.work, "even.csv")
    run(["simulate", ur5, "--time", "1", "--dt", "0.1", "--out", out, "--q0", q0])
    times = [float(r[0]) for r in csv_rows(out)]
    check(len(times) == 10 and times[-1] == 1.0, f"step times {times}")
    # Energy drift: a warning stating the relative drift, success otherwise.
    # (Without the limits: the flailing arm passes +-2 pi after 1 s, and the
    # damped limit springs would take energy out.)
    out = os.path.join(ARGS.work, "drift.csv")
    p = run(["simulate", ur5, "--time", "2", "--dt", "0.05", "--q0", q0, "--out", out, "--limits", "off"])
    check("modyn: warning:" in p.stderr and "relative drift of 0.02" in p.stderr and "smaller --dt" in p.stderr,
          f"no drift warning: {p.stderr!r}")
    check(os.path.exists(out), "the drifting (but finite) run wrote no CSV")
    p = run(["simulate", ur5, "--time", "0.5", "--dt", "0.001", "--q0", q0, "--out", out])
    check(p.stderr == "", f"a good run warns: {p.stderr!r}")
    # Blow-up: RK4 with 0.3 s steps from the neutral pose diverges (14.7 J -> 5e10 J
    # at 0.9 s); it fails with the time, and leaves no CSV, partial or temporary.
    out = os.path.join(ARGS.work, "blowup.csv")
    if os.path.exists(out):
        os.remove(out)
    expect_error(["simulate", ur5, "--time", "3", "--dt", "0.3", "--out", out], "ur5.urdf: simulation failed at t = 0.9 s",
                 "the integration diverged (energy 14.6892 J -> ", "no CSV written")
    check(not os.path.exists(out), "a failed run left its CSV")
    leftovers = [f for f in os.listdir(ARGS.work) if ".tmp-" in f]
    check(leftovers == [], f"temporary files left: {leftovers}")
    # A failed run leaves an existing file as it was.
    with open(out, "w") as f:
        f.write("previous\n")
    expect_error(["simulate", ur5, "--time", "3", "--dt", "0.3", "--out", out], "simulation failed")
    check(open(out).read() == "previous\n", "a failed run changed the existing CSV")


def case_simulate_palletizer():
    """Joint limits act as springs: the palletizer released from rest bounces on them."""
    pal = os.path.join(ARGS.source, "models", "palletizer.yaml")
    out = os.path.join(ARGS.work, "palletizer.csv")
    if os.path.exists(out):
        os.remove(out)
    # Without limits it folds its upper parallelogram at 0.58 s and stops there.
    expect_error(["simulate", pal, "--time", "3", "--out", out, "--limits", "off"],
                 "connecting rod 'upper_rod' is at a singular configuration")
    check(not os.path.exists(out), "a failed run wrote its CSV")
    # With them (the default) it runs the 3 s, the damped contacts taking energy out.
    p = run(["simulate", pal, "--time", "3", "--out", out])
    check(len(csv_rows(out)) == 3000, "palletizer run not complete")
    words = p.stdout.split()
    e0, e1 = float(words[words.index("energy") + 1]), float(words[words.index("->") + 1])
    check(e1 < e0 - 100.0, f"energy {e0} -> {e1}: the damped limits took nothing out")
    check(p.stderr == "", f"warning: {p.stderr!r}")
    # Undamped limit springs keep the energy (to the integration error at the contacts).
    p = run(["simulate", pal, "--time", "1", "--out", out, "--limit-damping-ratio", "0"])
    words = p.stdout.split()
    e0, e1 = float(words[words.index("energy") + 1]), float(words[words.index("->") + 1])
    check(abs(e1 - e0) < 1e-3 * abs(e0), f"undamped limits: energy {e0} -> {e1}")
    # A start outside the limits is an error naming the joint, its value and its limits.
    os.remove(out)
    expect_error(["simulate", pal, "--time", "1", "--out", out, "--q0", "0,1.2,0,0"],
                 "palletizer.yaml: --q0:", "joint 'R2' at 1.2 rad, outside its limits [-0.9, 0.9]",
                 "--limits off")
    check(not os.path.exists(out), "a refused start wrote a CSV")
    # R4 (dependent, = -(R2 + R3)) has limits too: R2 + R3 = 1.4 is outside them.
    expect_error(["simulate", pal, "--time", "1", "--out", out, "--q0", "0,0.7,0.7,0"],
                 "joint 'R4' at -1.4 rad, outside its limits [-1.3, 1.3]")
    run(["simulate", pal, "--time", "0.01", "--out", out, "--q0", "0,1.2,0,0", "--limits", "off"])
    expect_error(["simulate", pal, "--time", "1", "--out", out, "--limits", "of"], "--limits must be springs or off")
    expect_error(["simulate", pal, "--time", "1", "--out", out, "--limit-frequency", "0"],
                 "--limit-frequency must be a positive")
    expect_error(["simulate", pal, "--time", "1", "--out", out, "--limit-damping-ratio", "-1"],
                 "--limit-damping-ratio must be a finite number >= 0")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--modyn", required=True)
    ap.add_argument("--shared", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--model", help="model file for compute_reference (default: the shared URDF)")
    ap.add_argument("case")
    ap.add_argument("robot", nargs="?")
    ARGS = ap.parse_args()
    # One work directory per test case: ctest runs cases in parallel.
    ARGS.work = os.path.join(ARGS.work, ARGS.case + ("_" + ARGS.robot if ARGS.robot else ""))
    os.makedirs(ARGS.work, exist_ok=True)
    cases = {"info_json": case_info_json, "info_text": case_info_text, "info_yaml": case_info_yaml,
             "errors": case_errors, "simulate": case_simulate, "closed_loop": case_closed_loop,
             "simulate_limits": case_simulate_limits,
             "simulate_palletizer": case_simulate_palletizer, "compute_messages": case_compute_messages,
             "compute_stream": case_compute_stream,
             "compute_reference": lambda: case_compute_reference(ARGS.robot)}
    try:
        cases[ARGS.case]()
    except Failure as e:
        print(f"FAIL: {e}", file=sys.stderr)
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
