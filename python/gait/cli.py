"""The ``gait`` command: generate the bundled scenarios, list them, write MCAP and figures."""
from __future__ import annotations

import argparse
import sys
import time
from typing import List, Optional, Sequence


def _summary(name: str, patterns, seconds: float) -> str:
    lines = [f"scenario {name}: {len(patterns)} pattern(s), generated in {1e3 * seconds:.2f} ms"]
    for label, pat in patterns.items():
        lines.append(
            f"  {label}: {len(pat.footsteps)} footsteps, {pat.t[-1] - pat.t[0]:.2f} s, "
            f"{len(pat.t)} samples at {1e3 * pat.dt:.0f} ms, converged={pat.converged}"
        )
        lines.append("    pass   max ZMP error   RMS ZMP error")
        for k, p in enumerate(pat.passes):
            tag = " (unfiltered)" if k == 0 else ""
            lines.append(f"    {k:>4}   {1e3 * p.max_error:9.3f} mm   {1e3 * p.rms_error:9.3f} mm{tag}")
    return "\n".join(lines)


def _cmd_generate(args: argparse.Namespace) -> int:
    import gait

    robot = gait.Robot.load(args.robot)
    scenario = gait.Scenario.load(args.scenario)
    gen = gait.Generator(robot, dt=args.dt)
    t0 = time.perf_counter()
    patterns = scenario.run(gen)
    seconds = time.perf_counter() - t0
    print(_summary(scenario.name, patterns, seconds))
    final = list(patterns.values())[-1]
    if args.output:
        final.save_mcap(args.output, robot=robot)
        print(f"wrote {args.output}")
    if args.plot:
        from . import plot

        plot.top_view(list(patterns.values()), labels=list(patterns.keys()), path=args.plot)
        print(f"wrote {args.plot}")
    return 0


def _cmd_scenarios(args: argparse.Namespace) -> int:
    import gait

    for name in gait.Scenario.bundled():
        sc = gait.Scenario.load(name)
        print(f"{name:14s} {sc.description}")
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``gait`` console script."""
    parser = argparse.ArgumentParser(prog="gait", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate", help="generate a scenario's patterns")
    g.add_argument("scenario", help="a bundled scenario name or a scenario TOML file")
    g.add_argument("--robot", default="gaitbot", help="robot description (name or TOML path)")
    g.add_argument("--dt", type=float, default=0.01, help="sampling period (s)")
    g.add_argument("-o", "--output", help="write the final pattern as MCAP (for Foxglove)")
    g.add_argument("--plot", help="write a top-view figure (PNG)")
    g.set_defaults(func=_cmd_generate)
    s = sub.add_parser("scenarios", help="list the bundled scenarios")
    s.set_defaults(func=_cmd_scenarios)
    args = parser.parse_args(argv)
    import gait

    try:
        return int(args.func(args))
    except gait.GaitError as exc:
        print(f"gait: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
