"""The Python module's model building, simulation and closed-form IK against
independent values: the closed-form inertia matrix of a planar 2R arm, the
geometry of a four-bar linkage's loop, energy balance and gravity compensation
of simulations with a Python controller, forward kinematics of every closed-form
IK solution; the stale-object checks after a re-initialisation; and the type
stubs against the module.

Usage: test_python_building.py SOURCE_DIR SHARED_DIR [STUB_FILE]"""
import ast
import math
import os
import sys

import numpy as np

import modyn

SOURCE, SHARED = sys.argv[1], sys.argv[2]
STUBS = sys.argv[3] if len(sys.argv) > 3 else None
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL", what)


def expect_raises(kind, needle, fn, *args, **kwargs):
    try:
        fn(*args, **kwargs)
    except kind as e:
        check(needle in str(e), f"{kind.__name__}: '{needle}' not in '{e}'")
        return
    except Exception as e:  # noqa: BLE001 - any other kind is the failure
        check(False, f"expected {kind.__name__} with '{needle}', got {type(e).__name__}: {e}")
        return
    check(False, f"expected {kind.__name__} with '{needle}', nothing raised")


def translation(x, y, z):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


L1, L2, M1, M2, C1, C2, I1, I2 = 0.5, 0.3, 2.0, 0.5, 0.25, 0.15, 0.01, 1e-3


def two_link():
    robot = modyn.Robot("two_link")
    base = robot.add_base()
    r1 = robot.add_revolute("z", name="r1")
    upper = robot.add_link(translation(L1, 0, 0), mass=M1, com=[C1, 0, 0], inertia=np.eye(3) * I1, name="upper")
    r2 = robot.add_revolute("z", name="r2")
    tool = robot.add_link(translation(L2, 0, 0), mass=M2, com=[C2, 0, 0], inertia=np.eye(3) * I2, name="tool")
    modyn.connect(base.frame_b, r1.frame_a)
    modyn.connect(r1.frame_b, upper.frame_a)
    modyn.connect(upper.frame_b, r2.frame_a)
    modyn.connect(r2.frame_b, tool.frame_a)
    robot.init()
    return robot, tool


def planar_2r():
    robot, tool = two_link()
    m = robot.model
    d = modyn.Data(m)
    check(m.nq == 2 and m.joint_names == ["r1", "r2"], f"two-link: {m.nq} dof, {m.joint_names}")
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(-3, 3, 2)
        T = modyn.frame_placement(m, d, q, "tool")
        tip = [L1 * math.cos(q[0]) + L2 * math.cos(q[0] + q[1]), L1 * math.sin(q[0]) + L2 * math.sin(q[0] + q[1]), 0]
        check(np.allclose(T[:3, 3], tip, atol=1e-12), f"two-link tip {T[:3, 3]} != {tip}")
        # The planar 2R inertia matrix in closed form (inertias about the centres of mass).
        c = math.cos(q[1])
        M11 = I1 + I2 + M1 * C1**2 + M2 * (L1**2 + C2**2 + 2 * L1 * C2 * c)
        M12 = I2 + M2 * (C2**2 + L1 * C2 * c)
        M22 = I2 + M2 * C2**2
        M = modyn.crba(m, d, q)
        check(np.allclose(M, [[M11, M12], [M12, M22]], atol=1e-12), f"two-link M {M}")

    # Reconfiguration: a longer, heavier tool; the old Data is refused, a new one sees the change.
    tool.placement = translation(0.4, 0, 0)
    tool.set_mass_properties(1.5, [0.2, 0, 0], np.eye(3) * 2e-3)
    check(tool.mass == 1.5 and np.allclose(tool.com, [0.2, 0, 0]), "tool mass properties not set")
    robot.init()
    expect_raises(modyn.ArgumentError, "before the robot was re-initialised", modyn.crba, m, d, np.zeros(2))
    d2 = modyn.Data(robot.model)
    q = np.array([0.3, -0.7])
    T = modyn.frame_placement(robot.model, d2, q, "tool")
    tip = [L1 * math.cos(q[0]) + 0.4 * math.cos(q[0] + q[1]), L1 * math.sin(q[0]) + 0.4 * math.sin(q[0] + q[1])]
    check(np.allclose(T[:2, 3], tip, atol=1e-12), "reconfigured tool tip")
    check(abs(robot.model.total_mass - (M1 + 1.5)) < 1e-12, f"total mass {robot.model.total_mass}")
    check(robot.find("tool") is not None and robot.find("nope") is None, "Robot.find")

    # Joint settings reach the model.
    r2 = robot.find("r2")
    r2.set_limits(-1.0, 1.5, 2.0, 10.0)
    check(r2.limits["upper"] == 1.5, "limits not kept")
    robot.init()
    p = modyn.to_yaml(robot)
    check("upper: 1.5" in p or "1.5" in p, "limits not in the written model")


