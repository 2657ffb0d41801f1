"""What a simulation measured (SimResult): the CoP against the ZMP, its statistics, the
text summary and the figure."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Dict, List, Optional

import numpy as np

from .settings import DEFAULT, SimSettings

if TYPE_CHECKING:
    from matplotlib.figure import Figure

def _stats(err: np.ndarray, mask: np.ndarray) -> Dict[str, float]:
    e = err[mask]
    e = e[np.isfinite(e)]
    if len(e) == 0:
        return {"rms": math.nan, "max": math.nan, "n": 0}
    return {"rms": float(np.sqrt(np.mean(e ** 2))), "max": float(np.max(e)), "n": int(len(e))}


@dataclass
class SimResult:
    """What a simulation measured. Lengths in m, angles in rad, times in s.

    ``cop`` is the measured centre of pressure per pattern sample (NaN after a fall or while
    no foot touches), averaged over ``[t_i - dt/2, t_i + dt/2]``. ``errors`` holds RMS/max
    statistics of ``|cop - zmp|`` (horizontal distance) against the reference and the
    multibody ZMP, over all samples and split by support (single/double) and by distance to
    contact changes (near/away).
    """

    mode: str
    feedforward: bool
    fell: bool
    fall_time: Optional[float]
    t: np.ndarray
    cop: np.ndarray
    zmp_reference: np.ndarray
    zmp_multibody: Optional[np.ndarray]
    support: List[str]
    near_contact_change: np.ndarray
    errors: Dict[str, Dict[str, Dict[str, float]]]
    final_base_position_error: float
    #: m, largest distance of a sole from its planned position, at the last sample.
    final_sole_position_error: float
    #: m/s, base speed when the simulation ended.
    final_base_speed: float
    final_base_orientation_error: float
    final_base_position: np.ndarray
    planned_base_position: np.ndarray
    max_joint_error: float
    foot_slip: float
    foot_tilt: float
    max_torque_ratio: float
    initial_sink: float
    robot_name: str = ""
    settings: SimSettings = field(default=DEFAULT, repr=False)
    #: Per physics step up to a fall, at times ``trace["t"]`` (s): ``force`` and ``moment``
    #: (steps, 2, 3), the ground reaction on each sole (left, right) in world axes, the
    #: moment about the world origin; ``contacts`` (steps, 2) the number of sole-floor contact
    #: points; ``sole_position`` and ``sole_normal`` (steps, 2, 3); ``base`` (steps, 7) the
    #: base pose ``[position, quaternion w x y z]`` (MuJoCo order).
    trace: Dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    def summary(self) -> str:
        """A text table of the figures."""
        lines = [
            f"{self.robot_name or 'robot'}: mode {self.mode}"
            + (f" (feed-forward {'on' if self.feedforward else 'off'})" if self.mode == "servo" else "")
            + f", {len(self.t)} samples, {self.t[-1] - self.t[0]:.2f} s",
            f"  fell: {f'yes at t = {self.fall_time:.3f} s' if self.fell else 'no'}",
            "  CoP error (mm)        reference ZMP        multibody ZMP",
            "                        RMS      max         RMS      max       samples",
        ]
        for key in ("all", "single", "double", "away", "near"):
            ref = self.errors["reference"][key]
            mb = self.errors.get("multibody", {}).get(key, {"rms": math.nan, "max": math.nan})
            lines.append(
                f"  {key:20s} {1e3 * ref['rms']:8.3f} {1e3 * ref['max']:8.3f}    "
                f"{1e3 * mb['rms']:8.3f} {1e3 * mb['max']:8.3f}   {ref['n']:6d}"
            )
        lines += [
            f"  final base position error  {1e3 * self.final_base_position_error:.3f} mm, "
            f"orientation error {math.degrees(self.final_base_orientation_error):.4f} deg, "
            f"speed {1e3 * self.final_base_speed:.3f} mm/s",
            f"  final sole position error  {1e3 * self.final_sole_position_error:.3f} mm",
            f"  max joint tracking error   {self.max_joint_error:.3e} rad",
            f"  foot slip {1e3 * self.foot_slip:.4f} mm, sole tilt {math.degrees(self.foot_tilt):.4f} deg",
            f"  max |torque| / effort      {self.max_torque_ratio:.3f}",
            f"  initial sink into the floor {1e6 * self.initial_sink:.2f} um (soft-contact equilibrium)",
        ]
        return "\n".join(lines)

    def plot(self, path: Optional[str] = None, *, title: Optional[str] = None) -> "Figure":
        """Measured CoP against the reference (and multibody) ZMP, x and y against time, and
        the distance between them (mm); double support shaded, a fall marked."""
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True,
                                 gridspec_kw={"height_ratios": [1, 1, 0.8]})
        double = np.array([s == "double" for s in self.support])
        edges = np.flatnonzero(np.diff(np.r_[0, double.astype(int), 0]))
        for ax in axes:
            for lo, hi in zip(edges[::2], edges[1::2]):
                ax.axvspan(self.t[lo], self.t[min(hi, len(self.t) - 1)], color="0.92", lw=0)
        for k, (ax, lab) in enumerate(zip(axes[:2], ("x", "y"))):
            ax.plot(self.t, self.zmp_reference[:, k], color="k", lw=1.2, label="reference ZMP")
            if self.zmp_multibody is not None:
                ax.plot(self.t, self.zmp_multibody[:, k], color="tab:blue", lw=1.0, ls="--",
                        label="multibody ZMP (plan)")
            ax.plot(self.t, self.cop[:, k], color="tab:red", lw=0.9, label="measured CoP")
            ax.set_ylabel(f"{lab} (m)")
        err = 1e3 * np.linalg.norm(self.cop - self.zmp_reference, axis=1)
        axes[2].plot(self.t, err, color="tab:red", lw=0.8, label="|CoP - reference ZMP|")
        if self.zmp_multibody is not None:
            err_mb = 1e3 * np.linalg.norm(self.cop - self.zmp_multibody, axis=1)
            axes[2].plot(self.t, err_mb, color="tab:blue", lw=0.8, alpha=0.8,
                         label="|CoP - multibody ZMP|")
        axes[2].set_ylabel("error (mm)")
        axes[2].set_yscale("symlog", linthresh=1.0)
        axes[2].set_ylim(bottom=0)
        for ax in axes:
            ax.grid(alpha=0.3)
            if self.fell:
                ax.axvline(self.fall_time, color="tab:red", ls=":", lw=1.2)
        axes[0].legend(loc="best", fontsize=8)
        axes[2].legend(loc="upper left", fontsize=8)
        axes[2].set_xlabel("t (s); shaded: double support")
        e = self.errors["reference"]
        head = title or f"{self.robot_name} {self.mode}" + (
            f" (feed-forward {'on' if self.feedforward else 'off'})" if self.mode == "servo" else "")
        fall = f", FELL at {self.fall_time:.2f} s" if self.fell else ""
        axes[0].set_title(f"{head}: CoP - reference ZMP {1e3 * e['all']['rms']:.2f} mm RMS, "
                          f"{1e3 * e['away']['rms']:.2f} mm away from contact changes{fall}", fontsize=10)
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=110, bbox_inches="tight")
            plt.close(fig)
        return fig
