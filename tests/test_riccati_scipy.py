"""Cross-check of the preview controller's Riccati solution and gains against scipy.

Runs the Rust example ``preview_dump`` (the Python bindings will replace the subprocess),
solves the DARE of the same augmented system with ``scipy.linalg.solve_discrete_are``,
and recomputes Kajita's gains (Kajita et al. 2003, eq. (11)) from scipy's P in numpy.
"""

import json
import pathlib
import subprocess

import numpy as np
import pytest

scipy_linalg = pytest.importorskip("scipy.linalg")

ROOT = pathlib.Path(__file__).resolve().parents[1]
REL_TOL = 1e-8

# (dt, z, qe, qx, r, horizon)
CASES = [
    (0.005, 0.8, 1.0, 0.0, 1e-6, 1.6),
    (0.01, 0.6, 1.0, 0.0, 1e-6, 1.6),
    (0.02, 1.0, 1.0, 0.0, 1e-4, 1.6),
    (0.01, 0.8, 1.0, 1e-2, 1e-6, 1.0),
    (0.005, 1.0, 10.0, 1.0, 1e-4, 2.0),
    (0.02, 0.6, 1.0, 0.5, 1e-6, 0.5),
]


def dump(*args):
    cmd = ["cargo", "run", "--release", "-q", "-p", "gait-core", "--example", "preview_dump", "--"]
    cmd += [repr(float(a)) for a in args]
    out = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def rel_err(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.linalg.norm(a - b) / np.linalg.norm(b)


def kajita_gains(a, b, p, r, n_preview):
    """[G_i, G_x] = (R + B'PB)^-1 B'PA; G_p(j) = -(R + B'PB)^-1 B' (A_c')^(j-1) P I1."""
    s = r + (b.T @ p @ b).item()
    k = (b.T @ p @ a) / s
    a_c = a - b @ k
    v = p[:, [0]]
    gp = []
    for _ in range(n_preview):
        gp.append(-(b.T @ v).item() / s)
        v = a_c.T @ v
    return k[0, 0], k[0, 1:], np.array(gp)


@pytest.mark.parametrize("case", CASES, ids=[str(c) for c in CASES])
def test_riccati_and_gains_match_scipy(case):
    dt, z, qe, qx, r, horizon = case
    d = dump(*case)
    a = np.array(d["A"])
    b = np.array(d["B"]).reshape(4, 1)
    q = np.array(d["Q"])
    assert d["R"] == r

    # The augmented system is the documented one, built here independently.
    g = d["gravity"]
    a3 = np.array([[1, dt, dt**2 / 2], [0, 1, dt], [0, 0, 1]])
    b3 = np.array([[dt**3 / 6], [dt**2 / 2], [dt]])
    c3 = np.array([[1, 0, -z / g]])
    a_ref = np.block([[np.ones((1, 1)), c3 @ a3], [np.zeros((3, 1)), a3]])
    b_ref = np.vstack([c3 @ b3, b3])
    q_ref = np.diag([qe, qx, qx, qx])
    np.testing.assert_allclose(a, a_ref, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(b, b_ref, rtol=1e-15, atol=1e-18)
    np.testing.assert_allclose(q, q_ref, rtol=0, atol=0)

    p_scipy = scipy_linalg.solve_discrete_are(a, b, q, np.array([[r]]))
    p_rust = np.array(d["P"])
    assert rel_err(p_rust, p_scipy) < REL_TOL

    n_preview = round(horizon / dt)
    gi, gx, gp = kajita_gains(a, b, p_scipy, r, n_preview)
    assert len(d["Gp"]) == n_preview
    assert abs(d["Gi"] - gi) < REL_TOL * abs(gi)
    assert rel_err(d["Gx"], gx) < REL_TOL
    assert rel_err(d["Gp"], gp) < REL_TOL
    assert d["residual"] < 1e-9