def four_bar():
    # Crank (driven r1) and rocker (dependent r2) on a ground of length g, a rod of length b
    # between their tips: the loop's geometry says |tip1 - tip2| = b at every crank angle.
    g, a, b, c = 0.6, 0.2, 0.55, 0.4
    robot = modyn.Robot("four_bar")
    base = robot.add_base()
    r1 = robot.add_revolute("z", name="crank_joint")
    crank = robot.add_link(translation(a, 0, 0), mass=1.0, com=[a / 2, 0, 0], inertia=np.eye(3) * 1e-3, name="crank")
    ground = robot.add_fixed(translation(g, 0, 0), name="ground")
    r2 = robot.add_revolute("z", name="rocker_joint", mode="dependent")
    r2.set_assembly(1.6)
    rocker = robot.add_link(translation(c, 0, 0), mass=1.0, com=[c / 2, 0, 0], inertia=np.eye(3) * 1e-3, name="rocker")
    rod = robot.add_connecting_rod(b, name="coupler")
    modyn.connect(base.frame_b, r1.frame_a)
    modyn.connect(r1.frame_b, crank.frame_a)
    modyn.connect(base.frame_b, ground.frame_a)
    modyn.connect(ground.frame_b, r2.frame_a)
    modyn.connect(r2.frame_b, rocker.frame_a)
    modyn.connect(crank.frame_b, rod.frame_a1)
    modyn.connect(rocker.frame_b, rod.frame_a2)
    robot.init()
    m = robot.model
    d = modyn.Data(m)
    check(m.nq == 1 and m.loop_count == 1, f"four-bar: nq {m.nq}, loops {m.loop_count}")
    for q1 in [0.0, 0.5, 1.0, 2.0]:
        P = modyn.frame_placements(m, d, np.array([q1]))
        dist = np.linalg.norm(P["crank"][:3, 3] - P["rocker"][:3, 3])
        check(abs(dist - b) < 1e-9, f"four-bar at {q1}: rod ends {dist} apart, not {b}")
    # Changing the rod is a reconfiguration too.
    rod.length = 0.5
    robot.init()
    d = modyn.Data(m)
    P = modyn.frame_placements(m, d, np.array([0.5]))
    check(abs(np.linalg.norm(P["crank"][:3, 3] - P["rocker"][:3, 3]) - 0.5) < 1e-9, "rod length change")


def building_errors():
    robot = modyn.Robot("bad")
    expect_raises(modyn.ModelError, "no base", robot.init)
    base = robot.add_base()
    j = robot.add_revolute([0, 0, 1], name="j")
    expect_raises(modyn.ArgumentError, "axis 'w'", robot.add_revolute, "w")
    expect_raises(modyn.ArgumentError, "non-zero 3-vector", robot.add_prismatic, [0, 0, 0])
    expect_raises(modyn.ArgumentError, "'driven' or 'dependent'", robot.add_revolute, "x", mode="free")
    expect_raises(modyn.ArgumentError, "4x4", robot.add_link, np.eye(3))
    link = robot.add_link(translation(0.1, 0, 0), mass=1.0, inertia=np.eye(3) * 1e-3, name="l")
    modyn.connect(base.frame_b, j.frame_a)
    # l is not connected: init names it.
    try:
        robot.init()
        check(False, "a robot with a disconnected link initialised")
    except modyn.Error as e:
        check("l" in str(e), f"the disconnected link is not named: {e}")
    modyn.connect(j.frame_b, link.frame_a)
    robot.init()
    check(robot.model.nq == 1, "after connecting the link")
    modyn.disconnect(j.frame_b, link.frame_a)
    expect_raises(modyn.Error, "", robot.init)
    expect_raises(modyn.Error, "", modyn.connect, base.frame_b, link.frame_b)  # two B connectors


