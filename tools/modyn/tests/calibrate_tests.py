#!/usr/bin/env python3
"""Tests of `modyn calibrate`, run by ctest (tools/modyn/CMakeLists.txt).

  calibrate_tests.py --modyn EXE --shared DIR --source DIR --work DIR CASE

CASE: calibrate_ur5 (a simulated UR5 experiment written by --simulate,
calibrated from its files: RMS position error below 1e-9 m from above 1e-3 m;
the calibrated YAML and URDF read back by `modyn compute` predict the
validation poses to 1e-9; the report's keys; the plot), calibrate_position_only
(the frame's orientation parameters reported unidentifiable; a file without
orientation columns is position only), calibrate_noise (noise of 0.05 mm and
0.01 deg: validation RMS within twice the noise of a measured point, sqrt(3)
sigma; against the exact validation poses below sigma), calibrate_errors (every
malformed file: exit status 1 and a message naming file:line:column),
calibrate_select (--select K --candidates: K configurations written, their
rows those of the candidates file).
Only the Python standard library is used.
"""
import csv
import json
import math
import os

from clitest import check, run_case, run_modyn


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, ["calibrate"] + args, expect_ok)


def work(*parts):
    path = os.path.join(ARGS.work, *parts)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    return path


def ur5():
    return os.path.join(ARGS.shared, "robots", "ur5.urdf")


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def simulate(name, extra=()):
    d = work(name, "experiment", "x")[:-2]
    run([ur5(), "--frame", "tool0", "--simulate", d, "--seed", "3"] + list(extra))
    for f in ["measurements.csv", "validation.csv", "validation_exact.csv", "true_model.yaml",
              "true_errors.json"]:
        check(os.path.isfile(os.path.join(d, f)), f"--simulate wrote no {f}")
    return d


def compute_positions(model, header, rows):
    """Positions of tool0 that `modyn compute` gives for the rows' joint values."""
    joints = [h for h in header if h not in ("x", "y", "z", "qx", "qy", "qz", "qw")]
    states = {"joint_names": joints, "states": [{"q": r[:len(joints)]} for r in rows]}
    path = work("states.json")
    with open(path, "w") as f:
        json.dump(states, f)
    out = json.loads(run_modyn(ARGS.modyn, ["compute", model, "--frame", "tool0", "--states", path]).stdout)
    return [(s["pose"][3], s["pose"][7], s["pose"][11]) for s in out["states"]]


def max_position_error(model, csv_path):
    header, rows = read_csv(csv_path)
    ix = [header.index(c) for c in ("x", "y", "z")]
    predicted = compute_positions(model, header, rows)
    return max(math.dist(p, [r[i] for i in ix]) for p, r in zip(predicted, rows))


def case_ur5():
    d = simulate("ur5")
    truth = json.load(open(os.path.join(d, "true_errors.json")))
    check(truth["frame"] == "tool0" and len(truth["parameters"]) > 30, "true_errors.json")
    # The true model reproduces the exact validation poses.
    check(max_position_error(os.path.join(d, "true_model.yaml"), os.path.join(d, "validation_exact.csv")) < 1e-12,
          "true_model.yaml does not reproduce its measurements")
    for ext in ("yaml", "urdf"):
        out = work("ur5", f"calibrated.{ext}")
        report = work("ur5", f"report_{ext}.json")
        plot = work("ur5", f"plot_{ext}.svg")
        p = run([ur5(), "--frame", "tool0", "--measurements", os.path.join(d, "measurements.csv"),
                 "--validation", os.path.join(d, "validation.csv"), "--out", out, "--report", report,
                 "--plot", plot])
        check("identification before" in p.stdout and "position rms (m)" in p.stdout,
              f"no before/after table:\n{p.stdout}")
        r = json.load(open(report))
        for key in ["rms_position_before", "rms_position_after", "max_position_after", "condition_number",
                    "rank", "unidentifiable", "parameters", "identification", "validation", "warning"]:
            check(key in r, f"report has no '{key}'")
        check(r["rms_position_before"] > 1e-3, f"rms before {r['rms_position_before']}")
        check(r["rms_position_after"] < 1e-9, f"rms after {r['rms_position_after']}")
        check(r["validation"]["after"]["max_position"] < 1e-9, "validation after")
        check(r["rank"] == 30, f"rank {r['rank']}")
        check(all(set(p) == {"name", "value", "standard_deviation"} for p in r["parameters"]), "parameters")
        # Re-read by modyn compute, the calibrated model predicts the validation poses.
        err = max_position_error(out, os.path.join(d, "validation.csv"))
        check(err < 1e-9, f"calibrated {ext} predicts the validation set to {err} m")
        svg = open(plot).read()
        check(svg.startswith("<") and "identification, after" in svg and "log10 m" in svg, "plot")
    # --json prints the report.
    j = json.loads(run([ur5(), "--frame", "tool0", "--measurements", os.path.join(d, "measurements.csv"),
                        "--out", work("ur5", "c.yaml"), "--json"]).stdout)
    check(j["rms_position_after"] < 1e-9 and j["validation"] is None, "--json")


