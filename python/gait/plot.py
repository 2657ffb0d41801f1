"""Figures of a walking pattern, drawn with matplotlib.

Every function takes a :class:`gait.Pattern` (or several), returns the matplotlib
``Figure`` and, when ``path`` is given, also saves it there. matplotlib is imported lazily
(install the ``plot`` extra: ``pip install gait[plot]``).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from . import Pattern

from .plot_torques import torques

#: One pattern, a sequence of them, or a scenario's patterns by label.
Patterns = Union["Pattern", Sequence["Pattern"], Mapping[str, "Pattern"]]

__all__ = [
    "overview",
    "top_view",
    "zmp_passes",
    "zmp_passes_xy",
    "time_plot",
    "walk_top_view",
    "scenario_top_view",
    "scenario_figure",
    "torques",
]



def _join(pattern: Any, k: int) -> str:
    """The pass's join window apart (a regenerated pattern), and the returned pass marked."""
    s = pattern.passes[k]
    text = ""
    if not np.isnan(s.join_max_error):
        text = f"; outside join {1e3 * s.outside_max_error:.2f} mm, join {1e3 * s.join_max_error:.2f} mm"
    return text + (", returned" if k == pattern.returned_pass else "")

def _pyplot() -> Any:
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
    pats: List["Pattern"] = list(patterns) if isinstance(patterns, (list, tuple)) else [patterns]  # type: ignore[list-item]
    patterns = pats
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
    sel: Any = slice(None)
    if window is not None:
        sel = (t >= window[0]) & (t <= window[1])
    fig, (ax, ax_err) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    ax.plot(t[sel], ref[sel], "k-", lw=1.8, label="reference")
    for k in range(per_pass.shape[0]):
        stats = pattern.passes[k]
        lab = f"pass {k} (max {1e3 * stats.max_error:.2f} mm, rms {1e3 * stats.rms_error:.2f} mm{_join(pattern, k)})"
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


