"""Draws the figures in docs/ (described in docs/README.md) with gait itself.

    python scripts/figures.py [--out docs] [--robot gaitbot]

Every figure comes from the bundled scenarios on the bundled robot with the default
generator (10 ms samples, at most 5 filter passes, 1 mm tolerance). The numbers quoted in
docs/README.md are printed as the figures are drawn.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import gait
from gait import plot


def _passes(pattern: gait.Pattern) -> str:
    return ", ".join(
        f"{k}: {1e3 * p.max_error:.2f}/{1e3 * p.rms_error:.3f}" for k, p in enumerate(pattern.passes)
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "docs"))
    parser.add_argument("--robot", default="gaitbot")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    robot = gait.Robot.load(args.robot)
    generator = gait.Generator(robot)
    runs = {name: gait.Scenario.load(name).run(generator) for name in ("regular", "sudden_stop", "step_change")}
    regular = runs["regular"]["base"]
    stop = runs["sudden_stop"]["sudden_stop"]
    change = runs["step_change"]["step_change"]

    # Fig. 3: the regular walk, stage 1.
    fs = regular.footsteps
    lipm = np.asarray(regular.com_lipm)
    print(f"regular: {len(fs) - 2} steps ({len(regular.footsteps) - 4} commanded + capture + closing), "
          f"{regular.t[-1]:.2f} s; footsteps x {fs[0].position[0]:.2f} .. {fs[-1].position[0]:.2f} m; "
          f"LIPM CoM y within +-{np.abs(lipm[:, 1]).max() * 1e3:.1f} mm")
    plot.walk_top_view(
        regular, com="lipm", path=str(out / "fig3_regular_top_view.png"),
        title=(f"Regular walk (paper Fig. 3) on {regular.robot_name}: 14 steps of 0.15 m, 0.19 m wide, "
               f"apex velocity 0.082 m/s — stage-1 CoM and footprints"),
    )

    # Fig. 8: ZMP per pass of the regular walk, a couple of steps zoomed.
    print(f"regular, passes (max/RMS mm): {_passes(regular)}")
    step = fs[8]
    zoom = (step.touchdown - 0.3, step.touchdown + 1.9)
    plot.zmp_passes_xy(
        regular, zoom=zoom, path=str(out / "fig8_regular_zmp_passes.png"),
        title="Regular walk (paper Fig. 8): ZMP reference and multibody ZMP per filter pass",
    )

    # Fig. 5: the three scenarios.
    for label, p in (("sudden_stop", stop), ("step_change", change)):
        c = p.connection
        print(f"{label}: connection t = {c.time:.2f} s (sample {c.sample}, step {c.step}, {c.swing} foot "
              f"in the air); {len(p.footsteps) - 2} steps, {p.t[-1]:.2f} s; passes over the regenerated "
              f"samples (max/RMS mm): {_passes(p)}")
        landing = p.footsteps[c.support_footstep + 1]
        old = regular.footsteps[c.support_footstep + 1]
        print(f"  step in progress lands at ({landing.position[0]:.3f}, {landing.position[1]:.3f}) m "
              f"instead of ({old.position[0]:.3f}, {old.position[1]:.3f}) m, at t = {landing.touchdown:.2f} s "
              f"instead of {old.touchdown:.2f} s")
    plot.scenario_top_view(
        [regular, stop, change], labels=["regular", "sudden_stop", "step_change"],
        path=str(out / "fig5_scenarios_top_view.png"),
        title=("Regenerations (paper Fig. 5): 140 ms before the right foot lands at step 6, "
               "stop and back out, or lengthen the step by 7 cm"),
    )

    # Fig. 8 for the step change, around the connection.
    tc = change.connection.time
    plot.zmp_passes_xy(
        change, window=(tc - 1.0, tc + 3.0), zoom=(tc - 0.15, tc + 0.85),
        path=str(out / "fig8_step_change_zmp_passes.png"),
        title=(f"Step change: ZMP per filter pass around the connection (t = {tc:.2f} s); "
               "statistics over the regenerated samples"),
    )
    for name in ("fig3_regular_top_view", "fig8_regular_zmp_passes", "fig5_scenarios_top_view",
                 "fig8_step_change_zmp_passes"):
        print(f"wrote {out / name}.png")


if __name__ == "__main__":
    main()