def case_position_only():
    d = simulate("position_only")
    r = json.loads(run([ur5(), "--frame", "tool0", "--measurements", os.path.join(d, "measurements.csv"),
                        "--validation", os.path.join(d, "validation.csv"), "--position-only",
                        "--out", work("position_only", "c.yaml"), "--json"]).stdout)
    check(r["position_only"] and r["rank"] == 27, f"position-only rank {r['rank']}")
    names = " ".join(r["unidentifiable"])
    for axis in ("rx", "ry", "rz"):
        check(f"tool0.{axis}" in names, f"tool0.{axis} not named unidentifiable: {r['unidentifiable']}")
    check(r["validation"]["after"]["max_position"] < 1e-9, "position-only validation")
    # A file without orientation columns is position only by itself.
    header, rows = read_csv(os.path.join(d, "measurements.csv"))
    keep = [i for i, h in enumerate(header) if h not in ("qx", "qy", "qz", "qw")]
    path = work("position_only", "positions.csv")
    with open(path, "w") as f:
        f.write(",".join(header[i] for i in keep) + "\n")
        for row in rows:
            f.write(",".join(repr(row[i]) for i in keep) + "\n")
    r2 = json.loads(run([ur5(), "--frame", "tool0", "--measurements", path, "--out",
                         work("position_only", "c2.urdf"), "--json"]).stdout)
    check(r2["position_only"] and r2["rms_position_after"] < 1e-9, "positions-only file")


def case_noise():
    noise_p, noise_r = 5e-5, 0.01 * math.pi / 180
    d = simulate("noise", ["--noise-position", repr(noise_p), "--noise-orientation", repr(noise_r),
                           "--count", "80", "--validation-count", "40"])
    p = run([ur5(), "--frame", "tool0", "--measurements", os.path.join(d, "measurements.csv"),
             "--validation", os.path.join(d, "validation.csv"), "--out", work("noise", "c.yaml"),
             "--report", work("noise", "r.json")])
    print(p.stdout)
    r = json.load(open(work("noise", "r.json")))
    # The validation set is noisy too: its RMS distance to the truth is sqrt(3) noise.
    rms = r["validation"]["after"]["rms_position"]
    check(rms < 2 * math.sqrt(3) * noise_p, f"validation rms after {rms} m with noise {noise_p} m")
    check(r["validation"]["before"]["rms_position"] > 1e-3, "validation before")
    # Against the exact validation poses, the calibrated model's own error is
    # below the noise of one measurement coordinate.
    r = json.loads(run([ur5(), "--frame", "tool0", "--measurements", os.path.join(d, "measurements.csv"),
                        "--validation", os.path.join(d, "validation_exact.csv"), "--out",
                        work("noise", "c2.yaml"), "--json"]).stdout)
    model_rms = r["validation"]["after"]["rms_position"]
    check(model_rms < noise_p, f"calibrated model vs the exact poses: rms {model_rms} m")


