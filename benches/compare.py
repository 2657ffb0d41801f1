#!/usr/bin/env python3
"""Times gait and its peers in the same run, on the same work: the regular walk of the paper
(14 steps of 0.15 m, width 0.19 m, apex velocity 0.082 m/s, 10 ms samples).

    python benches/compare.py [--reps 20] [--core 1] [--skip-build] [--python-only]

What runs:
- gait through Rust: `benches/examples/bench_generate.rs` (release build), which times the
  whole generator (stage 1 + 2 filter passes with the multibody ZMP in the loop) and its
  parts, and exports the stage-1 ZMP reference, the footsteps and the final (q, v, a); in
  the real-time setting (`--pass0 0 --intermediate-spacing 0.03`: pass 0 not evaluated, pass 1 on
  the multibody model every 30 ms; the ratios are to this row), without pass 0 but with
  pass 1 at every sample, and with pass 0 (the default, which also reports the unfiltered
  error).
- gait's regeneration in the real-time setting, whole and streamed (until the first 10
  samples after the join are final): `benches/examples/bench_regenerate.rs` (no peer
  regenerates).
- gait through Python: `gait.Generator`, if the installed `gait` package has it; and, in
  alternating rounds on the same CPU, `Generator.generate(command, out=pattern)` (buffers
  reused, arrays as views) against Rust's `generate_into` in the real-time setting, with
  the ratio (`--python-only` runs just that).
- a numpy/scipy preview controller (Kajita 2003: gains from scipy's solve_discrete_are, then
  the loop) on our stage-1 ZMP reference.
- Drake's `ZmpPlanner` on the same reference (optional: `pip install drake`).
- Pinocchio's multibody ZMP (`computeCentroidalMomentumTimeVariation`) on our final states,
  in C++ (`benches/pinocchio_zmp.cpp`, built here with g++ into a temporary directory against
  the `pin` wheel's headers and library, with Eigen and urdfdom's headers from the cmeel
  packages: `pip install 'gait[bench]'`) and from a Python loop, beside ours on the full
  model (every joint, as Pinocchio's) and on the reduced one (arms locked: what the filter
  evaluates).
- PlaCo's walk pattern generator on TALOS for our footsteps (`benches/placo_walk.py`, run
  by the Python of a venv of its own, since PlaCo pins its own pinocchio: `--placo-python`
  or `$GAIT_PLACO_PYTHON`; `python3 -m venv /tmp/pv && /tmp/pv/bin/pip install placo`).

Peers are optional: each one that is missing is skipped with a note. No peer runs a
multibody filter; the table says what each computes.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
BIN = TARGET / "release" / "examples" / "bench_generate"
REGEN_BIN = TARGET / "release" / "examples" / "bench_regenerate"
G = 9.81


def median_time(fn, reps: int) -> float:
    """Median wall time of `fn()` in seconds, after one warm-up call."""
    fn()
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


REAL_TIME_SPACING = 0.03  # s between pass 1's multibody evaluations in the real-time setting


def run_ours(robot: str, reps: int, core: int | None, export: Path, pass0: bool,
             spacing: float = 0.0) -> dict | None:
    cmd = [str(BIN), "--robot", robot, "--reps", str(reps), "--export", str(export)]
    cmd += ["--pass0", "1" if pass0 else "0", "--intermediate-spacing", str(spacing)]
    if core is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(core)] + cmd
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    result = json.loads(out.strip().splitlines()[-1])
    if "skipped" in result:
        print(f"note: {robot}: {result['skipped']}")
        return None
    return result


def load_reference(export: Path):
    data = np.loadtxt(export / "reference.csv", delimiter=",", skiprows=1)
    return data[:, 0], data[:, 1:3], data[:, 3:6], data[:, 6:8]


# --- numpy/scipy preview controller (Kajita 2003) -------------------------------------------
def kajita_gains(dt: float, zc: float, horizon: float, qe=1.0, r=1e-6):
    from scipy.linalg import solve_discrete_are

    a = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])
    b = np.array([[dt**3 / 6], [dt * dt / 2], [dt]])
    c = np.array([[1, 0, -zc / G]])
    aa = np.block([[np.eye(1), c @ a], [np.zeros((3, 1)), a]])
    bb = np.vstack([c @ b, b])
    qq = np.zeros((4, 4))
    qq[0, 0] = qe
    p = solve_discrete_are(aa, bb, qq, np.array([[r]]))
    s = r + (bb.T @ p @ bb).item()
    k = (bb.T @ p @ aa) / s
    gi, gx = k[0, 0], k[0, 1:]
    ac = aa - bb @ k
    n = int(round(horizon / dt))
    x = -ac.T @ p[:, [0]]
    gp = np.empty(n)
    gp[0] = -gi
    for j in range(1, n):
        gp[j] = (bb.T @ x).item() / s
        x = ac.T @ x
    return a, b[:, 0], c[0], gi, gx, gp


def kajita_track(ref: np.ndarray, gains) -> np.ndarray:
    """Kajita's preview servo over a whole reference (held at its end); returns the CoM."""
    a, b, c, gi, gx, gp = gains
    n, nl = len(ref), len(gp)
    padded = np.concatenate([ref, np.full(nl + 1, ref[-1])])
    x = np.array([ref[0], 0.0, 0.0])
    # Start at rest on the reference (the windowed law's integral offset, as ours).
    esum = -(gx[0] + gp.sum()) * ref[0] / gi
    com = np.empty(n)
    for k in range(n):
        com[k] = x[0]
        esum += c @ x - ref[k]
        u = -gi * esum - gx @ x - gp @ padded[k + 1 : k + 1 + nl]
        x = a @ x + b * u
    return com


