"""Scenarios and regeneration from Python: the bundled scenario files, `Generator.regenerate`
against the Rust core (the same numbers, bit for bit), the join with the old pattern, typed
errors for bad input, and the `gait generate` / `gait scenarios` commands.

The multibody ZMP error right after a connection is not asserted on here: it is the filter's
business (crates/gait-core/src/regen.rs, Limitations) and tested in the core."""
from __future__ import annotations

import csv
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gait

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = ["regular", "step_change", "sudden_stop"]
#: The turning scenarios of issue 14 (tests/test_turning.py).
TURNING = ["circle", "regen_turn", "side_step", "turn_in_place", "walk_and_turn"]
STOP_AT = gait.Connection.before_touchdown(6, 0.14)

#: Every per-sample array of a pattern, compared bit for bit.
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
    return gait.Generator(robot)


@pytest.fixture(scope="module")
def runs(generator) -> dict:
    return {name: gait.Scenario.load(name).run(generator) for name in BUNDLED}


@pytest.fixture(scope="module")
def regular(runs) -> gait.Pattern:
    return runs["regular"]["base"]


def _assert_same(a: gait.Pattern, b: gait.Pattern) -> None:
    assert len(a) == len(b)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert [(p.max_error, p.rms_error) for p in a.passes] == [(p.max_error, p.rms_error) for p in b.passes]
    assert [(f.side, f.position.tolist(), f.touchdown, f.liftoff) for f in a.footsteps] == [
        (f.side, f.position.tolist(), f.touchdown, f.liftoff) for f in b.footsteps
    ]
    assert a.connection == b.connection


# ------------------------------------------------------------------------------------------
# Bundled scenarios
# ------------------------------------------------------------------------------------------


def test_bundled_scenarios_load(robot) -> None:
    assert gait.Scenario.bundled() == sorted(BUNDLED + TURNING) == gait.bundled_scenarios()
    for name in BUNDLED:
        s = gait.Scenario.load(name)
        assert s.name == name and s.description
        assert s.path == gait.scenarios_dir() / f"{name}.toml"
        assert s.command == gait.WalkCommand.uniform(
            steps=14, step_length=0.15, step_width=0.19, apex_velocity=0.082
        )
        assert gait.load_scenario(name).name == name
    assert gait.Scenario.load("regular").regenerations == []
    [(label, at, command)] = gait.Scenario.load("sudden_stop").regenerations
    assert label == "sudden_stop" and at == STOP_AT
    assert (at.kind, at.step, at.seconds, at.time) == ("before_touchdown", 6, 0.14, None)
    assert command.first_swing == "right" and len(command) == 4
    first = command.steps[0]
    assert (first.length, first.apex_velocity, first.apex_offset) == (0.20, 0.0, -0.02)
    assert all(s.apex_velocity == -0.082 for s in command.steps[1:])
    [(label, at, command)] = gait.Scenario.load("step_change").regenerations
    assert label == "step_change" and at == STOP_AT and command.steps[0].length == 0.22
    assert "sudden_stop" in repr(gait.Scenario.load("sudden_stop"))


def test_a_path_loads_like_the_name(tmp_path) -> None:
    copy = tmp_path / "mine.toml"
    shutil.copy(gait.scenarios_dir() / "sudden_stop.toml", copy)
    for source in (copy, str(copy)):
        s = gait.Scenario.load(source)
        assert s.name == "sudden_stop" and s.path == copy
        assert s.regenerations == gait.Scenario.load("sudden_stop").regenerations
    text = copy.read_text()
    assert gait.Scenario.from_toml(text).path is None
    assert gait.Scenario.from_toml(text).regenerations == s.regenerations


