"""Generating into a pattern made before (`out=`) and the pattern's arrays as numpy views of
its Rust memory: the same numbers as a fresh call, bit for bit; views that are read-only
snapshots (they keep their memory alive and never change); the errors for a pattern that
does not fit; and no growth of memory over repeated calls."""
from __future__ import annotations

import gc
import os
import threading
import tracemalloc

import numpy as np
import pytest

import gait

WALK = dict(steps=4, step_length=0.15, step_width=0.19, apex_velocity=0.082)
LONG = dict(steps=8, step_length=0.15, step_width=0.19, apex_velocity=0.082)
ARRAYS = [
    "t", "q", "v", "a", "com", "com_lipm", "waist", "waist_velocity", "waist_acceleration",
    "left_foot", "right_foot", "left_hand", "right_hand", "zmp_reference", "zmp_multibody",
    "zmp_passes", "phase",
]


@pytest.fixture(scope="module")
def robot() -> gait.Robot:
    return gait.Robot.load("gaitbot")


@pytest.fixture(scope="module")
def generator(robot) -> gait.Generator:
    # The real-time setting (2 passes, pass 0 not evaluated, pass 1 every 30 ms): fast, and
    # its NaN pass-0 statistics check that NaN compares as NaN, not as garbage.
    return gait.Generator(robot, max_passes=2, evaluate_unfiltered=False, intermediate_spacing=0.03)


def assert_identical(a: gait.Pattern, b: gait.Pattern) -> None:
    """Every array bit for bit (NaN where the other has NaN) and every other attribute."""
    assert len(a) == len(b)
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape and x.dtype == y.dtype, name
        if x.dtype.kind == "f":
            assert np.array_equal(x.view(np.uint64), y.view(np.uint64)), name
        else:
            assert np.array_equal(x, y), name
    assert [(f.side, f.position.tolist(), f.touchdown, f.liftoff) for f in a.footsteps] == [
        (f.side, f.position.tolist(), f.touchdown, f.liftoff) for f in b.footsteps
    ]
    stats_a = np.array([(s.max_error, s.rms_error) for s in a.passes])
    stats_b = np.array([(s.max_error, s.rms_error) for s in b.passes])
    assert np.array_equal(stats_a.view(np.uint64), stats_b.view(np.uint64))
    assert (a.converged, a.connection, a.dt) == (b.converged, b.connection, b.dt)


def data_address(array: np.ndarray) -> int:
    return int(array.__array_interface__["data"][0])


# ------------------------------------------------------------------------------------------
# out= gives what a fresh call gives
# ------------------------------------------------------------------------------------------


def test_generate_into_a_new_pattern_equals_a_fresh_call(generator) -> None:
    out = generator.new_pattern()
    assert len(out) == 0 and out.q.shape == (0, len(out.joint_names) + 7)
    command = gait.WalkCommand.uniform(**WALK)
    assert generator.generate(command, out=out) is out
    assert_identical(out, generator.generate(command))


def test_reusing_a_longer_pattern_leaves_nothing_of_it(generator) -> None:
    # A shorter walk into the buffers of a longer one: the arrays have the new length and
    # the new values; nothing of the old pattern shows past the end or in the statistics.
    out = generator.generate(gait.WalkCommand.uniform(**LONG))
    n_long = len(out)
    generator.generate(gait.WalkCommand.uniform(**WALK), out=out)
    fresh = generator.generate(gait.WalkCommand.uniform(**WALK))
    assert len(out) == len(fresh) < n_long
    assert_identical(out, fresh)


def test_regenerate_into_out_and_into_itself_equal_a_fresh_call(generator) -> None:
    scenario = gait.Scenario.load("sudden_stop")
    [(_, at, command)] = scenario.regenerations
    base = generator.generate(scenario.command)
    fresh = generator.regenerate(base, at, command)
    out = generator.new_pattern()
    assert generator.regenerate(base, at, command, out=out) is out
    assert_identical(out, fresh)
    # Into the pattern it reads: the call shares the old buffers, so the pattern gets fresh
    # ones, and the result is the same.
    again = generator.generate(scenario.command)
    assert generator.regenerate(again, at, command, out=again) is again
    assert_identical(again, fresh)


