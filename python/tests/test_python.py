"""The Python module against independent values: the reference data of
../shared/robots/reference (Pinocchio), finite differences, and the
identities tau = M a + h and aba(rnea(a)) = a; and every error path.

Usage: test_python.py SOURCE_DIR SHARED_DIR [MODYN_CLI] (ctest passes them;
the module is found on PYTHONPATH; with the command-line tool, the Python
calibration is compared with `modyn calibrate` on the same data)."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

import modyn

SOURCE, SHARED = sys.argv[1], sys.argv[2]
CLI = sys.argv[3] if len(sys.argv) > 3 else None
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL", what)


def expect_raises(kind, needle, fn, *args):
    try:
        fn(*args)
    except kind as e:
        check(needle in str(e), f"{kind.__name__}: '{needle}' not in '{e}'")
        return e
    except Exception as e:  # noqa: BLE001 - any other kind is the failure
        check(False, f"expected {kind.__name__} containing '{needle}', got {type(e).__name__}: {e}")
        return None
    check(False, f"expected {kind.__name__} containing '{needle}', nothing raised")
    return None


def rel(x, ref):
    return np.max(np.abs(np.asarray(x) - np.asarray(ref))) / (1.0 + np.max(np.abs(ref)))


def reference_robots():
    for name in ["ur5", "panda", "iiwa14", "solo12", "romeo_small"]:
        ref = json.load(open(os.path.join(SHARED, "robots", "reference", name + ".json")))
        robot = modyn.load(os.path.join(SHARED, "robots", name + ".urdf"))
        m = robot.model
        d = modyn.Data(m)
        check(m.joint_names == ref["joint_names"], f"{name}: joint order {m.joint_names}")
        n = m.nv
        ee = ref["end_effector_link"]
        for k, s in enumerate(ref["states"]):
            q, v, a = (np.array(s[key]) for key in ("q", "v", "a"))
            T = modyn.frame_placement(m, d, q, ee)
            check(np.max(np.abs(T - np.array(s["ee_pose"]).reshape(4, 4))) < 1e-9, f"{name} {k}: pose")
            J = modyn.frame_jacobian(m, d, q, ee)
            check(J.shape == (6, n), f"{name}: Jacobian shape {J.shape}")
            check(np.max(np.abs(J - np.array(s["ee_jacobian"]).reshape(6, n))) < 1e-9, f"{name} {k}: Jacobian")
            tau = modyn.rnea(m, d, q, v, a)
            check(rel(tau, s["tau_rnea"]) < 1e-8, f"{name} {k}: rnea")
            M = modyn.crba(m, d, q)
            check(rel(M, np.array(s["mass_matrix"]).reshape(n, n)) < 1e-8, f"{name} {k}: crba")
            check(rel(modyn.aba(m, d, q, v, np.array(s["tau_rnea"])), s["aba_ddq"]) < 1e-8, f"{name} {k}: aba")
            # tau = M a + h, with h = nonlinear_effects.
            check(rel(M @ a + modyn.nonlinear_effects(m, d, q, v), tau) < 1e-10, f"{name} {k}: M a + h")
        print(f"{name}: {len(ref['states'])} reference states")


def jacobian_by_differences():
    m = modyn.load(os.path.join(SHARED, "robots", "panda.urdf")).model
    d = modyn.Data(m)
    q = modyn.random_configuration(m, 5)
    frame = m.frame_names[-1]
    J = modyn.frame_jacobian(m, d, q, frame)
    h = 1e-6
    for i in range(m.nv):
        dq = np.zeros(m.nv)
        dq[i] = h
        Tp, Tm = modyn.frame_placement(m, d, q + dq, frame), modyn.frame_placement(m, d, q - dq, frame)
        lin = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        check(np.max(np.abs(lin - J[:3, i])) < 1e-8, f"panda: dp/dq_{i} {lin} vs {J[:3, i]}")
        # Angular: the skew part of dR R^T.
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ modyn.frame_placement(m, d, q, frame)[:3, :3].T
        w = np.array([W[2, 1], W[0, 2], W[1, 0]])
        check(np.max(np.abs(w - J[3:, i])) < 1e-8, f"panda: dR/dq_{i}")
    # The energies: d(T)/dt balance is the C++ tests' job; here T = v^T M v / 2.
    v = np.linspace(-1, 1, m.nv)
    check(abs(modyn.kinetic_energy(m, d, q, v) - 0.5 * v @ modyn.crba(m, d, q) @ v) < 1e-10, "panda: T")
    Y = modyn.joint_torque_regressor(m, d, q, v, v[::-1])
    check(rel(Y @ modyn.inertial_parameters(m), modyn.rnea(m, d, q, v, v[::-1])) < 1e-10, "panda: Y pi")


def inverse_kinematics():
    m = modyn.load(os.path.join(SHARED, "robots", "ur5.urdf")).model
    d = modyn.Data(m)
    # Bounded by restarts, not by time, so that a slow machine gives the same answer.
    ik = modyn.NumericalIk(m, "tool0", time_budget_ms=60000.0, max_restarts=50, seed=3)
    solved = 0
    for k in range(10):
        target = modyn.frame_placement(m, d, modyn.random_configuration(m, 100 + k), "tool0")
        r = ik.solve(target, np.zeros(m.nq))
        if r.success:
            solved += 1
            # Re-checked here by forward kinematics, not by the solver's own numbers.
            T = modyn.frame_placement(m, d, r.q, "tool0")
            check(np.max(np.abs(T[:3, 3] - target[:3, 3])) < 1e-5, f"ik {k}: position")
            check(np.max(np.abs(T[:3, :3] - target[:3, :3])) < 1e-5, f"ik {k}: orientation")
            check(r.status == "success" and r.message != "", f"ik {k}: status {r.status}")
    check(solved == 10, f"ik: {solved} of 10 reachable targets solved")
    far = np.eye(4)
    far[:3, 3] = [5.0, 0.0, 0.0]  # 5 m away: out of the UR5's reach
    r = modyn.NumericalIk(m, "tool0", time_budget_ms=60000.0, max_restarts=3).solve(far, np.zeros(6))
    check(not r.success and r.status == "unreachable within budget" and len(r.q) == 6, f"ik far: {r.status}")
    bad = np.eye(4)
    bad[0, 0] = 2.0
    expect_raises(modyn.ArgumentError, "target is not a rigid transform", ik.solve, bad, np.zeros(6))
    expect_raises(modyn.ArgumentError, "target must be a 4x4", ik.solve, np.eye(3), np.zeros(6))
    expect_raises(modyn.ArgumentError, "q has 2 entries", ik.solve, np.eye(4), np.zeros(2))
    expect_raises(modyn.ArgumentError, "time_budget_ms must be a positive", modyn.NumericalIk, m, "tool0",
                  False, 1e-6, 1e-6, -1.0)
    print(f"ik: {solved} of 10 solved")


def modular_and_loops():
    models = os.path.join(SOURCE, "models")
    arm = modyn.assemble(os.path.join(models, "modules_catalog.yaml"),
                         os.path.join(models, "modular_6dof_assembly.yaml"))
    m = arm.model
    check(m.nv == 6 and m.joint_names == ["j1", "j2", "j3", "j4", "j5", "j6"], f"modular arm: {m.joint_names}")
    # The exported URDF (drives included) loads as the same model.
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "arm.urdf")
        with open(path, "w") as f:
            f.write(modyn.to_urdf(m))
        again = modyn.load(path).model
    d, d2 = modyn.Data(m), modyn.Data(again)
    q, v, a = np.full(6, 0.3), np.linspace(-1, 1, 6), np.linspace(1, -0.5, 6)
    check(rel(modyn.rnea(again, d2, q, v, a), modyn.rnea(m, d, q, v, a)) < 1e-12, "modular arm: URDF round trip")
    # A closed-loop model: 4 independent of 6 joints; M is symmetric positive definite.
    p = modyn.load(os.path.join(models, "palletizer.yaml")).model
    dp = modyn.Data(p)
    check(p.nq == 4 and p.loop_count == 2, f"palletizer: nq {p.nq}, loops {p.loop_count}")
    q = np.array([0.3, 0.2, -0.1, 0.5])
    M = modyn.crba(p, dp, q)
    check(np.allclose(M, M.T, atol=1e-12) and np.all(np.linalg.eigvalsh(M) > 0), "palletizer: M")
    acc = np.array([0.5, -0.2, 0.1, 1.0])
    tau = modyn.rnea(p, dp, q, v[:4], acc)
    check(rel(modyn.aba(p, dp, q, v[:4], tau), acc) < 1e-9, "palletizer: aba(rnea(a)) = a")
    # Parameters per component: one column per name; the rod lengths act through the loops.
    names = p.component_parameter_names
    Jc = modyn.frame_component_parameter_jacobian(p, dp, q, "flange")
    check(Jc.shape == (6, len(names)) and "upper_rod.length" in names, "palletizer: component columns")
    check(np.linalg.norm(Jc[:, names.index("upper_rod.length")]) > 0.1, "palletizer: rod length column")
    dtau = modyn.joint_torque_component_derivative(p, dp, q, np.zeros(4), np.zeros(4), "flange", "mass")
    check(dtau.shape == (4,) and "flange" in p.mass_components, "palletizer: d tau / d m_flange")


def errors():
    expect_raises(modyn.ParseError, "/nonexistent/robot.urdf", modyn.load, "/nonexistent/robot.urdf")
    # A directory is named as one (it was "unknown model file type").
    models_dir = os.path.join(SOURCE, "models")
    expect_raises(modyn.ParseError, models_dir + ": is a directory; give the path of a model file inside it",
                  modyn.load, models_dir)
    bad = os.path.join(SOURCE, "tests", "data", "urdf", "bad_number.urdf")
    e = expect_raises(modyn.ParseError, "bad_number.urdf:", modyn.load, bad)
    check(isinstance(e, modyn.Error), "ParseError is a modyn.Error")
    robots = os.path.join(SHARED, "robots")
    e = expect_raises(modyn.ParseError, "is a directory", modyn.load, robots)
    check(e is not None and robots in str(e), f"the directory message names it: {e}")
    m = modyn.load(os.path.join(SHARED, "robots", "ur5.urdf")).model
    d = modyn.Data(m)
    e = expect_raises(modyn.ArgumentError, "q has 3 entries", modyn.rnea, m, d, np.zeros(3), np.zeros(6), np.zeros(6))
    check(isinstance(e, ValueError), "ArgumentError is a ValueError")
    expect_raises(modyn.ArgumentError, "has no frame 'nose'", modyn.frame_placement, m, d, np.zeros(6), "nose")
    expect_raises(modyn.ArgumentError, "unknown reference frame 'global'", modyn.frame_jacobian, m, d,
                  np.zeros(6), "tool0", "global")
    other = modyn.load(os.path.join(SHARED, "robots", "panda.urdf")).model
    expect_raises(modyn.ArgumentError, "the Data was made for model 'ur5'", modyn.crba, other, d, np.zeros(other.nq))
    expect_raises(TypeError, "", modyn.rnea, m, d, "zeros", np.zeros(6), np.zeros(6))
    check(modyn.__version__.count(".") == 2, f"version {modyn.__version__}")
    print("errors: checked")


def singularities():
    # modyn.singularity against numpy's SVD of modyn.frame_jacobian (a
    # different code path: the analyzer's own SVD works in a task basis).
    m = modyn.load(os.path.join(SHARED, "robots", "ur5.urdf")).model
    d = modyn.Data(m)
    q = np.array([0.3, -1.1, 1.4, -0.8, 1.1, 0.4])
    J = modyn.frame_jacobian(m, d, q, "tool0")
    s = modyn.singularity(m, "tool0", q)
    sv = np.linalg.svd(J, compute_uv=False)
    check(s["type"] == "none", f"ur5 generic: {s['type']}")
    check(rel(s["singular_values"], sv) < 1e-10, f"singular values {s['singular_values']} vs {sv}")
    check(abs(s["manipulability"] - abs(np.linalg.det(J))) < 1e-10, "manipulability = |det J|")
    check(abs(abs(s["serial_distance"]) - sv[-1] / sv[0]) < 1e-10, "serial distance")
    check(s["generic_rank"] == 6 and list(s["columns"]) == list(range(6)), "rank and columns")
    # The elbow stretched (q3 = 0): one lost direction, one null motion.
    q[2] = 0.0
    s = modyn.singularity(m, "tool0", q, space="full", length_scale=1.0, tolerance=1e-6)
    J = modyn.frame_jacobian(m, d, q, "tool0")
    check(s["type"] == "serial", f"elbow: {s['type']}")
    check(s["condition"] == float("inf"), "condition inf at a singularity")
    check(len(s["lost_directions"]) == 1 and len(s["null_motions"]) == 1, "one lost direction")
    check(np.linalg.norm(np.asarray(s["lost_directions"][0]) @ J) < 1e-9, "u^T J = 0")
    check(np.linalg.norm(J @ np.asarray(s["null_motions"][0])) < 1e-9, "J n = 0")
    # The flange's position alone is not singular there: the wrist moves it.
    p = modyn.singularity(m, "tool0", q, space="position")
    sv = np.linalg.svd(J[:3], compute_uv=False)
    check(p["type"] == "none" and rel(p["singular_values"], sv) < 1e-10, f"position space: {p}")
    delta = modyn.load(os.path.join(SOURCE, "models", "delta.yaml")).model
    s = modyn.singularity(delta, "platform", np.full(3, 0.3))
    check(s["type"] == "none" and abs(s["parallel_distance"]) > 0.01, f"delta home: {s}")
    expect_raises(modyn.ArgumentError, "space must be", modyn.singularity, m, "tool0", q, "joint")
    expect_raises(modyn.ArgumentError, "has no frame 'nose'", modyn.singularity, m, "nose", q)
    expect_raises(modyn.ArgumentError, "q has 3 entries", modyn.singularity, m, "tool0", np.zeros(3))
    print("singularities: checked")


def workspaces():
    # modyn.workspace on the 2R arm of tests/data/yaml/workspace_2r.yaml: its
    # tip reaches the annulus 0.2 <= r <= 0.8 (area 0.6 pi); the cells lie in
    # it and the same seed gives the same cells on one and two threads.
    m = modyn.load(os.path.join(SOURCE, "tests", "data", "yaml", "workspace_2r.yaml")).model
    w = modyn.workspace(m, "tip", samples=200000, resolution=64, threads=1)
    check(w["dimension"] == 2 and abs(w["area"] - 0.6 * np.pi) < 0.01 * 0.6 * np.pi, f"2R area: {w['area']}")
    r = np.linalg.norm(np.asarray(w["cells"]), axis=1)
    h = w["cell_size"]
    check(r.min() > 0.2 - h and r.max() < 0.8 + h, f"cells within the annulus: {r.min()}, {r.max()}")
    check(abs(w["manipulability"]["max"] - 0.15) < 1e-3, f"manipulability max l1 l2: {w['manipulability']}")
    w2 = modyn.workspace(m, "tip", samples=200000, resolution=64, threads=2)
    check(np.array_equal(np.asarray(w["cells"]), np.asarray(w2["cells"])) and w["area"] == w2["area"],
          "same cells on 1 and 2 threads")
    expect_raises(modyn.ArgumentError, "samples must be positive", modyn.workspace, m, "tip", 0)
    expect_raises(modyn.ArgumentError, "no joint moves frame 'base'", modyn.workspace, m, "base")
    print("workspaces: checked")


def dynamic_identification():
    # Identification from Pinocchio's reference states of the UR5 (q, v, a and
    # its rnea torques): noise-free, so the nominal's base parameters K pi come
    # back and the identified model reproduces the torques.
    ref = json.load(open(os.path.join(SHARED, "robots", "reference", "ur5.json")))
    m = modyn.load(os.path.join(SHARED, "robots", "ur5.urdf")).model
    d = modyn.Data(m)
    q, v, a, tau = (np.array([s[k] for s in ref["states"]]) for k in ("q", "v", "a", "tau_rnea"))
    r = modyn.identify_dynamics(m, q, v, a, tau)
    check(r.rms_tau_after < 1e-8 * (1 + r.rms_tau_before + np.abs(tau).max()), f"identify: rms {r.rms_tau_after}")
    check(rel(r.base_values, r.base_K @ r.nominal) < 1e-8, "identify: base values of the nominal")
    check(len(r.base_names) == r.rank and r.rank <= r.structural_rank, "identify: base names")
    mi = modyn.identified_model(m, r)
    di = modyn.Data(mi)
    check(max(rel(modyn.rnea(mi, di, q[k], v[k], a[k]), tau[k]) for k in range(len(q))) < 1e-8,
          "identified model: rnea")
    expect_raises(modyn.ArgumentError, "equations", modyn.identify_dynamics, m, q[:2], v[:2], a[:2], tau[:2])
    # The excitation generator: limits on its grid, a lower condition number.
    e = modyn.excitation_trajectory(m, samples=100, evaluations=100, acceleration=np.full(m.nv, 4.0))
    check(e["condition"] < e["initial_condition"], f"excitation: {e['condition']} vs {e['initial_condition']}")
    check(np.abs(e["a"]).max() <= 4.0, "excitation: acceleration limit")
    lim = [j for j in ref["joint_names"]]
    check(e["q"].shape == (100, m.nv) and len(lim) == m.nv, "excitation: shape")
    # Savitzky-Golay differentiation is exact for polynomials up to its order
    # (the error bound on smooth data is checked in the C++ tests).
    t = np.linspace(0.0, 2.0, 201)
    qp = np.stack([0.3 - 1.2 * t + 2.0 * t**2 - 0.7 * t**3 + 0.4 * t**4, 0.5 * t**3], axis=1)
    vp = np.stack([-1.2 + 4.0 * t - 2.1 * t**2 + 1.6 * t**3, 1.5 * t**2], axis=1)
    ap = np.stack([4.0 - 4.2 * t + 4.8 * t**2, 3.0 * t], axis=1)
    dv, da = modyn.differentiate_positions(list(t), qp, 10, 4)
    check(rel(dv, vp) < 1e-9 and rel(da, ap) < 1e-8, f"differentiate: {rel(dv, vp)}, {rel(da, ap)}")
    expect_raises(modyn.ArgumentError, "window", modyn.differentiate_positions, list(t[:5]), qp[:5], 10, 4)
    print(f"dynamic identification: rank {r.rank}, excitation condition {e['initial_condition']:.4g} -> {e['condition']:.4g}")
def calibration():
    """Kinematic calibration, the simulated experiment, measurement choice and
    the YAML writer; against the C++ command line on the same data."""
    ur5 = os.path.join(SHARED, "robots", "ur5.urdf")
    robot = modyn.load(ur5)
    m = robot.model
    ex = modyn.simulate_calibration_experiment(robot, "tool0", identification=40, validation=20, seed=4)
    check(ex["q"].shape == (40, 6) and ex["positions"].shape == (40, 3) and ex["quaternions"].shape == (40, 4),
          f"experiment shapes {ex['q'].shape} {ex['positions'].shape} {ex['quaternions'].shape}")
    check(ex["true_errors"].shape == (len(m.component_parameter_names),), "true_errors size")
    val = dict(validation_q=ex["validation_q"], validation_positions=ex["validation_positions"],
               validation_quaternions=ex["validation_quaternions"])
    r = modyn.calibrate_kinematics(robot, "tool0", ex["q"], ex["positions"], ex["quaternions"], **val)
    check(r.rank == 30 and r.converged, f"UR5 pose calibration rank {r.rank}")
    check(r.validation_before.rms_position > 1e-3, f"before {r.validation_before.rms_position}")
    check(r.validation_after.max_position < 1e-9, f"after {r.validation_after.max_position}")
    check(len(r.names) == len(r.values) == len(r.standard_deviations), "result sizes")
    rp = modyn.calibrate_kinematics(robot, "tool0", ex["q"], ex["positions"])
    check(rp.rank == 27 and all(f"tool0.{a}" in rp.unidentifiable for a in ("rx", "ry", "rz")),
          f"position only: rank {rp.rank}, {rp.unidentifiable[:5]}")
    if CLI:
        # The same measurements as a CSV for `modyn calibrate`: the same numbers.
        tmp = tempfile.mkdtemp()

        def write_csv(path, q, p, w):
            with open(path, "w") as f:
                f.write(",".join(m.joint_names) + ",x,y,z,qx,qy,qz,qw\n")
                for row in np.hstack([q, p, w]):
                    f.write(",".join(repr(float(x)) for x in row) + "\n")

        write_csv(os.path.join(tmp, "m.csv"), ex["q"], ex["positions"], ex["quaternions"])
        write_csv(os.path.join(tmp, "v.csv"), ex["validation_q"], ex["validation_positions"],
                  ex["validation_quaternions"])
        out = subprocess.run([CLI, "calibrate", ur5, "--frame", "tool0", "--measurements",
                              os.path.join(tmp, "m.csv"), "--validation", os.path.join(tmp, "v.csv"),
                              "--out", os.path.join(tmp, "c.yaml"), "--json"],
                             capture_output=True, text=True)
        check(out.returncode == 0, f"modyn calibrate: {out.stderr}")
        if out.returncode == 0:
            j = json.loads(out.stdout)
            check(j["rank"] == r.rank and j["iterations"] == r.iterations, "CLI rank, iterations")
            check(abs(j["condition_number"] - r.condition_number) <= 1e-12 * r.condition_number,
                  f"CLI condition {j['condition_number']} vs {r.condition_number}")
            cli_values = np.array([p["value"] for p in j["parameters"]])
            cli_sd = np.array([p["standard_deviation"] for p in j["parameters"]])
            check([p["name"] for p in j["parameters"]] == r.names, "CLI parameter names")
            check(np.max(np.abs(cli_values - r.values)) < 1e-15, "CLI parameter values")
            check(np.max(np.abs(cli_sd - r.standard_deviations)) < 1e-15, "CLI standard deviations")
            check(abs(j["validation"]["before"]["rms_position"] - r.validation_before.rms_position) < 1e-15,
                  "CLI validation before")
            check(j["unidentifiable"] == r.unidentifiable, "CLI unidentifiable")
    # Applied and written as YAML, the model read back predicts the validation poses.
    modyn.apply_calibration(robot, r)
    path = os.path.join(tempfile.mkdtemp(), "ur5_calibrated.yaml")
    modyn.save_yaml(robot, path)
    check(modyn.to_yaml(robot) == open(path).read(), "to_yaml and save_yaml")
    back = modyn.load(path).model
    d = modyn.Data(back)
    err = max(np.linalg.norm(modyn.frame_placement(back, d, q, "tool0")[:3, 3] - p)
              for q, p in zip(ex["validation_q"], ex["validation_positions"]))
    check(err < 1e-9, f"calibrated YAML read back: {err} m")
    # Measurement choice: better than the first k candidates, and its O1 that of the chosen rows.
    nominal = modyn.load(ur5)
    cand = modyn.simulate_calibration_experiment(nominal, "tool0", identification=80, validation=0, seed=9)["q"]
    sel = modyn.select_measurement_configurations(nominal, "tool0", cand, 10)
    check(len(sel["chosen"]) == 10 and sel["rank"] == 30, f"selection {sel}")
    chosen = modyn.observability_index(nominal, "tool0", cand[sel["chosen"]])
    first = modyn.observability_index(nominal, "tool0", cand[:10])
    check(chosen["o1"] == sel["o1"], "O1 of the chosen rows")
    check(sel["o1"] > first["o1"] and sel["condition_number"] < first["condition_number"],
          f"chosen O1 {sel['o1']} vs first {first['o1']}")
    expect_raises(modyn.ArgumentError, "positions must be 40 x 3", modyn.calibrate_kinematics, nominal,
                  "tool0", ex["q"], ex["positions"][:, :2])
    bad = ex["quaternions"].copy()
    bad[3] *= 2
    expect_raises(modyn.ArgumentError, "quaternion of row 3 is not of unit norm", modyn.calibrate_kinematics,
                  nominal, "tool0", ex["q"], ex["positions"], bad)
    expect_raises(modyn.ArgumentError, "must be between 1 and the 80 candidates",
                  modyn.select_measurement_configurations, nominal, "tool0", cand, 0)
    print("calibration: checked" + (" (and against modyn calibrate)" if CLI else ""))


def design():
    """modyn.design against modyn design on the same task: the same ranking. The
    task's poses are tool positions of a 3-dof arm (yaw, shoulder, linear axis)."""
    cat = os.path.join(SOURCE, "models", "modules_catalog.yaml")
    tmp = tempfile.mkdtemp()
    arm_path = os.path.join(tmp, "arm.yaml")
    with open(arm_path, "w") as f:
        f.write("base: b\nlinks:\n  - {name: b, module: BASE_PLATE}\n  - {name: c, module: CUBE100}\n"
                "  - {name: t, module: OFFSET300}\n  - {name: tool, module: GRIPPER}\n"
                "joints:\n  - {name: j1, module: RD60}\n  - {name: j2, module: RD60}\n"
                "  - {name: j3, module: LA300}\naim:\n  - [1, 0, 0]\n  - [1, 5, 0]\n  - [0, 1, 2]\n  - [0, 0, 1]\n")
    arm = modyn.assemble(cat, arm_path)
    d = modyn.Data(arm.model)
    poses = [modyn.frame_placement(arm.model, d, np.array(q), "tool")[:3, 3]
             for q in ([0.3, 0.5, 0.05], [-1.0, 0.9, 0.12], [2.0, -0.4, 0.2])]
    task = os.path.join(tmp, "task.yaml")
    with open(task, "w") as f:
        f.write("base: {module: BASE_PLATE}\ntool: {module: GRIPPER}\n"
                "inventory: {RD60: 2, LA300: 1, CUBE100: 1, OFFSET300: 1}\nposes:\n" +
                "".join(f"  - {{xyz: [{p[0]!r}, {p[1]!r}, {p[2]!r}]}}\n" for p in poses) + "ik: {restarts: 4}\n")
    r = modyn.design(cat, task, objective="mass", threads=2)
    check(r["feasible"] > 0 and r["distinct"] == r["evaluations"], f"design counts {r['feasible']} {r['distinct']}")
    best = r["ranking"][0]
    check(best["feasible"] and all(p["reached"] for p in best["poses"]), "design: best reaches every pose")
    g = modyn.design(cat, task, objective="mass", method="genetic", seed=2, population=10, generations=4)
    check(g["method"] == "genetic" and 0 < g["evaluations"] <= 10 * 5, "design: genetic")
    expect_raises(modyn.ArgumentError, "unknown objective 'speed'", modyn.design, cat, task, "speed")
    if CLI:
        out = subprocess.run([CLI, "design", cat, task, "--out", os.path.join(tmp, "out"), "--objective", "mass",
                              "--json"], capture_output=True, text=True)
        check(out.returncode == 0, f"modyn design: {out.stderr}")
        if out.returncode == 0:
            j = json.loads(out.stdout)
            check(j["distinct"] == r["distinct"] and j["feasible"] == r["feasible"], "CLI design counts")
            check([c["assembly"] for c in j["ranking"]] == [c["assembly"] for c in r["ranking"]], "CLI ranking")
            check(all(c["score"] == e["score"] for c, e in zip(j["ranking"], r["ranking"])), "CLI scores")
            check(all(np.max(np.abs(np.array(c["poses"][0]["q"]) - e["poses"][0]["q"])) == 0.0
                      for c, e in zip(j["ranking"], r["ranking"])), "CLI IK solutions")
    print(f"design: {r['distinct']} distinct assemblies, best {best['assembly']}" +
          (" (and against modyn design)" if CLI else ""))
