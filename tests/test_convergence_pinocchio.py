"""Issue 16: the returned pass's errors recomputed by Pinocchio (an independent
implementation) from the pattern's q, v, a: the multibody ZMP by the RNEA route (the
free-flyer's wrench is the total contact wrench, ZMP where its moment has no horizontal part;
see test_multibody_pinocchio.py), its largest distance to the ZMP reference equal to the
reported ``passes[returned_pass].max_error``. Over a few random walks on gaitbot, among them
one-pass walks that return the unfiltered pattern (pass 1 worse than pass 0)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]

import gait

REPO = Path(__file__).resolve().parent.parent


def pinocchio_zmp(model: pin.Model, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    data = model.createData()
    out = []
    for qk, vk, ak in zip(q, v, a):
        tau = pin.rnea(model, data, qk, vk, ak)
        pin.forwardKinematics(model, data, qk)  # the base placement (rnea leaves oMi stale)
        base = data.oMi[1]
        f = base.rotation @ tau[:3]
        n = base.rotation @ tau[3:6] + np.cross(base.translation, f)
        out.append([-n[1] / f[2], n[0] / f[2]])
    return np.array(out)


def test_the_returned_pass_is_what_pinocchio_computes_from_q_v_a() -> None:
    robot = gait.Robot.load("gaitbot")
    model = pin.buildModelFromUrdf(str(REPO / "models" / "gaitbot.urdf"), pin.JointModelFreeFlyer())
    rng = np.random.default_rng(16)
    cases = 0
    unfiltered = 0
    # Short fast steps: with one pass, pass 1 is worse than pass 0 on these (filter_cases.rs).
    fixed = [(6, -0.04, 0.17, -0.1), (6, 0.03, 0.16, 0.1)]
    for max_passes in (5, 1):
        g = gait.Generator(robot, max_passes=max_passes)
        # Backward walks (one in five) have negative lengths and apex velocities.
        signs = [1 if rng.uniform() < 0.8 else -1 for _ in range(4)]
        drawn = [(int(rng.integers(1, 5)), sign * rng.uniform(0.03, 0.2), rng.uniform(0.16, 0.24),
                  sign * rng.uniform(0.04, 0.14)) for sign in signs]
        for steps, length, width, speed in drawn + fixed:
            command = gait.WalkCommand.uniform(steps=steps, step_length=length,
                                               step_width=width, apex_velocity=speed)
            try:
                p = g.generate(command)
            except gait.GaitError:
                continue  # refused (infeasible): a typed error, not a pattern
            cases += 1
            zmp = pinocchio_zmp(model, p.q, p.v, p.a)
            # Same ZMP to round-off (RTOL of the Pinocchio comparison, scaled to metres).
            np.testing.assert_allclose(zmp, p.zmp_multibody, rtol=0, atol=1e-9)
            error = np.linalg.norm(zmp - p.zmp_reference, axis=1).max()
            reported = p.passes[p.returned_pass].max_error
            assert abs(error - reported) <= 1e-9, (error, reported)
            # Never worse than a pass it could have returned.
            assert all(reported <= s.max_error for s in p.passes if not np.isnan(s.max_error))
            unfiltered += p.returned_pass == 0
    assert cases >= 5 and unfiltered >= 1, (cases, unfiltered)
    print(f"{cases} patterns; {unfiltered} return the unfiltered pass")
