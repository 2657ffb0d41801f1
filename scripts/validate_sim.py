#!/usr/bin/env python3
"""Physics validation of gait.sim: test patterns built without the generator, then walks.

    python3 scripts/validate_sim.py [--section tests|walks|all] [--plots DIR] [--figures DIR] [--quick]

Test patterns (gait._sim_testing, gaitbot, 10 ms samples), against the plan's multibody ZMP:
  sway  standing on both soles, the waist sways 2 cm forward, 3 cm left, 1 cm down and back
        while leaning 0.05 rad (2 s);
  lift  weight shift of 10 cm onto the left foot (1.5 s), right foot lifted 3 cm and put
        down (1 s), shift back (1.5 s): single support and two contact changes.
Each is replayed in the configurations of docs/sim.md: the chosen settings (ideal drive and
servos), and the ablations that show what spoils the measurement (C1 interpolation, an
instantaneous CoP, MuJoCo's default contact and solver, stiff servos standing in for the
ideal drive).

Walks of the generator (gaitbot, dt = 10 ms): the regular walk (14 steps), a 4-step walk and,
when this build has the scenario loader, the regenerated scenarios (sudden_stop,
step_change); each filtered (the default generator) and unfiltered (max_passes = 0: stage 1
only, the waist on the LIPM CoM), in the ideal mode and with servos with and without
feed-forward, all with the same settings. Prints the CoP error against the reference ZMP and
the diagnostics of docs/sim.md (contact points per stance sole, the plan's ZMP averaged like
the measurement); --figures writes docs/sim_*.png.
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib
import sys
import time
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "models" / "gaitbot.urdf"
TOML = ROOT / "models" / "gaitbot.toml"


def _import_sim():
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


def test_patterns(args) -> None:
    """The sway and the lift in every configuration (docs/sim.md, first table)."""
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



# --------------------------------------------------------------------------------------------
# Walks of the generator
# --------------------------------------------------------------------------------------------


def walk_patterns(quick: bool):
    """{name: (filtered, unfiltered)} on gaitbot: the regular walk, 4 steps, and the
    regenerated scenarios when this build has them (their final pattern)."""
    import gait

    robot = gait.Robot.load("gaitbot")
    gens = {True: gait.Generator(robot), False: gait.Generator(robot, max_passes=0)}
    out = {}
    four = gait.WalkCommand.uniform(steps=4, step_length=0.15, step_width=0.19, apex_velocity=0.082)
    out["walk4"] = tuple(gens[f].generate(four) for f in (True, False))
    if quick:
        return out
    names = ["regular"] + [n for n in ("sudden_stop", "step_change") if n in gait.bundled_scenarios()]
    for name in names:
        scenario = gait.load_scenario(name)
        out[name] = tuple(list(scenario.run(gens[f]).values())[-1] for f in (True, False))
    missing = [n for n in ("sudden_stop", "step_change") if n not in names]
    if missing:
        print(f"(scenarios {', '.join(missing)} need gait.Scenario, not in this build: skipped)")
    return out


def windowed_plan_zmp(pattern, per: int = 20, sole_heights=None):
    """The plan's ZMP averaged like the measurement: the mean ground wrench of the
    interpolated plan (the simulator's quintic references, base included) over the centred
    window of each sample, from Robot.centroidal_momentum_rate. The part of the CoP error
    that is sampling (an acceleration that jumps between samples) shows as the difference
    between this and the pattern's sampled multibody ZMP."""
    from gait import sim

    robot = pattern.robot
    q, v, a, dt = pattern.q, pattern.v, pattern.a, pattern.dt
    if np.abs(q[:, 3:7] - [0, 0, 0, 1]).max() > 0 or np.abs(v[:, 3:6]).max() > 0:
        raise ValueError("windowed_plan_zmp assumes an upright base (as gait's patterns)")
    cols = lambda x, b: np.hstack([x[:, :3], x[:, b:]])  # noqa: E731
    itp = sim._Quintic(dt, cols(q, 7), cols(v, 6), cols(a, 6))
    n = len(pattern.t)
    k = np.arange((n - 1) * per + 1)
    i = np.minimum(k // per, n - 2)
    s = (k - i * per)[:, None] / per
    c = itp.c[:, i]
    pos = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
    vel = (c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])))) / dt
    acc = (2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]))) / dt**2
    qs = np.zeros((len(k), q.shape[1]))
    qs[:, :3], qs[:, 6], qs[:, 7:] = pos[:, :3], 1.0, pos[:, 3:]
    vs = np.zeros((len(k), v.shape[1]))
    as_ = np.zeros_like(vs)
    vs[:, :3], vs[:, 6:] = vel[:, :3], vel[:, 3:]
    as_[:, :3], as_[:, 6:] = acc[:, :3], acc[:, 3:]
    if sole_heights is not None:
        ph = np.asarray(pattern.phase)[np.minimum(np.round(k / per).astype(int), n - 1)]
        for side, frame in ((0, "l_sole"), (1, "r_sole")):
            z = robot.frame_placement(qs, frame)[:, 2, 3]
            stance = np.isin(ph, ["left", "double"] if side == 0 else ["right", "double"])
            sole_heights.append(np.abs(z[stance]))
    rate = robot.centroidal_momentum_rate(qs, vs, as_)
    com = robot.com(qs)
    force = rate[:, :3] + [0.0, 0.0, robot.mass * sim.GRAVITY]
    moment = rate[:, 3:] + np.cross(com, force)
    out = np.full((n, 2), np.nan)
    w = np.ones(per + 1)
    w[0] = w[-1] = 0.5
    h = per // 2
    for j in range(1, n - 1):
        f = w @ force[j * per - h:j * per + h + 1]
        m = w @ moment[j * per - h:j * per + h + 1]
        out[j] = [-m[1] / f[2], m[0] / f[2]]
    return out