def case_errors():
    d = simulate("errors", ["--count", "12", "--validation-count", "0"])
    header, rows = read_csv(os.path.join(d, "measurements.csv"))
    good = [",".join(repr(x) for x in r) for r in rows]

    def expect(name, lines, parts):
        path = work("errors", name + ".csv")
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        p = run([ur5(), "--frame", "tool0", "--measurements", path, "--out", work("errors", "c.yaml")],
                expect_ok=False)
        check(p.returncode == 1, f"{name}: exit {p.returncode}, stderr {p.stderr}")
        for part in parts:
            check(part in p.stderr, f"{name}: '{part}' not in: {p.stderr}")

    h = ",".join(header)
    n = len(header)
    expect("unknown_column", [h.replace("elbow_joint", "elbow")] + good,
           [f"{work('errors', 'unknown_column.csv')}:1:3: unknown column 'elbow'"])
    expect("missing_joint", [",".join(header[1:])] + [",".join(l.split(",")[1:]) for l in good],
           [":1:" + str(n) + ": missing column(s) 'shoulder_pan_joint'"])
    expect("missing_xyz", [",".join(header[:-5] + header[-4:])] + [",".join(l.split(",")[:-5] + l.split(",")[-4:]) for l in good],
           ["missing column(s) 'z'"])
    expect("partial_quaternion", [",".join(header[:-1])] + [",".join(l.split(",")[:-1]) for l in good],
           ["missing column(s) 'qw'"])
    expect("duplicate", [h + ",x"] + [l + ",0" for l in good], [f":1:{n + 1}: column 'x' appears twice"])
    expect("field_count", [h] + good[:4] + [",".join(good[4].split(",")[:-1])] + good[5:],
           [":6:" + str(n) + ": the row has " + str(n - 1) + " fields, the header " + str(n)])
    bad = good[2].split(",")
    bad[7] = "abc"
    expect("not_a_number", [h] + good[:2] + [",".join(bad)] + good[3:], [":4:8: column 'y': 'abc' is not a number"])
    bad[7] = "nan"
    expect("nan", [h] + good[:2] + [",".join(bad)] + good[3:], [":4:8: column 'y': nan is not a finite number"])
    bad[7] = "inf"
    expect("inf", [h] + good[:2] + [",".join(bad)] + good[3:], [":4:8: column 'y': inf is not a finite number"])
    bad = good[0].split(",")
    bad[-1] = "2"
    expect("quaternion", [h, ",".join(bad)] + good[1:], [":2:10: the quaternion (qx, qy, qz, qw) has norm"])
    expect("too_few", [h] + good[:3], [":4:1: too few rows: 3 measurement(s) of pose give 18 equations"])
    expect("empty", [h], [":2:1: the file has no measurement rows"])
    # Command-line mistakes.
    p = run([ur5(), "--frame", "nope", "--measurements", os.path.join(d, "measurements.csv"), "--out",
             work("errors", "c.yaml")], expect_ok=False)
    check(p.returncode == 1 and "nope" in p.stderr, f"unknown frame: {p.stderr}")
    p = run([ur5(), "--frame", "tool0", "--measurements", os.path.join(d, "measurements.csv"), "--out",
             work("errors", "c.txt")], expect_ok=False)
    check(p.returncode == 1 and ".yaml, .yml or .urdf" in p.stderr, f"bad --out: {p.stderr}")
    p = run([ur5(), "--frame", "tool0", "--out", work("errors", "c.yaml")], expect_ok=False)
    check(p.returncode == 1 and "--measurements" in p.stderr, f"no --measurements: {p.stderr}")


def case_select():
    d = simulate("select", ["--count", "60", "--validation-count", "0"])
    header, rows = read_csv(os.path.join(d, "measurements.csv"))
    joints = header[:6]
    # Candidates: the joint columns only, in another order.
    cand = work("select", "candidates.csv")
    with open(cand, "w") as f:
        f.write(",".join(reversed(joints)) + "\n")
        for r in rows:
            f.write(",".join(repr(x) for x in reversed(r[:6])) + "\n")
    out = work("select", "chosen.csv")
    j = json.loads(run([ur5(), "--frame", "tool0", "--select", "10", "--candidates", cand, "--out", out,
                        "--json"]).stdout)
    check(j["rank"] == 30 and len(j["chosen_lines"]) == 10, f"--select: {j}")
    check(j["o1"] > 0 and j["condition_number"] >= 1, "--select index")
    h2, chosen = read_csv(out)
    check(h2 == joints and len(chosen) == 10, f"chosen file {h2} {len(chosen)}")
    for line, row in zip(j["chosen_lines"], chosen):
        check(rows[line - 2][:6] == row, f"chosen row of line {line}")
    p = run([ur5(), "--frame", "tool0", "--select", "100", "--candidates", cand, "--out", out], expect_ok=False)
    check(p.returncode == 1 and "has only 60 candidate" in p.stderr, f"--select 100: {p.stderr}")
    p = run([ur5(), "--frame", "tool0", "--select", "4", "--candidates", cand, "--out", out], expect_ok=False)
    check(p.returncode == 1 and "fewer than the 30 directions" in p.stderr, f"--select 4: {p.stderr}")


CASES = {"calibrate_select": case_select, "calibrate_ur5": case_ur5, "calibrate_position_only": case_position_only,
         "calibrate_noise": case_noise, "calibrate_errors": case_errors}

if __name__ == "__main__":
    run_case(CASES, ["--modyn", "--shared", "--source", "--work"], globals())
