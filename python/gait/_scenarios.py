"""The scenarios ``gait generate`` runs, by name.

A scenario is anything with a ``name``, a ``description`` and ``run(generator)`` returning
its patterns by label (``{"regular": pattern, ...}``), in the order they were generated.
The scenarios bundled here are walking commands known by name; scenario files, with their
regenerations, are read by the Rust scenario loader when the package has one (it is looked
up as ``gait._gait.Scenario``, which supersedes the table below).
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Dict, List, Union

from . import _gait

PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class CommandScenario:
    """A scenario that is a single walking command, generated once."""

    name: str
    description: str
    command: _gait.WalkCommand

    def run(self, generator: _gait.Generator) -> Dict[str, _gait.Pattern]:
        """Generate the command; returns ``{name: pattern}``."""
        return {self.name: generator.generate(self.command)}


def _commands() -> Dict[str, CommandScenario]:
    regular = _gait.WalkCommand.uniform(
        steps=14, step_length=0.15, step_width=0.19, apex_velocity=0.082
    )
    return {
        "regular": CommandScenario(
            "regular",
            "the paper's regular walk (6.1): 14 steps of 0.15 m, 0.19 m wide, apex velocity 0.082 m/s",
            regular,
        ),
    }


def _loader() -> Any:
    """The Rust scenario class, if this build has one."""
    return getattr(_gait, "Scenario", None)


def bundled_scenarios() -> List[str]:
    """Names of the bundled scenarios, for ``load_scenario(name)`` and ``gait generate``."""
    loader = _loader()
    if loader is not None:
        return list(loader.bundled())
    return sorted(_commands())


def load_scenario(name: PathLike) -> Any:
    """The scenario called ``name`` (see :func:`bundled_scenarios`).

    Raises ParameterError for an unknown name.
    """
    loader = _loader()
    if loader is not None:
        return loader.load(name)
    try:
        key = os.fsdecode(os.fspath(name))
    except TypeError:
        raise _gait.ParameterError(
            f"a scenario is named by a str, got {type(name).__name__}"
        ) from None
    table = _commands()
    if key not in table:
        raise _gait.ParameterError(
            f"unknown scenario {key!r}; bundled scenarios: {', '.join(sorted(table))}"
        )
    return table[key]
