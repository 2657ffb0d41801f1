"""Robot and pattern files: the description TOML and URDF a simulation uses (from a
``gait.Robot``, a bundled name, a path or given values), and patterns saved as ``.npz``."""
from __future__ import annotations

import os
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from .settings import SimError

def load_description(path: "str | os.PathLike[str]") -> Tuple[Path, Dict[str, Any]]:
    """Read a robot description TOML; returns ``(urdf_path, description)``.

    The URDF path is resolved relative to the TOML file, as ``models/README.md`` specifies.
    """
    try:
        import tomllib
    except ImportError:  # pragma: no cover - Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef,import-not-found,unused-ignore]
    path = Path(path)
    with path.open("rb") as f:
        desc = tomllib.load(f)
    if "urdf" not in desc:
        raise SimError(f"{path}: the description has no 'urdf' key; pass urdf_path= and "
                       "description= to simulate this robot")
    return (path.parent / desc["urdf"]).resolve(), desc


def _description_path(robot: Any) -> Path:
    """The description TOML of ``robot``: a ``gait.Robot`` (found among the bundled models by
    its name), a bundled model name, or a path to a TOML."""
    from .. import _models

    if isinstance(robot, (str, os.PathLike)):
        try:
            path = _models.resolve_description(robot)
        except Exception as exc:  # gait.ModelNotFoundError, gait.ParameterError
            raise SimError(str(exc)) from exc
        if not path.is_file():
            raise SimError(f"robot description not found: {path}")
        return path
    name = getattr(robot, "name", None)
    if not isinstance(name, str):
        raise SimError(
            f"robot must be a gait.Robot, a bundled model name or a description TOML path, "
            f"got {type(robot).__name__}"
        )
    path = _models.models_dir() / f"{name}.toml"
    if not path.is_file():
        raise SimError(
            f"the robot {name!r} is not a bundled model, so its files are unknown to gait.sim: "
            f"pass robot='path/to/{name}.toml' (the description it was loaded from)"
        )
    return path


def resolve_robot(
    pattern: Any = None,
    robot: Any = None,
    urdf_path: "str | os.PathLike[str] | None" = None,
    description: Optional[Mapping[str, Any]] = None,
) -> Tuple[Path, Dict[str, Any]]:
    """The ``(urdf_path, description)`` to simulate, as :func:`simulate` chooses them.

    In order: ``urdf_path`` with ``description`` (a mapping, as read from a description
    TOML); ``robot`` (a ``gait.Robot`` of a bundled model, a bundled model name, or a
    description TOML path); the pattern's own robot (``pattern.robot`` of a ``gait.Pattern``,
    else its ``robot_name``).
    """
    if urdf_path is not None or description is not None:
        if urdf_path is None or description is None:
            raise SimError("give both urdf_path and description, or neither (then robot=...)")
        if not isinstance(description, Mapping):
            raise SimError(f"description must be a mapping (a parsed TOML), got {type(description).__name__}")
        return Path(urdf_path), dict(description)
    if robot is None:
        robot = getattr(pattern, "robot", None)
    if robot is None:
        robot = getattr(pattern, "robot_name", None) or None
    if robot is None:
        raise SimError(
            "no robot: the pattern names none (no 'robot' or 'robot_name'); pass robot= (a "
            "gait.Robot, a bundled model name or a description TOML) or urdf_path= and description="
        )
    return load_description(_description_path(robot))


def save_pattern(pattern: Any, path: "str | os.PathLike[str]") -> None:
    """Write the arrays :func:`simulate` reads (``dt, t, q, v, a, zmp_reference`` and, when
    present, ``zmp_multibody, phase, tau, joint_names, robot_name``) to an ``.npz`` file, for
    ``gait simulate FILE.npz`` and :func:`load_pattern`."""
    arrays: Dict[str, Any] = {"dt": np.float64(getattr(pattern, "dt"))}
    for name in ("t", "q", "v", "a", "zmp_reference", "zmp_multibody", "tau"):
        value = getattr(pattern, name, None)
        if value is not None:
            arrays[name] = np.asarray(value, dtype=float)
    for name in ("phase", "joint_names"):
        value = getattr(pattern, name, None)
        if value is not None:
            arrays[name] = np.asarray([str(x) for x in value])
    robot_name = getattr(pattern, "robot_name", None)
    if robot_name:
        arrays["robot_name"] = np.asarray(str(robot_name))
    np.savez(path, **arrays)


def load_pattern(path: "str | os.PathLike[str]") -> SimpleNamespace:
    """A pattern read back from :func:`save_pattern`'s ``.npz`` (a namespace of arrays).

    Raises SimError for a file that is not such a pattern (and OSError if it cannot be read).
    """
    import zipfile

    path = Path(path)
    if not path.is_file():
        raise SimError(f"pattern file not found: {path}")
    if not zipfile.is_zipfile(path):
        raise SimError(f"{path} is not a pattern file: not an .npz (as written by gait.sim.save_pattern)")
    try:
        with np.load(path, allow_pickle=False) as z:
            fields = {k: z[k] for k in z.files}
    except (ValueError, OSError, EOFError) as exc:
        raise SimError(f"{path} is not a pattern file (an .npz written by gait.sim.save_pattern): {exc}") from exc
    missing = [k for k in ("dt", "t", "q", "v", "a", "zmp_reference") if k not in fields]
    if missing:
        raise SimError(f"{path} is not a pattern file: it has no {', '.join(missing)} "
                       f"(it holds {', '.join(sorted(fields)) or 'nothing'})")
    pat = SimpleNamespace(**fields)
    pat.dt = float(np.asarray(pat.dt))
    if "robot_name" in fields:
        pat.robot_name = str(np.asarray(fields["robot_name"]))
    for name in ("phase", "joint_names"):
        if name in fields:
            setattr(pat, name, [str(x) for x in fields[name]])
    return pat


def _get(desc: Mapping[str, Any], dotted: str) -> Any:
    node: Any = desc
    for key in dotted.split("."):
        if not isinstance(node, Mapping) or key not in node:
            raise SimError(f"the robot description has no '{dotted}' key")
        node = node[key]
    return node
