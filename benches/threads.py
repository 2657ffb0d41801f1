"""Two threads generating at once finish sooner than one after the other: the GIL is released
while a pattern is generated. Not a test (timings belong in benches); run it:

    python benches/threads.py [--steps 14] [--repeat 3]

Each thread has its own Generator (a generator runs one call at a time); the robot is shared.
"""
from __future__ import annotations

import argparse
import os
import threading
import time

import gait


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=14)
    parser.add_argument("--repeat", type=int, default=3, help="patterns per thread")
    args = parser.parse_args()
    robot = gait.Robot.load("gaitbot")
    command = gait.WalkCommand.uniform(
        steps=args.steps, step_length=0.15, step_width=0.19, apex_velocity=0.082
    )
    generators = [gait.Generator(robot), gait.Generator(robot)]
    for g in generators:  # warm up
        g.generate(command)

    def work(g: gait.Generator) -> None:
        for _ in range(args.repeat):
            g.generate(command)

    t0 = time.perf_counter()
    for g in generators:
        work(g)
    sequential = time.perf_counter() - t0

    threads = [threading.Thread(target=work, args=(g,)) for g in generators]
    t0 = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    parallel = time.perf_counter() - t0

    n = 2 * args.repeat
    print(f"{n} patterns of {args.steps} steps, {os.cpu_count()} CPUs")
    print(f"one after the other: {sequential:.3f} s ({1e3 * sequential / n:.1f} ms per pattern)")
    print(f"two threads at once: {parallel:.3f} s ({1e3 * parallel / n:.1f} ms per pattern)")
    print(f"speed-up: {sequential / parallel:.2f}x")


if __name__ == "__main__":
    main()