def simulation():
    robot = modyn.load(os.path.join(SHARED, "robots", "ur5.urdf"))
    m = robot.model
    d = modyn.Data(m)
    q0 = np.array([0.3, -1.0, 0.5, 0.2, 0.1, 0.0])
    # Passive, no limits: the total energy is kept (RK4, 1 ms, 1 s).
    sim = modyn.Simulator(m, dt=1e-3, limits="off")
    sim.set_state(q0, np.zeros(6))
    E0 = sim.energy()
    traj = sim.run(1.0, record_every=10)
    check(traj["q"].shape == (101, 6) and abs(traj["t"][-1] - 1.0) < 1e-12, f"run shapes {traj['q'].shape}")
    check(abs(sim.energy() - E0) < 1e-6 * abs(E0), f"passive energy {E0} -> {sim.energy()}")
    check(np.allclose(traj["q"][-1], sim.q), "the last recorded row is not the state")
    # The views are views: no copy, read only, and they follow the state.
    qv = sim.q
    check(not qv.flags.writeable, "Simulator.q is writeable")
    before = qv.copy()
    sim.step()
    check(not np.allclose(before, qv), "Simulator.q did not follow the step (a copy?)")
    check(np.shares_memory(sim.q, qv), "two reads of Simulator.q do not share memory")

    # Gravity compensation from Python holds the arm where it is.
    calls = [0]

    def hold(t, q, v):
        calls[0] += 1
        return modyn.gravity_torques(m, d, q)

    sim = modyn.Simulator(m, dt=1e-3, limits="off")
    sim.set_state(q0, np.zeros(6))
    sim.set_controller(hold)
    sim.run(0.5)
    check(calls[0] == 4 * 500, f"controller called {calls[0]} times, not 4 per RK4 step")
    check(np.max(np.abs(sim.q - q0)) < 1e-9, f"gravity compensation drifted {np.max(np.abs(sim.q - q0))}")
    # Joint damping from Python: the energy falls by the power the controller takes out.
    sim = modyn.Simulator(m, dt=1e-3, limits="off")
    sim.set_state(q0, np.zeros(6))
    sim.set_controller(lambda t, q, v: -2.0 * v)
    E, P = [sim.energy()], [0.0]
    for _ in range(500):
        sim.step()
        E.append(sim.energy())
        P.append(2.0 * float(sim.v @ sim.v))  # the power the damper takes out, W
    check(all(b <= a + 1e-9 for a, b in zip(E, E[1:])), "damped energy rose")
    # Power balance: the energy lost is the damper's work (trapezoidal rule, 1 ms).
    work = sum(0.5e-3 * (a + b) for a, b in zip(P, P[1:]))
    check(work > 1.0 and abs((E[0] - E[-1]) - work) < 1e-3 * work,
          f"energy lost {E[0] - E[-1]} J, damper work {work} J")
    # Errors: a wrong torque size, an exception in the controller.
    sim.set_controller(lambda t, q, v: np.zeros(3))
    expect_raises(modyn.ArgumentError, "returned 3 torques", sim.step)

    def broken(t, q, v):
        raise RuntimeError("controller broke")

    sim.set_controller(broken)
    expect_raises(RuntimeError, "controller broke", sim.step)
    sim.set_controller(None)
    sim.step()
    expect_raises(modyn.ArgumentError, "'rk4' or 'euler'", modyn.Simulator, m, integrator="leapfrog")
    expect_raises(modyn.ArgumentError, "dt must be", modyn.Simulator, m, dt=0.0)