# ------------------------------------------------------------------------------------------
# Views
# ------------------------------------------------------------------------------------------


def test_arrays_are_read_only_views_made_once(generator) -> None:
    p = generator.generate(gait.WalkCommand.uniform(**WALK))
    for name in ARRAYS:
        array = getattr(p, name)
        assert getattr(p, name) is array, name
        assert not array.flags.writeable, name
        with pytest.raises(ValueError):
            array.flags.writeable = True
        with pytest.raises(ValueError):
            array[0] = array[0]
        assert not array.flags.owndata and array.base is not None, name
    # Zero copy: the same memory for every view of one array.
    assert np.shares_memory(p.q, p.q[5:, 7:])


def test_a_view_keeps_its_memory_after_the_pattern_and_generator_are_gone(robot) -> None:
    generator = gait.Generator(robot, max_passes=2, evaluate_unfiltered=False)
    p = generator.generate(gait.WalkCommand.uniform(**WALK))
    q, zmp_passes, com = p.q, p.zmp_passes, p.com[10:20]
    expected = (q.copy(), zmp_passes.copy(), com.copy())
    del generator, p
    gc.collect()
    # Other patterns allocated and freed meanwhile would reuse freed memory.
    other = gait.Generator(robot, max_passes=2, evaluate_unfiltered=False)
    for _ in range(3):
        other.generate(gait.WalkCommand.uniform(**LONG))
    for got, want in zip((q, zmp_passes, com), expected):
        assert np.array_equal(got, want, equal_nan=True)


def test_out_refills_in_place_when_no_view_is_held(generator) -> None:
    out = generator.new_pattern()
    command = gait.WalkCommand.uniform(**WALK)
    generator.generate(command, out=out)
    address = data_address(out.q)  # the view made here is held by the pattern only
    for _ in range(3):
        generator.generate(command, out=out)
        assert data_address(out.q) == address


def test_out_gives_fresh_buffers_when_a_view_is_held(generator) -> None:
    out = generator.generate(gait.WalkCommand.uniform(**LONG))
    held_q, held_row, held_phase = out.q, out.zmp_multibody[100], out.phase
    before = (held_q.copy(), held_row.copy(), held_phase.copy())
    generator.generate(gait.WalkCommand.uniform(**WALK), out=out)
    # The views held are snapshots of the old contents, unchanged ...
    for got, want in zip((held_q, held_row, held_phase), before):
        assert np.array_equal(got, want)
    # ... and the pattern shows the new walk in other memory.
    assert len(out) < len(held_q) and not np.shares_memory(out.q, held_q)
    assert_identical(out, generator.generate(gait.WalkCommand.uniform(**WALK)))


# ------------------------------------------------------------------------------------------
# Errors
# ------------------------------------------------------------------------------------------


def test_out_of_another_generator_is_a_parameter_error(robot, generator) -> None:
    command = gait.WalkCommand.uniform(**WALK)
    other = gait.Generator(robot, swing_height=0.06, max_passes=2, evaluate_unfiltered=False,
                           intermediate_spacing=0.03)
    with pytest.raises(gait.ParameterError, match=r"Generator.generate: out is a pattern of another generator"):
        generator.generate(command, out=other.new_pattern())
    scenario = gait.Scenario.load("sudden_stop")
    [(_, at, stop)] = scenario.regenerations
    base = generator.generate(scenario.command)
    with pytest.raises(gait.ParameterError, match=r"Generator.regenerate: out is a pattern of another generator"):
        generator.regenerate(base, at, stop, out=other.new_pattern())


def test_out_with_too_little_room_is_a_parameter_error(robot, generator) -> None:
    # The same robot and configuration but shorter buffers: the pattern could continue this
    # generator's patterns, but it cannot hold them.
    small = gait.Generator(robot, max_passes=2, evaluate_unfiltered=False,
                           intermediate_spacing=0.03, max_duration=20.0)
    with pytest.raises(gait.ParameterError, match=r"out has room for 2001 samples.*needs 4001.*max_duration = 40 s"):
        generator.generate(gait.WalkCommand.uniform(**WALK), out=small.new_pattern())
    # Larger buffers are fine.
    large = gait.Generator(robot, max_passes=2, evaluate_unfiltered=False,
                           intermediate_spacing=0.03, max_duration=60.0, max_steps=100)
    out = generator.generate(gait.WalkCommand.uniform(**WALK), out=large.new_pattern())
    assert_identical(out, generator.generate(gait.WalkCommand.uniform(**WALK)))


