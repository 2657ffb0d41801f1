"""The command line: ``gait render`` and the ``--video`` options of ``gait simulate``
(wired into the ``gait`` command by :mod:`gait.cli`)."""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any, Dict, Optional, Tuple

from .. import sim as _sim
from .api import render, render_simulation
from .backend import RenderParameterError, gl_backend
from .scene import CAMERAS
from .writer import SUFFIXES


def _size(text: str) -> Tuple[int, int]:
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--size {text!r}: expected WIDTHxHEIGHT in pixels, e.g. 960x540")


def _video_options(p: argparse.ArgumentParser, video_flag: str) -> None:
    p.add_argument("--fps", type=float, default=30.0, help=f"frames per second of the {video_flag} "
                   "(default 30; for a GIF 10, 20 or 25 play at their speed)")
    p.add_argument("--size", type=_size, default=(960, 540), help="WIDTHxHEIGHT in pixels (default 960x540)")
    p.add_argument("--camera", choices=CAMERAS, default="follow",
                   help="follow: a three-quarter view tracking the walk; side, top: fixed views of "
                   "the whole walk")
    p.add_argument("--speed", type=float, default=1.0, help="pattern seconds per video second (default 1)")


def add_cli(subparsers: "argparse._SubParsersAction[Any]",
            simulate_parser: Optional[argparse.ArgumentParser] = None) -> None:
    """Adds ``gait render`` to the ``gait`` command's subparsers and the ``--video`` options
    to its ``simulate`` parser (``simulate_parser``; then :func:`simulate_command` runs it)."""
    r = subparsers.add_parser(
        "render", help="write a video (MP4 or GIF) of a pattern played as planned",
        description="Generate a scenario (its final pattern, or --label LABEL) or read a pattern "
        "saved with gait.sim.save_pattern, and write a video of the robot playing it as planned, "
        "with the footprints, the reference and multibody ZMP and the connection of a regeneration.")
    r.add_argument("pattern", help="a scenario name (see `gait scenarios`), a scenario TOML, or a "
                   "pattern FILE.npz")
    r.add_argument("-o", "--output", required=True, help=f"the video: {', '.join(SUFFIXES)}")
    r.add_argument("--robot", help="robot description (bundled name or TOML path); default gaitbot, "
                   "or the robot a FILE.npz names")
    r.add_argument("--dt", type=float, default=0.01, help="sampling period of a generated pattern (s)")
    r.add_argument("--label", help="which pattern of the scenario (default its last)")
    r.add_argument("--start", type=float, help="first time shown (s)")
    r.add_argument("--stop", type=float, help="last time shown (s)")
    _video_options(r, "video")
    r.set_defaults(func=_cmd_render)
    if simulate_parser is not None:
        simulate_parser.add_argument("--video", help="also write a video of the simulation (.mp4, .gif, "
                                     "...): the measured CoP, contact forces and a fall as it happens")
        _video_options(simulate_parser, "--video")


def load_for_cli(source: str, robot: Optional[str], dt: float, label: Optional[str] = None,
                 max_passes: Optional[int] = None) -> Tuple[Any, Any, str]:
    """``(pattern, robot, title)`` of a CLI argument: a pattern ``.npz`` or a scenario (its
    pattern ``label``, default the last)."""
    import gait

    if source.endswith(".npz"):
        pattern = _sim.load_pattern(source)  # type: ignore[no-untyped-call, unused-ignore]
        return pattern, robot or getattr(pattern, "robot_name", None) or "gaitbot", Path(source).stem
    robot_model = gait.Robot.load(robot or "gaitbot")
    kwargs: Dict[str, Any] = {} if max_passes is None else {"max_passes": max_passes}
    scenario = gait.load_scenario(source)
    patterns = scenario.run(gait.Generator(robot_model, dt=dt, **kwargs))
    if label is None:
        label = list(patterns)[-1]
    if label not in patterns:
        raise RenderParameterError(f"--label {label!r}: the scenario {scenario.name!r} has the "
                                   f"patterns {', '.join(patterns)}")
    own = label in (list(patterns)[0], scenario.name)
    title = scenario.name if own else f"{scenario.name}: {label}"
    return patterns[label], robot or robot_model, title


def _mkdir_for(output: str) -> None:
    """The folder of a file the CLI writes (a library call requires it to exist)."""
    Path(output).expanduser().resolve().parent.mkdir(parents=True, exist_ok=True)


def _cmd_render(args: argparse.Namespace) -> int:
    pattern, robot, title = load_for_cli(str(args.pattern), args.robot, args.dt, args.label)
    _mkdir_for(args.output)
    n = render(pattern, args.output, fps=args.fps, size=args.size, camera=args.camera, robot=robot,
               title=title, start=args.start, stop=args.stop, speed=args.speed)
    size = Path(args.output).stat().st_size
    print(f"wrote {args.output}: {n} frames at {args.fps:g} fps, {args.size[0]}x{args.size[1]}, "
          f"{size / 1e6:.2f} MB (MUJOCO_GL={gl_backend()})")
    return 0


def simulate_command(args: argparse.Namespace, pattern: Any, robot: Any, label: str) -> _sim.SimResult:
    """What ``gait simulate`` runs: :func:`gait.sim.simulate`, or with ``--video``
    :func:`gait.video.render_simulation` (the same simulation, and the video)."""
    options: Dict[str, Any] = dict(robot=robot, mode=args.mode, feedforward=not args.no_feedforward)
    if not getattr(args, "video", None):
        return _sim.simulate(pattern, **options)
    _mkdir_for(args.video)
    stem = Path(str(args.pattern)).stem
    title = stem if label in ("base", stem, str(args.pattern)) else f"{stem}: {label}"
    result = render_simulation(pattern, args.video, fps=args.fps, size=args.size, camera=args.camera,
                               title=title, speed=args.speed, **options)
    print(f"wrote {args.video} ({Path(args.video).stat().st_size / 1e6:.2f} MB, MUJOCO_GL={gl_backend()})")
    return result
