#!/usr/bin/env python3
"""Tests of `modyn design`, run by ctest (tools/modyn/CMakeLists.txt).

  design_tests.py --modyn EXE --source DIR --work DIR CASE

CASE is one of: design_enumerate, design_genetic, design_errors, design_parallel,
design_parallel_errors. The task's
poses are tool positions of a 3-dof arm (yaw, shoulder, linear axis), computed by `modyn assemble` and
`modyn compute`; the design's best assembly is read back by `modyn assemble`
and its tool positions at the reported q checked by `modyn compute`. Only the
Python standard library is used.
"""
import json
import math
import os
import xml.etree.ElementTree as ET

from clitest import check, run_case, run_modyn

ARGS = None

ARM = """name: arm3
base: base
links:
  - {name: base, module: BASE_PLATE}
  - {name: l1, module: CUBE100}
  - {name: l2, module: OFFSET300}
  - {name: tool, module: GRIPPER}
joints:
  - {name: j1, module: RD60}
  - {name: j2, module: RD60}
  - {name: j3, module: LA300}
aim:
  - [1, 0, 0]
  - [1, 5, 0]
  - [0, 1, 2]
  - [0, 0, 1]
"""
QS = [[0.3, 0.5, 0.05], [-1.0, 0.9, 0.12], [2.0, -0.4, 0.2], [0.8, 1.1, 0.25]]
INVENTORY = "{RD60: 2, LA300: 1, CUBE100: 1, OFFSET300: 1, ELBOW90: 1}"


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, args, expect_ok)


def catalogue():
    return os.path.join(ARGS.source, "models", "modules_catalog.yaml")


def write(name, text):
    path = os.path.join(ARGS.work, name)
    with open(path, "w") as f:
        f.write(text if isinstance(text, str) else json.dumps(text))
    return path


def tool_positions(model, names, qs):
    states = write("states.json", {"joint_names": names, "states": [{"q": q} for q in qs]})
    got = json.loads(run(["compute", model, "--frame", "tool", "--states", states]).stdout)["states"]
    return [[s["pose"][3], s["pose"][7], s["pose"][11]] for s in got]


def task_text(poses, inventory=INVENTORY, extra=""):
    lines = "".join(f"  - {{xyz: [{p[0]!r}, {p[1]!r}, {p[2]!r}]}}\n" for p in poses)
    return ("base: {module: BASE_PLATE}\ntool: {module: GRIPPER}\ninventory: " + inventory +
            "\nposes:\n" + lines + "ik: {restarts: 4}\n" + extra)


def three_dof_task():
    model = os.path.join(ARGS.work, "arm3.yaml")
    run(["assemble", catalogue(), write("arm3_assembly.yaml", ARM), "--out", model])
    poses = tool_positions(model, ["j1", "j2", "j3"], QS)
    return write("task.yaml", task_text(poses)), poses


def case_design_enumerate():
    task, poses = three_dof_task()
    out = os.path.join(ARGS.work, "out")
    p = run(["design", catalogue(), task, "--out", out, "--objective", "dof", "--threads", "2"])
    check("distinct robots" in p.stdout and "rank  modules  dof" in p.stdout, p.stdout)
    for f in ("best.yaml", "best_model.yaml", "ranking.json", "best.svg"):
        check(os.path.exists(os.path.join(out, f)), f"{f} not written")
    ranking = json.load(open(os.path.join(out, "ranking.json")))
    best = ranking["ranking"][0]
    check(best["dof"] == 3 and best["feasible"], f"best: {best}")
    check(ranking["distinct"] == ranking["evaluations"] and ranking["distinct"] < ranking["sequences"],
          f"counts {ranking['distinct']} {ranking['evaluations']} {ranking['sequences']}")
    # The written assembly, read back by modyn assemble, reaches every pose at the reported q.
    model = os.path.join(ARGS.work, "best_assembled.yaml")
    run(["assemble", catalogue(), os.path.join(out, "best.yaml"), "--out", model])
    names = [f"j{k + 1}" for k in range(best["dof"])]
    qs = [pr["q"] for pr in best["poses"]]
    for which in (model, os.path.join(out, "best_model.yaml")):
        for got, want in zip(tool_positions(which, names, qs), poses):
            err = max(abs(a - b) for a, b in zip(got, want))
            check(err < 1e-4, f"{which}: tool at {got}, the task asks {want}")
    # modyn info reads best.yaml on its own (its catalog key is relative to it).
    run(["info", os.path.join(out, "best.yaml")])
    svg = ET.parse(os.path.join(out, "best.svg")).getroot()
    check(svg.tag.endswith("svg") and len(svg.findall(".//{http://www.w3.org/2000/svg}polyline")) == 2 * len(poses),
          "best.svg: one polyline per pose and view")
    j = json.loads(run(["design", catalogue(), task, "--out", out, "--objective", "dof", "--json"]).stdout)
    check(j["ranking"][0]["assembly"] == best["assembly"], "--json: another best")


