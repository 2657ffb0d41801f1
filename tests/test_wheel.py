"""The wheel as a user gets it: ``maturin build --release`` gives one abi3 wheel (CPython 3.9
and newer) carrying the bundled models and scenarios; installed into a fresh virtual
environment outside the repository, with nothing of Rust on PATH, it runs ``gait generate
regular`` and the README's Python example.

The wheel is built once per session (module fixture) into the repository's cargo target
directory, so a build that the test command already made is reused and only packaging runs
(seconds); the installation fetches numpy from the package index or pip's cache.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path
from typing import Dict, Iterator

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _maturin() -> list:
    exe = shutil.which("maturin", path=os.pathsep.join([str(Path(sys.executable).parent),
                                                         os.environ.get("PATH", "")]))
    if exe is None:
        pytest.fail("maturin is not installed (it is in the test extra: pip install 'gait[test]')")
    return [exe]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    env = dict(os.environ)
    env.setdefault("CARGO_TARGET_DIR", str(ROOT / "target"))
    subprocess.run([*_maturin(), "build", "--release", "--out", str(out)], cwd=ROOT, env=env,
                   check=True, capture_output=True, text=True, timeout=900)
    wheels = sorted(out.glob("gait-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


@pytest.fixture(scope="module")
def venv(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Dict[str, str]]:
    """A fresh virtual environment with the wheel installed; yields the environment in which
    to run its commands: PATH holds only the venv's bin (no cargo, no rustc)."""
    base = tmp_path_factory.mktemp("clean")
    venv_dir = base / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv_dir)], check=True, timeout=300)
    bin_dir = venv_dir / "bin"
    subprocess.run([str(bin_dir / "python"), "-m", "pip", "install", "--disable-pip-version-check",
                    "--quiet", str(wheel)], check=True, timeout=600, cwd=base)
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("CARGO", "RUSTUP", "PYTHON", "VIRTUAL_ENV", "GAIT"))}
    env["PATH"] = str(bin_dir)
    env["HOME"] = str(base)
    assert shutil.which("cargo", path=env["PATH"]) is None
    assert shutil.which("rustc", path=env["PATH"]) is None
    env["GAIT_TEST_CWD"] = str(base)
    yield env


def test_wheel_is_abi3_and_carries_the_bundled_files(wheel: Path) -> None:
    # e.g. gait-0.1.0-cp39-abi3-manylinux_2_34_x86_64.whl: one wheel for CPython >= 3.9
    assert re.match(r"gait-[0-9.]+-cp39-abi3-", wheel.name), wheel.name
    names = set(zipfile.ZipFile(wheel).namelist())
    for required in ("gait/models/gaitbot.toml", "gait/models/gaitbot.urdf",
                     "gait/models/talos.toml", "gait/scenarios/regular.toml",
                     "gait/scenarios/sudden_stop.toml", "gait/scenarios/step_change.toml",
                     "gait/py.typed", "gait/_gait.pyi", "gait/cli.py",
                     "gait/sim/__init__.py", "gait/sim/model.py", "gait/sim/playback.py"):
        assert required in names, required
    assert any(n.startswith("gait/_gait") and n.endswith(".so") for n in names)


def test_installed_wheel_runs_gait_generate(venv: Dict[str, str]) -> None:
    cwd = venv["GAIT_TEST_CWD"]
    done = subprocess.run(["gait", "generate", "regular", "-o", "regular.mcap"], cwd=cwd, env=venv,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("scenario regular: 1 pattern(s)")
    assert Path(cwd, "regular.mcap").stat().st_size > 100_000
    # The installed package, not the repository's sources.
    where = subprocess.run(["python", "-c", "import gait; print(gait.__file__)"], cwd=cwd, env=venv,
                           capture_output=True, text=True, check=True)
    assert not where.stdout.strip().startswith(str(ROOT)), where.stdout


def test_installed_wheel_runs_the_readme_example(venv: Dict[str, str]) -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    assert blocks, "README.md has no python block"
    example = blocks[0] + (
        "\nassert len(pattern) > 1000 and stopped.connection is not None"
        "\nassert set(patterns) == {'base', 'sudden_stop'}\nprint('example ok')\n"
    )
    done = subprocess.run(["python", "-c", example], cwd=venv["GAIT_TEST_CWD"], env=venv,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith("example ok")
