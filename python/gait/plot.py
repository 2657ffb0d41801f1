"""Figures of a walking pattern, drawn with matplotlib.

Every function takes a :class:`gait.Pattern` (or several), returns the matplotlib
``Figure`` and, when ``path`` is given, also saves it there. matplotlib is imported lazily
(install the ``plot`` extra: ``pip install gait[plot]``).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Optional, Sequence, Tuple

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from . import Pattern

__all__ = ["overview", "top_view", "zmp_passes", "time_plot"]


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("gait.plot needs matplotlib: pip install 'gait[plot]'") from exc
    return plt


def _finish(fig: "Figure", path: Optional[str]) -> "Figure":
    if path is not None:
        fig.savefig(path, dpi=130, bbox_inches="tight")
    return fig


def _sole_outline(center: np.ndarray, length: float, width: float) -> Tuple[np.ndarray, np.ndarray]:
    x0, y0 = float(center[0]), float(center[1])
    xs = x0 + np.array([-1, 1, 1, -1, -1]) * length / 2
    ys = y0 + np.array([-1, -1, 1, 1, -1]) * width / 2
    return xs, ys


def top_view(
    patterns: "Pattern | Sequence[Pattern]",
    *,
    labels: Optional[Sequence[str]] = None,
    zmp: bool = True,
    path: Optional[str] = None,
    title: Optional[str] = None,
) -> "Figure":
    """Top view of the CoM, the footsteps and the ZMP (the paper's Figs. 3 and 5).

    Several patterns (e.g. a regular walk and its regenerations) are drawn on one axis, each
    with its own colour; footprints are the soles at their touchdown positions.
    """
    plt = _pyplot()
    if not isinstance(patterns, (list, tuple)):
        patterns = [patterns]
    labels = list(labels) if labels is not None else [f"pattern {i}" for i in range(len(patterns))]
    fig, ax = plt.subplots(figsize=(10, 4.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (pat, label) in enumerate(zip(patterns, labels)):
        c = colours[k % len(colours)]
        length, width = pat.sole_size
        for step in pat.footsteps:
            xs, ys = _sole_outline(np.asarray(step.position), length, width)
            ax.plot(xs, ys, color=c, lw=0.9, alpha=0.8, ls="-" if step.side == "left" else "--")
        com = np.asarray(pat.com)
        ax.plot(com[:, 0], com[:, 1], color=c, lw=1.6, label=f"{label}: CoM")
        if zmp:
            z = np.asarray(pat.zmp_reference)
            ax.plot(z[:, 0], z[:, 1], color=c, lw=0.7, alpha=0.6, ls=":", label=f"{label}: ZMP ref")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    ax.legend(loc="upper left", fontsize=8, ncol=2)
    ax.set_title(title or "Top view: CoM, footsteps (left solid, right dashed) and ZMP reference")
    return _finish(fig, path)


def zmp_passes(
    pattern: "Pattern",
    *,
    axis: str = "x",
    window: Optional[Tuple[float, float]] = None,
    path: Optional[str] = None,
) -> "Figure":
    """The ZMP reference and the multibody ZMP of every filter pass (the paper's Fig. 8).

    Pass 0 is the unfiltered pattern (waist on the LIPM CoM); the lower panel shows each
    pass's error against the reference.
    """
    plt = _pyplot()
    i = {"x": 0, "y": 1}[axis]
    t = np.asarray(pattern.t)
    ref = np.asarray(pattern.zmp_reference)[:, i]
    per_pass = np.asarray(pattern.zmp_passes)  # (passes, N, 2)
    sel = slice(None)
    if window is not None:
        sel = (t >= window[0]) & (t <= window[1])
    fig, (ax, ax_err) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    ax.plot(t[sel], ref[sel], "k-", lw=1.8, label="reference")
    for k in range(per_pass.shape[0]):
        stats = pattern.passes[k]
        lab = f"pass {k} (max {1e3 * stats.max_error:.2f} mm, rms {1e3 * stats.rms_error:.2f} mm)"
        ax.plot(t[sel], per_pass[k, :, i][sel], lw=0.9, label=lab)
        ax_err.plot(t[sel], 1e3 * (per_pass[k, :, i] - ref)[sel], lw=0.9, label=f"pass {k}")
    ax.set_ylabel(f"ZMP {axis} (m)")
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    ax_err.set_ylabel("multibody - reference (mm)")
    ax_err.set_xlabel("t (s)")
    ax_err.grid(True, lw=0.3)
    ax.set_title(f"ZMP reference and multibody ZMP per filter pass ({axis})")
    return _finish(fig, path)


def time_plot(pattern: "Pattern", *, path: Optional[str] = None) -> "Figure":
    """CoM and ZMP (reference and final multibody) against time, sagittal and coronal."""
    plt = _pyplot()
    t = np.asarray(pattern.t)
    com = np.asarray(pattern.com)
    ref = np.asarray(pattern.zmp_reference)
    mb = np.asarray(pattern.zmp_multibody)
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for i, (ax, name) in enumerate(zip(axes, ("x", "y"))):
        ax.plot(t, com[:, i], lw=1.5, label="CoM")
        ax.plot(t, ref[:, i], "k--", lw=1.0, label="ZMP reference")
        ax.plot(t, mb[:, i], lw=0.9, label="ZMP multibody")
        ax.set_ylabel(f"{name} (m)")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("t (s)")
    return _finish(fig, path)


_SIDE_COLOURS = {"left": "#3b6fd4", "right": "#d4533b"}


def _draw_top(ax, pat, colour: str, prefix: str, first: bool) -> None:
    from matplotlib.patches import Rectangle

    length, width = pat.sole_size
    for i, step in enumerate(pat.footsteps):
        x, y = float(step.position[0]), float(step.position[1])
        c = _SIDE_COLOURS[step.side]
        ax.add_patch(
            Rectangle(
                (x - length / 2, y - width / 2), length, width,
                facecolor=c, edgecolor=c, alpha=0.16, lw=1.0,
                label=(f"{step.side} footprint" if first and i < 2 else None),
            )
        )
        if first:
            ax.text(x, y + np.sign(y) * (width / 2 + 0.012), str(i), ha="center",
                    va="bottom" if y > 0 else "top", fontsize=7, color=c)
    com = np.asarray(pat.com)
    ref = np.asarray(pat.zmp_reference)
    mb = np.asarray(pat.zmp_multibody)
    ax.plot(ref[:, 0], ref[:, 1], color="k", lw=1.0, ls="--", label=f"{prefix}ZMP reference")
    ax.plot(mb[:, 0], mb[:, 1], color="#8e2bbf", lw=0.8, alpha=0.8, label=f"{prefix}ZMP multibody")
    ax.plot(com[:, 0], com[:, 1], color=colour, lw=2.0, label=f"{prefix}CoM")


def overview(
    patterns: "Pattern | Sequence[Pattern]",
    *,
    labels: Optional[Sequence[str]] = None,
    path: Optional[str] = None,
    title: Optional[str] = None,
) -> "Figure":
    """One figure to judge a walk by: the top view (numbered footprints, CoM, ZMP reference
    and multibody ZMP), the lateral CoM and ZMP against time, the multibody ZMP error of the
    unfiltered and the final pattern against time, and every filter pass's error."""
    plt = _pyplot()
    if not isinstance(patterns, (list, tuple)):
        patterns = [patterns]
    labels = list(labels) if labels is not None else [f"pattern {i}" for i in range(len(patterns))]
    fig = plt.figure(figsize=(12, 8.2), constrained_layout=True)
    grid = fig.add_gridspec(3, 3, height_ratios=[1.25, 1, 1])
    ax_top = fig.add_subplot(grid[0, :])
    ax_y = fig.add_subplot(grid[1, :2])
    ax_e = fig.add_subplot(grid[2, :2], sharex=ax_y)
    ax_err = fig.add_subplot(grid[1:, 2])
    colours = ["#f0a30a", "#2a9d8f", "#e76f51", "#264653"]
    single = len(patterns) == 1
    for k, (pat, label) in enumerate(zip(patterns, labels)):
        c = colours[k % len(colours)]
        prefix = "" if single else f"{label}: "
        _draw_top(ax_top, pat, c, prefix, k == 0)
        t = np.asarray(pat.t)
        com = np.asarray(pat.com)
        ref = np.asarray(pat.zmp_reference)
        mb = np.asarray(pat.zmp_multibody)
        ax_y.plot(t, ref[:, 1], "k--", lw=1.0, label="ZMP reference" if k == 0 else None)
        ax_y.plot(t, mb[:, 1], color="#8e2bbf", lw=0.8, label="ZMP multibody" if k == 0 else None)
        ax_y.plot(t, com[:, 1], color=c, lw=1.8, label=f"{prefix}CoM")
        per_pass = np.asarray(pat.zmp_passes)
        e0 = 1e3 * np.linalg.norm(per_pass[0] - ref, axis=1)
        e_final = 1e3 * np.linalg.norm(mb - ref, axis=1)
        ax_e.plot(t, e0, color=c, lw=0.8, alpha=0.5, label=f"{prefix}pass 0 (unfiltered)")
        ax_e.plot(t, e_final, color=c, lw=1.2, label=f"{prefix}pass {len(pat.passes) - 1} (final)")
        passes = np.arange(len(pat.passes))
        mx = np.array([1e3 * p.max_error for p in pat.passes])
        rms = np.array([1e3 * p.rms_error for p in pat.passes])
        w = 0.8 / (2 * len(patterns))
        off = (2 * k) * w - 0.4 + w / 2
        ax_err.bar(passes + off, mx, w, color=c, label=f"{prefix}max")
        ax_err.bar(passes + off + w, rms, w, color=c, alpha=0.45, label=f"{prefix}RMS")
    last = patterns[-1]
    ax_top.set_aspect("equal", adjustable="datalim")
    ax_top.set_xlabel("x (m)")
    ax_top.set_ylabel("y (m)")
    ax_top.grid(True, lw=0.3)
    ax_top.legend(loc="upper left", fontsize=8, ncol=5, framealpha=0.9)
    duration = float(last.t[-1] - last.t[0])
    first_err, last_err = 1e3 * last.passes[0].max_error, 1e3 * last.passes[-1].max_error
    ax_top.set_title(
        title
        or (
            f"{last.robot_name} — {labels[-1]}: {len(last.footsteps)} footsteps, {duration:.2f} s; "
            f"largest multibody ZMP error {first_err:.1f} mm unfiltered, {last_err:.2f} mm filtered"
        )
    )
    ax_y.set_ylabel("y (m)")
    ax_y.set_title("lateral CoM and ZMP", fontsize=10)
    ax_e.set_ylabel("|ZMP multibody - reference| (mm)")
    ax_e.set_xlabel("t (s)")
    ax_e.set_yscale("log")
    ax_e.set_ylim(bottom=1e-3)
    ax_e.set_title("multibody ZMP error against time", fontsize=10)
    for ax in (ax_y, ax_e):
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="upper left", ncol=3)
    ax_err.set_yscale("log")
    ax_err.set_xlabel("filter pass (0 = unfiltered)")
    ax_err.set_ylabel("multibody ZMP error (mm)")
    ax_err.set_xticks(np.arange(max(len(p.passes) for p in patterns)))
    ax_err.grid(True, which="both", axis="y", lw=0.3)
    ax_err.legend(fontsize=7)
    ax_err.set_title("ZMP error per pass", fontsize=10)
    return _finish(fig, path)