def case_design_genetic():
    task, _ = three_dof_task()
    results = []
    for threads in ("1", "2"):
        out = os.path.join(ARGS.work, "out" + threads)
        run(["design", catalogue(), task, "--out", out, "--method", "genetic", "--seed", "3",
             "--population", "16", "--generations", "6", "--objective", "mass", "--threads", threads])
        r = json.load(open(os.path.join(out, "ranking.json")))
        del r["seconds"]
        results.append(r)
    check(results[0] == results[1], "the genetic search's answer depends on the thread count")
    check(results[0]["method"] == "genetic" and "distinct" not in results[0], "genetic: the counts")
    check(results[0]["ranking"][0]["feasible"], "genetic: no feasible design")


def case_design_errors():
    cat = catalogue()
    out = os.path.join(ARGS.work, "out")
    pose = [[0.3, 0.0, 0.3]]

    def fails(task_name, text, parts, extra_args=()):
        path = write(task_name, text)
        p = run(["design", cat, path, "--out", out] + list(extra_args), expect_ok=False)
        check(p.returncode != 0, f"{task_name}: accepted")
        for part in parts:
            check(part in p.stderr, f"{task_name}: '{part}' not in:\n{p.stderr}")

    fails("nan.yaml", task_text(pose).replace("0.3, 0.0", ".nan, 0.0", 1), ["nan.yaml:5:", "finite"])
    fails("unknown.yaml", task_text(pose, "{RD61: 2}"), ["unknown.yaml:3:", "'RD61'", "did you mean 'RD60'"])
    fails("empty.yaml", task_text(pose, "{}"), ["empty.yaml:3:", "non-empty mapping"])
    fails("far.yaml", task_text([[0.3, 0.0, 0.3], [3.0, 0.0, 0.3]], "{RD60: 2, OFFSET300: 1}"),
          ["far.yaml:6: no assembly of this inventory reaches pose 2; the nearest miss is", "m by BASE_PLATE"])
    check(os.path.exists(os.path.join(out, "ranking.json")), "ranking.json is written when nothing is feasible")
    fails("objective.yaml", task_text(pose, "{RD60: 2, OFFSET300: 1}"), ["unknown objective 'speed'"],
          ["--objective", "speed"])
    fails("method.yaml", task_text(pose, "{RD60: 2, OFFSET300: 1}"), ["--method must be"], ["--method", "random"])


def parallel_problem(extra_replacements=()):
    with open(os.path.join(ARGS.source, "models", "design", "stewart_problem.yaml")) as f:
        text = f.read()
    text = text.replace("samples: [3, 3, 3]", "samples: [2, 2, 2]").replace("grid: 5", "grid: 3")
    for a, b in extra_replacements:
        text = text.replace(a, b)
    return text


