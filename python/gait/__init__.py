"""gait: a two-stage humanoid walking-pattern generator.

>>> import gait
>>> robot = gait.Robot.load("gaitbot")
>>> command = gait.WalkCommand.uniform(steps=14, step_length=0.15, step_width=0.19,
...                                    apex_velocity=0.082)
>>> pattern = gait.Generator(robot).generate(command)
>>> pattern.save_mcap("regular.mcap")   # doctest: +SKIP
"""
from ._gait import (
    ConvergenceError,
    Footstep,
    GaitError,
    Generator,
    IkError,
    InvalidModelError,
    ModelError,
    ModelNotFoundError,
    OutputError,
    ParameterError,
    PassStats,
    Pattern,
    PlanError,
    Robot,
    Step,
    WalkCommand,
    __version__,
)
from ._models import bundled_models, models_dir
from ._scenarios import bundled_scenarios, load_scenario

__all__ = [
    "__version__",
    "Robot",
    "Step",
    "WalkCommand",
    "Generator",
    "Pattern",
    "Footstep",
    "PassStats",
    "models_dir",
    "bundled_models",
    "bundled_scenarios",
    "load_scenario",
    "GaitError",
    "ModelError",
    "ModelNotFoundError",
    "InvalidModelError",
    "ParameterError",
    "PlanError",
    "IkError",
    "ConvergenceError",
    "OutputError",
]
