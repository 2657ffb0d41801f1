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


def toml_names(directory: Path) -> List[str]:
    """Stems of the TOML files in ``directory`` (none if it does not exist), sorted."""
    if not directory.is_dir():
        return []
    return sorted(p.stem for p in directory.glob("*.toml"))


def bundled_models() -> List[str]:
    """Names of the bundled models, for ``Robot.load(name)``."""
    return toml_names(models_dir())


def bare_name(path: PathLike, expects: str) -> "str | None":
    """``path`` as text if it is a bare name (no directory separator, no suffix), which names a
    bundled file, else ``None``. ``expects`` completes the ParameterError for a non-path,
    e.g. ``"Robot.load expects a path (str or os.PathLike) or a bundled model name"``."""
    try:
        text = os.fsdecode(os.fspath(path))
    except TypeError:
        raise _gait.ParameterError(f"{expects}, got {type(path).__name__}") from None
    if text and "/" not in text and os.sep not in text and Path(text).suffix == "":
        return text
    return None


def resolve_description(path: PathLike) -> Path:
    """The description file ``Robot.load(path)`` reads.

    A bare name (no directory separator, no suffix), such as ``"gaitbot"``, names a bundled
    model; anything else is a path to a description TOML, used as given.
    """
    text = bare_name(
        path, "Robot.load expects a path (str or os.PathLike) or a bundled model name"
    )
    if text is None:
        return Path(os.fsdecode(os.fspath(path)))
    candidate = models_dir() / f"{text}.toml"
    if not candidate.is_file():
        known = ", ".join(bundled_models()) or "none found"
        raise _gait.ModelNotFoundError(
            f"no bundled model named '{text}' (bundled: {known}); "
            f"to load a file, pass its path, e.g. './{text}.toml'"
        )
    return candidate
