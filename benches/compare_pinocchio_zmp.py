"""Times the multibody ZMP of Pinocchio and of gait on the same random states, same run.

Pinocchio: ``pin.computeCentroidalMomentumTimeVariation`` plus the ZMP formula (see
``tests/test_multibody_pinocchio.py`` for its derivation), and the ``pin.rnea`` route, called
from Python once per state. gait: ``Robot.multibody_zmp`` once per state, and batched (one call
for all states, the GIL released).

Per-state Python calls include the interpreter and argument-conversion overhead (about a
microsecond or more per call for either library), so they overstate the C++/Rust cost; the
batched gait figure is close to the Rust-side per-sample cost that the criterion bench
(``cargo bench -p gait-benches --bench multibody``) measures directly. Pinocchio has no batched
Python API; its per-state figure is an upper bound of its C++ cost.

Run: ``python benches/compare_pinocchio_zmp.py [--states N]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Callable, List, Tuple

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]

import gait

REPO = Path(__file__).resolve().parent.parent


def talos_urdf() -> Path:
    for p in sys.path:
        c = Path(p) / (
            "cmeel.prefix/share/example-robot-data/robots/talos_data/robots/talos_reduced.urdf"
        )
        if c.is_file():
            return c
    raise SystemExit("example-robot-data's TALOS is not installed")


def talos_robot(urdf: Path) -> "gait.Robot":
    return gait.Robot.from_urdf(
        urdf,
        base_link="base_link",
        left_sole="left_sole_link",
        right_sole="right_sole_link",
        sole_length=0.2,
        sole_width=0.1,
        left_leg=[f"leg_left_{k}_joint" for k in range(1, 7)],
        right_leg=[f"leg_right_{k}_joint" for k in range(1, 7)],
        foot_separation=0.2,
        com_height=0.87,
        nominal_joints={"leg_left_4_joint": 0.6, "leg_right_4_joint": 0.6},
        max_stride=0.3,
        min_step_width=0.15,
        max_step_width=0.35,
    )


def states(model: pin.Model, n: int) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    q = np.empty((n, model.nq))
    q[:, :3] = rng.uniform(-1, 1, (n, 3)) + [0, 0, 1]
    quat = rng.normal(size=(n, 4))
    q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    q[:, 7:] = rng.uniform(model.lowerPositionLimit[7:], model.upperPositionLimit[7:], (n, model.nq - 7))
    return q, rng.uniform(-2, 2, (n, model.nv)), rng.uniform(-2, 2, (n, model.nv))


def best_of(f: Callable[[], object], repeats: int = 5) -> float:
    """Smallest wall time of `repeats` runs of `f` (s)."""
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=2000)
    n = parser.parse_args().states
    cases = [
        ("talos", talos_robot(talos_urdf()), talos_urdf()),
        ("gaitbot", gait.Robot.load("gaitbot"), REPO / "models" / "gaitbot.urdf"),
    ]
    rows: List[Tuple[str, float, float, float, float, float]] = []
    total = n
    for name, robot, urdf in cases:
        n = total
        model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
        data = model.createData()
        mass = pin.computeTotalMass(model)
        g = model.gravity.linear
        q, v, a = states(model, n)
        # Keep the states with a ZMP (a few random accelerations need the ground to pull).
        fz = []
        for k in range(n):
            pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k])
            fz.append(data.dhg.linear[2] - mass * g[2])
        keep = np.array(fz) > 0
        q, v, a = q[keep], v[keep], a[keep]

        n = len(q)

        def pin_centroidal() -> None:
            for k in range(n):
                pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k])
                dhg = data.dhg.vector
                c = data.com[0]
                f = dhg[:3] - mass * g
                m = dhg[3:] + np.cross(c, f)
                _ = (-m[1] / f[2], m[0] / f[2])

        def pin_centroidal_call_only() -> None:
            for k in range(n):
                pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k])

        def pin_rnea_call_only() -> None:
            for k in range(n):
                pin.rnea(model, data, q[k], v[k], a[k])

        def ours_single() -> None:
            for k in range(n):
                robot.multibody_zmp(q[k], v[k], a[k])

        def ours_batch() -> None:
            robot.multibody_zmp(q, v, a)

        us = 1e6 / n
        rows.append(
            (
                name,
                best_of(pin_centroidal) * us,
                best_of(pin_centroidal_call_only) * us,
                best_of(pin_rnea_call_only) * us,
                best_of(ours_single) * us,
                best_of(ours_batch) * us,
            )
        )
    print(f"multibody ZMP per state, {total} random states (those with f_z > 0), best of 5 (us):")
    print(
        f"{'model':8} {'pin cmtv+zmp':>13} {'pin cmtv':>9} {'pin rnea':>9} "
        f"{'gait 1/call':>12} {'gait batch':>11} {'pin cmtv / gait batch':>22}"
    )
    for name, pz, pc, pr, o1, ob in rows:
        print(f"{name:8} {pz:13.2f} {pc:9.2f} {pr:9.2f} {o1:12.2f} {ob:11.2f} {pc / ob:22.2f}")
    print(
        "Per-call columns include Python overhead (interpreter, numpy->Eigen/Rust conversion);\n"
        "'pin cmtv' is the bare Pinocchio call per state, an upper bound of its C++ cost.\n"
        "'gait batch' is one call for all states: close to the Rust per-sample cost (see the\n"
        "criterion bench for that figure)."
    )


if __name__ == "__main__":
    main()