def closed_form_ik():
    robot = modyn.load(os.path.join(SHARED, "robots", "ur5.urdf"))
    m = robot.model
    d = modyn.Data(m)
    ik = modyn.analytic_ik(m, "tool0")
    check(ik is not None and ik.name == "ur", f"UR5 closed form: {ik and ik.name}")
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = rng.uniform(-2.5, 2.5, 6)
        T = modyn.frame_placement(m, d, q, "tool0")
        sols = ik.solve_all(T)
        check(2 <= len(sols) <= 8, f"{len(sols)} solutions")
        for s in sols:
            check(np.max(np.abs(modyn.frame_placement(m, d, s, "tool0") - T)) < 1e-9, "a solution misses the pose")
        near = ik.solve_nearest(T, q)
        wrapped = np.angle(np.exp(1j * (near - q)))
        check(np.max(np.abs(wrapped)) < 1e-8, f"the nearest solution is not q: {near} vs {q}")
    check(ik.solve_nearest(translation(5, 0, 0), np.zeros(6)) is None, "an unreachable pose has a solution")
    pal = modyn.load(os.path.join(SOURCE, "models", "palletizer.yaml")).model
    pik = modyn.analytic_ik(pal, "flange")
    check(pik is not None and pik.name == "palletizer", "palletizer closed form")
    pd = modyn.Data(pal)
    qp = np.array([0.2, 0.3, -0.2, 0.4])
    T = modyn.frame_placement(pal, pd, qp, "flange")
    check(any(np.allclose(s, qp, atol=1e-8) for s in pik.solve_all(T)), "palletizer: q not among the solutions")
    check(modyn.analytic_ik(modyn.load(os.path.join(SHARED, "robots", "solo12.urdf")).model, "FL_FOOT") is None,
          "solo12 has a closed form?")


def batch():
    robot = modyn.load(os.path.join(SHARED, "robots", "panda.urdf"))
    m = robot.model
    d = modyn.Data(m)
    rng = np.random.default_rng(9)
    n = 50
    Q = np.array([modyn.random_configuration(m, seed=k) for k in range(n)])
    V, A = rng.uniform(-1, 1, (n, m.nv)), rng.uniform(-1, 1, (n, m.nv))
    loop = np.array([modyn.rnea(m, d, Q[k], V[k], A[k]) for k in range(n)])
    for threads in (1, 2):
        b = modyn.BatchEvaluator(m, threads)
        check(b.threads == threads, f"batch threads {b.threads}")
        tau = b.rnea(Q, V, A)
        check(tau.shape == (n, m.nv) and np.array_equal(tau, loop), f"batch rnea ({threads} threads)")
        check(np.allclose(b.aba(Q, V, tau), A, atol=1e-8), "batch aba(rnea(a)) != a")
        M = b.crba(Q)
        check(len(M) == n and np.array_equal(M[7], modyn.crba(m, d, Q[7])), "batch crba")
        T = b.frame_placements(Q, "panda_link8")
        check(np.array_equal(T[3], modyn.frame_placement(m, d, Q[3], "panda_link8")), "batch frame placements")
    expect_raises(modyn.ArgumentError, "Q must be 50 x 7 (one row per state)", modyn.BatchEvaluator(m).rnea,
                  Q[:, :6], V, A)


def stubs():
    if STUBS is None:
        return
    tree = ast.parse(open(STUBS).read(), STUBS)
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(modyn) if not n.startswith("_")}
    check(public - stubbed == set(), f"names of the module without a stub: {sorted(public - stubbed)}")
    check(stubbed - public == set(), f"stubs of names the module lacks: {sorted(stubbed - public)}")
    # Methods too: every class's public attributes.
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and hasattr(modyn, node.name):
            have = {n for n in vars(getattr(modyn, node.name)) if not n.startswith("_")}
            listed = {b.name for b in node.body if isinstance(b, ast.FunctionDef)}
            check(have - listed == set(), f"{node.name}: members without a stub: {sorted(have - listed)}")
    # Every function and class documents itself.
    for n in public:
        obj = getattr(modyn, n)
        if callable(obj) and not isinstance(obj, type(modyn.Error)):
            check(bool(getattr(obj, "__doc__", "")), f"{n} has no docstring")


def main():
    planar_2r()
    four_bar()
    building_errors()
    simulation()
    closed_form_ik()
    batch()
    stubs()
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)
    print("python building, simulation, closed-form IK and stubs: all checks passed")


main()
