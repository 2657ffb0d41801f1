"""The Python package type-checks under ``mypy --strict`` (configuration in pyproject.toml:
the bundled models' tool scripts are excluded, MuJoCo and Pinocchio have no types). The
compiled module is checked through its stub ``_gait.pyi``; that the stub matches the built
module is tests/test_robot.py's stubtest."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_mypy_strict_is_clean(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(tmp_path / "cache"),
         "python/gait"],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Success: no issues found" in out.stdout
