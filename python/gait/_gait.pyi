"""Type stubs of the compiled module ``gait._gait`` (re-exported by ``gait``)."""
import os
from pathlib import Path
from typing import Any, Dict, Iterable, List, Literal, Optional, Sequence, Tuple, Union, final, overload

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]
_Side = Literal["left", "right"]

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "__version__",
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
    "Robot",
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
    "describe",
]

__version__: str

class GaitError(Exception):
    """Base class of every error raised by gait."""

class ModelError(GaitError):
    """The robot model (URDF) or its description is unusable."""

class ModelNotFoundError(ModelError, FileNotFoundError):
    """A model or description file (or a bundled model name) does not exist."""

class InvalidModelError(ModelError, ValueError):
    """The URDF or description is malformed or physically invalid; the message names the
    offending link, joint, frame or field."""

class ParameterError(GaitError, ValueError):
    """A parameter, shape, dtype or value passed in is invalid."""

class PlanError(GaitError, ValueError):
    """The walking command cannot be planned."""

class IkError(PlanError):
    """A pose the legs cannot reach."""

class ConvergenceError(GaitError):
    """The filter missed its tolerance (strict mode only)."""

class OutputError(GaitError, OSError):
    """A file (MCAP) cannot be written."""

class ScenarioError(GaitError):
    """A scenario file cannot be used."""

class ScenarioNotFoundError(ScenarioError, FileNotFoundError):
    """A scenario file does not exist or cannot be read."""

class InvalidScenarioError(ScenarioError, ValueError):
    """A scenario file is malformed: bad TOML, an unknown field, an incomplete walk or a
    repeated label; the message says which."""

