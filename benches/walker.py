"""The online walker from Python against the same session from Rust, in one run (issue 15).

A seeded joystick session on gaitbot: a new velocity every 0.3 to 1.5 s (``vx`` in [-0.1,
0.2] m/s, ``yaw_rate`` in [-0.3, 0.3] rad/s) through ``Walker.set_command`` and
``Walker.advance(1)``, as ``benches/examples/bench_walker.rs`` does from Rust. "set" is a
command change until its first new sample is final; "advance" the mean cost of a sample
handed out (the numpy arrays of the sample built, the re-plan at each new single support
included). Prints one JSON line per side and the Python / Rust ratios.

    python benches/walker.py [--changes 200] [--passes 2] [--rust target/release/examples/bench_walker]

The Rust side runs the example binary (built with ``cargo build --release -p gait-benches
--example bench_walker``) pinned like this script if ``taskset`` is given to both.
"""
from __future__ import annotations

import argparse
import json
import random
import subprocess
import time
from pathlib import Path

import numpy as np

import gait

ROOT = Path(__file__).resolve().parent.parent


def python_session(changes: int, passes: int, seed: int) -> dict:
    generator = gait.Generator(
        gait.Robot.load("gaitbot"), max_passes=passes, evaluate_unfiltered=False,
        intermediate_spacing=0.03, max_duration=120.0, max_steps=160,
    )
    rng = random.Random(seed)
    start = gait.VelocityCommand(vx=0.1)
    walker = gait.Walker(generator, start)
    set_times: list[float] = []
    refused = 0
    advance_time, advanced = 0.0, 0
    next_change = 1.0
    dt = generator.dt
    while len(set_times) < changes:
        t = walker.cursor * dt
        if t > 100.0:
            walker, next_change = gait.Walker(generator, start), 1.0
            continue
        if t >= next_change:
            cmd = gait.VelocityCommand(vx=rng.uniform(-0.1, 0.2), yaw_rate=rng.uniform(-0.3, 0.3))
            t0 = time.perf_counter()
            try:
                walker.set_command(cmd)
                set_times.append(time.perf_counter() - t0)
            except gait.GaitError:
                refused += 1
            next_change = t + rng.uniform(0.3, 1.5)
        t0 = time.perf_counter()
        n = len(walker.advance(1)["t"])
        advance_time += time.perf_counter() - t0
        advanced += n
        if n == 0:
            walker, next_change = gait.Walker(generator, start), 1.0
    s = np.sort(set_times)
    return {
        "side": "python", "passes": passes, "changes": len(s), "refused": refused,
        "set_median_ms": round(1e3 * float(np.median(s)), 3),
        "set_p90_ms": round(1e3 * float(s[int(round(0.9 * (len(s) - 1)))]), 3),
        "set_worst_ms": round(1e3 * float(s[-1]), 3),
        "advance_per_sample_us": round(1e6 * advance_time / max(advanced, 1), 2),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--changes", type=int, default=200)
    ap.add_argument("--passes", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rust", default=str(ROOT / "target" / "release" / "examples" / "bench_walker"))
    args = ap.parse_args()
    py = python_session(args.changes, args.passes, args.seed)
    print(json.dumps(py))
    if not Path(args.rust).exists():
        print(f"(no Rust side: {args.rust} not built)")
        return
    out = subprocess.run(
        [args.rust, "--changes", str(args.changes), "--passes", str(args.passes), "--real-time"],
        check=True, capture_output=True, text=True,
    ).stdout.strip().splitlines()[-1]
    rust = json.loads(out)
    print(json.dumps({"side": "rust", **rust}))
    for key in ("set_median_ms", "set_worst_ms", "advance_per_sample_us"):
        print(f"{key}: python / rust = {py[key] / rust[key]:.2f}")


if __name__ == "__main__":
    main()