def test_the_bundled_scenarios_run(runs, regular) -> None:
    assert list(runs["regular"]) == ["base"]
    assert list(runs["sudden_stop"]) == ["base", "sudden_stop"]
    assert list(runs["step_change"]) == ["base", "step_change"]
    assert regular.connection is None and regular.converged
    assert len(regular.footsteps) == 18  # two standing feet, 14 steps, capture and closing
    lipm = regular.com_lipm
    assert lipm.shape == (len(regular), 3) and not lipm.flags.writeable
    np.testing.assert_allclose(lipm[:, 2], gait.Robot.load("gaitbot").com_height)
    for name in ("sudden_stop", "step_change"):
        base, new = runs[name]["base"], runs[name][name]
        _assert_same(base, regular)  # the same base walk in every scenario
        cp = new.connection
        assert (cp.sample, cp.swing, cp.step, cp.support_footstep) == (1007, "right", 6, 7)
        assert cp.time == pytest.approx(base.footsteps[8].touchdown - 0.14, abs=base.dt / 2)
        assert f"regenerated from t = {cp.time:.2f} s" in repr(new)
    # Paper 6.2: the step in progress lengthened by 5 cm, then the robot backs out to a stop.
    stop = runs["sudden_stop"]["sudden_stop"]
    fs = stop.footsteps
    assert fs[8].position[0] == pytest.approx(fs[7].position[0] + 0.20)
    assert [f.position[0] for f in fs[9:12]] == pytest.approx([fs[8].position[0] - 0.15 * k for k in (1, 2, 3)])
    assert np.abs(stop.com_lipm[-1, :2] - (fs[-1].position[:2] + fs[-2].position[:2]) / 2).max() < 1e-9
    # Paper 6.3: the longer step lands further out (longer single support), nothing commanded.
    change = runs["step_change"]["step_change"]
    assert change.footsteps[8].position[0] == pytest.approx(change.footsteps[7].position[0] + 0.22)
    assert change.footsteps[8].position[1] < regular.footsteps[8].position[1] - 0.03


# ------------------------------------------------------------------------------------------
# Regeneration against the core and against the old pattern
# ------------------------------------------------------------------------------------------


def test_python_regenerate_equals_scenario_run(runs, generator) -> None:
    for name in ("sudden_stop", "step_change"):
        scenario = gait.Scenario.load(name)
        base = generator.generate(scenario.command)
        _assert_same(base, runs[name]["base"])
        [(label, at, command)] = scenario.regenerations
        assert generator.connection_point(base, at) == runs[name][label].connection
        _assert_same(generator.regenerate(base, at, command), runs[name][label])


def _scenario_example() -> Path | None:
    exe = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "examples" / "scenario"
    if shutil.which("cargo") is not None:  # (re)build it: cheap when it is up to date
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", "gait-core", "--example", "scenario"],
            cwd=ROOT, check=True,
        )
    return exe if exe.exists() else None


def test_sudden_stop_equals_the_rust_example(tmp_path, generator) -> None:
    exe = _scenario_example()
    if exe is None:
        pytest.skip("cargo is not available to build the Rust example")
    subprocess.run([str(exe), "sudden_stop", "--csv", str(tmp_path)], cwd=ROOT, check=True,
                   capture_output=True)
    scenario = gait.Scenario.load("sudden_stop")
    base = generator.generate(scenario.command)
    at = gait.Connection.before_touchdown(6, 0.14)
    back = gait.Step(length=-0.15, width=0.19, apex_velocity=-0.082)
    stop = gait.WalkCommand(
        [gait.Step(length=0.20, width=0.19, apex_velocity=0.0, apex_offset=-0.02), back, back, back]
    )
    for label, pattern in (("base", base), ("sudden_stop", generator.regenerate(base, at, stop))):
        with open(tmp_path / f"sudden_stop_{label}.csv") as f:
            rows = list(csv.reader(f))
        header, values = rows[0], np.array(rows[1:], dtype=float)  # Rust prints round-trip floats
        col = {name: values[:, i] for i, name in enumerate(header)}
        assert len(values) == len(pattern)

        def cols(*names: str) -> np.ndarray:
            return np.stack([col[n] for n in names], axis=1)

        np.testing.assert_array_equal(col["t"], pattern.t)
        np.testing.assert_array_equal(cols("com_x", "com_y", "com_z"), pattern.com)
        np.testing.assert_array_equal(cols("lipm_x", "lipm_y"), pattern.com_lipm[:, :2])
        np.testing.assert_array_equal(cols("left_x", "left_y", "left_z"), pattern.left_foot)
        np.testing.assert_array_equal(cols("right_x", "right_y", "right_z"), pattern.right_foot)
        np.testing.assert_array_equal(cols("zmp_ref_x", "zmp_ref_y"), pattern.zmp_reference)
        for k in range(len(pattern.passes)):
            np.testing.assert_array_equal(cols(f"zmp_p{k}_x", f"zmp_p{k}_y"), pattern.zmp_passes[k])


