#!/usr/bin/env python3
"""Tests of `modyn view` in a real browser, run by ctest (tools/modyn/CMakeLists.txt).

  view_tests.py --modyn EXE --shared DIR --source DIR --work DIR CASE

CASE: view_ur5, view_panda, view_solo12 (../shared/robots), view_palletizer,
view_stewart (models/*.yaml: loops), view_modular (models/modular_6dof_assembly.yaml),
view_points (a workspace's cells as a point cloud), view_errors (bad input).
Each writes the page of the model with a trajectory of `modyn simulate`, opens
it in headless Chromium (DevTools protocol on a pipe, headless_chromium.py)
and checks: no console error; the robot covers a sane share of a screenshot
(pixels that change when the robot is hidden, the panel hidden too); a joint
slider moves pixels;
two times of the trajectory player give different pictures; the poses read
back from the page at trajectory samples are `modyn compute`'s for the same
q to 1e-9. Screenshots are left in --work. Only the Python standard library
and numpy (python3-numpy, as the README's set-up installs) are used.
"""
import json
import os
import pathlib

from clitest import Failure, check, run_case, run_modyn
from headless_chromium import Browser, decode_png

WIDTH, HEIGHT = 640, 480


def model_path(case):
    return {
        "view_ur5": os.path.join(ARGS.shared, "robots/ur5.urdf"),
        "view_panda": os.path.join(ARGS.shared, "robots/panda.urdf"),
        "view_solo12": os.path.join(ARGS.shared, "robots/solo12.urdf"),
        "view_palletizer": os.path.join(ARGS.source, "models/palletizer.yaml"),
        "view_stewart": os.path.join(ARGS.source, "models/stewart.yaml"),
        "view_modular": os.path.join(ARGS.source, "models/modular_6dof_assembly.yaml"),
    }[case]


def read_csv(path):
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:] if line]
    return header, rows


def changed_pixels(a, b):
    """Pixels where any channel differs by more than 8 (antialiasing noise aside)."""
    import numpy as np

    return int((np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=2) > 8).sum())


def compute_poses(model, frame, joint_names, qs, work):
    """world_T_frame per q from `modyn compute`, as 16 numbers column-major (the page's order)."""
    states = os.path.join(work, "states.json")  # one per case: the cases run in parallel
    with open(states, "w") as f:
        json.dump({"joint_names": joint_names, "states": [{"q": q} for q in qs]}, f)
    p = run_modyn(ARGS.modyn, ["compute", model, "--frame", frame, "--states", states])
    poses = []
    for s in json.loads(p.stdout)["states"]:
        m = s["pose"]  # row-major
        poses.append([m[4 * r + c] for c in range(4) for r in range(4)])
    return poses