@pytest.mark.parametrize("bad", [3, "pattern", np.zeros(3), gait.WalkCommand.uniform(**WALK)])
def test_out_not_a_pattern_is_a_parameter_error(generator, bad) -> None:
    with pytest.raises(gait.ParameterError, match=r"Generator.generate: out must be a gait.Pattern"):
        generator.generate(gait.WalkCommand.uniform(**WALK), out=bad)


def test_a_failed_call_leaves_out_empty_not_stale(generator) -> None:
    out = generator.generate(gait.WalkCommand.uniform(**WALK))
    held = out.q
    too_long = gait.WalkCommand.uniform(**{**WALK, "steps": 70})  # more than max_steps = 64
    with pytest.raises(gait.ParameterError, match="max_steps"):
        generator.generate(too_long, out=out)
    # Reading it says so, rather than showing half-written buffers; the view held before is
    # the old pattern still.
    for read in (lambda: out.q, lambda: len(out), lambda: out.passes):
        with pytest.raises(gait.GaitError, match="failed, so it holds no pattern"):
            read()
    assert "failed" in repr(out) and held.shape[0] > 0
    with pytest.raises(gait.ParameterError, match="regenerate: pattern: the last call"):
        generator.regenerate(out, 1.0, gait.WalkCommand.uniform(**WALK))
    # A call that succeeds makes it a pattern again.
    generator.generate(gait.WalkCommand.uniform(**WALK), out=out)
    assert_identical(out, generator.generate(gait.WalkCommand.uniform(**WALK)))


def test_reading_a_pattern_while_another_thread_generates_into_it(generator) -> None:
    # The call releases the GIL; a reader in another thread meanwhile gets either the old
    # contents (before the call took the buffers), a GaitError saying the pattern is being
    # generated into, or the new contents: never half-written arrays.
    old_cmd, new_cmd = gait.WalkCommand.uniform(**LONG), gait.WalkCommand.uniform(**WALK)
    old_q = generator.generate(old_cmd).q.copy()
    new_q = generator.generate(new_cmd).q.copy()
    out = generator.generate(old_cmd)
    worker = threading.Thread(target=generator.generate, args=(new_cmd,), kwargs={"out": out})
    seen = set()
    worker.start()
    while worker.is_alive():
        try:
            q = out.q
        except gait.GaitError as e:
            assert "being generated into" in str(e)
            seen.add("busy")
            continue
        if np.array_equal(q, old_q):
            seen.add("old")
        else:
            assert np.array_equal(q, new_q)
            seen.add("new")
        del q
    worker.join()
    assert np.array_equal(out.q, new_q)
    assert seen <= {"old", "busy", "new"}


# ------------------------------------------------------------------------------------------
# Memory
# ------------------------------------------------------------------------------------------


def _rss_bytes() -> int:
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc (Linux)")
def test_repeated_out_calls_do_not_grow_memory(generator) -> None:
    command = gait.WalkCommand.uniform(**WALK)
    out = generator.new_pattern()
    generator.generate(command, out=out)  # warm-up: the pool's workspace, the views' types
    one_pattern = sum(getattr(out, n).nbytes for n in ARRAYS)  # about 1.4 MB here
    gc.collect()
    rss_before = _rss_bytes()
    tracemalloc.start()
    for _ in range(50):
        generator.generate(command, out=out)
        float(out.q[-1, 0] + out.zmp_multibody[-1, 0])  # read through the views, dropped
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    growth = _rss_bytes() - rss_before
    # Python-side allocations (numpy's are traced) stay at a few small objects per call: a
    # copy of the arrays would be `one_pattern` bytes each call. The process RSS (Rust
    # allocations included) grows by less than two patterns over 50 calls; a copy or a leak
    # per call would keep 50 of them.
    assert peak < 64 * 1024, peak
    assert growth < 2 * one_pattern, (growth, one_pattern)