def test_regenerate_keeps_the_old_pattern_before_the_connection(regular, generator, runs) -> None:
    new = runs["sudden_stop"]["sudden_stop"]
    k = new.connection.sample
    for name in ARRAYS:
        old_a, new_a = getattr(regular, name), getattr(new, name)
        if name == "zmp_passes":
            old_a, new_a = old_a[:, :k], new_a[: len(old_a), :k]
        else:
            old_a, new_a = old_a[:k], new_a[:k]
        np.testing.assert_array_equal(new_a, old_a, err_msg=name)
    # The first regenerated sample starts from the old state there.
    for name in ("com_lipm", "left_foot", "right_foot", "waist", "waist_velocity"):
        np.testing.assert_allclose(getattr(new, name)[k], getattr(regular, name)[k], atol=1e-9, err_msg=name)
    kept = new.connection.support_footstep + 1
    assert [f.position.tolist() for f in new.footsteps[:kept]] == [f.position.tolist() for f in regular.footsteps[:kept]]


def test_regenerating_the_same_walk_reproduces_it(regular, generator) -> None:
    # The join's least-squares fix changes the first samples after a join on purpose; without
    # it the continuation is exact.
    exact = gait.Generator(generator.robot, **{**generator.config, "join_fix": False})
    regular = exact.generate(gait.WalkCommand.uniform(steps=14, step_length=0.15, step_width=0.19, apex_velocity=0.082))
    rest = gait.WalkCommand.uniform(steps=8, step_length=0.15, step_width=0.19, apex_velocity=0.082)
    again = exact.regenerate(regular, STOP_AT, rest)
    assert len(again) == len(regular)
    # Round-off (measured: 1.4e-12 m, the x drift of the restarted pendulum over 12 s).
    for name in ("com_lipm", "left_foot", "right_foot", "zmp_reference", "waist", "com", "zmp_multibody", "q"):
        np.testing.assert_allclose(getattr(again, name), getattr(regular, name), rtol=0, atol=1e-10, err_msg=name)
    # The regeneration's statistics are over its regenerated samples: the old pattern's
    # error over the same samples (its own largest error may lie before the connection,
    # without the join fix at the start's sample 1).
    k = again.connection.sample
    old = np.linalg.norm(regular.zmp_multibody[k:] - regular.zmp_reference[k:], axis=1).max()
    assert again.passes[-1].max_error == pytest.approx(old, rel=1e-9)


def test_connection_given_as_a_time(regular, generator) -> None:
    cp = generator.connection_point(regular, STOP_AT)
    assert generator.connection_point(regular, cp.time) == cp
    assert generator.connection_point(regular, gait.Connection.at(cp.time + 0.004)) == cp
    assert generator.connection_point(regular, np.float64(cp.time)) == cp
    assert gait.Connection.at(cp.time) == gait.Connection.at(cp.time)
    assert gait.Connection.at(1.0) != gait.Connection.before_touchdown(1, 1.0)
    assert repr(STOP_AT) == "Connection.before_touchdown(6, 0.14)"
    assert (gait.Connection.at(2.5).kind, gait.Connection.at(2.5).time) == ("at", 2.5)


# ------------------------------------------------------------------------------------------
# Bad input
# ------------------------------------------------------------------------------------------

