"""``gait describe URDF [-o robot.toml]``: derive a robot description from a URDF alone and
print every derived value (legs, soles, base orientation, nominal posture, com_height,
foot separation, step limits) as the TOML of a description file, written with ``-o``; the
file loads back to the same robot with ``gait.Robot.load`` and can be edited to override
anything."""
from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any, Dict


def _options(args: argparse.Namespace) -> Dict[str, Any]:
    options: Dict[str, Any] = {}
    for key in ("left_foot", "right_foot", "leg_shortening", "com_height", "name"):
        value = getattr(args, key)
        if value is not None:
            options[key] = value
    for key in ("sole_offset", "sole_size", "base_rpy"):
        value = getattr(args, key)
        if value is not None:
            options[key] = tuple(value)
    return options


def _cmd_describe(args: argparse.Namespace) -> int:
    import gait

    from .cli import UsageError

    urdf = Path(args.urdf)
    reference = str(urdf)
    output = None
    if args.output is not None:
        output = Path(args.output)
        if output.suffix != ".toml":
            raise UsageError(f"-o {args.output}: a description is a .toml file")
        if not output.parent.resolve().is_dir():
            raise UsageError(f"-o {args.output}: the directory {output.parent} does not exist")
        # The URDF as seen from the description's directory (Robot.load resolves it there).
        reference = os.path.relpath(urdf.resolve(), output.parent.resolve())
    text = gait.describe(urdf, urdf_reference=reference, **_options(args))
    print(text, end="")
    if output is not None:
        output.write_text(text)
        print(f"wrote {args.output}")
    return 0


def add_cli(sub: Any) -> None:
    """Adds ``gait describe`` to the ``gait`` command's subparsers."""
    d = sub.add_parser(
        "describe",
        help="derive a robot description from a URDF and print it (or write it with -o)",
        description="Derive what gait needs to walk a humanoid from its URDF alone (the two "
        "6-joint legs, the soles, the base orientation, a nominal posture by IK with flat soles "
        "and the CoM over their midpoint, com_height, foot separation, step limits), print "
        "every value and write them as a description TOML that gait.Robot.load reads back.",
    )
    d.add_argument("urdf", help="the robot's URDF file")
    d.add_argument("-o", "--output", metavar="ROBOT.toml", help="write the description")
    d.add_argument("--name", help="robot name (default the URDF's)")
    d.add_argument("--left-foot", dest="left_foot", metavar="LINK",
                   help="the left foot's link, when the tree does not tell")
    d.add_argument("--right-foot", dest="right_foot", metavar="LINK",
                   help="the right foot's link")
    d.add_argument("--sole-offset", dest="sole_offset", type=float, nargs=3,
                   metavar=("X", "Y", "Z"), help="the sole centre in the foot link (m)")
    d.add_argument("--sole-size", dest="sole_size", type=float, nargs=2,
                   metavar=("LENGTH", "WIDTH"), help="the sole size (m)")
    d.add_argument("--base-rpy", dest="base_rpy", type=float, nargs=3,
                   metavar=("ROLL", "PITCH", "YAW"),
                   help="the base link's orientation in the walking frame (rad)")
    d.add_argument("--leg-shortening", dest="leg_shortening", type=float, metavar="M",
                   help="knee bend: the base lowered this far below straight legs (m)")
    d.add_argument("--com-height", dest="com_height", type=float, metavar="M",
                   help="the nominal CoM height (m), instead of --leg-shortening")
    d.set_defaults(func=_cmd_describe)
