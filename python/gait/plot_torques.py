"""The figure of a pattern's inverse dynamics: the leg joints' torques against their effort
limits, and the two soles' normal forces against the robot's weight (``gait.plot.torques``)."""
from __future__ import annotations

from typing import TYPE_CHECKING, Optional

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from . import Pattern


def torques(pattern: "Pattern", *, path: Optional[str] = None) -> "Figure":
    """Leg torques over time, each as a fraction of its URDF effort limit (so one axis holds
    all twelve and the limit is the line at 1), the peak named per joint; below, the left
    and right normal forces with their sum and the weight ``m g``. Joints over their limit
    (``pattern.effort_excesses``) are listed in the title."""
    from .plot import _finish, _pyplot

    plt = _pyplot()
    robot = pattern.robot
    names = pattern.joint_names
    limits = np.asarray(robot.effort_limits)
    legs = robot.leg_joint_indices
    t, tau = pattern.t, pattern.tau
    fig, (ax, ax_f) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for j in legs:
        ratio = tau[:, j] / limits[j] if np.isfinite(limits[j]) else np.zeros_like(t)
        peak = float(np.abs(tau[:, j]).max())
        ax.plot(t, ratio, lw=0.9, label=f"{names[j]} (peak {peak:.0f} / {limits[j]:.0f} N m)")
    for y in (-1.0, 1.0):
        ax.axhline(y, color="k", lw=1.2, ls="--")
    ax.set_ylabel("torque / effort limit")
    ax.set_ylim(-1.15, 1.15)
    ax.legend(fontsize=6, ncol=3, loc="lower center")
    over = pattern.effort_excesses
    title = "leg torques: no effort limit exceeded" if not over else (
        "over the effort limit: "
        + ", ".join(f"{e.joint_name} by {e.excess:.1f} N m at {e.peak_time:.2f} s" for e in over)
    )
    ax.set_title(f"{pattern.robot_name}: {title}", fontsize=9)
    left, right = pattern.left_wrench[:, 2], pattern.right_wrench[:, 2]
    weight = robot.mass * 9.81
    ax_f.plot(t, left, label="left normal force")
    ax_f.plot(t, right, label="right normal force")
    ax_f.plot(t, left + right, color="k", lw=0.8, label="sum")
    ax_f.axhline(weight, color="gray", ls=":", label="weight m g")
    ax_f.set_xlabel("t (s)")
    ax_f.set_ylabel("N")
    ax_f.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return _finish(fig, path)