MALFORMED = {
    "name = 'x'\n[walk\n": "TOML parse error",
    "name = 'x'\n[walk]\nstep_count = 3\n": "unknown field `step_count`",
    "name = 'x'\n[walk]\nsteps = 3\nlength = 0.15\n": "`steps` needs `length`, `width` and `apex_velocity`",
    "name = 'x'\n[walk]\n": "no steps",
    "[walk]\nsteps = 1\nlength = 0.1\nwidth = 0.19\napex_velocity = 0.1\n": "missing field `name`",
    (
        "name = 'x'\n[walk]\nsteps = 9\nlength = 0.1\nwidth = 0.19\napex_velocity = 0.1\n"
        "[[regenerate]]\nlabel = 'a'\nconnection = { at = 5.0 }\n"
        "walk = { steps = 1, length = 0.1, width = 0.19, apex_velocity = 0.1 }\n"
        "[[regenerate]]\nlabel = 'a'\nconnection = { at = 6.0 }\n"
        "walk = { steps = 1, length = 0.1, width = 0.19, apex_velocity = 0.1 }\n"
    ): "label 'a' is repeated",
    (
        "name = 'x'\n[walk]\nsteps = 9\nlength = 0.1\nwidth = 0.19\napex_velocity = 0.1\n"
        "[[regenerate]]\nlabel = 'a'\nconnection = { sometime = 5.0 }\n"
        "walk = { steps = 1, length = 0.1, width = 0.19, apex_velocity = 0.1 }\n"
    ): "unknown variant `sometime`",
}


def test_bad_scenarios(tmp_path) -> None:
    with pytest.raises(gait.ParameterError, match="unknown scenario 'nowhere'; bundled scenarios: circle, regen_turn, regular, "
                       "side_step, step_change, sudden_stop, turn_in_place, walk_and_turn"):
        gait.Scenario.load("nowhere")
    with pytest.raises(gait.ParameterError, match="unknown scenario"):
        gait.load_scenario("nowhere")
    with pytest.raises(gait.ParameterError, match="got int"):
        gait.Scenario.load(3)  # type: ignore[arg-type]
    with pytest.raises(gait.ParameterError, match="text must be a str"):
        gait.Scenario.from_toml(b"name = 'x'")  # type: ignore[arg-type]
    with pytest.raises(gait.ScenarioNotFoundError, match="absent.toml") as info:
        gait.Scenario.load(tmp_path / "absent.toml")
    assert isinstance(info.value, FileNotFoundError) and isinstance(info.value, gait.ScenarioError)
    for text, message in MALFORMED.items():
        with pytest.raises(gait.InvalidScenarioError, match=message) as info:
            gait.Scenario.from_toml(text)
        assert isinstance(info.value, ValueError) and isinstance(info.value, gait.GaitError)
        path = tmp_path / "bad.toml"
        path.write_text(text)
        with pytest.raises(gait.InvalidScenarioError, match=message):
            gait.Scenario.load(path)


def test_bad_regenerations(regular, generator, robot) -> None:
    rest = gait.WalkCommand.uniform(steps=3, step_length=0.15, step_width=0.19, apex_velocity=0.082)
    double = regular.footsteps[8].touchdown + 0.03  # both feet down just after a touchdown
    assert regular.phase[int(round(double / regular.dt))] == "double"
    cases = [
        (double, rest, gait.PlanError, r"at \d+\.\d+ s falls in a double support"),
        (0.0, rest, gait.PlanError, "double support"),
        (regular.t[-1] + 1.0, rest, gait.ParameterError, "lies after the pattern ends"),
        (-0.5, rest, gait.ParameterError, "lies before the pattern starts"),
        (math.nan, rest, gait.ParameterError, "at = nan is not finite"),
        (math.inf, rest, gait.ParameterError, "at = inf is not finite"),
        (gait.Connection.before_touchdown(40, 0.1), rest, gait.ParameterError, "step 40 does not exist"),
        (STOP_AT, gait.WalkCommand(rest.steps, first_swing="left"), gait.PlanError,
         "swings the Left foot first, but the Right foot is in the air"),
        (STOP_AT, gait.WalkCommand.uniform(steps=3, step_length=0.9, step_width=0.19, apex_velocity=0.082),
         gait.ParameterError, "length"),
        (STOP_AT, gait.WalkCommand.uniform(steps=3, step_length=0.25, step_width=0.19, apex_velocity=0.082),
         gait.PlanError, "from the connection state: step 0: the lateral CoM crosses the support foot"),
        (gait.Connection.before_touchdown(6, 0.01), rest, gait.PlanError,
         r"the swing foot has 0\.0\d+ s left until its new touchdown, less than the minimum"),
        (gait.Connection.before_touchdown(6, 0.06), gait.WalkCommand.uniform(steps=3, step_length=0.2, step_width=0.19, apex_velocity=0.082),
         gait.PlanError, "the swing foot would need .* m/s\\^2 to reach the new landing"),
        ("soon", rest, gait.ParameterError, "a time in seconds .* or a gait.Connection"),
        (True, rest, gait.ParameterError, "a time in seconds"),
        (STOP_AT, None, gait.ParameterError, "command must be a gait.WalkCommand"),
    ]
    for at, command, error, message in cases:
        with pytest.raises(error, match=message) as info:
            generator.regenerate(regular, at, command)
        assert str(info.value).startswith("Generator.regenerate: "), info.value
    for at, _, error, message in cases[:7]:  # the connection itself is bad
        with pytest.raises(error, match=message) as info:
            generator.connection_point(regular, at)
        assert str(info.value).startswith("Generator.connection_point: "), info.value
    with pytest.raises(gait.ParameterError, match="pattern must be a gait.Pattern"):
        generator.regenerate(None, STOP_AT, rest)  # type: ignore[arg-type]
    with pytest.raises(gait.ParameterError, match="does not match this generator"):
        gait.Generator(robot, dt=0.005).regenerate(regular, STOP_AT, rest)
    with pytest.raises(gait.ParameterError, match="t = nan is not finite"):
        gait.Connection.at(float("nan"))
    with pytest.raises(gait.ParameterError, match="step = -1 is negative"):
        gait.Connection.before_touchdown(-1, 0.1)
    with pytest.raises(gait.ParameterError, match="generator must be a gait.Generator"):
        gait.Scenario.load("regular").run(robot)  # type: ignore[arg-type]
    # The generator still works, and gives the same numbers.
    cp = generator.connection_point(regular, STOP_AT)
    assert (cp.sample, cp.swing) == (1007, "right")


