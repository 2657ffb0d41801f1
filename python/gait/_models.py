"""Where the robot models bundled with gait live, and how ``Robot.load`` resolves a name."""
from __future__ import annotations

import os
from pathlib import Path
from typing import List, Union

from . import _gait

PathLike = Union[str, "os.PathLike[str]"]


def models_dir() -> Path:
    """The directory of the bundled models (``gait/models`` in the installed package).

    In a source checkout ``python/gait/models`` is a symbolic link to the repository's
    ``models/`` directory; the wheel carries real copies of the URDF and TOML files.
    """
    return (Path(__file__).parent / "models").resolve()


def bundled_models() -> List[str]:
    """Names of the bundled models, for ``Robot.load(name)``."""
    directory = models_dir()
    if not directory.is_dir():
        return []
    return sorted(p.stem for p in directory.glob("*.toml"))


def _is_bare_name(text: str) -> bool:
    return bool(text) and "/" not in text and os.sep not in text and Path(text).suffix == ""


def resolve_description(path: PathLike) -> Path:
    """The description file ``Robot.load(path)`` reads.

    A bare name (no directory separator, no suffix), such as ``"gaitbot"``, names a bundled
    model; anything else is a path to a description TOML, used as given.
    """
    try:
        text = os.fsdecode(os.fspath(path))
    except TypeError:
        raise _gait.ParameterError(
            f"Robot.load expects a path (str or os.PathLike) or a bundled model name, "
            f"got {type(path).__name__}"
        ) from None
    if not _is_bare_name(text):
        return Path(text)
    candidate = models_dir() / f"{text}.toml"
    if not candidate.is_file():
        known = ", ".join(bundled_models()) or "none found"
        raise _gait.ModelNotFoundError(
            f"no bundled model named '{text}' (bundled: {known}); "
            f"to load a file, pass its path, e.g. './{text}.toml'"
        )
    return candidate