def contact_diagnostics(res, pattern):
    """Fractions of physics steps, while a sole is planned in stance: that sole touching on
    fewer than its 4 corners (rocking on an edge or a corner), and not touching at all."""
    tr = res.trace
    per = int(round(pattern.dt / res.settings.timestep))
    idx = np.minimum(np.round(np.arange(len(tr["t"])) / per).astype(int), len(pattern.t) - 1)
    phase = np.asarray(pattern.phase)[idx]
    stance = np.stack([np.isin(phase, ["left", "double"]), np.isin(phase, ["right", "double"])], axis=1)
    near = res.near_contact_change[idx]
    c = tr["contacts"]
    out = {}
    for label, mask in (("away", ~near), ("near", near)):
        st = stance & mask[:, None]
        out[label] = (float(np.mean(c[st] < 4)), float(np.mean(c[st] == 0)))
    return out


def walks(args, sim) -> None:
    pats = walk_patterns(args.quick)
    modes = [("ideal", "ideal", True), ("servo + ff", "servo", True), ("servo, no ff", "servo", False)]
    print("\nWalks (gaitbot, 10 ms): CoP error against the reference ZMP, mm (all / away from "
          "contact changes / near); final base error mm")
    print(f"{'pattern':12s} {'filter':6s} {'mode':13s} {'fell':>8s} {'RMS':>7s} {'max':>7s} "
          f"{'away RMS':>8s} {'away max':>8s} {'near RMS':>8s} {'mb RMS':>7s} {'mb away':>7s} "
          f"{'base':>7s} {'soles':>7s} {'slip':>6s} {'s':>5s}")
    figures = {}
    for name, (filt, raw) in pats.items():
        for mlabel, mode, ff in modes:
            for flabel, pat in (("on", filt), ("off", raw)):
                t0 = time.perf_counter()
                res = sim.simulate(pat, mode=mode, feedforward=ff)
                secs = time.perf_counter() - t0
                e, mb = res.errors["reference"], res.errors["multibody"]
                fell = f"{res.fall_time:.2f} s" if res.fell else "no"
                print(f"{name:12s} {flabel:6s} {mlabel:13s} {fell:>8s} {1e3 * e['all']['rms']:7.2f} "
                      f"{1e3 * e['all']['max']:7.1f} {1e3 * e['away']['rms']:8.3f} {1e3 * e['away']['max']:8.2f} "
                      f"{1e3 * e['near']['rms']:8.2f} {1e3 * mb['all']['rms']:7.2f} {1e3 * mb['away']['rms']:7.3f} "
                      f"{1e3 * res.final_base_position_error:7.3f} {1e3 * res.final_sole_position_error:7.3f} "
                      f"{1e3 * res.foot_slip:6.2f} {secs:5.1f}", flush=True)
                figures[(name, mlabel, flabel)] = res
        if name in ("regular", "walk4"):
            fine = dataclasses.replace(sim.DEFAULT, timestep=0.00025, contact_solref=(0.0005, 1.0))
            for flabel, pat in (("on", filt), ("off", raw)):
                res = sim.simulate(pat, mode="ideal", settings=fine)
                e = res.errors["reference"]
                print(f"{name:12s} {flabel:6s} {'ideal, fine':13s} {'yes' if res.fell else 'no':>8s} "
                      f"{1e3 * e['all']['rms']:7.2f} {1e3 * e['all']['max']:7.1f} {1e3 * e['away']['rms']:8.3f} "
                      f"{1e3 * e['away']['max']:8.2f} {1e3 * e['near']['rms']:8.2f}   (0.25 ms step, 0.5 ms contact)")
            # where the ideal errors come from (docs/sim.md, "Where the error is")
            for flabel, pat in (("on", filt), ("off", raw)):
                res = figures[(name, "ideal", flabel)]
                heights = []
                win = windowed_plan_zmp(pat, sole_heights=heights)
                zs = np.concatenate(heights)
                rms = lambda x: 1e3 * float(np.sqrt(np.nanmean(x ** 2)))  # noqa: E731
                mx = lambda x: 1e3 * float(np.nanmax(x))  # noqa: E731
                sl = slice(1, -1)
                d_samp = np.linalg.norm(win - pat.zmp_multibody, axis=1)[sl]
                d_meas = np.linalg.norm(res.cop - win, axis=1)[sl]
                cd = contact_diagnostics(res, pat)
                print(f"  {name} filter {flabel}, ideal: windowed plan ZMP - sampled multibody ZMP "
                      f"{rms(d_samp):.3f} RMS / {mx(d_samp):.2f} max; measured CoP - windowed plan ZMP "
                      f"{rms(d_meas):.3f} RMS / {mx(d_meas):.2f} max; stance soles on < 4 corners "
                      f"{100 * cd['away'][0]:.1f} % of steps away from contact changes, "
                      f"{100 * cd['near'][0]:.1f} % near; not touching {100 * cd['away'][1]:.2f} % / "
                      f"{100 * cd['near'][1]:.2f} %; planned stance soles between samples (quintic "
                      f"joints) up to {1e9 * zs.max():.0f} nm off the floor ({1e9 * np.sqrt(np.mean(zs ** 2)):.1f} nm "
                      f"RMS), against a static sink of {1e9 * res.initial_sink:.0f} nm under the full weight")
    if args.figures:
        out = Path(args.figures)
        out.mkdir(parents=True, exist_ok=True)
        name = "regular" if "regular" in pats else "walk4"
        for mlabel, slug in (("ideal", "ideal"), ("servo + ff", "servo"), ("servo, no ff", "servo_noff")):
            path = out / f"sim_{name}_{slug}.png"
            comparison_figure(figures[(name, mlabel, "on")], figures[(name, mlabel, "off")],
                              f"{name} walk, {mlabel}", path)
            print(f"wrote {path}")
        path = out / f"sim_{name}_contact.png"
        contact_figure(figures[(name, "ideal", "on")], pats[name][0], path)
        print(f"wrote {path}")


