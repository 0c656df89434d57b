#!/usr/bin/env python3
"""Tests of what the `modyn` commands write for people and scripts, run by ctest.

  output_tests.py --modyn EXE --shared DIR --source DIR --work DIR CASE

CASE: simulate_plot (`modyn simulate --plot DIR`: SVG and PNG files of the joint
positions, velocities and energy; a 5000-step run thinned to at most 2001
samples that still end at the final time; the total energy of a conservative
RK4 run flat on the plot while the kinetic energy spans it; the legend names
every joint), ik_plot (`modyn ik --plot DIR`: solved-within curve, times and
errors, listed in the JSON output; failures get their own legend entry),
json_everywhere (every command takes --json and then prints one JSON document),
help (`modyn --help` lists every command with one line each), progress (a run of
more than a second draws a progress bar on a terminal's stderr and erases it;
into a pipe it draws nothing).
Only the Python standard library is used.
"""
import json
import os
import pty
import re
import struct
import subprocess
import threading

from clitest import check, run_case, run_modyn


def run(args, expect_ok=True):
    return run_modyn(ARGS.modyn, args, expect_ok)


def work(*parts):
    path = os.path.join(ARGS.work, *parts)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    return path


def ur5():
    return os.path.join(ARGS.shared, "robots", "ur5.urdf")


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    check(head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG file")
    check(head[12:16] == b"IHDR", f"{path}: no IHDR chunk first")
    return struct.unpack(">II", head[16:24])


def polylines(svg_path):
    """Each <polyline>'s points as a list of (x, y) pixels, in drawing order."""
    with open(svg_path) as f:
        text = f.read()
    lines = []
    for m in re.finditer(r'<polyline[^>]*points="([^"]*)"', text):
        lines.append([tuple(float(c) for c in p.split(",")) for p in m.group(1).split()])
    return lines, text


def case_simulate_plot():
    out = work("plots")
    csv_path = work("run.csv")
    q0 = "0.3,-1,0.5,0.2,0.1,0"
    p = run(["simulate", ur5(), "--time", "5", "--dt", "0.001", "--q0", q0, "--limits", "off", "--out", csv_path,
             "--plot", out, "--json"])
    summary = json.loads(p.stdout)
    check(summary["steps"] == 5000, summary)
    names = ["joint_positions", "joint_velocities", "energy"]
    for n in names:
        for ext in ("svg", "png"):
            path = os.path.join(out, f"{n}.{ext}")
            check(path in summary["plots"], f"{path} not listed in {summary['plots']}")
            check(os.path.getsize(path) > 1000, f"{path} is nearly empty")
        check(png_size(os.path.join(out, f"{n}.png")) == (800, 600), f"{n}.png is not 800 x 600")

    lines, text = polylines(os.path.join(out, "joint_positions.svg"))
    check(len(lines) == 6, f"{len(lines)} lines for 6 joints")
    for j in ["shoulder_pan_joint", "elbow_joint", "wrist_3_joint"]:
        check(j in text, f"legend without {j}")
    check("time [s]" in text and "joint positions [rad]" in text, "axis labels or units missing")
    for pts in lines:
        check(1000 <= len(pts) <= 2001, f"{len(pts)} samples: not thinned to 1000..2001")
        xs = [x for x, _ in pts]
        check(all(b > a for a, b in zip(xs, xs[1:])), "time not increasing along a line")
    # Every line spans the same time range: first and last samples at t = 0 and t = 5.
    check(len({(round(l[0][0], 2), round(l[-1][0], 2)) for l in lines}) == 1, "lines end at different times")

    lines, text = polylines(os.path.join(out, "energy.svg"))
    check(len(lines) == 3 and all(k in text for k in ("kinetic", "potential", "total")), "energy legend")
    kinetic, _, total = lines
    span = lambda pts: max(y for _, y in pts) - min(y for _, y in pts)
    check(span(kinetic) > 100, f"kinetic energy spans only {span(kinetic)} px")
    check(span(total) < 1.0, f"the total energy of a conservative run moves {span(total)} px")

    # Errors: a --plot path that cannot be a directory, before any simulation.
    blocker = work("not_a_dir")
    open(blocker, "w").close()
    p = run(["simulate", ur5(), "--time", "0.1", "--out", csv_path, "--plot", blocker], expect_ok=False)
    check(p.returncode == 1 and "--plot: cannot create directory" in p.stderr, p.stderr)


def case_ik_plot():
    # Targets: tool0 poses at three configurations (from modyn compute) and one
    # position far out of reach.
    names = json.loads(run(["info", ur5(), "--json"]).stdout)["joint_names"]
    qs = [[0.1, -1.0, 1.2, 0.3, 0.5, 0.2], [-0.5, -1.4, 1.0, -0.2, 1.0, 0.0], [1.0, -0.7, 0.9, 0.5, -0.8, 0.4]]
    states = work("states.json")
    with open(states, "w") as f:
        json.dump({"joint_names": names, "states": [{"q": q} for q in qs]}, f)
    computed = json.loads(run(["compute", ur5(), "--frame", "tool0", "--states", states]).stdout)
    targets = [{"pose": s["pose"]} for s in computed["states"]]
    targets.append({"position": [5.0, 0.0, 0.0]})
    tfile = work("targets.json")
    with open(tfile, "w") as f:
        json.dump({"targets": targets}, f)
    out = work("ikplots")
    p = run(["ik", ur5(), "--frame", "tool0", "--targets", tfile, "--plot", out, "--solver", "numerical",
             "--timeout-ms", "20", "--json"])
    result = json.loads(p.stdout)
    ok = [r["success"] for r in result["results"]]
    check(ok == [True, True, True, False], f"successes {ok}")
    for n in ("ik_solved_within", "ik_time", "ik_errors"):
        for ext in ("svg", "png"):
            path = os.path.join(out, f"{n}.{ext}")
            check(path in result["plots"], f"{path} not in {result['plots']}")
            check(os.path.getsize(path) > 1000, f"{path} nearly empty")
    _, text = polylines(os.path.join(out, "ik_time.svg"))
    check("not solved" in text and "solved" in text and "solve time [us]" in text, "ik_time legend or axis")
    lines, text = polylines(os.path.join(out, "ik_solved_within.svg"))
    check("solved (3 of 4)" in text, "the curve's legend does not count 3 of 4")
    # The step curve: 2 points per solved target after the origin; it ends at 3/4 of the height.
    check(len(lines) == 1 and len(lines[0]) == 1 + 2 * 3, f"step curve points {[len(l) for l in lines]}")


def case_json_everywhere():
    w = ARGS.work
    src = ARGS.source
    names = json.loads(run(["info", ur5(), "--json"]).stdout)["joint_names"]
    states = work("states.json")
    with open(states, "w") as f:
        json.dump({"joint_names": names, "states": [{"q": [0.1] * 6}]}, f)
    targets = work("targets.json")
    with open(targets, "w") as f:
        json.dump({"targets": [{"position": [0.3, 0.2, 0.4]}]}, f)
    catalogue = os.path.join(src, "models", "modules_catalog.yaml")
    assembly = os.path.join(src, "models", "modular_6dof_assembly.yaml")
    calib = os.path.join(w, "calib")
    commands = {
        "info": ["info", ur5()],
        "compute": ["compute", ur5(), "--frame", "tool0", "--states", states],
        "ik": ["ik", ur5(), "--frame", "tool0", "--targets", targets],
        "simulate": ["simulate", ur5(), "--time", "0.01", "--out", os.path.join(w, "s.csv")],
        "singularity": ["singularity", ur5(), "--frame", "tool0", "--q", "0.1,0.2,0.3,0.4,0.5,0.6"],
        "assemble": ["assemble", catalogue, assembly, "--out", os.path.join(w, "arm.yaml")],
        "workspace": ["workspace", ur5(), "--frame", "tool0", "--samples", "2000", "--resolution", "8"],
        "identify": ["identify", ur5(), "--simulate", os.path.join(w, "id.csv"), "--evaluations", "5"],
        "calibrate": ["calibrate", ur5(), "--frame", "tool0", "--simulate", calib, "--count", "25"],
        "codegen": ["codegen", ur5(), "--out", os.path.join(w, "gen"), "--functions", "rnea"],
    }
    # Every command of `modyn --help` is covered here (so a new command must say what --json does).
    listed = set(help_commands())
    check(listed <= set(commands) | {"view", "design"}, f"commands without a --json check: {listed - set(commands)}")
    for name, args in commands.items():
        p = run(args + ["--json"])
        try:
            json.loads(p.stdout)
        except json.JSONDecodeError as e:
            check(False, f"modyn {name} --json printed no JSON document ({e}): {p.stdout[:300]}")
    # identify and calibrate on the files they just simulated, --json too.
    p = run(["identify", ur5(), "--data", os.path.join(w, "id.csv"), "--json"])
    check("rms_tau_after" in json.loads(p.stdout), "identify --json report")
    p = run(["calibrate", ur5(), "--frame", "tool0", "--measurements", os.path.join(calib, "measurements.csv"),
             "--out", os.path.join(w, "cal.yaml"), "--json"])
    check("rms_position_after" in json.loads(p.stdout), "calibrate --json report")


def help_commands():
    p = run(["--help"])
    text = p.stdout
    check("Subcommands:" in text, "no command list in modyn --help")
    block = text.split("Subcommands:", 1)[1]
    commands = []
    for line in block.splitlines():
        m = re.match(r"^  ([a-z]+)\s{2,}(\S.*)$", line)
        if m:
            commands.append(m.group(1))
    return commands


def case_help():
    commands = help_commands()
    for c in ["info", "compute", "ik", "simulate", "singularity", "assemble", "workspace", "identify",
              "calibrate"]:
        check(c in commands, f"modyn --help does not list {c} with a one-line description")
    text = run(["--help"]).stdout
    check("--json" in text, "the help's footer does not say that every command takes --json")
    for c in commands:
        sub = run([c, "--help"]).stdout
        check("--json" in sub, f"modyn {c} --help has no --json option")


def case_progress():
    romeo = os.path.join(ARGS.shared, "robots", "romeo_small.urdf")
    csv_path = work("romeo.csv")
    args = [ARGS.modyn, "simulate", romeo, "--time", "20", "--limits", "off", "--out", csv_path]
    master, slave = pty.openpty()
    chunks = []
    reader = threading.Thread(target=lambda: _drain(master, chunks))
    reader.start()
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=slave, timeout=600)
    os.close(slave)
    reader.join()
    os.close(master)
    err = b"".join(chunks).decode(errors="replace")
    check(p.returncode == 0, f"simulate exited {p.returncode}: {err[-500:]}")
    check(re.search(r"\rsimulate \[[#.]{30}\] +\d+% \d+/20000", err) is not None,
          f"no progress bar on the terminal: {err[-300:]!r}")
    check(err.rstrip("\n").endswith("\r\x1b[K") or "\r\x1b[K" in err, "the bar is not erased at the end")
    # Into a pipe: nothing but the model's warnings.
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    check("simulate [" not in p.stderr, "a progress bar went into a pipe")
    os.remove(csv_path)


def _drain(fd, chunks):
    while True:
        try:
            data = os.read(fd, 4096)
        except OSError:
            return
        if not data:
            return
        chunks.append(data)


if __name__ == "__main__":
    run_case({"simulate_plot": case_simulate_plot, "ik_plot": case_ik_plot,
              "json_everywhere": case_json_everywhere, "help": case_help,
              "progress": case_progress},
             ["--modyn", "--shared", "--source", "--work"], globals())
