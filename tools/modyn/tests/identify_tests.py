#!/usr/bin/env python3
"""Tests of `modyn identify`, run by ctest (tools/modyn/CMakeLists.txt).

  identify_tests.py --modyn EXE --source DIR --shared DIR --work DIR CASE

CASE: identify_ur5 (--simulate a perturbed UR5, identify the nominal from it:
rms_tau_after tiny against rms_tau_before; the written URDF, used as the model
of a second run on the same data, predicts the torques from the start, which
checks the file and not only the report), identify_friction (friction added
to the simulation, recovered by --friction), identify_positions (t, q, tau
only: differentiated), identify_palletizer (closed loops, rods with mass),
identify_consistent (noisy data, --consistent: no non-physical body),
identify_errors (malformed files: exit status 1 and FILE:LINE:COLUMN).
Only the Python standard library is used.
"""
import json
import os

from clitest import check, run_case, run_modyn


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, ["identify"] + args, expect_ok)


def work(name):
    os.makedirs(ARGS.work, exist_ok=True)
    return os.path.join(ARGS.work, name)


def ur5():
    return os.path.join(ARGS.shared, "robots", "ur5.urdf")


def identify_json(model, data, extra=()):
    return json.loads(run([model, "--data", data, "--json"] + list(extra)).stdout)


def case_ur5():
    data = work("ur5_sim.csv")
    run([ur5(), "--simulate", data, "--perturb", "0.2", "--duration", "20", "--rate", "20"])
    out, report = work("ur5_identified.urdf"), work("ur5_report.json")
    run([ur5(), "--data", data, "--out", out, "--report", report])
    r = json.load(open(report))
    for key in ["rms_tau_before", "rms_tau_after", "base_parameters", "condition_number"]:
        check(key in r, f"report has no '{key}'")
    check(r["rms_tau_before"] > 0.1, f"rms before {r['rms_tau_before']}")
    check(r["rms_tau_after"] < 1e-8 * r["rms_tau_before"], f"rms after {r['rms_tau_after']}")
    check(all({"name", "value", "standard_deviation"} <= set(b) for b in r["base_parameters"]),
          "base parameter entries")
    check(any(" + " in b["name"] or " - " in b["name"] for b in r["base_parameters"]),
          "no combination named")
    # The written model reproduces the data on its own.
    again = identify_json(out, data)
    check(again["rms_tau_before"] < 1e-6 * r["rms_tau_before"],
          f"identified URDF: rms before {again['rms_tau_before']}")


def case_friction():
    data = work("ur5_friction.csv")
    run([ur5(), "--simulate", data, "--duration", "20", "--rate", "20", "--viscous", "0.7",
         "--coulomb", "1.5"])
    plain = identify_json(ur5(), data)
    r = identify_json(ur5(), data, ["--friction"])
    check(plain["rms_tau_after"] > 0.1, f"without --friction rms {plain['rms_tau_after']}")
    check(r["rms_tau_after"] < 1e-8, f"with --friction rms {r['rms_tau_after']}")
    check(len(r["friction"]) == 6, f"friction of {len(r['friction'])} joints")
    for joint, f in r["friction"].items():
        check(abs(f["viscous"] - 0.7) < 1e-7 and abs(f["coulomb"] - 1.5) < 1e-7, f"{joint}: {f}")


def case_positions():
    data = work("ur5_positions.csv")
    run([ur5(), "--simulate", data, "--perturb", "0.2", "--duration", "20", "--rate", "100",
         "--positions-only"])
    header = open(data).readline().strip().split(",")
    check(header[0] == "t" and not any(h.startswith("v_") for h in header), f"header {header}")
    r = identify_json(ur5(), data)
    check(r["derivatives"].startswith("savitzky-golay"), r["derivatives"])
    check(r["rms_tau_after"] < 1e-3 * r["rms_tau_before"],
          f"rms {r['rms_tau_before']} -> {r['rms_tau_after']}")