def comparison_figure(filtered, unfiltered, title, path) -> None:
    """Filtered | unfiltered side by side: y and x of the CoP against the reference ZMP, and
    the error (mm, symlog), under identical settings."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(13, 7.5), sharex=True, sharey="row",
                             gridspec_kw={"height_ratios": [1, 1, 0.8]})
    for col, (res, label) in enumerate(((filtered, "filtered (default generator)"),
                                        (unfiltered, "unfiltered (stage 1 only, max_passes=0)"))):
        ax = axes[:, col]
        for k, lab in ((0, "y"), (1, "x")):
            j = 1 - k
            ax[k].plot(res.t, res.zmp_reference[:, j], color="k", lw=1.1, label="reference ZMP")
            ax[k].plot(res.t, res.zmp_multibody[:, j], color="tab:blue", lw=0.9, ls="--",
                       label="multibody ZMP (plan)")
            ax[k].plot(res.t, res.cop[:, j], color="tab:red", lw=0.8, label="measured CoP")
            ax[k].set_ylabel(f"{lab} (m)")
        err = 1e3 * np.linalg.norm(res.cop - res.zmp_reference, axis=1)
        ax[2].plot(res.t, err, color="tab:red", lw=0.7)
        ax[2].set_yscale("symlog", linthresh=1.0)
        ax[2].set_ylim(0, 400)
        ax[2].set_ylabel("|CoP - ref| (mm)")
        ax[2].set_xlabel("t (s)")
        e = res.errors["reference"]
        fall = f"; FELL at {res.fall_time:.2f} s" if res.fell else ""
        ax[0].set_title(f"{label}\nCoP - reference: {1e3 * e['all']['rms']:.2f} mm RMS, "
                        f"{1e3 * e['away']['rms']:.2f} mm away from contact changes{fall}", fontsize=9)
        for a in ax:
            a.grid(alpha=0.3)
            if res.fell:
                a.axvline(res.fall_time, color="tab:red", ls=":", lw=1.2)
    axes[0, 0].legend(loc="lower left", fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def contact_figure(res, pattern, path) -> None:
    """Around the second touchdown of the filtered walk: per physics step, the contact points
    of each sole and the total CoP (no averaging) against the plan, with the 10 ms average."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tr = res.trace
    ph = list(pattern.phase)
    changes = [pattern.t[i] for i in range(1, len(ph)) if ph[i] != ph[i - 1]]
    tc = changes[1]  # the first touchdown (end of the first single support)
    sel = (tr["t"] > tc - 0.03) & (tr["t"] < tc + 0.17)
    t = tr["t"][sel]
    f = tr["force"][sel].sum(axis=1)
    m = tr["moment"][sel].sum(axis=1)
    cop_x = -m[:, 1] / np.where(f[:, 2] > 1.0, f[:, 2], np.nan)
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    sp = (pattern.t > tc - 0.03) & (pattern.t < tc + 0.17)
    axes[0].plot(t, 1e3 * cop_x, ".", ms=2.5, color="tab:red", label="CoP x per 0.5 ms physics step")
    axes[0].plot(pattern.t[sp], 1e3 * res.cop[sp, 0], "o-", ms=3, color="tab:orange", lw=1,
                 label="measured CoP (10 ms centred mean)")
    axes[0].plot(pattern.t[sp], 1e3 * pattern.zmp_multibody[sp, 0], "s--", ms=3, color="tab:blue", lw=1,
                 label="multibody ZMP (plan)")
    axes[0].set_ylabel("x (mm)")
    axes[0].legend(fontsize=7, loc="upper left")
    for k, lab in enumerate(("left", "right")):
        axes[1].step(t, tr["contacts"][sel, k] + 0.08 * k, where="post", lw=0.8, label=f"{lab} sole")
        axes[2].plot(t, tr["force"][sel, k, 2], lw=0.8, label=f"{lab} sole")
    axes[1].set_ylabel("contact points")
    axes[1].legend(fontsize=7)
    axes[2].set_ylabel("normal force (N)")
    axes[2].set_xlabel("t (s)")
    axes[2].legend(fontsize=7)
    for a in axes:
        a.grid(alpha=0.3)
        for c in changes:
            if t[0] <= c <= t[-1]:
                a.axvline(c, color="k", ls=":", lw=0.8)
    axes[0].set_title("filtered walk, ideal mode: a touchdown, double support, the next lift-off (dotted)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--section", choices=("tests", "walks", "all"), default="all")
    p.add_argument("--plots", help="directory for the test patterns' CoP figures")
    p.add_argument("--figures", help="directory for the walk figures (sim_*.png; docs/)")
    p.add_argument("--quick", action="store_true", help="only the sway (chosen settings) and the 4-step walk")
    args = p.parse_args(argv)
    sim, _ = _import_sim()
    if args.section in ("tests", "all"):
        test_patterns(args)
    if args.section in ("walks", "all"):
        walks(args, sim)
    return 0


if __name__ == "__main__":
    sys.exit(main())
