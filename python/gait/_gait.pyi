"""Type stubs of the compiled module ``gait._gait`` (re-exported by ``gait``)."""
import os
from typing import Dict, List, Optional, Sequence, Tuple, Union, final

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
    "Robot",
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