def case_design_parallel():
    """The design's model file, driven by `modyn compute` at leg lengths computed
    here from the report's variables (docs/design.md's geometry), puts the
    platform at the workspace's corners."""
    problem = write("problem.yaml", parallel_problem())
    out = os.path.join(ARGS.work, "out")
    j = json.loads(run(["design-parallel", problem, "--out", out, "--threads", "2", "--json"]).stdout)
    check(j["feasible"] and j["samples"] == 64 and j["samples_good"] == 64, f"report: {j}")
    check(1.0 <= j["worst_condition"] <= 50.0 and j["mean_condition"] <= j["worst_condition"], "conditions")
    v = j["verification"]
    check(v["loops_closed"] == 64 and v["position_error"] < 1e-9 and v["parallel_sign_constant"], f"verification {v}")
    with open(os.path.join(out, "report.json")) as f:
        check(json.load(f)["design"] == j["design"], "report.json is what --json printed")
    model = os.path.join(out, "best_model.yaml")
    info = json.loads(run(["info", model, "--json"]).stdout)
    check(info["nq"] == 6, f"the model has {info['nq']} coordinates")
    d = j["design"]
    deg = math.pi / 180

    def joints(radius, separation):
        pts = []
        for k in range(6):
            t = (k // 2) * 2 * math.pi / 3 + (-1 if k % 2 == 0 else 1) * separation * deg / 2
            pts.append([radius * math.cos(t), radius * math.sin(t), 0.0])
        return pts

    a = joints(d["base_radius"], d["base_separation_deg"])
    b = joints(d["platform_radius"], d["platform_separation_deg"])
    targets, states = [], []
    for corner in [(-1, -1, -1), (1, 1, 1), (1, -1, 1)]:
        p = [0.05 * corner[0], 0.05 * corner[1], 0.8 + 0.04 * corner[2]]
        r, pi, y = 5 * deg * corner[0], 5 * deg * corner[1], 10 * deg * corner[2]
        cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(pi), math.sin(pi), math.cos(y), math.sin(y)
        R = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
             [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
             [-sp, cp * sr, cp * cr]]
        lengths = []
        for k in range(6):
            w = [p[i] + sum(R[i][c] * b[k][c] for c in range(3)) - a[k][i] for i in range(3)]
            lengths.append(math.sqrt(sum(x * x for x in w)))
        targets.append((p, R))
        states.append({"q": lengths})
    path = write("legs.json", {"joint_names": [f"leg{k + 1}" for k in range(6)], "states": states})
    got = json.loads(run(["compute", model, "--frame", "platform", "--states", path]).stdout)["states"]
    for (p, R), s in zip(targets, got):
        T = s["pose"]
        err = max(abs(T[3] - p[0]), abs(T[7] - p[1]), abs(T[11] - p[2]))
        err_r = max(abs(T[4 * i + c] - R[i][c]) for i in range(3) for c in range(3))
        check(err < 1e-9 and err_r < 1e-9, f"platform at {T}, expected {p} {R}")


def case_design_parallel_errors():
    out = os.path.join(ARGS.work, "out")

    def fails(name, text, parts):
        path = write(name, text)
        p = run(["design-parallel", path, "--out", out], expect_ok=False)
        check(p.returncode == 1, f"{name}: exit {p.returncode}")
        for part in parts:
            check(part in p.stderr, f"{name}: '{part}' not in:\n{p.stderr}")

    fails("family.yaml", parallel_problem([("family: stewart", "family: delta")]),
          ["family.yaml:6:", "must be 'stewart'"])
    fails("nan.yaml", parallel_problem([("center: [0, 0, 0.8]", "center: [0, .nan, 0.8]")]),
          ["nan.yaml:17:", "center"])
    fails("range.yaml", parallel_problem([("[0.35, 0.6]", "[0.6, 0.35]")]), ["range.yaml:8:", "lower <= upper"])
    fails("large.yaml", parallel_problem([("half_extents: [0.05, 0.05, 0.04]", "half_extents: [0.05, 0.05, 0.5]")]),
          ["large.yaml:16: no design within the ranges and modules has the required workspace", "pose ",
           "of module 'LA"])
    check(os.path.exists(os.path.join(out, "report.json")), "report.json is written when nothing is feasible")


if __name__ == "__main__":
    run_case({"design_enumerate": case_design_enumerate, "design_genetic": case_design_genetic,
              "design_errors": case_design_errors, "design_parallel": case_design_parallel,
              "design_parallel_errors": case_design_parallel_errors}, ["--modyn", "--source", "--work"], globals())
