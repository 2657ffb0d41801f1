"""Helpers shared by the Python tests."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

TALOS_IN_PACKAGE = "cmeel.prefix/share/example-robot-data/robots/talos_data/robots/talos_reduced.urdf"


def talos_urdf() -> Path:
    """TALOS's URDF from example-robot-data (a test extra). Skips when it is missing, unless
    ``GAIT_REQUIRE_TALOS`` is set (the test command sets it), where that is a failure."""
    for p in sys.path:
        candidate = Path(p) / TALOS_IN_PACKAGE
        if candidate.is_file():
            return candidate
    if os.environ.get("GAIT_REQUIRE_TALOS"):
        pytest.fail("example-robot-data's TALOS is not installed (GAIT_REQUIRE_TALOS is set)")
    pytest.skip("example-robot-data's TALOS is not installed")


def pinocchio_zmp(model, pattern) -> np.ndarray:
    """Pinocchio's ZMP ``(N, 2)`` of a pattern's ``q, v, a`` on flat ground: the contact
    force and moment from the centroidal momentum's rate
    (``computeCentroidalMomentumTimeVariation``), the point where the moment's horizontal
    part vanishes (as in ``test_multibody_pinocchio.py``)."""
    import pinocchio as pin  # type: ignore[import-untyped]

    data = model.createData()
    mass = pin.computeTotalMass(model)
    g = model.gravity.linear
    zmp = np.empty((len(pattern), 2))
    for k in range(len(pattern)):
        pin.computeCentroidalMomentumTimeVariation(model, data, pattern.q[k], pattern.v[k],
                                                   pattern.a[k])
        c = data.com[0]
        dhg = data.dhg.vector
        f = dhg[:3] - mass * g
        n_o = dhg[3:] + np.cross(c, f)
        zmp[k] = (-n_o[1] / f[2], n_o[0] / f[2])
    return zmp