def design_parallel():
    """modyn.design_parallel: the same design for 1 and 2 threads and as modyn
    design-parallel; its model loads and its platform is where the samples put it."""
    tmp = tempfile.mkdtemp()
    problem = os.path.join(tmp, "problem.yaml")
    with open(os.path.join(SOURCE, "models", "design", "stewart_problem.yaml")) as f:
        text = f.read()
    text = text.replace("samples: [3, 3, 3]", "samples: [2, 2, 2]").replace("grid: 5", "grid: 3")
    with open(problem, "w") as f:
        f.write(text)
    r1 = modyn.design_parallel(problem, threads=1)
    r2 = modyn.design_parallel(problem, threads=2)
    check(r1["feasible"] and r1["design"] == r2["design"] and r1["worst_condition"] == r2["worst_condition"],
          "design_parallel: same design for 1 and 2 threads")
    v = r1["verification"]
    check(v["loops_closed"] == v["samples"] == r1["samples"] == 64 and v["position_error"] < 1e-9
          and v["type2_samples"] == 0, f"design_parallel: re-check {v}")
    robot = modyn.load(write_temp(r1["model_yaml"], "stewart_design.yaml"))
    check(robot.model.nq == 6, "design_parallel: the model has six legs")
    bad = os.path.join(tmp, "bad.yaml")
    with open(bad, "w") as f:
        f.write(text.replace("family: stewart", "family: hexapod"))
    expect_raises(modyn.ParseError, "bad.yaml:6: problem 'family' must be 'stewart'", modyn.design_parallel, bad)
    if CLI:
        out = subprocess.run([CLI, "design-parallel", problem, "--out", os.path.join(tmp, "out"), "--json"],
                             capture_output=True, text=True)
        check(out.returncode == 0, f"modyn design-parallel: {out.stderr}")
        if out.returncode == 0:
            j = json.loads(out.stdout)
            check(j["design"] == r1["design"] and j["worst_condition"] == r1["worst_condition"],
                  "design_parallel: CLI design")
    print(f"design_parallel: worst condition {r1['worst_condition']:.4g}, legs {r1['design']['actuator']}" +
          (" (and against modyn design-parallel)" if CLI else ""))