def _draw_top(ax: Any, pat: "Pattern", colour: str, prefix: str, first: bool) -> None:
    from matplotlib.patches import Rectangle

    length, width = pat.sole_size
    for i, step in enumerate(pat.footsteps):
        x, y = float(step.position[0]), float(step.position[1])
        c = _SIDE_COLOURS[step.side]
        ax.add_patch(
            Rectangle(
                (x - length / 2, y - width / 2), length, width,
                angle=math.degrees(float(getattr(step, "yaw", 0.0))), rotation_point="center",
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
    pats: List["Pattern"] = list(patterns) if isinstance(patterns, (list, tuple)) else [patterns]  # type: ignore[list-item]
    patterns = pats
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
        if np.isfinite(e0).any():  # pass 0 is NaN when not evaluated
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
    first_err, last_err = 1e3 * last.passes[0].max_error, 1e3 * last.passes[last.returned_pass].max_error
    # Pass 0 is NaN when the generator did not evaluate it (evaluate_unfiltered=False).
    unfiltered = "unfiltered not evaluated" if np.isnan(first_err) else f"{first_err:.1f} mm unfiltered"
    ax_top.set_title(
        title
        or (
            f"{last.robot_name} — {labels[-1]}: {len(last.footsteps)} footsteps, {duration:.2f} s; "
            f"largest multibody ZMP error {unfiltered}, {last_err:.2f} mm filtered"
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


# --- Figures after the paper (Figs. 3, 5 and 8) and of scenarios ------------------------------

#: Colours of the patterns of a scenario figure: the base walk first, then the regenerations.
_PATTERN_COLOURS = ["#404040", "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"]


def _com_of(pat: "Pattern", com: str) -> np.ndarray:
    if com == "lipm":
        return np.asarray(pat.com_lipm)
    if com == "multibody":
        return np.asarray(pat.com)
    raise ValueError(f"com must be 'lipm' or 'multibody', got {com!r}")


def _com_label(com: str) -> str:
    return "CoM (LIPM, stage 1)" if com == "lipm" else "CoM (multibody)"


def _footprint(ax: Any, step: Any, length: float, width: float, *, colour: str, fill: bool,
               label: Optional[str] = None, ls: str = "-") -> None:
    from matplotlib.patches import Rectangle

    x, y = float(step.position[0]), float(step.position[1])
    # The sole turned by the footstep's yaw about its centre.
    angle = math.degrees(float(getattr(step, "yaw", 0.0)))
    ax.add_patch(
        Rectangle(
            (x - length / 2, y - width / 2), length, width,
            angle=angle, rotation_point="center",
            facecolor=colour if fill else "none", edgecolor=colour,
            alpha=0.22 if fill else 0.95, lw=1.0 if fill else 1.4, ls=ls, label=label,
        )
    )
    if fill:  # a crisp outline over the translucent fill
        ax.add_patch(
            Rectangle((x - length / 2, y - width / 2), length, width, angle=angle,
                      rotation_point="center", facecolor="none", edgecolor=colour, lw=0.8, ls=ls)
        )


def walk_top_view(
    pattern: "Pattern",
    *,
    com: str = "lipm",
    zmp: bool = True,
    path: Optional[str] = None,
    title: Optional[str] = None,
) -> "Figure":
    """Top view of one walk like the paper's Fig. 3: the numbered footprints (soles at their
    placements, left blue, right red), the CoM (the stage-1 pendulum's by default, or
    ``com="multibody"``) and, with ``zmp``, the ZMP reference."""
    plt = _pyplot()
    length, width = pattern.sole_size
    fs = pattern.footsteps
    xs = np.array([f.position[0] for f in fs])
    span = float(xs.max() - xs.min()) + length
    fig, ax = plt.subplots(figsize=(min(16.0, 3.0 + 5.0 * span), 4.0), constrained_layout=True)
    for i, step in enumerate(fs):
        side_c = _SIDE_COLOURS[step.side]
        _footprint(ax, step, length, width, colour=side_c, fill=True,
                   label=f"{step.side} footprint" if i < 2 else None)
        y = float(step.position[1])
        ax.text(float(step.position[0]), y + np.sign(y) * (width / 2 + 0.008), str(i),
                ha="center", va="bottom" if y > 0 else "top", fontsize=7, color=side_c)
    if zmp:
        ref = np.asarray(pattern.zmp_reference)
        ax.plot(ref[:, 0], ref[:, 1], color="k", lw=0.8, ls="--", alpha=0.7, label="ZMP reference")
    c = _com_of(pattern, com)
    ax.plot(c[:, 0], c[:, 1], color="#f0a30a", lw=2.0, label=_com_label(com))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_ylim(-0.24, 0.30)
    ax.grid(True, lw=0.3)
    ax.legend(loc="upper left", fontsize=8, ncol=4, framealpha=0.9)
    duration = float(pattern.t[-1] - pattern.t[0])
    ax.set_title(title or f"{pattern.robot_name}: {len(fs) - 2} steps, {duration:.2f} s — top view")
    return _finish(fig, path)


def _split(patterns: Any, labels: Optional[Sequence[str]]) -> Tuple[List["Pattern"], List[str]]:
    if isinstance(patterns, dict):
        labels = list(patterns.keys()) if labels is None else list(labels)
        patterns = list(patterns.values())
    elif not isinstance(patterns, (list, tuple)):
        patterns = [patterns]
    else:
        patterns = list(patterns)
    labels = list(labels) if labels is not None else [f"pattern {i}" for i in range(len(patterns))]
    return patterns, labels


def _number(ax: Any, step: Any, index: int, width: float, colour: str, inner: bool = False) -> None:
    y = float(step.position[1])
    side = -np.sign(y) if inner else np.sign(y)
    offset = (width / 2 - 0.022) if inner else (width / 2 + 0.008)
    ax.text(float(step.position[0]), y + side * offset, str(index), ha="center",
            va="bottom" if side > 0 else "top", fontsize=6.5, color=colour, clip_on=True)


def _draw_walk(ax: Any, pat: "Pattern", label: str, colour: str, com: str) -> None:
    """A pattern from standing: filled, numbered footprints and its CoM."""
    length, width = pat.sole_size
    for i, step in enumerate(pat.footsteps):
        side_c = _SIDE_COLOURS[step.side]
        _footprint(ax, step, length, width, colour=side_c, fill=True,
                   label=(f"{step.side} footprint" if i < 2 else None))
        _number(ax, step, i, width, side_c)
    c = _com_of(pat, com)
    ax.plot(c[:, 0], c[:, 1], color=colour, lw=1.8, label=f"{label}: {_com_label(com)}")


def _draw_regenerated(ax: Any, pat: "Pattern", label: str, colour: str, com: str,
                      reference: "Optional[Pattern]", reference_label: str) -> None:
    """A regenerated pattern: the footprints before the connection filled, the new ones
    outlined in its colour (numbers inside), its CoM from the connection, and the pattern
    ``reference`` it departs from (thin grey, its footprints still to come dashed)."""
    length, width = pat.sole_size
    cp = pat.connection
    if cp is None:
        raise ValueError(f"{label}: not a regenerated pattern (it has no connection)")
    c = _com_of(pat, com)
    if reference is not None:
        rc = _com_of(reference, com)
        ax.plot(rc[cp.sample:, 0], rc[cp.sample:, 1], color="#777777", lw=1.0, ls="--",
                label=f"{reference_label} walked on: CoM")
        for i, step in enumerate(reference.footsteps[cp.support_footstep + 1:]):
            _footprint(ax, step, length, width, colour="#9a9a9a", fill=False, ls=":",
                       label=(f"{reference_label} walked on: footprints" if i == 0 else None))
    for i, step in enumerate(pat.footsteps):
        if i <= cp.support_footstep:
            side_c = _SIDE_COLOURS[step.side]
            _footprint(ax, step, length, width, colour=side_c, fill=True,
                       label=(f"{step.side} footprint" if i < 2 else None))
            _number(ax, step, i, width, side_c)
        else:
            _footprint(ax, step, length, width, colour=colour, fill=False,
                       label=(f"{label}: new footprints" if i == cp.support_footstep + 1 else None))
            _number(ax, step, i, width, colour, inner=True)
    ax.plot(c[:cp.sample + 1, 0], c[:cp.sample + 1, 1], color="#404040", lw=1.8,
            label="CoM up to the connection")
    ax.plot(c[cp.sample:, 0], c[cp.sample:, 1], color=colour, lw=2.0,
            label=f"{label}: CoM from the connection")
    ax.plot(c[cp.sample, 0], c[cp.sample, 1], "o", ms=6, mfc="white", mec=colour, mew=1.8,
            zorder=5, label=f"connection, t = {cp.time:.2f} s ({cp.swing} foot in the air)")


def _draw_scenario_top(ax: Any, patterns: Sequence["Pattern"], labels: Sequence[str], com: str) -> None:
    """All patterns on one axis (for :func:`scenario_figure`): the patterns from standing,
    and each regenerated one departing from the pattern before it."""
    for k, (pat, label) in enumerate(zip(patterns, labels)):
        colour = _PATTERN_COLOURS[k % len(_PATTERN_COLOURS)]
        if pat.connection is None:
            _draw_walk(ax, pat, label, colour, com)
        else:
            cp = pat.connection
            length, width = pat.sole_size
            for i, step in enumerate(pat.footsteps[cp.support_footstep + 1:]):
                _footprint(ax, step, length, width, colour=colour, fill=False,
                           label=(f"{label}: new footprints" if i == 0 else None))
                _number(ax, step, cp.support_footstep + 1 + i, width, colour, inner=True)
            c = _com_of(pat, com)
            ax.plot(c[cp.sample:, 0], c[cp.sample:, 1], color=colour, lw=2.0,
                    label=f"{label}: CoM from the connection")
            ax.plot(c[cp.sample, 0], c[cp.sample, 1], "o", ms=6, mfc="white", mec=colour,
                    mew=1.8, zorder=5, label=f"{label}: connection, t = {cp.time:.2f} s")


def scenario_top_view(
    patterns: "Patterns",
    *,
    labels: Optional[Sequence[str]] = None,
    com: str = "lipm",
    path: Optional[str] = None,
    title: Optional[str] = None,
    xlim: Optional[Tuple[float, float]] = None,
) -> "Figure":
    """Top views of a walk and its regenerations like the paper's Fig. 5, one panel per
    pattern, stacked on a common ``x`` axis (aspect 1:1). ``patterns`` is a list (or
    ``{label: pattern}``, e.g. ``Scenario.run``'s result). A pattern from standing shows its
    numbered footprints (left blue, right red) and CoM; a regenerated pattern shows the
    footprints before its connection filled, its new ones outlined (numbered inside), its
    CoM before (grey) and after (its colour) the connection (circle), and, thin and grey,
    how the first pattern would have gone on. The CoM is the stage-1 pendulum's unless
    ``com="multibody"``."""
    plt = _pyplot()
    patterns, labels = _split(patterns, labels)
    xs = np.concatenate([[f.position[0] for f in p.footsteps] for p in patterns])
    lo, hi = (float(xs.min()) - 0.15, float(xs.max()) + 0.15) if xlim is None else xlim
    n = len(patterns)
    width_in = min(16.0, 2.0 + 5.5 * (hi - lo))
    fig, axes = plt.subplots(n, 1, figsize=(width_in, 0.6 + n * (0.62 * width_in * 0.56 / (hi - lo) + 0.35)),
                             sharex=True, squeeze=False, constrained_layout=True)
    first = patterns[0]
    for k, (ax, pat, label) in enumerate(zip(axes[:, 0], patterns, labels)):
        colour = _PATTERN_COLOURS[k % len(_PATTERN_COLOURS)]
        if pat.connection is None:
            _draw_walk(ax, pat, label, colour, com)
            info = f"{len(pat.footsteps) - 2} steps, {float(pat.t[-1]):.2f} s"
        else:
            _draw_regenerated(ax, pat, label, colour, com, first if first is not pat else None,
                              labels[0])
            cp = pat.connection
            info = (f"regenerated at t = {cp.time:.2f} s, step {cp.step} in progress; "
                    f"{len(pat.footsteps) - 2} steps, {float(pat.t[-1]):.2f} s")
        ax.set_aspect("equal")
        ax.set_xlim(lo, hi)
        ax.set_ylim(-0.26, 0.36)
        ax.set_ylabel("y (m)")
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper left", fontsize=7, ncol=4, framealpha=0.92)
        ax.set_title(f"{label}: {info}", fontsize=10, loc="left")
    axes[-1, 0].set_xlabel("x (m)")
    fig.suptitle(title or f"{first.robot_name}: top views of " + ", ".join(labels))
    return _finish(fig, path)


def _window_of(pattern: "Pattern", window: Optional[Tuple[float, float]]) -> np.ndarray:
    t = np.asarray(pattern.t)
    if window is None:
        return np.ones_like(t, dtype=bool)
    return (t >= window[0]) & (t <= window[1])


def _draw_passes(axes: Any, pattern: "Pattern", sel: np.ndarray, *, legend: bool) -> None:
    """ZMP x, y and the error norm of every pass over the samples ``sel`` on three axes."""
    t = np.asarray(pattern.t)
    ref = np.asarray(pattern.zmp_reference)
    per_pass = np.asarray(pattern.zmp_passes)
    cmap = _pyplot().get_cmap("viridis")
    n = per_pass.shape[0]
    regen = pattern.connection is not None
    for i, ax in enumerate(axes[:2]):
        ax.plot(t[sel], ref[sel, i], color="k", lw=2.2, label="ZMP reference")
    for k in range(n):
        colour = "#d62728" if k == 0 else cmap(0.9 * (k - 1) / max(1, n - 2))
        s = pattern.passes[k]
        scope = " (regenerated samples)" if regen and k == 0 else ""
        label = (f"pass {k}{' unfiltered' if k == 0 else ''}: max {1e3 * s.max_error:.1f} mm, "
                 f"RMS {1e3 * s.rms_error:.2f} mm{_join(pattern, k)}{scope}")
        for i, ax in enumerate(axes[:2]):
            ax.plot(t[sel], per_pass[k, sel, i], color=colour, lw=1.0 if k else 0.9,
                    alpha=0.95, label=label if i == 0 else None)
        err = 1e3 * np.linalg.norm(per_pass[k] - ref, axis=1)
        axes[2].plot(t[sel], np.maximum(err[sel], 1e-4), color=colour, lw=0.9)
    if pattern.connection is not None:
        tc = pattern.connection.time
        for ax in axes:
            if t[sel][0] <= tc <= t[sel][-1]:
                ax.axvline(tc, color="#555555", lw=0.9, ls=":",
                           label="connection" if ax is axes[0] else None)
    axes[0].set_ylabel("ZMP x (m)")
    axes[1].set_ylabel("ZMP y (m)")
    axes[2].set_ylabel("|multibody - ref| (mm)")
    axes[2].set_yscale("log")
    axes[2].set_ylim(1e-2, 300)
    axes[2].axhline(1.0, color="k", lw=0.6, ls="--")
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    if legend:
        fig = axes[0].get_figure()
        fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncol=4,
                   fontsize=8, frameon=False)


def zmp_passes_xy(
    pattern: "Pattern",
    *,
    window: Optional[Tuple[float, float]] = None,
    zoom: Optional[Tuple[float, float]] = None,
    path: Optional[str] = None,
    title: Optional[str] = None,
) -> "Figure":
    """The ZMP reference and the multibody ZMP of every filter pass, ``x`` and ``y``, and
    each pass's error against the reference (log scale; the dashed line is 1 mm), like the
    paper's Fig. 8. ``window`` limits the left column, ``zoom`` adds a right column over a
    shorter window. Pass 0 is the unfiltered pattern (waist on the LIPM CoM). For a
    regenerated pattern the statistics in the legend cover the regenerated samples and a
    dotted line marks the connection."""
    plt = _pyplot()
    cols = 2 if zoom is not None else 1
    fig, axes = plt.subplots(
        3, cols, figsize=(7.0 * cols + 1.0, 8.0), sharex="col", squeeze=False,
        gridspec_kw={"height_ratios": [1, 1, 0.8]}, constrained_layout=True,
    )
    _draw_passes(axes[:, 0], pattern, _window_of(pattern, window), legend=True)
    if zoom is not None:
        _draw_passes(axes[:, 1], pattern, _window_of(pattern, zoom), legend=False)
        axes[0, 1].set_title(f"zoom: {zoom[0]:.2f} to {zoom[1]:.2f} s", fontsize=10)
        for i in range(2):  # mark the zoom on the full view
            axes[i, 0].axvspan(zoom[0], zoom[1], color="#999999", alpha=0.12, lw=0)
    fig.suptitle(title or f"{pattern.robot_name}: ZMP reference and multibody ZMP per filter pass")
    return _finish(fig, path)


def scenario_figure(
    patterns: "Patterns",
    *,
    labels: Optional[Sequence[str]] = None,
    path: Optional[str] = None,
    title: Optional[str] = None,
    before: float = 1.0,
    after: float = 2.5,
) -> "Figure":
    """The figure of a scenario with regenerations (what ``gait generate --plot`` draws for
    one): the top view of all its patterns (as :func:`scenario_top_view`) above the ZMP
    reference and multibody ZMP of every pass of the last pattern from ``before`` seconds
    before its connection to ``after`` seconds after it. A scenario without regenerations
    gets :func:`overview`."""
    patterns, labels = _split(patterns, labels)
    last = patterns[-1]
    if last.connection is None:
        return overview(patterns, labels=labels, path=path, title=title)
    plt = _pyplot()
    fig = plt.figure(figsize=(13, 11), constrained_layout=True)
    grid = fig.add_gridspec(4, 1, height_ratios=[1.35, 1, 1, 0.8])
    ax_top = fig.add_subplot(grid[0])
    _draw_scenario_top(ax_top, patterns, labels, "lipm")
    ax_top.set_aspect("equal", adjustable="datalim")
    ax_top.set_xlabel("x (m)")
    ax_top.set_ylabel("y (m)")
    ax_top.grid(True, lw=0.3)
    ax_top.legend(loc="upper left", fontsize=7, ncol=3, framealpha=0.92)
    ax_top.set_title(title or f"{last.robot_name}: " + ", ".join(labels) + " — top view")
    axes = [fig.add_subplot(grid[1])]
    axes += [fig.add_subplot(grid[i], sharex=axes[0]) for i in (2, 3)]
    tc = last.connection.time
    _draw_passes(axes, last, _window_of(last, (tc - before, tc + after)), legend=True)
    axes[0].set_title(f"{labels[-1]}: ZMP per filter pass around the connection", fontsize=10)
    return _finish(fig, path)