def numpy_preview(t, zmp, zc, reps):
    dt = t[1] - t[0]

    def run():
        g = kajita_gains(dt, zc, 1.6)
        return kajita_track(zmp[:, 0], g), kajita_track(zmp[:, 1], g)

    seconds = median_time(run, reps)
    cx, cy = run()
    return seconds, (cx, cy)


# --- Drake ------------------------------------------------------------------------------------
def drake_zmp(t, zmp, zc, reps):
    from pydrake.planning import ZmpPlanner
    from pydrake.trajectories import PiecewisePolynomial

    def run():
        planner = ZmpPlanner()
        traj = PiecewisePolynomial.FirstOrderHold(t, zmp.T)
        x0 = np.array([zmp[0, 0], zmp[0, 1], 0.0, 0.0])
        planner.Plan(traj, x0, zc, G)  # Drake's default weights (Qy = I, R = 0.1 I)
        return np.array([planner.get_nominal_com(tk) for tk in t])

    seconds = median_time(run, reps)
    return seconds, run()


# --- Pinocchio --------------------------------------------------------------------------------
def pinocchio_zmp(urdf: Path, export: Path, reps: int):
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    q = np.loadtxt(export / "q.csv", delimiter=",")
    v = np.loadtxt(export / "v.csv", delimiter=",")
    a = np.loadtxt(export / "a.csv", delimiter=",")
    if q.shape[1] != model.nq:
        raise RuntimeError(f"nq {q.shape[1]} vs Pinocchio's {model.nq}")
    mass = sum(i.mass for i in model.inertias)

    def zmps():
        out = np.empty((len(q), 2))
        for k in range(len(q)):
            pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k])
            c = data.com[0]
            f = data.dhg.linear + np.array([0.0, 0.0, mass * G])
            n_o = data.dhg.angular + np.cross(c, f)
            out[k] = (-n_o[1] / f[2], n_o[0] / f[2])
        return out

    def bare():
        for k in range(len(q)):
            pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k])

    seconds = median_time(bare, max(3, reps // 4))
    return seconds / len(q), zmps(), pin.__version__


def cmeel_prefix(distribution: str) -> Path | None:
    """The ``cmeel.prefix`` directory an installed cmeel distribution (``pin``,
    ``cmeel-eigen``...) put its files under, found through its record."""
    from importlib import metadata

    try:
        dist = metadata.distribution(distribution)
    except metadata.PackageNotFoundError:
        return None
    for entry in dist.files or []:
        parts = entry.parts
        if parts and parts[0] == "cmeel.prefix":
            return Path(str(dist.locate_file("cmeel.prefix")))
    return None


CPP_DEFINES = [
    # The definitions the pin wheel's CMake targets export (cmeel.prefix/lib/cmake/pinocchio):
    # the headers must see the library's configuration.
    "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "PINOCCHIO_WITH_URDFDOM",
    "PINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3", "PINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0",
    "PINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0", "BOOST_MPL_LIMIT_LIST_SIZE=30",
    "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "BOOST_FUSION_INVOKE_MAX_ARITY=12",
]


def build_pinocchio_timer(build_dir: Path) -> Path:
    """Compiles benches/pinocchio_zmp.cpp with g++ (-O3, the default x86-64 target as our
    release build) against the pin wheel; returns the executable."""
    compiler = shutil.which("g++")
    if compiler is None:
        raise RuntimeError("g++ not found (apt-get install g++)")
    prefixes = {name: cmeel_prefix(name) for name in ("pin", "cmeel-eigen", "cmeel-urdfdom-headers")}
    missing = [name for name, prefix in prefixes.items() if prefix is None]
    if missing:
        raise RuntimeError(f"not installed: {', '.join(missing)} (pip install 'gait[bench]')")
    pin_prefix = prefixes["pin"]
    includes = [pin_prefix / "include", prefixes["cmeel-eigen"] / "include" / "eigen3",
                prefixes["cmeel-urdfdom-headers"] / "include" / "urdfdom_headers"]
    exe = build_dir / "pinocchio_zmp"
    cmd = [compiler, "-std=c++17", "-O3", "-DNDEBUG", *[f"-D{d}" for d in CPP_DEFINES],
           *[f"-I{i}" for i in includes], str(ROOT / "benches" / "pinocchio_zmp.cpp"), "-o", str(exe),
           f"-L{pin_prefix / 'lib'}", "-lpinocchio_parsers", "-lpinocchio_default",
           f"-Wl,-rpath,{pin_prefix / 'lib'}"]
    print("building the Pinocchio C++ timer (g++, about 40 s)...", flush=True)
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return exe


def pinocchio_cpp_zmp(exe: Path, urdf: Path, export: Path, reps: int, core: int | None):
    """Pinocchio's ZMP per state in C++ on the exported states: (median us, ZMPs)."""
    out_csv = export / "pinocchio_cpp_zmp.csv"
    cmd = [str(exe), str(urdf), *(str(export / f"{x}.csv") for x in "qva"), str(reps), str(out_csv)]
    if core is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(core)] + cmd
    result = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    return result["median_us"], np.loadtxt(out_csv, delimiter=",")


# --- Python gait ------------------------------------------------------------------------------
def python_gait(reps):
    import gait

    if not hasattr(gait, "Generator"):
        raise RuntimeError("the installed gait package has no Generator (py branch not merged)")
    robot = gait.Robot.load(str(ROOT / "models" / "gaitbot.toml"))
    gen = gait.Generator(robot, max_passes=2, evaluate_unfiltered=False,
                         intermediate_spacing=REAL_TIME_SPACING)
    command = gait.WalkCommand.uniform(steps=14, step_length=0.15, step_width=0.19, apex_velocity=0.082)
    return median_time(lambda: gen.generate(command), reps)


def python_against_rust(reps: int, core: int | None, export: Path, rounds: int = 5) -> dict:
    """The regular walk in the real-time setting (2 passes, no pass 0, pass 1 every 30 ms)
    on gaitbot: `Generator.generate(command, out=pattern)` in this process against Rust's
    `generate_into` (the `bench_generate` example, one workspace and one pattern), in
    alternating rounds on the same CPU; per round the median of `reps` calls. Returns the
    medians over the rounds (ms per call) and their ratio."""
    import gait

    if core is not None and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {core})
    robot = gait.Robot.load(str(ROOT / "models" / "gaitbot.toml"))
    gen = gait.Generator(robot, max_passes=2, evaluate_unfiltered=False,
                         intermediate_spacing=REAL_TIME_SPACING)
    command = gait.WalkCommand.uniform(steps=14, step_length=0.15, step_width=0.19,
                                       apex_velocity=0.082)
    out = gen.new_pattern()
    rust, into, fresh = [], [], []
    for _ in range(rounds):
        r = run_ours("gaitbot", reps, core, export, pass0=False, spacing=REAL_TIME_SPACING)
        rust.append(r["median_ms"])
        into.append(1e3 * median_time(lambda: gen.generate(command, out=out), reps))
        fresh.append(1e3 * median_time(lambda: gen.generate(command), reps))
    if core is not None and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, range(os.cpu_count() or 1))
    rust_ms, into_ms, fresh_ms = (statistics.median(x) for x in (rust, into, fresh))
    return {"samples": len(out), "rust_ms": rust_ms, "out_ms": into_ms, "fresh_ms": fresh_ms,
            "ratio": into_ms / rust_ms, "fresh_ratio": fresh_ms / rust_ms,
            "rounds": {"rust": rust, "out": into, "fresh": fresh}}