def case_palletizer():
    model = os.path.join(ARGS.source, "models", "palletizer.yaml")
    data = work("palletizer.csv")
    run([model, "--simulate", data, "--perturb", "0.2", "--duration", "20", "--rate", "20"])
    r = identify_json(model, data)
    check(r["rms_tau_before"] > 1.0, f"rms before {r['rms_tau_before']}")
    check(r["rms_tau_after"] < 1e-8 * r["rms_tau_before"], f"rms after {r['rms_tau_after']}")
    names = [p["name"] for p in r["parameters"]]
    check("lower_rod.m" in names and "upper_rod.m" in names, "rod masses are not parameters")
    # URDF cannot hold the loops: a clear error, no file.
    out = work("palletizer.urdf")
    p = run([model, "--data", data, "--out", out], expect_ok=False)
    check(p.returncode == 1 and "loop" in p.stderr, f"{p.returncode} {p.stderr!r}")
    # The model format holds them: identified from the same data, the written
    # model fits it as the report says (identify's own rms on the re-read model).
    out = work("palletizer_identified.yaml")
    cs = identify_json(model, data, ["--consistent", "--out", out])
    again = identify_json(out, data)
    check(abs(again["rms_tau_before"] - cs["rms_tau_after"]) < 1e-9 * r["rms_tau_before"],
          f"re-read model: rms {again['rms_tau_before']}, identified {cs['rms_tau_after']}")


def case_consistent():
    data = work("ur5_noisy.csv")
    run([ur5(), "--simulate", data, "--perturb", "0.2", "--duration", "2", "--rate", "10",
         "--noise", "2", "--harmonics", "2", "--seed", "3"])
    ls = identify_json(ur5(), data)
    cs = identify_json(ur5(), data, ["--consistent"])
    check(cs["consistent"] and cs["non_physical"] == "", f"consistent: {cs['non_physical']!r}")
    check(cs["rms_tau_after"] < 1.2 * ls["rms_tau_least_squares"],
          f"consistent rms {cs['rms_tau_after']} vs LS {ls['rms_tau_least_squares']}")


def case_errors():
    data = work("ur5_good.csv")
    run([ur5(), "--simulate", data, "--duration", "5", "--rate", "10"])
    lines = open(data).read().splitlines()
    header = lines[0].split(",")

    def variant(name, text, needles):
        path = work(name)
        with open(path, "w") as f:
            f.write(text)
        p = run([ur5(), "--data", path], expect_ok=False)
        check(p.returncode == 1, f"{name}: exit {p.returncode} {p.stderr!r}")
        for n in needles:
            check(n in p.stderr, f"{name}: '{n}' not in {p.stderr!r}")
        check(p.stdout == "", f"{name}: wrote {p.stdout!r}")

    bad = list(header)
    bad[2] = "q_elbow"
    col = len(",".join(header[:2])) + 2
    variant("bad_name.csv", "\n".join([",".join(bad)] + lines[1:]) + "\n",
            [f"bad_name.csv:1:{col}:", "unknown column 'q_elbow'"])
    missing = [h for h in header if h != "v_wrist_2_joint"]
    idx = header.index("v_wrist_2_joint")
    rows = [",".join(c for k, c in enumerate(l.split(",")) if k != idx) for l in lines[1:]]
    variant("missing.csv", "\n".join([",".join(missing)] + rows) + "\n",
            ["missing.csv:1:", "missing column 'v_wrist_2_joint'", "joint 'wrist_2_joint'"])
    short = lines[1:]
    short[2] = ",".join(short[2].split(",")[:-1])
    variant("count.csv", "\n".join([lines[0]] + short) + "\n",
            ["count.csv:4:", f"{len(header) - 1} values", f"header has {len(header)} columns"])
    nan = lines[1:]
    cells = nan[4].split(",")
    cells[3] = "nan"
    nan[4] = ",".join(cells)
    col = len(",".join(cells[:3])) + 2
    variant("nan.csv", "\n".join([lines[0]] + nan) + "\n",
            [f"nan.csv:6:{col}:", "not finite", f"column '{header[3]}'"])
    word = lines[1:]
    cells = word[0].split(",")
    cells[1] = "1.2.3"
    word[0] = ",".join(cells)
    variant("word.csv", "\n".join([lines[0]] + word) + "\n",
            ["word.csv:2:3:", "'1.2.3' is not a number"])
    variant("few.csv", "\n".join(lines[:4]) + "\n", ["few.csv:4:1:", "3 data rows", "base parameters"])
    p = run([ur5()], expect_ok=False)
    check(p.returncode == 1 and "--data" in p.stderr, f"no data: {p.stderr!r}")
    p = run([ur5(), "--data", data, "--out", work("x.txt")], expect_ok=False)
    check(p.returncode == 1 and ".yaml, .yml or .urdf" in p.stderr, f"txt out: {p.stderr!r}")


CASES = {"identify_ur5": case_ur5, "identify_friction": case_friction,
         "identify_positions": case_positions, "identify_palletizer": case_palletizer,
         "identify_consistent": case_consistent, "identify_errors": case_errors}

if __name__ == "__main__":
    run_case(CASES, ["--modyn", "--source", "--shared", "--work"], globals())
