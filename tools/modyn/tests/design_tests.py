#!/usr/bin/env python3
"""Tests of `modyn design`, run by ctest (tools/modyn/CMakeLists.txt).

  design_tests.py --modyn EXE --source DIR --work DIR CASE

CASE is one of: design_enumerate, design_genetic, design_errors. The task's
poses are tool positions of a 3-dof arm (yaw, shoulder, linear axis), computed by `modyn assemble` and
`modyn compute`; the design's best assembly is read back by `modyn assemble`
and its tool positions at the reported q checked by `modyn compute`. Only the
Python standard library is used.
"""
import json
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


if __name__ == "__main__":
    run_case({"design_enumerate": case_design_enumerate, "design_genetic": case_design_genetic,
              "design_errors": case_design_errors}, ["--modyn", "--source", "--work"], globals())
