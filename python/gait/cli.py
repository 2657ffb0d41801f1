"""The `gait` command: generate scenarios (a walk and its regenerations), list the bundled
ones, replay a pattern in MuJoCo, write MCAP files and figures.

Every output option is checked before the computation starts; every error is one line on
standard error (exit status 2), without a traceback (set GAIT_TRACEBACK=1 to see one).
"""
from __future__ import annotations

import argparse
import io
import os
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, NoReturn, Optional, Sequence

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ._gait import Pattern, Scenario

DESCRIPTION = (
    "gait: a humanoid walking-pattern generator. Generate a scenario (a walk and its "
    "regenerations) and write it as MCAP for Foxglove and as a figure, list the bundled "
    "scenarios, or replay a pattern in MuJoCo."
)

CONVERGED_NOTE = (
    "returned: the pass the pattern is, the one with the smallest maximum error (never a "
    "pass worse than an earlier one; for a regenerated pattern, among the passes that "
    "continue every correction of the pattern it joins). "
    "converged: the returned pass's maximum multibody ZMP error is within the generator's "
    "tolerance ({tolerance}); for a regenerated pattern outside the join window (the first "
    "0.4 s after the join, where the old pattern fixes the waist's state), and within 3 mm "
    "in that window (the 'join' column). "
    "NO: still above it after the filter's passes (at most {max_passes}); the pattern is "
    "written all the same."
)


class UsageError(Exception):
    """A command-line value refused before any computation (exit status 2)."""


