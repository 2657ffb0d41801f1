"""The ``gait`` command: generate scenarios (a walk and its regenerations), list the bundled
ones, write MCAP and figures."""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence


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
    patterns: Dict[str, object],
    seconds: float,
    commanded: Optional[Dict[str, int]] = None,
) -> str:
    """The summary printed by ``gait generate``: one row per pattern (``steps`` are the
    commanded steps of the whole walk, without the planner's capture and closing steps),
    then the errors of every pass (for a regenerated pattern, over its regenerated
    samples)."""
    lines = [f"scenario {name}: {len(patterns)} pattern(s) in {1e3 * seconds:.1f} ms"]
    rows = [["pattern", "steps", "footsteps", "duration", "samples", "regenerated from",
             "passes", "max ZMP error", "converged"]]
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
                f"{1e3 * pat.passes[-1].max_error:.3f} mm",
                "yes" if pat.converged else "NO",
            ]
        )
    lines += _table(rows, [False, True, True, True, True, False, True, True, False])
    for label, pat in patterns.items():
        lines.append("")
        scope = " (regenerated samples)" if pat.connection is not None else ""
        lines.append(f"  {label}: multibody ZMP error per pass{scope}")
        rows = [["pass", "max", "rms", ""]]
        for k, p in enumerate(pat.passes):
            rows.append(
                [
                    str(k),
                    f"{1e3 * p.max_error:.3f} mm",
                    f"{1e3 * p.rms_error:.3f} mm",
                    "unfiltered (LIPM waist)" if k == 0 else "",
                ]
            )
        lines += _table(rows, [True, True, True, False])
    return "\n".join(lines)


def _commanded_steps(scenario, patterns: Dict[str, object]) -> Dict[str, int]:
    """Commanded steps of each pattern's whole walk: a regeneration keeps the steps before
    the one in progress and walks its own command from there."""
    out = {"base": len(scenario.command)}
    for label, _, command in scenario.regenerations:
        pat = patterns.get(label)
        if pat is not None and pat.connection is not None:
            out[label] = pat.connection.step + len(command)
    return out


def _parent(path: str) -> None:
    """Creates the directory an output file goes into."""
    Path(path).expanduser().resolve().parent.mkdir(parents=True, exist_ok=True)


def _cmd_generate(args: argparse.Namespace) -> int:
    import gait

    robot = gait.Robot.load(args.robot)
    scenario = gait.Scenario.load(args.scenario)
    generator = gait.Generator(robot, dt=args.dt)
    t0 = time.perf_counter()
    patterns = scenario.run(generator)
    seconds = time.perf_counter() - t0
    print(summary(scenario.name, patterns, seconds, _commanded_steps(scenario, patterns)))
    final = list(patterns.values())[-1]
    if args.output:
        _parent(args.output)
        final.save_mcap(args.output, robot=robot)
        print(f"wrote {args.output} ({list(patterns)[-1]})")
    if args.plot:
        from . import plot

        _parent(args.plot)
        plot.scenario_figure(patterns, path=args.plot)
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
    from . import sim

    source = str(args.pattern)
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
    if args.plot:
        result.plot(args.plot)
        print(f"wrote {args.plot}")
    return 1 if result.fell else 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``gait`` console script."""
    parser = argparse.ArgumentParser(prog="gait", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate", help="generate a scenario's patterns")
    g.add_argument("scenario", help="a bundled scenario name (see `gait scenarios`) or a scenario TOML file")
    g.add_argument("--robot", default="gaitbot", help="robot description (bundled name or TOML path)")
    g.add_argument("--dt", type=float, default=0.01, help="sampling period (s)")
    g.add_argument("-o", "--output", help="write the last pattern as MCAP (for Foxglove)")
    g.add_argument(
        "--plot",
        help="write the scenario's figure (PNG, PDF, SVG): the overview of a single walk, or the "
        "top view of all patterns and the ZMP per pass of the last one around its connection",
    )
    g.set_defaults(func=_cmd_generate)
    s = sub.add_parser("scenarios", help="list the bundled scenarios")
    s.set_defaults(func=_cmd_scenarios)
    m = sub.add_parser(
        "simulate",
        help="replay a pattern in MuJoCo and compare the measured CoP with the ZMP",
        description="Generate a scenario (its final pattern) or read a pattern saved with "
        "gait.sim.save_pattern, replay it in MuJoCo (gait.sim) and print the CoP error. "
        "Exit status 1 if the robot falls.",
    )
    m.add_argument("pattern", help="a scenario name (see `gait scenarios`) or a pattern FILE.npz")
    m.add_argument("--robot", help="robot description (bundled name or TOML path); "
                   "default gaitbot, or the robot a FILE.npz names")
    m.add_argument("--mode", choices=("ideal", "servo"), default="ideal",
                   help="ideal: joints follow the plan exactly; servo: position servos within "
                   "the URDF effort limits")
    m.add_argument("--no-feedforward", action="store_true",
                   help="servo mode without the inverse-dynamics joint torques")
    m.add_argument("--dt", type=float, default=0.01, help="sampling period of a generated pattern (s)")
    m.add_argument("--max-passes", type=int, default=None,
                   help="filter passes of a generated pattern (0: stage 1 only, unfiltered)")
    m.add_argument("--plot", help="write the measured CoP against the reference ZMP (PNG, PDF, SVG)")
    m.set_defaults(func=_cmd_simulate)
    from .video.cli import add_cli  # `gait render` and `gait simulate --video`

    add_cli(sub, m)
    args = parser.parse_args(argv)
    import gait

    try:
        return int(args.func(args))
    except gait.GaitError as exc:
        print(f"gait: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"gait: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
