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
from ._models import bare_name, toml_names

PathLike = Union[str, "os.PathLike[str]"]


def scenarios_dir() -> Path:
    """The directory of the bundled scenarios (``gait/scenarios`` in the installed package).

    In a source checkout ``python/gait/scenarios`` is a symbolic link to the repository's
    ``scenarios/`` directory; the wheel carries real copies of the TOML files.
    """
    return (Path(__file__).parent / "scenarios").resolve()


def bundled_scenarios() -> List[str]:
    """Names of the bundled scenarios, for ``Scenario.load(name)`` and ``gait generate``."""
    return toml_names(scenarios_dir())


def resolve_scenario(path: PathLike) -> Path:
    """The file ``Scenario.load(path)`` reads.

    A bare name (no directory separator, no suffix), such as ``"sudden_stop"``, names a
    bundled scenario (ParameterError, listing them, if there is none of that name); anything
    else is a path to a scenario TOML, used as given.
    """
    text = bare_name(
        path, "Scenario.load expects a path (str or os.PathLike) or a bundled scenario name"
    )
    if text is None:
        return Path(os.fsdecode(os.fspath(path)))
    # Looked up among the bundled names (a name the file system refuses is not bundled).
    candidate = scenarios_dir() / f"{text}.toml"
    if text not in bundled_scenarios():
        known = ", ".join(bundled_scenarios()) or "none found"
        raise _gait.ParameterError(
            f"Scenario.load: unknown scenario '{text}'; bundled scenarios: {known} "
            f"(to load a file, pass its path, e.g. './{text}.toml')"
        )
    return candidate


def load_scenario(name: PathLike) -> "_gait.Scenario":
    """``gait.Scenario.load(name)``: a bundled scenario by name, or a scenario file."""
    return _gait.Scenario.load(name)