def test_an_infeasible_scenario_names_itself(generator) -> None:
    late = (
        "name = 'late'\n[walk]\nsteps = 4\nlength = 0.15\nwidth = 0.19\napex_velocity = 0.082\n"
        "[[regenerate]]\nlabel = 'never'\nconnection = { at = 500.0 }\n"
        "walk = { steps = 1, length = 0.1, width = 0.19, apex_velocity = 0.1 }\n"
    )
    with pytest.raises(gait.ParameterError, match="Scenario.run 'late': the connection time 500 s lies after"):
        gait.Scenario.from_toml(late).run(generator)


# ------------------------------------------------------------------------------------------
# The gait command
# ------------------------------------------------------------------------------------------


def _gait(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "gait.cli", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


def test_gait_generate_sudden_stop(tmp_path) -> None:
    out = _gait("generate", "sudden_stop", "-o", "out/stop/sudden_stop.mcap", "--plot", "figs/stop.png",
                cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith("scenario sudden_stop: 2 pattern(s) in ")
    rows = {line.split()[0]: line.split() for line in lines[2:4]}
    assert rows["base"][1:3] == ["14", "18"]
    assert rows["sudden_stop"][1:3] == ["10", "14"]  # 6 steps walked, 4 commanded; +2 standing +2 closing
    assert "t = 10.07 s (step 6, right foot up)" in out.stdout
    assert "sudden_stop: multibody ZMP error per pass (regenerated samples)" in out.stdout
    mcap, png = tmp_path / "out" / "stop" / "sudden_stop.mcap", tmp_path / "figs" / "stop.png"
    assert mcap.read_bytes()[:8] == b"\x89MCAP0\r\n"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000


def test_gait_scenarios_lists_the_bundled_ones(tmp_path) -> None:
    out = _gait("scenarios", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert [line.split()[0] for line in lines] == sorted(BUNDLED + TURNING)
    assert "Sudden stop" in lines[sorted(BUNDLED + TURNING).index("sudden_stop")]


def test_gait_generate_errors(tmp_path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\n[walk\n")
    for args, message in (
        (("generate", "nowhere"), "ParameterError: Scenario.load: unknown scenario 'nowhere'"),
        (("generate", str(tmp_path / "absent.toml")), "ScenarioNotFoundError"),
        (("generate", str(bad)), "InvalidScenarioError"),
    ):
        out = _gait(*args, cwd=tmp_path)
        assert out.returncode == 2 and message in out.stderr, out.stderr
