"""The Python derivatives of the dynamics (modyn.rnea_derivatives,
modyn.aba_derivatives) against central finite differences of modyn.rnea and
modyn.aba done here, on fixed-base robots of ../shared/robots (q a vector
space there), ddq_dtau against the inverse of crba, and the closed-loop
palletizer refused with modyn.ArgumentError.

Usage: test_python_derivatives.py SOURCE_DIR SHARED_DIR"""
import os
import sys

import numpy as np

import modyn

SOURCE, SHARED = sys.argv[1], sys.argv[2]
failures = []
H = 1e-6


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL", what)


def central(f, x, others, slot):
    """Columns d f / d x_k by central differences, x in argument `slot`."""
    cols = []
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = H
        plus, minus = list(others), list(others)
        plus[slot], minus[slot] = x + e, x - e
        cols.append((f(*plus) - f(*minus)) / (2 * H))
    return np.column_stack(cols)


def err(analytic, fd):
    return np.max(np.abs(analytic - fd)) / (1.0 + np.max(np.abs(fd)))


rng = np.random.default_rng(3)
for name in ["ur5", "panda", "iiwa14"]:
    m = modyn.load(os.path.join(SHARED, "robots", name + ".urdf")).model
    d, dfd = modyn.Data(m), modyn.Data(m)
    q = modyn.random_configuration(m, 5)
    v, a = rng.uniform(-1, 1, m.nv), rng.uniform(-1, 1, m.nv)

    def tau_of(qq, vv, aa):
        return modyn.rnea(m, dfd, qq, vv, aa)

    dq, dv = modyn.rnea_derivatives(m, d, q, v, a)
    check(dq.shape == (m.nv, m.nv) and dv.shape == (m.nv, m.nv), f"{name}: shapes {dq.shape}")
    e = err(dq, central(tau_of, q, [q, v, a], 0))
    check(e < 1e-6, f"{name}: dtau_dq differs from finite differences by {e:.2e}")
    e = err(dv, central(tau_of, v, [q, v, a], 1))
    check(e < 1e-6, f"{name}: dtau_dv differs from finite differences by {e:.2e}")

    tau = modyn.rnea(m, dfd, q, v, a)

    def qdd_of(qq, vv, tt):
        return modyn.aba(m, dfd, qq, vv, tt)

    fq, fv, ft = modyn.aba_derivatives(m, d, q, v, tau)
    e = err(fq, central(qdd_of, q, [q, v, tau], 0))
    check(e < 1e-6, f"{name}: ddq_dq differs from finite differences by {e:.2e}")
    e = err(fv, central(qdd_of, v, [q, v, tau], 1))
    check(e < 1e-6, f"{name}: ddq_dv differs from finite differences by {e:.2e}")
    e = err(ft, central(qdd_of, tau, [q, v, tau], 2))
    check(e < 1e-6, f"{name}: ddq_dtau differs from finite differences by {e:.2e}")
    e = err(ft, np.linalg.inv(modyn.crba(m, dfd, q)))
    check(e < 1e-9, f"{name}: ddq_dtau differs from inv(crba) by {e:.2e}")

# Closed loops are not supported yet: a clear error, not wrong numbers.
p = modyn.load(os.path.join(SOURCE, "models", "palletizer.yaml")).model
dp = modyn.Data(p)
q0, z = modyn.neutral_configuration(p), np.zeros(p.nv)
try:
    modyn.rnea_derivatives(p, dp, q0, z, z)
    check(False, "palletizer: closed loops accepted")
except modyn.ArgumentError as ex:
    check("closed loops" in str(ex), f"palletizer: unexpected message {ex}")

if failures:
    print(len(failures), "failures")
    sys.exit(1)
print("derivatives: all checks passed")
