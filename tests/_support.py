"""Helpers shared by the Python tests."""
from __future__ import annotations

import os
import sys
from pathlib import Path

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