def _table(rows: List[List[str]], right: Sequence[bool]) -> List[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    out = []
    for r in rows:
        cells = [c.rjust(w) if ra else c.ljust(w) for c, w, ra in zip(r, widths, right)]
        out.append("  " + "  ".join(cells).rstrip())
    return out


def _steps(commanded: Optional[Dict[str, int]], label: str) -> str:
    if commanded is None or label not in commanded:
        return "-"
    return str(commanded[label])


def summary(
    name: str,
    patterns: "Dict[str, Pattern]",
    seconds: float,
    commanded: Optional[Dict[str, int]] = None,
    *,
    config: Optional[Dict[str, Any]] = None,
) -> str:
    """The summary printed by ``gait generate``: one row per pattern (``steps`` are the
    commanded steps of the whole walk, without the planner's capture and closing steps),
    then the errors of every pass (for a regenerated pattern, over its regenerated
    samples), then what ``converged`` means for the generator's ``config`` (its tolerance
    and pass limit; the note is left out without a config)."""
    lines = [f"scenario {name}: {len(patterns)} pattern(s) in {1e3 * seconds:.1f} ms"]
    rows = [["pattern", "steps", "footsteps", "duration", "samples", "regenerated from",
             "passes", "returned", "max ZMP error", "converged"]]
    for label, pat in patterns.items():
        cp = pat.connection
        rows.append(
            [
                label,
                _steps(commanded, label),
                str(len(pat.footsteps)),
                f"{pat.t[-1] - pat.t[0]:.2f} s",
                f"{len(pat)} x {1e3 * pat.dt:g} ms",
                "-" if cp is None else f"t = {cp.time:.2f} s (step {cp.step}, {cp.swing} foot up)",
                str(len(pat.passes) - 1),
                str(pat.returned_pass),
                f"{1e3 * pat.passes[pat.returned_pass].max_error:.3f} mm",
                "yes" if pat.converged else "NO",
            ]
        )
    lines += _table(rows, [False, True, True, True, True, False, True, True, True, False])
    for label, pat in patterns.items():
        lines.append("")
        scope = " (regenerated samples)" if pat.connection is not None else ""
        lines.append(f"  {label}: multibody ZMP error per pass{scope}")
        joined = pat.connection is not None
        rows = [["pass", "max", "rms"] + (["outside join", "join (0.4 s)"] if joined else []) + [""]]
        for k, p in enumerate(pat.passes):
            split = [f"{1e3 * p.outside_max_error:.3f} mm",
                     f"{1e3 * p.join_max_error:.3f} mm"] if joined else []
            rows.append(
                [
                    str(k),
                    f"{1e3 * p.max_error:.3f} mm",
                    f"{1e3 * p.rms_error:.3f} mm",
                    *split,
                    ("unfiltered (LIPM waist)" if k == 0 else "")
                    + (" <- returned" if k == pat.returned_pass else ""),
                ]
            )
        lines += _table(rows, [True] * (len(rows[0]) - 1) + [False])
    if config is not None:
        lines.append("")
        lines.append("  " + CONVERGED_NOTE.format(
            tolerance=f"{1e3 * float(config['tolerance']):g} mm", max_passes=config["max_passes"]))
    return "\n".join(lines)


def _commanded_steps(scenario: "Scenario", patterns: "Dict[str, Pattern]") -> Dict[str, int]:
    """Commanded steps of each pattern's whole walk: a regeneration keeps the steps before
    the one in progress and walks its own command from there."""
    out = {"base": len(scenario.command)}
    for label, _, command in scenario.regenerations:
        pat = patterns.get(label)
        if pat is not None and pat.connection is not None:
            out[label] = pat.connection.step + len(command)
    return out


# ---- output options, checked before the computation ----


def figure_formats() -> List[str]:
    """The file suffixes matplotlib's Agg canvas writes (``.png``, ``.pdf``, ``.svg``...).
    Raises UsageError when matplotlib is not installed."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise UsageError("--plot needs matplotlib: pip install 'gait[plot]'") from None
    return sorted("." + s for s in FigureCanvasAgg(Figure()).get_supported_filetypes())


def check_output(option: str, value: Optional[str], suffixes: Sequence[str]) -> Optional[Path]:
    """The output file named by ``option`` (``None`` when the option is absent), checked
    without writing anything: not empty, ending in one of ``suffixes``, not a directory,
    under directories that exist or can be made, and writable. Raises UsageError naming the
    option, the value and what is admissible."""
    if value is None:
        return None
    shown = f"{option} {value!r}"
    if value.strip() == "":
        raise UsageError(f"{shown}: empty; expected a file path ending in {' or '.join(suffixes)}")
    path = Path(value).expanduser()
    if path.suffix.lower() not in suffixes:
        what = f"'{path.suffix}'" if path.suffix else "no suffix"
        raise UsageError(f"{shown}: {what}; expected a file name ending in {', '.join(suffixes)}")
    if path.is_dir():
        raise UsageError(f"{shown}: is a directory; expected a file path")
    parent = path.absolute().parent
    ancestor = parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise UsageError(f"{shown}: '{ancestor}' is a file, not a directory; expected a path "
                         "under directories (missing ones are made)")
    if path.exists():
        if not os.access(path, os.W_OK):
            raise UsageError(f"{shown}: not writable (permission denied)")
    elif not os.access(ancestor, os.W_OK | os.X_OK):
        raise UsageError(f"{shown}: cannot create files under '{ancestor}' (permission denied)")
    return path


def _make_parent(option: str, path: Path) -> None:
    """Creates the directories ``path`` goes into."""
    try:
        path.absolute().parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{option} '{path}': cannot make its directory: {exc.strerror or exc}") from None


def save_figure(option: str, fig: "Figure", path: Path, *, dpi: int) -> None:
    """Renders ``fig`` in memory in the format of ``path``'s suffix, then writes it; a failed
    write (a full disk, /dev/full) is a one-line error naming the option and the path."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format=path.suffix[1:].lower(), dpi=dpi, bbox_inches="tight")
    _make_parent(option, path)
    try:
        with open(path, "wb") as f:
            f.write(buffer.getbuffer())
    except OSError as exc:
        raise UsageError(f"{option} '{path}': cannot write: {exc.strerror or exc}") from None


def save_mcap(option: str, pattern: "Pattern", path: Path, robot: Any) -> None:
    """Writes ``pattern`` as MCAP; a failure names the option and the path."""
    import gait

    _make_parent(option, path)
    try:
        pattern.save_mcap(path, robot=robot)
    except (gait.OutputError, OSError) as exc:
        raise UsageError(f"{option} '{path}': {exc}") from None


# ---- sub-commands ----


def _cmd_generate(args: argparse.Namespace) -> int:
    import gait

    output = check_output("-o/--output", args.output, [".mcap"])
    plot_path = check_output("--plot", args.plot, figure_formats()) if args.plot is not None else None
    robot = gait.Robot.load(args.robot)
    scenario = gait.Scenario.load(args.scenario)
    generator = gait.Generator(robot, dt=args.dt)
    t0 = time.perf_counter()
    patterns = scenario.run(generator)
    seconds = time.perf_counter() - t0
    print(summary(scenario.name, patterns, seconds, _commanded_steps(scenario, patterns),
                  config=generator.config))
    final = list(patterns.values())[-1]
    if output is not None:
        save_mcap("-o/--output", final, output, robot)
        print(f"wrote {args.output} ({list(patterns)[-1]})")
    if plot_path is not None:
        from . import plot

        save_figure("--plot", plot.scenario_figure(patterns), plot_path, dpi=130)
        print(f"wrote {args.plot}")
    return 0


def _cmd_scenarios(args: argparse.Namespace) -> int:
    import gait

    names = gait.Scenario.bundled()
    width = max((len(n) for n in names), default=0)
    for name in names:
        print(f"{name:{width}s}  {gait.Scenario.load(name).description}")
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    """``gait simulate``: replay a scenario's final pattern (or a saved one) in MuJoCo."""
    import gait

    plot_path = check_output("--plot", args.plot, figure_formats()) if args.plot is not None else None
    try:
        from . import sim
    except ImportError as exc:  # pragma: no cover - mujoco is a test extra
        raise UsageError(f"gait simulate needs MuJoCo: pip install 'gait[sim]' ({exc})") from None

    source = str(args.pattern)
    robot: Any
    pattern: Any
    if source.endswith(".npz"):
        pattern = sim.load_pattern(source)
        robot = args.robot or getattr(pattern, "robot_name", None) or "gaitbot"
        label = source
    else:
        robot_model = gait.Robot.load(args.robot or "gaitbot")
        kwargs = {} if args.max_passes is None else {"max_passes": args.max_passes}
        generator = gait.Generator(robot_model, dt=args.dt, **kwargs)
        patterns = gait.load_scenario(source).run(generator)
        label, pattern = list(patterns.items())[-1]
        robot = args.robot or robot_model
    from .video.cli import simulate_command  # gait.sim.simulate, and the video with --video

    result = simulate_command(args, pattern, robot, label)
    print(f"{label}:")
    print(result.summary())
    if plot_path is not None:
        save_figure("--plot", result.plot(), plot_path, dpi=110)
        print(f"wrote {args.plot}")
    return 1 if result.fell else 0


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``gait generate: argument --dt: ...``)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    """The ``gait`` command's argument parser."""
    from . import __version__

    top = _Parser(prog="gait", description=DESCRIPTION)
    top.add_argument("--version", action="version", version=f"gait {__version__}")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    g = sub.add_parser(
        "generate",
        help="generate a scenario's patterns",
        description="Generate a scenario's patterns (its walk and its regenerations), print "
        "the steps, durations and the multibody ZMP error of every filter pass, and write the "
        "last pattern as MCAP and the scenario as a figure.",
        epilog=CONVERGED_NOTE.format(tolerance="1 mm by default", max_passes="5 by default"),
    )
    g.add_argument("scenario", help="a bundled scenario name (see 'gait scenarios') or a scenario TOML file")
    g.add_argument("--robot", default="gaitbot", help="robot description: a bundled name or a TOML path "
                   "(default gaitbot)")
    g.add_argument("--dt", type=float, default=0.01, help="sampling period in seconds (default 0.01)")
    g.add_argument("-o", "--output", metavar="FILE.mcap", help="write the last pattern as MCAP (for Foxglove)")
    g.add_argument(
        "--plot", metavar="FILE",
        help="write the scenario's figure (.png, .pdf, .svg, ...): the overview of a single walk, "
        "or the top view of all patterns and the ZMP per pass of the last one around its connection",
    )
    g.set_defaults(func=_cmd_generate)
    s = sub.add_parser("scenarios", help="list the bundled scenarios",
                       description="List the bundled scenarios with their descriptions.")
    s.set_defaults(func=_cmd_scenarios)
    m = sub.add_parser(
        "simulate",
        help="replay a pattern in MuJoCo and compare the measured CoP with the ZMP",
        description="Generate a scenario (its final pattern) or read a pattern saved with "
        "gait.sim.save_pattern, replay it in MuJoCo (gait.sim) and print the CoP error. "
        "Exit status 1 if the robot falls.",
    )
    m.add_argument("pattern", help="a scenario name (see 'gait scenarios') or a pattern FILE.npz")
    m.add_argument("--robot", help="robot description (bundled name or TOML path); "
                   "default gaitbot, or the robot a FILE.npz names")
    m.add_argument("--mode", choices=("ideal", "servo"), default="ideal",
                   help="ideal: joints follow the plan exactly; servo: position servos within "
                   "the URDF effort limits")
    m.add_argument("--no-feedforward", action="store_true",
                   help="servo mode without the inverse-dynamics joint torques")
    m.add_argument("--dt", type=float, default=0.01, help="sampling period of a generated pattern "
                   "in seconds (default 0.01)")
    m.add_argument("--max-passes", type=int, default=None,
                   help="filter passes of a generated pattern (0: stage 1 only, unfiltered)")
    m.add_argument("--plot", metavar="FILE",
                   help="write the measured CoP against the reference ZMP (.png, .pdf, .svg, ...)")
    m.set_defaults(func=_cmd_simulate)
    from .video.cli import add_cli  # `gait render` and `gait simulate --video`

    add_cli(sub, m)
    from ._describe_cli import add_cli as add_describe  # `gait describe URDF`

    add_describe(sub)
    return top


def _fail(message: str) -> int:
    print(f"gait: {message}".replace("\n", " "), file=sys.stderr)
    return 2


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``gait`` console script; returns the exit status (0 done, 1 the
    simulated robot fell, 2 an error, reported in one line on standard error)."""
    args = parser().parse_args(argv)
    import gait

    try:
        return int(args.func(args))
    except UsageError as exc:
        return _fail(str(exc))
    except gait.GaitError as exc:
        return _fail(f"{type(exc).__name__}: {exc}")
    except OSError as exc:
        return _fail(f"{type(exc).__name__}: {exc}")
    except KeyboardInterrupt:
        return _fail("interrupted")
    except Exception as exc:  # a bug: still one line, unless asked for the traceback
        if os.environ.get("GAIT_TRACEBACK"):
            raise
        return _fail(f"internal error (a bug; GAIT_TRACEBACK=1 shows where): "
                     f"{type(exc).__name__}: {exc}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