def print_python_against_rust(reps: int, core: int | None, export: Path) -> None:
    try:
        r = python_against_rust(reps, core, export)
    except Exception as e:  # noqa: BLE001
        print(f"note: Python against Rust: skipped ({type(e).__name__}: {e})")
        return
    print(f"Python against Rust, regular walk on gaitbot ({r['samples']} samples), real time "
          f"(2 passes, no pass 0, pass 1 every {1e3 * REAL_TIME_SPACING:.0f} ms); median of "
          f"{len(r['rounds']['rust'])} alternating rounds of {reps} calls each, ms per call:")
    print(f"  Rust generate_into (bench_generate)     {r['rust_ms']:8.3f}  1.00")
    print(f"  Python generate(command, out=pattern)   {r['out_ms']:8.3f}  {r['ratio']:.3f}")
    print(f"  Python generate(command) (fresh)        {r['fresh_ms']:8.3f}  {r['fresh_ratio']:.3f}")
    rounds = r["rounds"]
    print("  rounds (rust / out / fresh): " + "; ".join(
        f"{a:.2f} / {b:.2f} / {c:.2f}" for a, b, c in zip(rounds["rust"], rounds["out"], rounds["fresh"])))


def placo_walk(python: str, footsteps: Path, urdf: Path) -> dict:
    """PlaCo on TALOS for our footsteps, by `benches/placo_walk.py` in PlaCo's own venv."""
    cmd = [python, str(ROOT / "benches" / "placo_walk.py"), "--footsteps", str(footsteps),
           "--urdf", str(urdf), "--reps", "1"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    try:
        result = json.loads(out.stdout)
    except json.JSONDecodeError:
        raise RuntimeError(f"placo_walk.py printed no JSON: {out.stderr.strip()[-300:]}")
    if "error" in result:
        raise RuntimeError(result["error"])
    return result


def talos_urdf() -> Path | None:
    for p in sys.path:
        f = Path(p) / "cmeel.prefix/share/example-robot-data/robots/talos_data/robots/talos_reduced.urdf"
        if f.is_file():
            return f
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--core", type=int, default=1, help="CPU for taskset (-1: none)")
    ap.add_argument("--skip-build", action="store_true")
    ap.add_argument("--python-only", action="store_true",
                    help="only Python's generate(..., out=) against Rust's generate_into")
    ap.add_argument("--placo-python", default=os.environ.get("GAIT_PLACO_PYTHON"),
                    help="Python of a venv with placo (it pins its own pinocchio)")
    args = ap.parse_args()
    core = None if args.core < 0 else args.core
    if not args.skip_build:
        for example in ["bench_generate", "bench_regenerate"]:
            subprocess.run(
                ["cargo", "build", "--release", "-q", "-p", "gait-benches", "--example", example],
                cwd=ROOT,
                check=True,
            )
    print(f"load average before: {os.getloadavg()}")
    tmp = Path(tempfile.mkdtemp(prefix="gait-compare-"))
    if args.python_only:
        print_python_against_rust(args.reps, core, tmp / "python-rust")
        print(f"load average after: {os.getloadavg()}")
        shutil.rmtree(tmp, ignore_errors=True)
        return
    ours = {}
    every_sample = {}
    with_pass0 = {}
    for robot in ["gaitbot", "talos"]:
        r = run_ours(robot, args.reps, core, tmp / robot, pass0=False, spacing=REAL_TIME_SPACING)
        if r:
            ours[robot] = r
            every_sample[robot] = run_ours(robot, args.reps, core, tmp / (robot + "-every"), False)
            with_pass0[robot] = run_ours(robot, args.reps, core, tmp / (robot + "-pass0"), True)
    g = ours["gaitbot"]
    rows = []  # (name, seconds for the walk or per state, what)

    def per10(seconds, duration):
        return seconds * 1e3 * 10.0 / duration

    for name, r in ours.items():
        print(
            f"ours/{name}: {r['samples']} samples ({r['duration_s']} s), {r['median_ms']:.2f} ms "
            f"median ({r['per_10s_ms']:.2f} ms per 10 s), passes (max, rms mm) {r['passes_mm']}"
        )
        rows.append((f"gait (Rust) {name}, full pipeline, real time", r["per_10s_ms"],
                     g["per_10s_ms"], "stage 1 + IK + multibody ZMP, 2 filter passes "
                     f"(pass 1 evaluated every {1e3 * REAL_TIME_SPACING:.0f} ms), "
                     f"final max error {r['passes_mm'][-1][0]:.2f} mm"))
        e = every_sample[name]
        rows.append((f"gait (Rust) {name}, pass 1 at every sample", e["per_10s_ms"],
                     g["per_10s_ms"], f"the same, final max error {e['passes_mm'][-1][0]:.2f} mm"))
        w = with_pass0[name]
        rows.append((f"gait (Rust) {name}, full pipeline + pass 0", w["per_10s_ms"],
                     g["per_10s_ms"], "the same and the unfiltered pattern's multibody ZMP"))
    rows.append(("gait (Rust) stage 1 alone", per10(g["stage1_ms"] / 1e3, g["duration_s"]),
                 g["per_10s_ms"], "footsteps, LIPM CoM, feet, ZMP reference"))
    rows.append(("gait (Rust) cart-table preview pass (x, y)",
                 per10(g["preview_pass_ms"] / 1e3, g["duration_s"]), g["per_10s_ms"],
                 "the cart-table part only, gains precomputed"))
    rows.append(("paper (Kryczka et al.), WABIAN-2R", 30.0, g["per_10s_ms"],
                 "their full two-stage pipeline, 2.1 GHz i7"))

    t, zmp, com, mb = load_reference(tmp / "gaitbot")
    zc = float(np.mean(com[:, 2]))
    duration = g["duration_s"]
    notes = []
    try:
        s, (cx, cy) = numpy_preview(t, zmp, zc, max(3, args.reps // 4))
        rows.append(("numpy/scipy preview control", per10(s, duration), g["per_10s_ms"],
                     "Kajita gains (scipy DARE) + loop; cart-table only, no footsteps, no multibody"))
    except Exception as e:  # noqa: BLE001
        notes.append(f"numpy preview: skipped ({e})")
    try:
        s, _ = drake_zmp(t, zmp, zc, max(3, args.reps // 4))
        rows.append(("Drake ZmpPlanner", per10(s, duration), g["per_10s_ms"],
                     "LQR on the cart-table (2D LIPM) + CoM sampling; no footsteps, no multibody"))
    except Exception as e:  # noqa: BLE001
        notes.append(f"Drake ZmpPlanner: skipped ({type(e).__name__}: {e})")
    try:
        s = python_gait(max(3, args.reps // 4))
        rows.append(("gait (Python) gaitbot, full pipeline, real time", per10(s, duration),
                     g["per_10s_ms"], "the same as the Rust row, through the bindings"))
    except Exception as e:  # noqa: BLE001
        notes.append(f"gait through Python: skipped ({e})")
    placo_result = None
    if not args.placo_python:
        notes.append("PlaCo: skipped (no --placo-python / $GAIT_PLACO_PYTHON)")
    elif "talos" not in ours or talos_urdf() is None:
        notes.append("PlaCo: skipped (TALOS not found)")
    else:
        try:
            placo_result = placo_walk(args.placo_python, tmp / "talos-pass0" / "footsteps.csv",
                                      talos_urdf())
            t_ours = ours["talos"]["per_10s_ms"]
            rows.append((f"PlaCo {placo_result['placo_version']} walk plan, TALOS, whole walk",
                         placo_result["per_10s_ms"], g["per_10s_ms"],
                         "one QP over the whole walk (LIPM jerks, ZMP in the supports); "
                         "cost grows ~quadratically with the walk, so per 10 s is not linear"))
            w = placo_result.get("window")
            if w:
                rows.append((f"PlaCo walk plan, TALOS, {w['steps']}-step window",
                             w["plan_ms_median"] * 10.0 / w["duration_s"], g["per_10s_ms"],
                             "one replanning QP over a 4-step horizon, per 10 s of that horizon"))
            if placo_result.get("ik_ms") is not None:
                rows.append(("PlaCo kinematics (WalkTasks + QP IK), TALOS",
                             placo_result["ik_ms"] * 10.0 / placo_result["duration_s"],
                             g["per_10s_ms"],
                             f"one IK QP per sample ({placo_result['ik_us_per_sample']:.1f} us), "
                             f"vs ours {t_ours:.2f} ms per 10 s for IK + multibody filter"))
        except Exception as e:  # noqa: BLE001
            notes.append(f"PlaCo: skipped ({type(e).__name__}: {e})")

    print()
    print(f"{'what':52s} {'ms / 10 s':>10s} {'x ours':>8s}  computes")
    for name, ms, ref, what in rows:
        print(f"{name:52s} {ms:10.3f} {ms / ref:8.2f}  {what}")

    print()
    try:
        cpp_timer = build_pinocchio_timer(tmp)
    except Exception as e:  # noqa: BLE001
        cpp_timer = None
        notes.append(f"Pinocchio C++: skipped ({type(e).__name__}: {str(e)[-300:]})")
    print(f"{'multibody ZMP per state (the same final states)':58s} {'us':>8s} {'x ours full':>11s}")
    for name, urdf in [("gaitbot", ROOT / "models" / "gaitbot.urdf"), ("talos", talos_urdf())]:
        if name not in ours or urdf is None:
            continue
        r = ours[name]
        full = r["zmp_full_us"]
        _, _, _, mb = load_reference(tmp / name)
        print(f"{'ours (Rust), full model, ' + name:58s} {full:8.3f} {1.0:11.2f}")
        if cpp_timer is not None:
            try:
                us, zc = pinocchio_cpp_zmp(cpp_timer, urdf, tmp / name, args.reps, core)
                print(f"{'Pinocchio (C++), full model, ' + name:58s} {us:8.3f} {us / full:11.2f}"
                      f"  (max |ZMP diff| {np.abs(zc - mb).max() * 1e3:.1e} mm)")
            except Exception as e:  # noqa: BLE001
                notes.append(f"Pinocchio C++ on {name}: skipped ({type(e).__name__}: {e})")
        try:
            per_state, zp, version = pinocchio_zmp(urdf, tmp / name, args.reps)
            print(f"{'Pinocchio ' + version + ' from a Python loop, full model, ' + name:58s} "
                  f"{per_state * 1e6:8.3f} {per_state * 1e6 / full:11.2f}")
        except Exception as e:  # noqa: BLE001
            notes.append(f"Pinocchio from Python on {name}: skipped ({type(e).__name__}: {e})")
        print(f"{'ours (Rust), reduced model (arms locked, as in the filter), ' + name:58s} "
              f"{r['zmp_reduced_us']:8.3f} {r['zmp_reduced_us'] / full:11.2f}")
    print()
    try:
        for passes, stream in [(2, 0), (2, 10), (3, 10)]:
            cmd = [str(REGEN_BIN), "--points", "1000", "--passes", str(passes),
                   "--intermediate-spacing", str(REAL_TIME_SPACING), "--stream", str(stream)]
            if core is not None and shutil.which("taskset"):
                cmd = ["taskset", "-c", str(core)] + cmd
            regen = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
            st, rnd = regen["sudden_stop"], regen["random"]
            what = "whole" if stream == 0 else f"streamed, until its first {stream} samples are final"
            print(f"regeneration, {what} (gaitbot, real time: {passes} passes, no pass 0, pass 1 "
                  f"every {1e3 * REAL_TIME_SPACING:.0f} ms; no peer regenerates)")
            print(f"  sudden_stop point: {st['samples']} regenerated samples, {st['median_ms']:.3f} ms median, "
                  f"max ZMP error {st['max_error_mm']:.2f} mm"
                  + (f", then {st['rest_us_per_sample']:.2f} us per further sample" if stream else ""))
            print(f"  {rnd['points']} random points: median {rnd['median_ms']:.3f} ms, p99 {rnd['p99_ms']:.3f} ms, "
                  f"worst {rnd['worst_ms']:.3f} ms ({rnd['worst_over_median']:.2f} x median), "
                  f"{rnd['samples_min']} to {rnd['samples_max']} samples")
    except Exception as e:  # noqa: BLE001
        notes.append(f"regeneration: skipped ({type(e).__name__}: {e})")
    print()
    print_python_against_rust(args.reps, core, tmp / "python-rust")
    print()
    for n in notes:
        print("note:", n)
    print(f"load average after: {os.getloadavg()}")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
