"""A pattern as the simulator reads it: the arrays checked (shapes, finiteness, uniform
time, unit quaternions, joint names, support phases) into a plan, and the joint references
between samples (quintic or cubic Hermite interpolation)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, List, Optional, Tuple, Union

import numpy as np

from .settings import PHASE_CODES, SimError

def _array(
    pattern: Any, name: str, shape: Tuple[Optional[int], ...], required: bool = True
) -> Optional[np.ndarray]:
    value = getattr(pattern, name, None)
    if value is None:
        if required:
            raise SimError(f"not a pattern: it has no '{name}' attribute")
        return None
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise SimError(f"pattern.{name} is not numeric: {exc}") from exc
    if arr.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, arr.shape)):
        want = "(" + ", ".join("?" if s is None else str(s) for s in shape) + ")"
        raise SimError(f"pattern.{name} has shape {arr.shape}, expected {want}")
    if not np.all(np.isfinite(arr)):
        raise SimError(f"pattern.{name} has non-finite values")
    return arr


def _required(pattern: Any, name: str, shape: Tuple[Optional[int], ...]) -> np.ndarray:
    """:func:`_array` of an attribute every pattern has."""
    arr = _array(pattern, name, shape)
    assert arr is not None  # _array raised SimError otherwise
    return arr


@dataclass
class _Plan:
    dt: float
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    zmp_ref: np.ndarray
    zmp_mb: Optional[np.ndarray]
    tau: Optional[np.ndarray]
    phase: Optional[List[str]]
    joint_names: List[str]


def _check_pattern(pattern: Any, joint_names: List[str], robot: str) -> _Plan:
    if not hasattr(pattern, "q") or not hasattr(pattern, "t"):
        raise SimError(
            f"not a pattern: {type(pattern).__name__} has no 't'/'q' attributes "
            "(expected dt, t, q, v, a, zmp_reference)"
        )
    nj = len(joint_names)
    t = _required(pattern, "t", (None,))
    n = len(t)
    if n < 2:
        raise SimError(f"the pattern has {n} sample(s); at least 2 are needed")
    names = getattr(pattern, "joint_names", None)
    q = _required(pattern, "q", (n, None))
    if q.shape[1] != 7 + nj:
        raise SimError(
            f"pattern.q has {q.shape[1]} columns = 7 base + {q.shape[1] - 7} joints, but the "
            f"model {robot!r} has {nj} joints: expected q of shape ({n}, {7 + nj}) "
            "(base position, quaternion x y z w, joints in Pinocchio order)"
        )
    v = _required(pattern, "v", (n, 6 + nj))
    a = _required(pattern, "a", (n, 6 + nj))
    zr = _required(pattern, "zmp_reference", (n, 2))
    zm = _array(pattern, "zmp_multibody", (n, 2), required=False)
    tau = _array(pattern, "tau", (n, nj), required=False)
    try:
        dt = float(getattr(pattern, "dt"))
    except (AttributeError, TypeError, ValueError) as exc:
        raise SimError("pattern.dt must be a number (s)") from exc
    if not dt > 0 or not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-9):
        raise SimError(f"pattern.t must be uniformly sampled at pattern.dt = {dt}")
    nrm = np.linalg.norm(q[:, 3:7], axis=1)
    if np.any(np.abs(nrm - 1.0) > 1e-6):
        raise SimError("pattern.q[:, 3:7] must be unit quaternions (x, y, z, w)")
    if names is not None:
        names = [str(x) for x in names]
        if sorted(names) != sorted(joint_names):
            missing = sorted(set(joint_names) - set(names))
            extra = sorted(set(names) - set(joint_names))
            raise SimError(f"pattern.joint_names do not match the model: missing {missing}, unknown {extra}")
    else:
        names = list(joint_names)
    phase = getattr(pattern, "phase", None)
    if phase is not None:
        phase = [_phase_name(p) for p in phase]
        if len(phase) != n:
            raise SimError(f"pattern.phase has {len(phase)} entries, expected {n}")
    return _Plan(dt, t, q, v, a, zr, zm, tau, phase, names)


def _phase_name(p: Any) -> str:
    if isinstance(p, (bytes, str)):
        s = p.decode() if isinstance(p, bytes) else p
        s = s.lower()
        for key in ("double", "left", "right"):
            if s.startswith(key) or s == key[0] + "s":
                return key
        raise SimError(f"unknown support phase {p!r}; expected 'left', 'right' or 'double'")
    if hasattr(p, "name"):  # an enum
        return _phase_name(p.name)
    try:
        return PHASE_CODES[int(p)]
    except (KeyError, TypeError, ValueError) as exc:
        raise SimError(f"unknown support phase {p!r}; expected one of {PHASE_CODES}") from exc


def _quat_xyzw_to_wxyz(q: np.ndarray) -> np.ndarray:
    return np.array([q[3], q[0], q[1], q[2]])


def _rot_from_wxyz(w: np.ndarray) -> np.ndarray:
    a, b, c, d = w
    return np.array([
        [1 - 2 * (c * c + d * d), 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (b * c + a * d), 1 - 2 * (b * b + d * d), 2 * (c * d - a * b)],
        [2 * (b * d - a * c), 2 * (c * d + a * b), 1 - 2 * (b * b + c * c)],
    ])


class _Quintic:
    """C2 piecewise quintic Hermite interpolation of (q, v, a) samples, per column."""

    def __init__(self, dt: float, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> None:
        self.dt = dt
        self.n = len(q)
        h = dt
        c0, c1, c2 = q[:-1], h * v[:-1], 0.5 * h * h * a[:-1]
        dp = q[1:] - c0 - c1 - c2
        dv = h * v[1:] - c1 - 2 * c2
        da = h * h * a[1:] - 2 * c2
        c3 = 10 * dp - 4 * dv + 0.5 * da
        c4 = -15 * dp + 7 * dv - da
        c5 = 6 * dp - 3 * dv + 0.5 * da
        self.c = np.stack([c0, c1, c2, c3, c4, c5])  # (6, N-1, ncols)

    def __call__(self, time: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        h = self.dt
        i = min(max(int(math.floor(time / h)), 0), self.n - 2)
        s = time / h - i
        c = self.c[:, i]
        p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
        d1 = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])))
        d2 = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]))
        return p, d1 / h, d2 / (h * h)


def _grid(dt: float, n: int, h: float, count: int) -> Tuple[np.ndarray, np.ndarray]:
    """Interval index and local coordinate of the times ``k h``, ``k < count`` (past the last
    sample the last interval continues)."""
    per = dt / h
    k = np.arange(count)
    i = np.minimum(np.floor(k / per + 1e-9).astype(int), n - 2)
    return i, (k * h - i * dt) / dt


def _table(interp: "Union[_Quintic, _Cubic]", h: float, count: int) -> Tuple[np.ndarray, np.ndarray]:
    """Positions and velocities of ``interp`` at the times ``k h``, ``k < count`` (vectorised)."""
    i, s = _grid(interp.dt, interp.n, h, count)
    c = interp.c[:, i]  # (order, count, ncols)
    s = s[:, None]
    p = np.zeros_like(c[0])
    d1 = np.zeros_like(c[0])
    for j in range(len(c) - 1, -1, -1):  # Horner
        p = p * s + c[j]
        if j > 0:
            d1 = d1 * s + j * c[j]
    return p, d1 / interp.dt


class _Cubic:
    """C1 piecewise cubic Hermite interpolation of (q, v) samples (for comparison only)."""

    def __init__(self, dt: float, q: np.ndarray, v: np.ndarray) -> None:
        self.dt = dt
        self.n = len(q)
        h = dt
        c0, c1 = q[:-1], h * v[:-1]
        dp = q[1:] - c0 - c1
        dv = h * v[1:] - c1
        self.c = np.stack([c0, c1, 3 * dp - dv, -2 * dp + dv])

    def __call__(self, time: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        h = self.dt
        i = min(max(int(math.floor(time / h)), 0), self.n - 2)
        s = time / h - i
        c = self.c[:, i]
        p = c[0] + s * (c[1] + s * (c[2] + s * c[3]))
        d1 = c[1] + s * (2 * c[2] + s * 3 * c[3])
        d2 = 2 * c[2] + s * 6 * c[3]
        return p, d1 / h, d2 / (h * h)