def viewer():
    """write_viewer: the page's data carries modyn's poses (the browser side is
    tools/modyn/tests/view_tests.py)."""
    robot = modyn.load(os.path.join(SHARED, "robots/ur5.urdf"))
    m = robot.model
    path = os.path.join(tempfile.mkdtemp(), "ur5.html")
    t = np.array([0.0, 0.1, 0.2])
    Q = np.array([[0.1 * k, -0.5, 0.3, 0.2 * k, 0.1, -0.2] for k in range(3)])
    if not modyn.viewer_available():
        expect_raises(modyn.Error, "not in this build", modyn.write_viewer, robot, path)
        print("viewer: not in this build (no node/npm), the error checked")
        return
    out = modyn.write_viewer(robot, path, q=Q[1], trajectory=(t, Q))
    check(out["out"] == path and out["samples"] == 3 and out["sliders"] == 6, f"summary {out}")
    html = open(path).read()
    marker = '<script type="application/json" id="modyn-data">'
    start = html.index(marker) + len(marker)
    data = json.loads(html[start:html.index("</script>", start)])
    names = [b["name"] for b in data["bodies"]]
    frames = {f["name"]: f for f in data["frames"]}
    d = modyn.Data(m)

    def pose(numbers):  # 12 numbers, column-major 3 x 4
        T = np.eye(4)
        T[:3, :3] = np.array(numbers[:9]).reshape(3, 3).T
        T[:3, 3] = numbers[9:12]
        return T

    nb = len(names)
    worst = 0.0
    for k in range(3):
        for name in ("tool0", "wrist_2_link", "upper_arm_link"):
            f = frames[name]
            body = pose(data["trajectory"]["poses"][12 * (k * nb + f["body"]):][:12])
            got = body @ pose(f["T"])
            worst = max(worst, np.abs(got - modyn.frame_placement(m, d, Q[k], name)).max())
    check(worst < 1e-12, f"viewer trajectory poses vs frame_placement: {worst:.1e}")
    base = pose(data["base"][12 * frames["tool0"]["body"]:][:12]) @ pose(frames["tool0"]["T"])
    check(np.abs(base - modyn.frame_placement(m, d, Q[1], "tool0")).max() < 1e-12, "base pose at q")
    check(modyn.write_viewer(m, path)["samples"] == 0, "a Model works too")
    expect_raises(modyn.ArgumentError, "needs Q of len(t) x nq = 3 x 6, got 3 x 5", modyn.write_viewer,
                  robot, path, None, (t, Q[:, :5]))
    expect_raises(modyn.ParseError, "unknown column 'q_x'", modyn.write_viewer, robot, path, None,
                  write_temp("t,q_x\n0,1\n", "bad.csv"))
    print(f"viewer: page data within {worst:.1e} of frame_placement")


def write_temp(text, name):
    path = os.path.join(tempfile.mkdtemp(), name)
    with open(path, "w") as f:
        f.write(text)
    return path


def main():
    reference_robots()
    jacobian_by_differences()
    inverse_kinematics()
    modular_and_loops()
    singularities()
    workspaces()
    dynamic_identification()
    calibration()
    design()
    design_parallel()
    viewer()
    errors()
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)
    print("python bindings: all checks passed")


main()
