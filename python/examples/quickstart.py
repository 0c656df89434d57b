"""modyn from Python: load the UR5, compute its tool pose, Jacobian and
dynamics, check tau = M a + h, then assemble the modular arm of
models/modular_6dof_assembly.yaml and compare it with its URDF export.

Run from the repository root: PYTHONPATH=build/python python3 python/examples/quickstart.py"""
import os
import sys
import tempfile

import numpy as np

import modyn

root = sys.argv[1] if len(sys.argv) > 1 else "."
robot = modyn.load(os.path.join(root, "..", "shared", "robots", "ur5.urdf"))
m = robot.model
d = modyn.Data(m)
print(m, "joints:", ", ".join(m.joint_names))

q = np.array([0.1, -1.2, 1.4, -0.3, 1.57, 0.0])
v = np.full(m.nv, 0.2)
a = np.linspace(-1.0, 1.0, m.nv)
T = modyn.frame_placement(m, d, q, "tool0")
print("tool0 position [m]:", np.round(T[:3, 3], 4))
J = modyn.frame_jacobian(m, d, q, "tool0")
print("tool0 linear speed at v [m/s]:", round(float(np.linalg.norm(J[:3] @ v)), 4))

tau = modyn.rnea(m, d, q, v, a)
M = modyn.crba(m, d, q)
h = modyn.nonlinear_effects(m, d, q, v)
print("tau [N m]:", np.round(tau, 3))
print("|tau - (M a + h)| =", f"{np.max(np.abs(tau - (M @ a + h))):.1e}")
assert np.allclose(tau, M @ a + h, atol=1e-10)
assert np.allclose(modyn.aba(m, d, q, v, tau), a, atol=1e-10)

models = os.path.join(root, "models")
arm = modyn.assemble(os.path.join(models, "modules_catalog.yaml"),
                     os.path.join(models, "modular_6dof_assembly.yaml"))
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "arm.urdf")
    with open(path, "w") as f:
        f.write(modyn.to_urdf(arm.model))
    again = modyn.load(path)
qa = np.full(6, 0.4)
ta = modyn.rnea(arm.model, modyn.Data(arm.model), qa, np.ones(6), np.zeros(6))
tb = modyn.rnea(again.model, modyn.Data(again.model), qa, np.ones(6), np.zeros(6))
print("modular arm: tau with its drives [N m]:", np.round(ta, 3))
print("same after the URDF round trip:", np.allclose(ta, tb, rtol=1e-12, atol=1e-12))
assert np.allclose(ta, tb, rtol=1e-12, atol=1e-12)
