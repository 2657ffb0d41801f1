"""Where the scenarios bundled with gait live, and how ``Scenario.load`` resolves a name.

A scenario (``gait.Scenario``, read by the Rust loader ``gait_core::scenario``) is a TOML
file with a base walk and the regenerations applied to it; the format is described in
``scenarios/README.md``.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import List, Union

from . import _gait

PathLike = Union[str, "os.PathLike[str]"]


def scenarios_dir() -> Path:
    """The directory of the bundled scenarios (``gait/scenarios`` in the installed package).

    In a source checkout ``python/gait/scenarios`` is a symbolic link to the repository's
    ``scenarios/`` directory; the wheel carries real copies of the TOML files.
    """
    return (Path(__file__).parent / "scenarios").resolve()


def bundled_scenarios() -> List[str]:
    """Names of the bundled scenarios, for ``Scenario.load(name)`` and ``gait generate``."""
    directory = scenarios_dir()
    if not directory.is_dir():
        return []
    return sorted(p.stem for p in directory.glob("*.toml"))


def _is_bare_name(text: str) -> bool:
    return bool(text) and "/" not in text and os.sep not in text and Path(text).suffix == ""


def resolve_scenario(path: PathLike) -> Path:
    """The file ``Scenario.load(path)`` reads.

    A bare name (no directory separator, no suffix), such as ``"sudden_stop"``, names a
    bundled scenario (ParameterError, listing them, if there is none of that name); anything
    else is a path to a scenario TOML, used as given.
    """
    try:
        text = os.fsdecode(os.fspath(path))
    except TypeError:
        raise _gait.ParameterError(
            f"Scenario.load expects a path (str or os.PathLike) or a bundled scenario name, "
            f"got {type(path).__name__}"
        ) from None
    if not _is_bare_name(text):
        return Path(text)
    candidate = scenarios_dir() / f"{text}.toml"
    if not candidate.is_file():
        known = ", ".join(bundled_scenarios()) or "none found"
        raise _gait.ParameterError(
            f"Scenario.load: unknown scenario '{text}'; bundled scenarios: {known} "
            f"(to load a file, pass its path, e.g. './{text}.toml')"
        )
    return candidate


def load_scenario(name: PathLike) -> "_gait.Scenario":
    """``gait.Scenario.load(name)``: a bundled scenario by name, or a scenario file."""
    return _gait.Scenario.load(name)
