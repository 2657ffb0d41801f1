"""The simulation settings (chosen once, the same for every pattern compared), the error
type of gait.sim and the constants shared by its modules."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Tuple

from .._gait import ParameterError as _ParameterError

GRAVITY = 9.81  # m/s^2, the same as Pinocchio's default model.gravity


class SimError(_ParameterError):
    """A pattern, robot, description or option that the simulator cannot use (says what was
    expected). A :class:`gait.ParameterError`, hence a :class:`gait.GaitError` and a
    ``ValueError``."""


@dataclass(frozen=True)
class SimSettings:
    """Simulation settings, chosen once and the same for every pattern compared.

    The values and the measurements that led to them are in ``docs/sim.md``.
    """

    #: s, physics step (20 steps per 10 ms pattern sample).
    timestep: float = 0.0005
    #: MuJoCo solver: Newton, run to a tight tolerance.
    iterations: int = 200
    tolerance: float = 1e-12
    ls_iterations: int = 50
    #: Post-processing of friction forces that removes the creep of soft friction.
    noslip_iterations: int = 20
    noslip_tolerance: float = 1e-12
    #: Elliptic friction cones; impratio > 1 makes friction stiffer than the normal direction.
    impratio: float = 10.0
    #: Sole-floor contact: time constant (s) and damping ratio of the constraint, and
    #: impedance (d0, dwidth, width m, midpoint, power). Stiff: 1 ms (= 2 timesteps, the
    #: stiffest MuJoCo accepts), critically damped, d close to 1 (little constraint softness).
    contact_solref: Tuple[float, float] = (0.001, 1.0)
    contact_solimp: Tuple[float, float, float, float, float] = (0.99, 0.999, 0.0005, 0.5, 2.0)
    friction: float = 1.0
    #: Half thickness of the sole boxes (m); their bottom face lies in the sole frame's xy plane.
    sole_half_thickness: float = 0.005
    #: ideal mode: armature added to every joint (kg m^2), the inertial penalty of the drive.
    ideal_armature: float = 1e4
    #: servo mode: kp = effort / servo_full_effort_error (N m/rad), kd critically damped on
    #: the joint's own inertia (diagonal of the mass matrix in the first state).
    servo_full_effort_error: float = 0.05
    servo_damping_ratio: float = 1.0
    #: Fall detection: base height below this fraction of the initial, or base tilt above
    #: this angle (rad).
    fall_height_ratio: float = 0.7
    fall_tilt: float = math.radians(30.0)
    #: Friction cone: elliptic (True) or MuJoCo's default pyramidal.
    elliptic_cone: bool = True
    #: Clamp the servo torques to the URDF effort (False only to show stiff unlimited servos).
    servo_effort_limited: bool = True
    #: Joint reference interpolation between samples: "quintic" (C2, from q, v, a) or
    #: "cubic" (C1, from q, v; only to show what it spoils).
    interpolation: str = "quintic"
    #: CoP per sample: "centred" mean over [t_i - dt/2, t_i + dt/2], or "instant" (the value
    #: at t_i; only to show what it spoils).
    cop_window: str = "centred"
    #: s, samples this close to a lift-off or touchdown are reported as "near contact changes".
    contact_change_window: float = 0.05
    #: m, a planned sole this close to the ground (and flat) is in contact when the pattern has
    #: no ``phase``.
    contact_height: float = 1e-5
    #: N, measured normal force above which a sole counts as touching the floor.
    contact_force_threshold: float = 1.0


DEFAULT = SimSettings()

# gait.Pattern.phase holds the strings 'left', 'right', 'double'; integer codes are accepted
# from other producers of patterns.
PHASE_CODES: Dict[int, str] = {0: "double", 1: "left", 2: "right"}
