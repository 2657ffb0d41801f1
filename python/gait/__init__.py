"""gait: a two-stage humanoid walking-pattern generator.

>>> import gait
>>> robot = gait.Robot.load("gaitbot")
>>> command = gait.WalkCommand.uniform(steps=14, step_length=0.15, step_width=0.19,
...                                    apex_velocity=0.082)
>>> pattern = gait.Generator(robot).generate(command)
>>> pattern.save_mcap("regular.mcap")   # doctest: +SKIP

Regeneration (paper section 5): 140 ms before the right foot lands at step 6, lengthen the
step in progress and back out (the bundled ``sudden_stop`` scenario does the same):

>>> back = gait.Step(length=-0.15, width=0.19, apex_velocity=-0.082)
>>> stop = gait.WalkCommand([gait.Step(length=0.20, width=0.19, apex_velocity=0.0,
...                                    apex_offset=-0.02), back, back, back])
>>> at = gait.Connection.before_touchdown(6, 0.14)
>>> stopped = gait.Generator(robot).regenerate(pattern, at, stop)  # doctest: +SKIP
>>> patterns = gait.Scenario.load("sudden_stop").run(gait.Generator(robot))  # doctest: +SKIP

Online (a joystick): a ``Walker`` executes a pattern and regenerates it whenever the
command changes; ``advance`` hands out the next samples:

>>> walker = gait.Walker(gait.Generator(robot), gait.VelocityCommand(vx=0.1))  # doctest: +SKIP
>>> samples = walker.advance(10)  # doctest: +SKIP
>>> walker.set_command(gait.VelocityCommand(vx=0.15, yaw_rate=0.2))  # doctest: +SKIP
>>> walker.stop()  # doctest: +SKIP

A goal: stop standing at a world pose (x, y in m, yaw in rad), from standing or while walking:

>>> to_goal = gait.Generator(robot).generate(gait.GoalCommand(x=1.0, y=0.5, yaw=1.0))  # doctest: +SKIP
>>> walker.set_command(gait.GoalCommand(x=2.0, y=0.0, yaw=0.0))  # doctest: +SKIP
"""
from ._gait import (
    Connection,
    ConnectionPoint,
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
    EffortExcess,
    Pattern,
    PlanError,
    Robot,
    Scenario,
    ScenarioError,
    ScenarioNotFoundError,
    InvalidScenarioError,
    Step,
    WalkCommand,
    VelocityCommand,
    GoalCommand,
    Walker,
    Adjustment,
    __version__,
    describe,
)
from ._models import bundled_models, models_dir
from ._scenarios import bundled_scenarios, load_scenario, scenarios_dir
from .video import RenderError, RenderParameterError, RenderUnavailableError, render

__all__ = [
    "__version__",
    "Robot",
    "describe",
    "Step",
    "WalkCommand",
    "VelocityCommand",
    "GoalCommand",
    "Walker",
    "Adjustment",
    "Generator",
    "Pattern",
    "Footstep",
    "PassStats",
    "EffortExcess",
    "Connection",
    "ConnectionPoint",
    "Scenario",
    "models_dir",
    "bundled_models",
    "scenarios_dir",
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
    "ScenarioError",
    "ScenarioNotFoundError",
    "InvalidScenarioError",
    "render",
    "RenderError",
    "RenderUnavailableError",
    "RenderParameterError",
]
