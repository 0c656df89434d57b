#!/usr/bin/env python3
"""Tests of `modyn codegen`, run by ctest (tools/modyn/CMakeLists.txt).

  codegen_tests.py --modyn EXE --shared DIR --source DIR --work DIR CASE

robot_ROBOT: generates C for ../shared/robots/ROBOT.urdf, compiles it with the
system's C compiler (C99, -Wall -Wextra -pedantic -Werror) together with a small
driver that evaluates the states of ../shared/robots/reference/ROBOT.json, and
compares with those reference values (Pinocchio's): the end-effector pose from
PREFIX_fk, its Jacobian from PREFIX_jacobian, tau from PREFIX_rnea, M from PREFIX_crba and qdd from PREFIX_aba, to
1e-9 relative as `modyn compute` is checked. errors: what the command refuses.
Only the Python standard library is used.
"""
import json
import os
import shutil
import subprocess

from clitest import check, run_case, run_modyn

CC = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, args, expect_ok)


def c_array(name, values):
    return f"static const double {name}[] = {{{', '.join(repr(float(x)) for x in values) or '0'}}};\n"


def robot_case(robot):
    def case():
        check(CC is not None, "no C compiler (cc, gcc or clang) on PATH")
        ref_path = os.path.join(ARGS.shared, "robots", "reference", robot + ".json")
        with open(ref_path) as f:
            ref = json.load(f)
        out_dir = os.path.join(ARGS.work, robot)
        shutil.rmtree(out_dir, ignore_errors=True)
        urdf = os.path.join(ARGS.shared, "robots", robot + ".urdf")
        info = json.loads(run(["codegen", urdf, "--out", out_dir, "--prefix", "robot", "--frame",
                               ref["end_effector_link"], "--json"]).stdout)
        check(info["prefix"] == "robot", f"prefix {info['prefix']!r}")
        names = [f["name"] for f in info["functions"]]
        check(names == ["robot_fk", "robot_jacobian", "robot_rnea", "robot_gravity", "robot_crba", "robot_aba"],
              f"functions {names}")
        n = ref["dof"]
        check(info["nv"] == n, f"nv {info['nv']} != {n}")
        states = ref["states"]
        driver = ['#include <stdio.h>\n#include <string.h>\n#include "robot.h"\n']
        driver.append(c_array("Q", [x for s in states for x in s["q"]]))
        driver.append(c_array("V", [x for s in states for x in s["v"]]))
        driver.append(c_array("A", [x for s in states for x in s["a"]]))
        driver.append(c_array("TAU", [x for s in states for x in s["tau_rnea"]]))
        driver.append(f"""
int main(void) {{
  static double T[12 * ROBOT_NFRAMES], J[6 * ROBOT_NV], tau[ROBOT_NV], M[ROBOT_NV * ROBOT_NV], qdd[ROBOT_NV];
  int s, k, f = -1;
  for (k = 0; k < ROBOT_NFRAMES; ++k)
    if (strcmp(robot_frame_names[k], "{ref['end_effector_link']}") == 0) f = k;
  if (f < 0) return 3;
  printf("[");
  for (s = 0; s < {len(states)}; ++s) {{
    const double* q = Q + s * ROBOT_NQ;
    robot_fk(q, T);
    robot_jacobian(q, J);
    robot_rnea(q, V + s * ROBOT_NV, A + s * ROBOT_NV, tau);
    robot_crba(q, M);
    robot_aba(q, V + s * ROBOT_NV, TAU + s * ROBOT_NV, qdd);
    printf("%s{{\\"pose\\": [", s ? ", " : "");
    for (k = 0; k < 12; ++k) printf("%s%.17g", k ? ", " : "", T[12 * f + k]);
    printf("], \\"J\\": [");
    for (k = 0; k < 6 * ROBOT_NV; ++k) printf("%s%.17g", k ? ", " : "", J[k]);
    printf("], \\"tau\\": [");
    for (k = 0; k < ROBOT_NV; ++k) printf("%s%.17g", k ? ", " : "", tau[k]);
    printf("], \\"M\\": [");
    for (k = 0; k < ROBOT_NV * ROBOT_NV; ++k) printf("%s%.17g", k ? ", " : "", M[k]);
    printf("], \\"qdd\\": [");
    for (k = 0; k < ROBOT_NV; ++k) printf("%s%.17g", k ? ", " : "", qdd[k]);
    printf("]}}");
  }}
  printf("]\\n");
  return 0;
}}
""")
        with open(os.path.join(out_dir, "driver.c"), "w") as f:
            f.write("".join(driver))
        exe = os.path.join(out_dir, "driver")
        p = subprocess.run([CC, "-std=c99", "-O1", "-Wall", "-Wextra", "-pedantic", "-Werror", "-o", exe,
                            os.path.join(out_dir, "driver.c"), os.path.join(out_dir, "robot.c"), "-lm"],
                           capture_output=True, text=True, timeout=600)
        check(p.returncode == 0, f"the generated C does not compile:\n{p.stderr[:3000]}")
        p = subprocess.run([exe], capture_output=True, text=True, timeout=60)
        check(p.returncode == 0, f"the driver exited {p.returncode}")
        got = json.loads(p.stdout)
        worst = {}
        for k, (g, r) in enumerate(zip(got, states)):
            # fk: R row-major then p; the reference: a 4x4 row-major transform.
            pose = [r["ee_pose"][4 * i + j] for i in range(3) for j in range(3)] + \
                   [r["ee_pose"][4 * i + 3] for i in range(3)]
            for key, values, expected in (("pose", g["pose"], pose), ("J", g["J"], r["ee_jacobian"]),
                                          ("tau", g["tau"], r["tau_rnea"]),
                                          ("M", g["M"], r["mass_matrix"]), ("qdd", g["qdd"], r["aba_ddq"])):
                check(len(values) == len(expected), f"state {k}: {key} has {len(values)} numbers")
                scale = 1.0 + max(abs(x) for x in expected)
                d = max(abs(a - b) for a, b in zip(values, expected)) / scale
                check(d <= 1e-9, f"state {k}: {key} differs from the reference by {d:.3g} (relative)")
                worst[key] = max(worst.get(key, 0.0), d)
        print(f"{robot}: {len(states)} states, " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    return case


def case_errors():
    delta = os.path.join(ARGS.source, "models", "delta.yaml")
    ur5 = os.path.join(ARGS.shared, "robots", "ur5.urdf")
    for args, needle in (([delta], "closed numerically"),
                         ([ur5, "--functions", "rnea,jacobian2"], "unknown function 'jacobian2'"),
                         ([ur5, "--prefix", "my-robot"], "not a C identifier")):
        p = run(["codegen"] + args + ["--out", os.path.join(ARGS.work, "bad")], expect_ok=False)
        check(p.returncode == 1, f"codegen {args}: exit {p.returncode}, expected 1")
        check(needle in p.stderr, f"codegen {args}: stderr lacks {needle!r}:\n{p.stderr}")
    p = run(["codegen", ur5], expect_ok=False)
    check(p.returncode == 2 and "--out" in p.stderr, f"no --out: exit {p.returncode}\n{p.stderr}")


CASES = {"errors": case_errors}
for r in ("ur5", "panda", "iiwa14", "solo12", "romeo_small"):
    CASES["robot_" + r] = robot_case(r)

if __name__ == "__main__":
    run_case(CASES, ["--modyn", "--shared", "--source", "--work"], globals())
