#!/usr/bin/env python3
"""Physics validation of gait.sim on two patterns built without the generator.

    python3 scripts/validate_sim.py [--plots DIR] [--quick]

Patterns (gait._sim_testing, gaitbot, 10 ms samples):
  sway  standing on both soles, the waist sways 2 cm forward, 3 cm left, 1 cm down and back
        while leaning 0.05 rad (2 s);
  lift  weight shift of 10 cm onto the left foot (1.5 s), right foot lifted 3 cm and put
        down (1 s), shift back (1.5 s): single support and two contact changes.

Each is replayed in the configurations of docs/sim.md: the chosen settings (ideal drive and
servos), and the ablations that show what spoils the measurement (C1 interpolation, an
instantaneous CoP, MuJoCo's default contact and solver, stiff servos standing in for the
ideal drive). Prints the CoP error against the multibody ZMP of the plan (mm).
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib
import sys
import time
import tomllib
import types
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "models" / "gaitbot.urdf"
TOML = ROOT / "models" / "gaitbot.toml"


def _import_sim():
    """gait.sim without gait/__init__ (the compiled gait._gait may not be built)."""
    try:
        import gait  # noqa: F401
        return importlib.import_module("gait.sim"), importlib.import_module("gait._sim_testing")
    except ImportError:
        stub = types.ModuleType("gait")
        stub.__path__ = [str(ROOT / "python" / "gait")]
        sys.modules["gait"] = stub
        return importlib.import_module("gait.sim"), importlib.import_module("gait._sim_testing")


def configurations(sim):
    base = sim.DEFAULT
    mujoco_default = dataclasses.replace(
        base, timestep=0.002, iterations=100, tolerance=1e-8, ls_iterations=50,
        noslip_iterations=0, impratio=1.0, elliptic_cone=False,
        contact_solref=(0.02, 1.0), contact_solimp=(0.9, 0.95, 0.001, 0.5, 2.0),
    )
    stiff5 = dataclasses.replace(base, servo_full_effort_error=1e-2, servo_effort_limited=False)
    stiff25 = dataclasses.replace(base, servo_full_effort_error=2e-3, servo_effort_limited=False)
    return [
        ("ideal (chosen settings)", "ideal", True, base),
        ("ideal, C1 cubic references", "ideal", True, dataclasses.replace(base, interpolation="cubic")),
        ("ideal, instantaneous CoP", "ideal", True, dataclasses.replace(base, cop_window="instant")),
        ("ideal, C1 and instantaneous CoP", "ideal", True,
         dataclasses.replace(base, interpolation="cubic", cop_window="instant")),
        ("ideal, MuJoCo default contact/solver", "ideal", True, mujoco_default),
        ("servo + inverse-dynamics feed-forward", "servo", True, base),
        ("servo, no feed-forward", "servo", False, base),
        ("stiff servo (kp x5, unlimited), no ff", "servo", False, stiff5),
        ("stiff servo (kp x25, unlimited), no ff", "servo", False, stiff25),
    ]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--plots", help="directory for the CoP figures")
    p.add_argument("--quick", action="store_true", help="only the sway, chosen settings")
    args = p.parse_args(argv)
    sim, simtest = _import_sim()
    with TOML.open("rb") as f:
        desc = tomllib.load(f)
    patterns = {"sway": simtest.standing_sway(URDF, desc, pitch=0.05)}
    if not args.quick:
        patterns["lift"] = simtest.lift_right_foot(URDF, desc)
    configs = configurations(sim)
    if args.quick:
        configs = [c for c in configs if c[3] is sim.DEFAULT]
    if args.plots:
        Path(args.plots).mkdir(parents=True, exist_ok=True)
    header = (f"{'pattern':6s} {'configuration':40s} {'fell':>5s} {'RMS':>8s} {'max':>8s} "
              f"{'away RMS':>9s} {'near RMS':>9s} {'slip':>7s} {'tilt':>7s} {'joint err':>9s} {'s':>5s}")
    print("CoP error against the plan's multibody ZMP, mm (slip mm, tilt deg, joint error rad)")
    print(header)
    for pname, pat in patterns.items():
        for label, mode, ff, settings in configs:
            t0 = time.perf_counter()
            res = sim.simulate(pat, urdf_path=URDF, description=desc, mode=mode, feedforward=ff,
                               settings=settings)
            secs = time.perf_counter() - t0
            e = res.errors["multibody"]
            near = e["near"]["rms"]
            print(f"{pname:6s} {label:40s} {'yes' if res.fell else 'no':>5s} {1e3 * e['all']['rms']:8.3f} "
                  f"{1e3 * e['all']['max']:8.3f} {1e3 * e['away']['rms']:9.3f} "
                  f"{(1e3 * near if near == near else float('nan')):9.3f} {1e3 * res.foot_slip:7.3f} "
                  f"{res.foot_tilt * 57.29578:7.3f} {res.max_joint_error:9.2e} {secs:5.1f}")
            if args.plots:
                slug = label.split(" (")[0].replace(" ", "_").replace(",", "").replace("/", "-").replace("+", "")
                res.plot(str(Path(args.plots) / f"{pname}_{slug}.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