def view_case(case):
    model = model_path(case)
    work = os.path.join(ARGS.work, case)
    os.makedirs(work, exist_ok=True)
    csv = os.path.join(work, "trajectory.csv")
    # Starts within the limits: the Stewart platform's neutral configuration
    # (legs of length 0) does not close, it starts at its assembly lengths; the
    # Panda's joint 4 has limits [-3.07, -0.07].
    start = {"view_stewart": ["--q0", ",".join(["0.8586587807083299"] * 6)],
             "view_panda": ["--q0", "0.2,-0.3,0.1,-1.8,0.1,1.6,0.3"]}.get(case, [])
    run_modyn(ARGS.modyn, ["simulate", model, "--time", "0.3", "--dt", "0.002", "--out", csv] + start)
    html = os.path.join(work, "view.html")
    p = run_modyn(ARGS.modyn, ["view", model, "--trajectory", csv, "--out", html, "--json"])
    summary = json.loads(p.stdout)
    header, rows = read_csv(csv)
    check(summary["out"] == html and summary["samples"] == len(rows) and summary["bodies"] > 0,
          f"--json summary {summary}")
    check(os.path.getsize(html) > 100_000, "the page carries three.js")
    text = pathlib.Path(html).read_text()
    check("<script src" not in text and "<link" not in text, "the page loads nothing from elsewhere")

    with Browser(WIDTH, HEIGHT) as b:
        b.open(pathlib.Path(html).as_uri())
        check(not b.errors, f"console errors: {b.errors}")

        def shot(name):
            png = b.screenshot()
            pathlib.Path(work, name + ".png").write_bytes(png)
            return decode_png(png)

        shot("page")  # with the panel, for a person to look at
        b.evaluate("modynViewer.setPanelVisible(false)")  # the pictures compared: the model alone
        base = shot("base")
        b.evaluate("modynViewer.setRobotVisible(false)")
        empty = shot("hidden")
        b.evaluate("modynViewer.setRobotVisible(true)")
        robot = changed_pixels(base, empty)
        share = robot / (WIDTH * HEIGHT)
        check(0.003 < share < 0.7, f"the robot covers {share:.2%} of the picture")

        # A joint slider: the closed sample halfway from the base value to the
        # farthest one (not a whole turn away, which would look the same).
        sliders = b.evaluate("modynViewer.sliders")
        check(len(sliders) > 0, "the page has joint sliders")
        s = sliders[0]
        values = b.evaluate("modynViewer.closedSamples(0)")
        check(len(values) > 1, f"slider {s['joint']} closes at {values}")
        far = max(values, key=lambda v: abs(v - s["base"]))
        target = min(values, key=lambda v: abs(v - 0.5 * (s["base"] + far)))
        b.evaluate(f"modynViewer.setJoint(0, {target!r})")
        moved = shot("slider")
        check(changed_pixels(base, moved) > 0.02 * robot,
              f"slider {s['joint']} to {target}: {changed_pixels(base, moved)} pixels changed "
              f"of {robot} robot pixels")

        # The trajectory player: the first and the last sample look different.
        times = b.evaluate("modynViewer.times")
        check(len(times) == len(rows), f"{len(times)} player samples for {len(rows)} rows")
        b.evaluate(f"modynViewer.setTime({times[0]!r})")
        first = shot("trajectory_first")
        b.evaluate(f"modynViewer.setTime({times[-1]!r})")
        last = shot("trajectory_last")
        check(changed_pixels(first, last) > 0.02 * robot,
              f"trajectory start and end differ by {changed_pixels(first, last)} pixels only")

        # Play: the player moves on in real time (from the last sample, it starts over).
        b.evaluate("modynViewer.setTime(modynViewer.times[0])")
        frames_before = b.evaluate("modynViewer.frameCount()")
        # Clicked, then watched within the page every 20 ms (up to 3 s: software
        # rendering on a loaded machine is slow) until it leaves sample 0.
        playing, index = b.evaluate(
            "document.querySelector('#panel button').click(), new Promise((done) => {"
            " const start = performance.now();"
            " const look = () => (modynViewer.timeIndex() > 0 || performance.now() - start > 3000)"
            "   ? done([modynViewer.playing(), modynViewer.timeIndex()]) : setTimeout(look, 20);"
            " look(); })")
        b.evaluate("document.querySelector('#panel button').click()")  # pause
        drawn = b.evaluate("modynViewer.frameCount()") - frames_before
        check(playing and index > 0 and drawn > 0,
              f"playing {playing}, at sample {index} after up to 3 s, {drawn} frames drawn")

        # Frame by frame, the page's poses are modyn compute's at the CSV's q.
        q_columns = [k for k, h in enumerate(header) if h.startswith("q_")]
        joint_names = [header[k][2:] for k in q_columns]
        picks = sorted({0, len(rows) // 3, (2 * len(rows)) // 3, len(rows) - 1})
        qs = [[rows[i][k] for k in q_columns] for i in picks]
        frames = b.evaluate("modynViewer.frameNames")
        chosen = sorted({frames[0], frames[len(frames) // 2], frames[-1]})
        worst = 0.0
        for frame in chosen:
            expected = compute_poses(model, frame, joint_names, qs, work)
            for i, e in zip(picks, expected):
                check(b.evaluate(f"modynViewer.setTime({times[i]!r})") == i, f"sample {i}")
                got = b.evaluate(f"modynViewer.framePose({json.dumps(frame)})")
                worst = max(worst, max(abs(x - y) for x, y in zip(got, e)))
        check(worst < 1e-9, f"page poses differ from modyn compute by {worst:.2e}")
        check(not b.errors, f"console errors: {b.errors}")
    print(f"{case}: robot {share:.1%} of the picture, slider {s['joint']} -> {target:.3f}, "
          f"{len(rows)} trajectory samples, {len(chosen)} frames x {len(picks)} samples "
          f"within {worst:.1e} of modyn compute")


def view_points():
    """A workspace's cells (modyn workspace --out) drawn as a point cloud."""
    work = os.path.join(ARGS.work, "view_points")
    arm = os.path.join(ARGS.source, "tests/data/yaml/workspace_2r.yaml")
    run_modyn(ARGS.modyn, ["workspace", arm, "--frame", "tip", "--samples", "20000", "--threads", "1",
                           "--resolution", "16", "--out", work])
    ply = os.path.join(work, "workspace_cells.ply")
    vertices = next(int(line.split()[2]) for line in pathlib.Path(ply).read_text().splitlines()
                    if line.startswith("element vertex"))
    html = os.path.join(work, "view.html")
    summary = json.loads(run_modyn(ARGS.modyn, ["view", arm, "--points", ply, "--out", html,
                                                "--json"]).stdout)
    check(summary["points"] == vertices and vertices > 50, f"{summary['points']} points of {vertices}")
    with Browser(WIDTH, HEIGHT) as b:
        b.open(pathlib.Path(html).as_uri())
        b.evaluate("modynViewer.setPanelVisible(false)")
        check(b.evaluate("modynViewer.pointCount") == vertices, "the page holds every point")
        with_points = decode_png(b.screenshot())
        b.evaluate("modynViewer.setPointsVisible(false)")
        without = decode_png(b.screenshot())
        pathlib.Path(work, "points.png").write_bytes(b.screenshot())
        changed = changed_pixels(with_points, without)
        check(changed > 0.002 * WIDTH * HEIGHT, f"the points cover {changed} pixels")
        check(not b.errors, f"console errors: {b.errors}")
    print(f"view_points: {vertices} points drawn over {changed} pixels")


def view_errors():
    """Bad input: exit status 1 and a message naming the file, line or option; a
    missing mesh is a warning and the page is still written."""
    work = os.path.join(ARGS.work, "view_errors")
    os.makedirs(work, exist_ok=True)
    ur5 = os.path.join(ARGS.shared, "robots/ur5.urdf")
    out = os.path.join(work, "x.html")

    def fails(args, needle):
        p = run_modyn(ARGS.modyn, ["view"] + args, expect_ok=False)
        check(p.returncode == 1 and needle in p.stderr and p.stdout == "",
              f"modyn view {' '.join(args)}: exit {p.returncode}, stderr {p.stderr!r}")

    fails([ur5, "--q", "1,2", "--out", out], "--q needs 6 comma-separated numbers")
    csv = os.path.join(work, "bad.csv")
    pathlib.Path(csv).write_text("t,q_shoulder_pan_joint,q_typo\n0,0,0\n")
    fails([ur5, "--trajectory", csv, "--out", out], f"{csv}:1: unknown column 'q_typo' (column 3)")
    ply = os.path.join(work, "bad.ply")
    pathlib.Path(ply).write_text("ply\nformat binary_little_endian 1.0\nend_header\n")
    fails([ur5, "--points", ply, "--out", out], f"{ply}:2: format 'binary_little_endian': only ascii")
    fails([ur5, "--out", os.path.join(work, "no/such/dir/x.html")], "viewer: cannot write")
    # A URDF whose mesh is missing: a warning, the link drawn from its inertia.
    urdf = os.path.join(work, "mesh.urdf")
    pathlib.Path(urdf).write_text(
        '<robot name="m"><link name="base"/><link name="a"><inertial><mass value="1"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
        '<visual><geometry><mesh filename="meshes/gone.stl"/></geometry></visual></link>'
        '<joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    p = run_modyn(ARGS.modyn, ["view", urdf, "--out", out, "--json"])
    check("warning:" in p.stderr and "mesh 'meshes/gone.stl' not found" in p.stderr,
          f"missing-mesh warning: {p.stderr!r}")
    check(len(json.loads(p.stdout)["warnings"]) == 1 and os.path.getsize(out) > 100_000,
          "the page is written with its warning")
    print("view_errors: checked")


CASES = {name: (lambda n=name: view_case(n)) for name in
         ("view_ur5", "view_panda", "view_solo12", "view_palletizer", "view_stewart",
          "view_modular")}
CASES["view_points"] = view_points
CASES["view_errors"] = view_errors

if __name__ == "__main__":
    run_case(CASES, ["--modyn", "--shared", "--source", "--work"], globals())