@final
class Robot:
    """A robot: its multibody model (from URDF) and its description, validated against each
    other. Immutable."""

    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"]) -> "Robot":
        """Load a description TOML and the URDF it names (relative to the TOML). A bare name
        such as ``"gaitbot"`` loads a bundled model (see ``gait.bundled_models()``).

        Raises ModelNotFoundError for a missing file or unknown bundled name, and
        InvalidModelError for an invalid URDF or description.
        """
    @overload
    @staticmethod
    def from_urdf(
        urdf_path: Union[str, "os.PathLike[str]"],
        *,
        name: Optional[str] = None,
        left_foot: Optional[str] = None,
        right_foot: Optional[str] = None,
        sole_offset: Optional[Tuple[float, float, float]] = None,
        sole_size: Optional[Tuple[float, float]] = None,
        base_rpy: Optional[Tuple[float, float, float]] = None,
        leg_shortening: Optional[float] = None,
        com_height: Optional[float] = None,
    ) -> "Robot":
        """Load a humanoid's URDF and derive its description (the two 6-joint legs, the
        soles, the base orientation, a nominal posture by IK with flat soles and the CoM
        over their midpoint, com_height, foot separation, step limits); every option
        overrides a derived value (see ``gait describe``). Lengths in metres, angles in
        radians.

        Raises InvalidModelError naming what cannot be derived and what to give.
        """
    @overload
    @staticmethod
    def from_urdf(
        urdf_path: Union[str, "os.PathLike[str]"],
        *,
        base_link: str,
        left_sole: str,
        right_sole: str,
        sole_length: float,
        sole_width: float,
        left_leg: Sequence[str],
        right_leg: Sequence[str],
        foot_separation: float,
        com_height: float,
        max_stride: float,
        min_step_width: float,
        max_step_width: float,
        name: Optional[str] = None,
        left_arm: Optional[Sequence[str]] = None,
        right_arm: Optional[Sequence[str]] = None,
        left_hand: Optional[str] = None,
        right_hand: Optional[str] = None,
        nominal_joints: Optional[Dict[str, float]] = None,
    ) -> "Robot":
        """Load a third-party URDF with its description given as keyword arguments (the keys
        of a description TOML, flattened). Lengths in metres, angles in radians. ``name``
        defaults to the URDF file's stem.

        Raises ParameterError for a missing, unknown or mistyped keyword.
        """
    @property
    def name(self) -> str:
        """Robot name."""
    @property
    def mass(self) -> float:
        """Total mass (kg)."""
    @property
    def joint_names(self) -> List[str]:
        """Actuated joint names in configuration order (``q[7:]``, Pinocchio's order)."""
    @property
    def effort_limits(self) -> List[float]:
        """URDF effort limits of the actuated joints (N m; ``inf`` for none), in
        ``joint_names`` order."""
    @property
    def leg_joint_indices(self) -> List[int]:
        """Indices into ``joint_names`` of the left then the right leg's six joints."""
    @property
    def nq(self) -> int:
        """Configuration size: 7 (free-flyer base, quaternion) plus one per joint."""
    @property
    def nv(self) -> int:
        """Velocity size: 6 plus one per joint."""
    @property
    def com_height(self) -> float:
        """Nominal CoM height above the ground (m), the LIPM height."""
    @property
    def nominal_configuration(self) -> NDArray[np.float64]:
        """Nominal standing configuration (nq,): base upright, sole midpoint at the origin."""
    @property
    def sole_size(self) -> Tuple[float, float]:
        """Sole (length, width) in metres."""
    @property
    def foot_separation(self) -> float:
        """Nominal lateral distance between the sole centres (m)."""
    @property
    def frame_names(self) -> List[str]:
        """Frame names (every URDF link), in ``frame_placements`` order."""
    def com(self, q: ArrayLike) -> NDArray[np.float64]:
        """CoM position (m, world): ``q`` of shape ``(nq,)`` gives ``(3,)``, ``(N, nq)`` gives
        ``(N, 3)``. State convention of Pinocchio's free-flyer: ``q = [base position,
        quaternion x y z w, joints]``; the quaternion must have unit norm within 1e-6.

        Raises ParameterError for a wrong shape or dtype, NaN/inf, or an unnormalised
        quaternion.
        """
    def frame_placement(self, q: ArrayLike, name: str) -> NDArray[np.float64]:
        """World placement of frame ``name`` as a 4x4 homogeneous matrix (``(N, 4, 4)`` for a
        batch). Raises ParameterError for an unknown frame or a bad ``q``."""
    def frame_placements(self, q: ArrayLike) -> NDArray[np.float64]:
        """World placements of all frames, ``(nframes, 4, 4)``, at one configuration."""
    def centroidal_momentum_rate(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> NDArray[np.float64]:
        """Rate of the centroidal momentum ``[m c'', dL_G/dt]`` (world axes, angular part about
        the CoM; Pinocchio's ``data.dhg``): ``(6,)`` or ``(N, 6)``. ``v = [base linear, base
        angular velocity (both in the base frame), joint rates]``, ``a = dv/dt``."""
    def multibody_zmp(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> NDArray[np.float64]:
        """The multibody ZMP ``(x, y)`` (m) on the ground ``z = 0``: ``(2,)`` or ``(N, 2)``.
        From the total contact wrench ``f = dP/dt - m g``, ``n_O = dL_O/dt - c x m g``:
        ``x = -n_y / f_z``, ``y = n_x / f_z``. Batches run without the GIL.

        Raises ParameterError for bad input, and when ``f_z <= 0`` (falling: no ZMP); in a
        batch the message names the sample.
        """

    def sole_corners(self, x: float, y: float, yaw: float = 0.0) -> NDArray[np.float64]:
        """The four corners ``(4, 2)`` (world x, y; m) of a sole centred at ``(x, y)`` with
        heading ``yaw`` (rad about world z), counter-clockwise seen from above, starting at the
        back right. Raises ParameterError for a non-finite number."""

    def support_polygon(
        self, phase: str, left: Sequence[float], right: Sequence[float]
    ) -> NDArray[np.float64]:
        """The support polygon ``(n, 2)`` (world x, y; m; counter-clockwise) for contact
        ``phase`` (``"left"``, ``"right"`` or ``"double"``, as in ``Pattern.phase``) with the
        soles at ``left`` and ``right``, each ``(x, y)`` or ``(x, y, yaw)``: the supporting
        sole, or the convex hull of both. Raises ParameterError for a bad phase or pose."""

@final
class Step:
    """One step of a walking command: the swing that places a foot and the CoM apex over it.
    Immutable; compares by value."""

    def __new__(
        cls,
        *,
        length: float,
        width: float,
        apex_velocity: float,
        apex_offset: float = 0.0,
        lateral_target: Optional[float] = None,
        turn: float = 0.0,
    ) -> "Step":
        """In the previous support foot's frame: ``length``: signed distance along its heading
        (m, negative walks backward); ``width``: lateral distance across it (m); ``turn``:
        yaw of the placed foot relative to it (rad, counter-clockwise, at most pi/2 either way
        here, the robot's ``max_turn`` when generated); ``apex_velocity``: CoM velocity at the
        apex over this foot (m/s, signed like ``length``: a forward step needs
        ``apex_velocity >= 0``, a backward one ``<= 0``; 0 makes a turn-around step, which
        needs an ``apex_offset``); ``apex_offset``: position of the apex along the heading
        relative to the foot (m); ``lateral_target``: world y
        of the CoM at the exchange onto this foot (m), None for the walking line; it is
        reached when the next step keeps it; the first two steps of a walk follow the walking
        line (a target other than None or 0 there is refused: the lateral placement decides
        two steps ahead).

        Raises ParameterError for a value that is not a finite real number, a turn beyond
        pi/2, or a length and apex_velocity of opposite signs (the core's
        ``StepCommand::validate``). Ranges that depend on the robot are
        checked when the command is generated.
        """
    @property
    def length(self) -> float: ...
    @property
    def width(self) -> float: ...
    @property
    def turn(self) -> float: ...
    @property
    def apex_velocity(self) -> float: ...
    @property
    def apex_offset(self) -> float: ...
    @property
    def lateral_target(self) -> Optional[float]: ...

@final
class WalkCommand:
    """A walk from standing to standing: the steps in order and the foot that swings first.
    The planner appends a capture step and a closing step. Immutable; compares by value."""

    def __new__(cls, steps: Iterable[Step], *, first_swing: _Side = "right") -> "WalkCommand":
        """Raises ParameterError if an item is not a ``Step`` or ``first_swing`` is not
        ``'left'`` or ``'right'``."""
    @staticmethod
    def uniform(
        *,
        steps: int,
        step_length: float,
        step_width: float,
        apex_velocity: float,
        first_swing: _Side = "right",
    ) -> "WalkCommand":
        """``steps`` identical steps on the walking line (the paper's regular walk:
        ``steps=14, step_length=0.15, step_width=0.19, apex_velocity=0.082``). ``steps``
        is at most 10000 (``gait_core::command::MAX_STEPS``), checked before allocating."""
    @property
    def steps(self) -> List[Step]: ...
    @property
    def first_swing(self) -> _Side: ...
    def __len__(self) -> int: ...

@final
class VelocityCommand:
    """A walking velocity in the robot's heading frame, expanded by the generator into
    steady LIPM steps (``gait_core::command::velocity``): ``vx`` (m/s, negative walks
    backward) and ``yaw_rate`` (rad/s) ramped by at most 0.1 m/s a step, the stride at most
    the robot's ``max_stride`` and its legs' reach, the turn at most ``max_turn``; ``vy``
    must be 0 (side stepping is not planned yet); ``step_time``: apex-to-apex time of a
    steady step (s, in [0.5, 2]); ``steps``: the horizon (1 to 64), after which a generated
    pattern stops; ``first_swing``: the foot that swings first from standing (a
    regeneration swings the foot in the air). What the generator changes is listed in
    ``Pattern.adjustments``. Immutable; compares by value."""

    def __new__(
        cls,
        *,
        vx: float = 0.0,
        vy: float = 0.0,
        yaw_rate: float = 0.0,
        step_time: float = 1.07,
        steps: int = 6,
        first_swing: _Side = "left",
    ) -> "VelocityCommand":
        """Raises ParameterError naming the keyword, its value and the range."""
    @property
    def vx(self) -> float: ...
    @property
    def vy(self) -> float: ...
    @property
    def yaw_rate(self) -> float: ...
    @property
    def step_time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def first_swing(self) -> _Side: ...

@final
class GoalCommand:
    """A world pose to stop at (``gait_core::command::goal``): the two final soles'
    mid-point at (``x``, ``y``) (m, world, within 10 m of the origin) and their mean heading
    ``yaw`` (rad, in [-2 pi, 2 pi], reached modulo a full turn), within 0.1 mm and 1e-6 rad
    of the plan. The generator walks it with the velocity command's steady steps: turn
    towards the goal, walk, turn to ``yaw`` (or the turns on the walk's own steps, or
    backward, whichever takes fewer steps; no side steps: a goal to the side is reached by
    turning towards it). ``step_time``: apex-to-apex time of a steady step (s, in [0.5, 2]);
    ``max_speed``: fastest walk (m/s, > 0; None for the robot's own); ``first_swing``: the
    foot that swings first from standing (a regeneration swings the foot in the air). What
    the generator changes is listed in ``Pattern.adjustments``. Immutable; compares by
    value."""

    def __new__(
        cls,
        *,
        x: float = 0.0,
        y: float = 0.0,
        yaw: float = 0.0,
        step_time: float = 1.07,
        max_speed: Optional[float] = None,
        first_swing: _Side = "left",
    ) -> "GoalCommand":
        """Raises ParameterError naming the keyword, its value and the range."""
    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def yaw(self) -> float: ...
    @property
    def step_time(self) -> float: ...
    @property
    def max_speed(self) -> Optional[float]: ...
    @property
    def first_swing(self) -> _Side: ...

@final
class Adjustment:
    """One change the generator made to a command to make it feasible."""

    @property
    def step(self) -> Optional[int]:
        """The step of the expanded walk, None for the command as a whole."""
    @property
    def field(self) -> str:
        """The keyword changed (``vx``, ``length``, ``turn``, ``connection``, ...)."""
    @property
    def asked(self) -> float: ...
    @property
    def applied(self) -> float: ...
    @property
    def reason(self) -> str:
        """Why, in words."""

@final
class Walker:
    """The online walker (``gait_core::walker``): the pattern being executed, a cursor in
    it, and commands that change at any moment. A command change regenerates from the
    earliest admissible connection at or after the cursor (streamed: the call returns once
    the first new sample is final); a velocity command is re-planned at every new single
    support, so that its horizon's stop is never reached while it holds."""

    def __new__(cls, generator: Generator, initial: Union[WalkCommand, VelocityCommand, GoalCommand]) -> "Walker":
        """Generates ``initial`` from standing."""
    def set_command(self, command: Union[WalkCommand, VelocityCommand, GoalCommand]) -> ConnectionPoint:
        """Walks ``command`` from now on; returns the connection. Raises PlanError when no
        connection up to the pattern's end admits it."""
    def stop(self) -> Optional[ConnectionPoint]:
        """The quickest stop the state admits (the speed ramps down, the walk ends standing):
        the connection, or None where the walk ends with the stop the executed pattern
        already has (no connection admits a quicker one)."""
    def advance(self, n: int) -> Dict[str, "np.ndarray"]:
        """The next ``n`` samples (fewer at the end) as new arrays: ``t`` (n,), ``q``
        (n, nq), ``v``, ``a`` (n, nv), ``zmp_reference`` (n, 2), ``left_foot``,
        ``right_foot`` (n, 3), ``phase`` (n,) uint8 (0 double support, 1 left support, 2
        right support)."""
    @property
    def cursor(self) -> int: ...
    @property
    def connections(self) -> List[int]:
        """The connection sample of every regeneration so far, in order (the joins)."""
    @property
    def finished(self) -> bool: ...
    def pattern(self) -> "Pattern":
        """A copy of the whole pattern being executed."""
    def __len__(self) -> int: ...

@final
class Generator:
    """The two-stage generator for one robot: LIPM stepping, then the dynamics filter
    (ZMP preview control with the multibody ZMP in the loop).

    Construction computes the preview gains and the robot's response model once; the
    generator is immutable after. ``generate`` and ``regenerate`` release the GIL and each
    run with a workspace of their own (from a small pool), so calls on one generator from
    several threads run in parallel. A failed call leaves the generator usable.
    """

    def __new__(
        cls,
        robot: Robot,
        *,
        dt: float = 0.01,
        swing_height: float = 0.05,
        double_support: float = 0.1,
        zmp_filter_window: float = 0.1,
        rest_time: float = 1.6,
        preview_horizon: float = 1.6,
        qe: float = 1.0,
        qx: float = 0.0,
        r: float = 1e-6,
        tolerance: float = 1e-3,
        max_passes: int = 10,
        max_duration: float = 40.0,
        max_steps: int = 64,
        strict: bool = False,
        join_fix: bool = True,
        evaluate_unfiltered: bool = True,
        intermediate_spacing: float = 0.0,
        correction_r: float = 1e-8,
    ) -> "Generator":
        """Times in seconds, lengths in metres. ``qe``, ``qx``, ``r``: preview-control
        weights (Kajita 2003) of pass 1; ``correction_r``: the jerk weight of the correction
        passes (smaller than ``r``: a correction tracks the residual's fast part, the swing
        leg's ZMP at lift-off and touchdown); ``tolerance``: largest multibody ZMP error (m) at which the
        filter stops; ``max_passes``: most filter passes (0 to 100; 0 gives the unfiltered
        stage-1 pattern, pass 0, the waist on the LIPM CoM); ``max_duration``,
        ``max_steps``: the longest pattern and command the buffers are sized for;
        ``strict``: raise ConvergenceError instead of returning an unconverged pattern;
        ``join_fix``: the least-squares fix of the correction passes' first samples after a
        regenerated pattern's join and after the start from rest (off, regenerating with the
        old command reproduces the old pattern);
        ``evaluate_unfiltered``: evaluate pass 0 (the unfiltered pattern) on the multibody
        model; off saves a third of the time with two passes, and pass 0's statistics and
        ZMP are then NaN (not computed); ``intermediate_spacing``: evaluate every pass but
        the last on the multibody model only every ``intermediate_spacing`` seconds (0:
        every sample; at most 0.1 s; needs ``max_passes >= 2``, and the filter then always
        runs ``max_passes``), the multibody ZMP in between from the response model plus the
        last evaluated discrepancy, interpolated for the next pass; 0.03 s at 10 ms
        sampling saves two thirds of pass 1's time and moves the two-pass error by 0.07 mm.

        Raises ParameterError for an invalid value.
        """
    def new_pattern(self) -> "Pattern":
        """An empty pattern (no samples) with this generator's buffers, to pass as ``out=``."""
    def generate(
        self, command: Union[WalkCommand, VelocityCommand, GoalCommand], *, out: Optional["Pattern"] = None
    ) -> "Pattern":
        """The pattern of ``command``.

        ``out``: a pattern of this generator (``new_pattern()`` or an earlier result) to
        generate into, returned: its buffers are refilled in place when no array of it is
        still referenced, otherwise it gets fresh buffers and those arrays keep showing the
        old contents (see ``Pattern``). If the call raises, ``out`` holds no pattern until a
        later call into it succeeds (reading it raises GaitError).

        Raises ParameterError (a command value out of range, too many steps or samples;
        ``out`` not a pattern of this generator's robot and configuration, or with other
        buffer sizes), PlanError (the command cannot be walked), IkError (a pose the legs
        cannot reach) and, with ``strict=True``, ConvergenceError.
        """
    def regenerate(
        self,
        pattern: "Pattern",
        at: Union[float, "Connection"],
        command: Union[WalkCommand, VelocityCommand, GoalCommand],
        *,
        out: Optional["Pattern"] = None,
    ) -> "Pattern":
        """Regenerate ``pattern`` from the connection ``at`` (paper section 5): a time in
        seconds (absolute, moved to the nearest sample) or a ``Connection``. ``command`` is
        the walk from the step in progress on: its first step places the foot in the air at
        the connection (``first_swing`` must be that foot, see ``connection_point``), its
        length measured from the support foot. The new pattern equals ``pattern`` before
        the connection sample, bit for bit, and is planned and filtered anew from the state
        there; its ``passes`` cover the regenerated samples only. Releases the GIL.
        ``out`` as for ``generate`` (it may be ``pattern`` itself: that one then gets fresh
        buffers, since the call reads the old ones).

        Raises ParameterError (not a pattern of this robot, a connection before the start,
        after the end, not finite or naming a step that does not exist, a bad command value)
        and PlanError (a connection in a double support, the wrong ``first_swing``, a swing
        too short, fast or abrupt to make the new landing, or no plan from that state).
        """
    def connection_point(self, pattern: "Pattern", at: Union[float, "Connection"]) -> "ConnectionPoint":
        """Resolve ``at`` on ``pattern`` without regenerating; raises as ``regenerate`` does
        for a connection that cannot be used."""
    @property
    def robot(self) -> Robot: ...
    @property
    def dt(self) -> float:
        """Sampling period (s)."""
    @property
    def config(self) -> Dict[str, Any]:
        """The keyword arguments: ``Generator(robot, **g.config)`` builds an equal one."""

@final
class PassStats:
    """Largest and RMS multibody ZMP error of one filter pass (m); both NaN for pass 0 of
    a generator made with ``evaluate_unfiltered=False`` (not computed)."""

    @property
    def max_error(self) -> float: ...
    @property
    def rms_error(self) -> float: ...
    @property
    def join_max_error(self) -> float:
        """Largest error in the first 0.4 s after a regeneration's join (NaN without one)."""
    @property
    def outside_max_error(self) -> float:
        """Largest error outside that window (``max_error`` without a join)."""

@final
class EffortExcess:
    """A joint whose torque exceeds its URDF effort limit somewhere in a pattern."""

    @property
    def joint(self) -> int:
        """Index in ``Pattern.joint_names`` (a column of ``Pattern.tau``)."""
    @property
    def joint_name(self) -> str: ...
    @property
    def peak_sample(self) -> int: ...
    @property
    def peak_time(self) -> float:
        """Time of the largest excess (s)."""
    @property
    def torque(self) -> float:
        """Torque at the peak (N m)."""
    @property
    def limit(self) -> float:
        """The effort limit (N m)."""
    @property
    def excess(self) -> float:
        """``abs(torque) - limit`` at the peak (N m)."""
    @property
    def samples(self) -> Tuple[int, int]:
        """First and last sample over the limit."""
    @property
    def count(self) -> int:
        """Number of samples over the limit."""

@final
class Footstep:
    """One foot placement."""

    @property
    def side(self) -> _Side: ...
    @property
    def position(self) -> _F64:
        """Sole centre on the ground, ``(3,)`` (m, world)."""
    @property
    def yaw(self) -> float:
        """Heading of the sole about world z (rad; the turns accumulate, not wrapped)."""
    @property
    def touchdown(self) -> float:
        """When the foot lands (s); 0 for the standing feet."""
    @property
    def liftoff(self) -> float:
        """When it lifts off (s); the pattern's end for the final feet."""

@final
class Pattern:
    """A walking pattern. World frame, SI units; ``N = len(p)``.

    Every array is a read-only numpy view of the pattern's own memory (no copy; made once
    per contents, so ``p.q is p.q``; ``numpy.array(p.q)`` gives a writeable copy), except
    ``phase`` (a copy). A view is a snapshot: it keeps the memory it shows alive after the
    pattern and its generator are gone, and never changes. Generating into the pattern
    again (``out=p``) refills its buffers in place only when no array of it (nor a slice of
    one) is referenced any more; if one is, the pattern gets fresh buffers and the arrays
    held keep the old contents (copy-on-write). To keep ``out=`` allocation-free, drop the
    arrays (or copy what you keep) before the next call."""

    @property
    def dt(self) -> float: ...
    @property
    def t(self) -> _F64:
        """``(N,)`` sample times (s)."""
    @property
    def q(self) -> _F64:
        """``(N, nq)`` configurations: base position, base quaternion (x, y, z, w), joints in
        ``joint_names`` order (Pinocchio's free-flyer convention)."""
    @property
    def v(self) -> _F64:
        """``(N, nv)`` velocities: base linear and angular (base frame), joints."""
    @property
    def a(self) -> _F64:
        """``(N, nv)`` accelerations."""
    @property
    def com(self) -> _F64:
        """``(N, 3)`` multibody centre of mass."""
    @property
    def com_lipm(self) -> _F64:
        """``(N, 3)`` stage-1 CoM: the linear inverted pendulum's, at the CoM height."""
    @property
    def waist(self) -> _F64:
        """``(N, 3)`` waist (base) position; its orientation stays the identity."""
    @property
    def waist_velocity(self) -> _F64: ...
    @property
    def waist_acceleration(self) -> _F64: ...
    @property
    def left_foot(self) -> _F64:
        """``(N, 3)`` left sole centre."""
    @property
    def right_foot(self) -> _F64: ...
    @property
    def left_foot_yaw(self) -> _F64:
        """Left sole yaw about world z, rate, acceleration ``(N, 3)`` (rad, rad/s, rad/s^2)."""
    @property
    def right_foot_yaw(self) -> _F64:
        """Right sole yaw, rate, acceleration ``(N, 3)``."""
    @property
    def left_foot_orientation(self) -> _F64:
        """Left sole orientation ``(N, 4)``, unit quaternions ``x y z w`` (a new array per call)."""
    @property
    def right_foot_orientation(self) -> _F64:
        """Right sole orientation ``(N, 4)``, ``x y z w``."""
    @property
    def waist_orientation(self) -> _F64:
        """Waist orientation ``(N, 4)``, ``x y z w``: the base's quaternion of ``q``."""
    @property
    def waist_yaw(self) -> _F64:
        """Waist (and trunk) yaw, rate, acceleration ``(N, 3)``: the mean of the feet yaws."""
    @property
    def left_hand(self) -> _F64:
        """``(N, 3)`` left hand frame (the waist if the robot has no hands)."""
    @property
    def right_hand(self) -> _F64: ...
    @property
    def zmp_reference(self) -> _F64:
        """``(N, 2)`` ZMP reference."""
    @property
    def zmp_multibody(self) -> _F64:
        """``(N, 2)`` multibody ZMP of the final pattern."""
    @property
    def zmp_passes(self) -> _F64:
        """``(P, N, 2)`` multibody ZMP of every pass; pass 0 is unfiltered (NaN when the
        generator has ``evaluate_unfiltered=False``)."""
    @property
    def phase(self) -> npt.NDArray[np.str_]:
        """``(N,)`` support phase: ``'left'``, ``'right'`` or ``'double'``."""
    @property
    def tau(self) -> _F64:
        """``(N, nj)`` joint torques (N m), ``joint_names`` order: inverse dynamics with the
        sole wrenches below."""
    @property
    def left_wrench(self) -> _F64:
        """``(N, 6)`` left sole wrench: force (N), then moment (N m) about the sole frame's
        origin, world axes; zero while the foot swings."""
    @property
    def right_wrench(self) -> _F64: ...
    @property
    def left_cop(self) -> _F64:
        """``(N, 3)`` left foot's centre of pressure on the ground (m); its sole centre while
        it swings."""
    @property
    def right_cop(self) -> _F64: ...
    @property
    def effort_exceeded(self) -> bool:
        """Whether a torque exceeds its effort limit somewhere (see ``effort_excesses``)."""
    @property
    def effort_excesses(self) -> List[EffortExcess]: ...
    @property
    def footsteps(self) -> List[Footstep]:
        """The footsteps in order, the two standing feet first."""
    @property
    def adjustments(self) -> List[Adjustment]:
        """What the generator changed of the command to make it feasible (a velocity
        command's clamps and repairs); empty for a walk planned as given."""
    @property
    def passes(self) -> List[PassStats]:
        """Errors of every pass; pass 0 is the unfiltered pattern (NaN when not evaluated,
        ``evaluate_unfiltered=False``)."""
    @property
    def connection(self) -> Optional["ConnectionPoint"]:
        """Where a regenerated pattern joins the pattern it came from (samples before
        ``connection.sample`` are that pattern's); None for a pattern from standing."""
    @property
    def returned_pass(self) -> int:
        """The pass the pattern is: the best exact pass, never one worse than an earlier
        (``passes[returned_pass]`` are its errors)."""
    @property
    def converged(self) -> bool: ...
    @property
    def sole_size(self) -> Tuple[float, float]: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def robot_name(self) -> str: ...
    @property
    def joint_names(self) -> List[str]: ...
    def save_mcap(
        self, path: Union[str, "os.PathLike[str]"], *, robot: Optional[Robot] = None
    ) -> None:
        """Write the pattern as MCAP for Foxglove: ``/tf`` (foxglove.FrameTransforms),
        ``/joint_states`` (foxglove.JointStates), ``/scene`` (foxglove.SceneUpdate:
        footprints, support polygon, CoM and ZMP), ``/com``, ``/zmp``, ``/zmp_reference``
        (gait.Point3) with one message per sample, ``/robot_description``
        (foxglove.RobotDescription) once, and the URDF as an attachment.

        Raises OutputError if the file cannot be written, ParameterError if ``robot`` is
        not the pattern's robot.
        """
    def __len__(self) -> int: ...

@final
class Connection:
    """Where a regenerated pattern joins the old one. Immutable; compares by value."""

    @staticmethod
    def at(t: float) -> "Connection":
        """At absolute time ``t`` (s) of the old pattern (moved to the nearest sample)."""
    @staticmethod
    def before_touchdown(step: int, seconds: float) -> "Connection":
        """``seconds`` before the foot of step ``step`` lands: ``step`` indexes the old
        pattern's steps (the command's, then the capture and closing steps; over the whole
        joined walk for a regenerated pattern) and places ``footsteps[step + 2]``."""
    @property
    def kind(self) -> Literal["at", "before_touchdown"]: ...
    @property
    def time(self) -> Optional[float]:
        """The time of an ``at`` connection (s), else None."""
    @property
    def step(self) -> Optional[int]:
        """The step of a ``before_touchdown`` connection, else None."""
    @property
    def seconds(self) -> Optional[float]:
        """How long before the touchdown (s), for ``before_touchdown``, else None."""

@final
class ConnectionPoint:
    """A connection resolved on a pattern."""

    @property
    def time(self) -> float:
        """The connection time (s), ``sample * dt``."""
    @property
    def sample(self) -> int:
        """The first regenerated sample; earlier samples are the old pattern's."""
    @property
    def swing(self) -> _Side:
        """The foot in the air: the new command's ``first_swing``."""
    @property
    def step(self) -> int:
        """The step in progress (an index into the old pattern's steps)."""
    @property
    def support_footstep(self) -> int:
        """Index of the support foot in the old pattern's ``footsteps``."""

@final
class Scenario:
    """A scenario file: a base walk from standing and regenerations, each applied to the
    pattern before it (format in ``scenarios/README.md``). Validated when loaded;
    immutable."""

    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """Load a scenario TOML; a bare name such as ``"sudden_stop"`` loads a bundled one
        (see ``Scenario.bundled()``).

        Raises ParameterError for an unknown bundled name (listing the bundled ones),
        ScenarioNotFoundError for a file that cannot be read and InvalidScenarioError for an
        invalid file.
        """
    @staticmethod
    def from_toml(text: str) -> "Scenario":
        """Parse a scenario from TOML text; raises InvalidScenarioError."""
    @staticmethod
    def bundled() -> List[str]:
        """Names of the bundled scenarios."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def path(self) -> Optional[Path]:
        """The file it was read from, or None."""
    @property
    def command(self) -> WalkCommand:
        """The base walk's command."""
    @property
    def regenerations(self) -> List[Tuple[str, Connection, WalkCommand]]:
        """``(label, connection, command)`` of each regeneration, in order. A command's
        ``first_swing`` is the file's or, when the file leaves it out, the foot that lands
        at a ``before_touchdown`` connection's step (``run`` uses the foot in the air at the
        connection; for an ``at`` connection without ``first_swing`` only
        ``Generator.connection_point`` tells it)."""
    def run(self, generator: Generator) -> Dict[str, "Pattern"]:
        """Generate the base walk (label ``'base'``) and every regeneration in order, each
        from the pattern before it; ``{label: pattern}`` in that order. Releases the GIL.

        Raises what ``Generator.generate`` and ``Generator.regenerate`` raise.
        """


def describe(
    urdf_path: Union[str, "os.PathLike[str]"],
    *,
    urdf_reference: Optional[str] = None,
    name: Optional[str] = None,
    left_foot: Optional[str] = None,
    right_foot: Optional[str] = None,
    sole_offset: Optional[Tuple[float, float, float]] = None,
    sole_size: Optional[Tuple[float, float]] = None,
    base_rpy: Optional[Tuple[float, float, float]] = None,
    leg_shortening: Optional[float] = None,
    com_height: Optional[float] = None,
) -> str:
    """The description ``Robot.from_urdf(urdf_path, **options)`` derives, as the TOML text of
    a description file (how each value was found in comments). ``urdf_reference`` is what
    its ``urdf`` key says (relative to where the file will be; default ``urdf_path``)."""
