"""Property-based tests (hypothesis, derandomized) on the Python API and the ``gait`` command.

Random robot options, commands, generator options, connection points, file paths and
command lines. Every outcome must be one of two classes:

* a ``gait.GaitError`` whose message names the keyword (or file) that was changed, so the
  user can act on it; infeasible plans (PlanError, IkError) name the step instead;
* a valid result: every array finite (pass 0's statistics may be NaN when it is not
  evaluated, as documented), physically sane (the bounds below, each with its reason).

Never another exception type, a Rust panic (``pyo3_runtime.PanicException``, a
BaseException), a crash or a hang. Outcomes are counted per test; ``GAIT_FUZZ_REPORT=path``
writes the counts as JSON (the counts of the last run are in the report of the session that
wrote this file).

Inputs are drawn around a valid baseline: one to three keywords changed at a time (so the
message can be checked for the keyword), from valid ranges, their edges and hostile values
(NaN, infinities, zero, negative, huge, wrong types).
"""
from __future__ import annotations

import contextlib
import io
import json
import math
import os
import subprocess
import sys
import tomllib
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Tuple

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import gait
from gait import cli

ROOT = Path(__file__).resolve().parents[1]
GAITBOT_URDF = ROOT / "models" / "gaitbot.urdf"
GAITBOT = tomllib.loads((ROOT / "models" / "gaitbot.toml").read_text())

OUTCOMES: Dict[str, Counter] = defaultdict(Counter)
#: GAIT_FUZZ_COLLECT=1: record the failures (input, message) and print them at the end instead
#: of failing at the first (to survey the findings; the suite runs without it).
COLLECT = bool(os.environ.get("GAIT_FUZZ_COLLECT"))
FINDINGS: Dict[str, Dict[str, str]] = defaultdict(dict)


def finding(test: str, key: str, text: str) -> None:
    if COLLECT:
        FINDINGS[test].setdefault(key, text)
    else:
        pytest.fail(f"{test}: {text}")


#: Robot.from_urdf's keywords and the description TOML elements its messages name.
TOML_NAMES = {
    "left_sole": "feet.left_sole", "right_sole": "feet.right_sole", "sole_length": "feet.sole_length",
    "sole_width": "feet.sole_width", "left_leg": "legs.left", "right_leg": "legs.right",
    "left_arm": "arms.left", "right_arm": "arms.right", "left_hand": "hands.left",
    "right_hand": "hands.right", "foot_separation": "nominal.foot_separation",
    "com_height": "nominal.com_height", "nominal_joints": "nominal.joints",
    "max_stride": "limits.max_stride", "min_step_width": "limits.min_step_width",
    "max_step_width": "limits.max_step_width",
}


def names(message: str, keyword: str) -> bool:
    """Whether ``message`` names ``keyword`` (as written, or with spaces for underscores)."""
    return keyword in message or keyword.replace("_", " ") in message

FUZZ = settings(
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                           HealthCheck.data_too_large, HealthCheck.filter_too_much],
)


@pytest.fixture(scope="module", autouse=True)
def report() -> Iterator[None]:
    yield
    path = os.environ.get("GAIT_FUZZ_REPORT")
    summary = {name: dict(counts) for name, counts in OUTCOMES.items()}
    if path:
        Path(path).write_text(json.dumps(summary, indent=1, sort_keys=True))
    print("\nfuzz outcomes:", json.dumps(summary, sort_keys=True))
    if COLLECT:
        print("findings:", json.dumps(FINDINGS, indent=1, sort_keys=True))


def outcome(test: str, cls: str) -> None:
    OUTCOMES[test][cls] += 1


def classify(test: str, call: Callable[[], Any], keywords: List[str]) -> Tuple[Optional[Any], Optional[BaseException]]:
    """Runs ``call``; a GaitError must name one of ``keywords`` (ParameterError, model and
    scenario errors) or be an infeasible plan; any other exception fails the test."""
    try:
        result = call()
    except gait.GaitError as exc:
        message = str(exc)
        assert message.strip(), f"{type(exc).__name__} without a message"
        if not isinstance(exc, (gait.PlanError, gait.ConvergenceError)) and not any(
                names(message, k) for k in keywords):
            finding(test, f"{type(exc).__name__}: {message[:60]}",
                    f"{type(exc).__name__} without the keyword {keywords}: {message}")
        outcome(test, f"{type(exc).__name__}")
        return None, exc
    except BaseException as exc:  # a panic, TypeError, OSError...: a finding
        if isinstance(exc, (KeyboardInterrupt, SystemExit)):
            raise
        finding(test, f"{type(exc).__name__}: {str(exc)[:60]}",
                f"{type(exc).__module__}.{type(exc).__name__}: {exc} (keywords {keywords})")
        outcome(test, f"FINDING {type(exc).__name__}")
        return None, exc
    return result, None


# ---- what a valid pattern must satisfy ----


def check_pattern(pattern: gait.Pattern, robot: gait.Robot, config: Dict[str, Any],
                  sole_ceiling: Optional[float] = None) -> None:
    """``sole_ceiling``: the highest a sole may go (m), by default the swing height."""
    n = len(pattern)
    dt = config["dt"]
    assert n >= 2
    t = pattern.t
    # Sampling: uniform at dt (1e-9 s: round-off of k * dt over 1e5 samples).
    np.testing.assert_allclose(np.diff(t), dt, rtol=0, atol=1e-9)
    arrays = {name: getattr(pattern, name) for name in (
        "q", "v", "a", "com", "com_lipm", "waist", "left_foot", "right_foot",
        "zmp_reference", "zmp_multibody")}
    for name, arr in arrays.items():
        assert arr.shape[0] == n, name
        assert np.all(np.isfinite(arr)), f"pattern.{name} is not finite"
    assert pattern.q.shape[1] == robot.nq and pattern.v.shape[1] == robot.nv
    # Unit base quaternions (1e-9: normalised in double precision).
    np.testing.assert_allclose(np.linalg.norm(pattern.q[:, 3:7], axis=1), 1.0, atol=1e-9)
    # Soles: never below the floor, never above the swing height (1 mm of margin: the swing
    # trajectory's apex is the swing height itself).
    ceiling = config["swing_height"] if sole_ceiling is None else sole_ceiling
    for foot in (pattern.left_foot, pattern.right_foot):
        assert foot[:, 2].min() >= -1e-9
        assert foot[:, 2].max() <= ceiling + 1e-3
    # The LIPM CoM stays at the robot's CoM height (the model's plane, eq. (1)).
    np.testing.assert_allclose(pattern.com_lipm[:, 2], robot.com_height, atol=1e-9)
    # The reference ZMP stays within the footprints' extent (the planner puts it under a
    # sole or between the two in double support), 1e-6 m of round-off.
    length, width = robot.sole_size
    xs = np.array([f.position[0] for f in pattern.footsteps])
    ys = np.array([f.position[1] for f in pattern.footsteps])
    half = 0.5 * math.hypot(length, width) + 1e-6
    zr = pattern.zmp_reference
    assert zr[:, 0].min() >= xs.min() - half and zr[:, 0].max() <= xs.max() + half
    assert zr[:, 1].min() >= ys.min() - half and zr[:, 1].max() <= ys.max() + half
    passes = pattern.passes
    best = pattern.returned_pass
    # All passes run, or stopped converged, or after two passes not better than the best.
    assert (len(passes) == config["max_passes"] + 1 or (len(passes) >= 1 and pattern.converged)
            or len(passes) - 1 >= best + 2)
    for k, p in enumerate(passes):
        if k == 0 and not config["evaluate_unfiltered"] and config["max_passes"] > 0:
            assert math.isnan(p.max_error)  # documented: pass 0 not computed
            continue
        if k > best and math.isinf(p.max_error):
            continue  # documented: a pass that failed at a sample, the best earlier returned
        assert math.isfinite(p.max_error) and math.isfinite(p.rms_error)
        assert 0.0 <= p.rms_error <= p.max_error + 1e-15
    if pattern.converged:
        assert passes[best].max_error <= config["tolerance"]


# ---- strategies ----

hostile_float = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e-300, 1e300, -1e300, 1e6]),
    st.floats(allow_nan=True, allow_infinity=True),
)
wrong_type = st.sampled_from(["0.1", None, [0.1], {"x": 1}, b"1", object()])


def around(low: float, high: float) -> st.SearchStrategy[Any]:
    """Mostly valid values of [low, high], sometimes its edges or beyond, sometimes hostile."""
    return st.one_of(
        st.floats(low, high),
        st.floats(low, high),
        st.sampled_from([low, high]),
        st.floats(-10 * abs(high) - 1, 10 * abs(high) + 1),
        hostile_float,
        wrong_type,
    )


# ---- generator options ----

GENERATOR_OPTIONS: Dict[str, st.SearchStrategy[Any]] = {
    "dt": around(0.005, 0.05),
    "swing_height": around(0.0, 0.1),
    "double_support": around(0.0, 0.3),
    "zmp_filter_window": around(0.0, 0.3),
    "rest_time": around(0.2, 3.0),
    "preview_horizon": around(0.2, 2.5),
    "qe": around(0.0, 10.0),
    "qx": around(0.0, 10.0),
    "r": around(1e-9, 1e-3),
    "tolerance": around(1e-5, 1e-2),
    "max_passes": st.one_of(st.integers(-2, 3), st.sampled_from([100, 101, 2**31, -(2**63)]),
                            hostile_float, wrong_type),
    "max_duration": around(1.0, 60.0),
    "max_steps": st.one_of(st.integers(-1, 80), st.sampled_from([2**40]), wrong_type),
    "strict": st.one_of(st.booleans(), wrong_type, st.integers(-1, 2)),
    "join_fix": st.one_of(st.booleans(), wrong_type),
    "evaluate_unfiltered": st.one_of(st.booleans(), wrong_type),
    "intermediate_spacing": around(0.0, 0.1),
    "correction_r": around(1e-10, 1e-4),
}
SHORT_WALK = gait.WalkCommand.uniform(steps=2, step_length=0.12, step_width=0.19, apex_velocity=0.08)


@pytest.fixture(scope="module")
def robot() -> gait.Robot:
    return gait.Robot.load("gaitbot")


@settings(FUZZ, max_examples=700)
@given(options=st.dictionaries(st.sampled_from(sorted(GENERATOR_OPTIONS)), st.none(), min_size=1, max_size=3)
       .flatmap(lambda keys: st.fixed_dictionaries({k: GENERATOR_OPTIONS[k] for k in keys})))
def test_generator_options(robot: gait.Robot, options: Dict[str, Any]) -> None:
    options = dict(options)
    # Valid results are generated only where it stays cheap: at most 2 passes, dt >= 5 ms.
    options.setdefault("max_passes", 1)
    generator, _ = classify("generator_options", lambda: gait.Generator(robot, **options),
                            list(options))
    if generator is None:
        return
    config = generator.config
    if not (isinstance(config["max_passes"], int) and config["max_passes"] <= 2 and config["dt"] >= 0.005
            and config["preview_horizon"] <= 3.0):
        outcome("generator_options", "constructed (not run: too costly)")
        return
    pattern, _ = classify("generator_options.generate", lambda: generator.generate(SHORT_WALK),
                          list(options) + ["max_duration", "samples", "steps"])
    if pattern is not None:
        check_pattern(pattern, robot, config)
        outcome("generator_options.generate", "valid pattern")


# ---- robot options ----

ROBOT_BASE: Dict[str, Any] = dict(
    name="fuzzbot",
    base_link=GAITBOT["base_link"],
    left_sole=GAITBOT["feet"]["left_sole"],
    right_sole=GAITBOT["feet"]["right_sole"],
    sole_length=GAITBOT["feet"]["sole_length"],
    sole_width=GAITBOT["feet"]["sole_width"],
    left_leg=GAITBOT["legs"]["left"],
    right_leg=GAITBOT["legs"]["right"],
    left_arm=GAITBOT["arms"]["left"],
    right_arm=GAITBOT["arms"]["right"],
    left_hand=GAITBOT["hands"]["left"],
    right_hand=GAITBOT["hands"]["right"],
    foot_separation=GAITBOT["nominal"]["foot_separation"],
    com_height=GAITBOT["nominal"]["com_height"],
    nominal_joints=GAITBOT["nominal"]["joints"],
    max_stride=GAITBOT["limits"]["max_stride"],
    min_step_width=GAITBOT["limits"]["min_step_width"],
    max_step_width=GAITBOT["limits"]["max_step_width"],
)
LINKS = ["waist", "l_sole", "r_sole", "l_foot", "r_foot", "l_hand", "r_hand", "chest", "head",
         "l_shank", "nowhere", "", "l_sole ", "WAIST"]
JOINTS = GAITBOT["legs"]["left"] + GAITBOT["legs"]["right"] + GAITBOT["arms"]["left"] + ["trunk_yaw", "nope", ""]


def joint_lists(base: List[str]) -> st.SearchStrategy[Any]:
    return st.one_of(
        st.permutations(base),
        st.lists(st.sampled_from(JOINTS), max_size=8),
        st.just(base[:-1]),
        st.just(base + base[:1]),
        wrong_type,
    )


ROBOT_OPTIONS: Dict[str, st.SearchStrategy[Any]] = {
    "base_link": st.one_of(st.sampled_from(LINKS), wrong_type),
    "left_sole": st.one_of(st.sampled_from(LINKS), wrong_type),
    "right_sole": st.one_of(st.sampled_from(LINKS), wrong_type),
    "left_hand": st.one_of(st.sampled_from(LINKS), wrong_type),
    "right_hand": st.one_of(st.sampled_from(LINKS), wrong_type),
    "sole_length": around(0.05, 0.4),
    "sole_width": around(0.03, 0.25),
    "foot_separation": around(0.12, 0.3),
    "com_height": around(0.4, 1.0),
    "max_stride": around(0.1, 0.6),
    "min_step_width": around(0.1, 0.25),
    "max_step_width": around(0.2, 0.45),
    "left_leg": joint_lists(GAITBOT["legs"]["left"]),
    "right_leg": joint_lists(GAITBOT["legs"]["right"]),
    "left_arm": joint_lists(GAITBOT["arms"]["left"]),
    "nominal_joints": st.one_of(
        st.dictionaries(st.sampled_from(JOINTS), around(-1.0, 1.0), max_size=4),
        wrong_type,
    ),
}
ROBOT_COMMAND = gait.WalkCommand.uniform(steps=2, step_length=0.1, step_width=0.19, apex_velocity=0.08)


@pytest.fixture(scope="module")
def pass0_config() -> Dict[str, Any]:
    return {"max_passes": 0}


@settings(FUZZ, max_examples=500)
@given(options=st.dictionaries(st.sampled_from(sorted(ROBOT_OPTIONS)), st.none(), min_size=1, max_size=2)
       .flatmap(lambda keys: st.fixed_dictionaries({k: ROBOT_OPTIONS[k] for k in keys})))
def test_robot_options(options: Dict[str, Any]) -> None:
    kwargs = {**ROBOT_BASE, **options}
    # The keyword, its description TOML element, or the value given (a frame name).
    keywords = list(options) + [TOML_NAMES[k] for k in options if k in TOML_NAMES] + [
        f"'{v}'" for v in options.values() if isinstance(v, str) and v]
    keywords += ["hands", "left_hand", "right_hand"] * any("hand" in k for k in options)
    robot, _ = classify("robot_options", lambda: gait.Robot.from_urdf(GAITBOT_URDF, **kwargs), keywords)
    if robot is None:
        return
    assert math.isfinite(robot.mass) and robot.mass > 0
    generator, _ = classify("robot_options.generator", lambda: gait.Generator(robot, max_passes=0),
                            list(options))
    if generator is None:
        return
    pattern, _ = classify("robot_options.generate", lambda: generator.generate(ROBOT_COMMAND),
                          list(options) + ["step", "length", "width"])
    if pattern is not None:
        check_pattern(pattern, robot, generator.config)
        outcome("robot_options.generate", "valid pattern")


# ---- commands ----


@st.composite
def commands(draw: Any) -> Tuple[gait.WalkCommand, List[str]]:
    steps = []
    changed: List[str] = []
    for _ in range(draw(st.integers(1, 6))):
        fields: Dict[str, Any] = dict(length=0.12, width=0.19, apex_velocity=0.08)
        for key in draw(st.lists(st.sampled_from(["length", "width", "apex_velocity", "apex_offset",
                                                  "lateral_target"]), max_size=2, unique=True)):
            value = draw({
                "length": st.one_of(st.floats(-0.1, 0.6), hostile_float),
                "width": st.one_of(st.floats(-0.4, 0.6), hostile_float),
                "apex_velocity": st.one_of(st.floats(-0.3, 0.5), hostile_float),
                "apex_offset": st.one_of(st.floats(-0.1, 0.1), hostile_float),
                "lateral_target": st.one_of(st.floats(-0.3, 0.3), hostile_float),
            }[key])
            fields[key] = value
            changed.append(key)
        step, _ = classify("commands.step", lambda: gait.Step(**fields), list(fields))
        if step is not None:
            steps.append(step)
    return gait.WalkCommand(steps, first_swing=draw(st.sampled_from(["left", "right"]))), changed


@pytest.fixture(scope="module")
def fast_generator(robot: gait.Robot) -> gait.Generator:
    return gait.Generator(robot, max_passes=1, max_duration=20.0)


@settings(FUZZ, max_examples=600)
@given(drawn=commands())
def test_commands(robot: gait.Robot, fast_generator: gait.Generator,
                  drawn: Tuple[gait.WalkCommand, List[str]]) -> None:
    command, changed = drawn
    pattern, _ = classify("commands", lambda: fast_generator.generate(command),
                          changed + ["step", "steps", "samples", "max_duration"])
    if pattern is not None:
        check_pattern(pattern, robot, fast_generator.config)
        outcome("commands", "valid pattern")


# ---- connection points and regenerations ----


@pytest.fixture(scope="module")
def walk(fast_generator: gait.Generator) -> gait.Pattern:
    return fast_generator.generate(
        gait.WalkCommand.uniform(steps=6, step_length=0.15, step_width=0.19, apex_velocity=0.082))


connections = st.one_of(
    st.floats(-1.0, 12.0),
    st.floats(1.7, 9.0),  # the walking part of the 6-step walk (1.6 s of standing first)
    hostile_float,
    st.builds(lambda s, x: ("before_touchdown", s, x),
              st.one_of(st.integers(-2, 10), st.sampled_from([2**40])),
              st.one_of(st.floats(-0.1, 0.8), hostile_float)),
)


@settings(FUZZ, max_examples=400)
@given(at=connections, steps=st.integers(0, 4), length=st.floats(0.0, 0.3),
       swing=st.sampled_from(["same", "same", "same", "other"]))
def test_connection_points(robot: gait.Robot, fast_generator: gait.Generator, walk: gait.Pattern,
                           at: Any, steps: int, length: float, swing: str) -> None:
    if isinstance(at, tuple):
        connection, _ = classify("connections.make",
                                 lambda: gait.Connection.before_touchdown(at[1], at[2]), ["step", "seconds"])
        keywords = ["step", "seconds", "touchdown"]
    else:
        connection, _ = classify("connections.make", lambda: gait.Connection.at(at), ["at", "time", "t "])
        keywords = ["at", "time", "t ", "t="]
    if connection is None:
        return
    point, _ = classify("connections.point", lambda: fast_generator.connection_point(walk, connection),
                        keywords + ["connection", "swing", "sample"])
    if point is None:
        return
    assert 0 <= point.sample < len(walk) and math.isfinite(point.time)
    first = point.swing if swing == "same" else ("left" if point.swing == "right" else "right")
    command = gait.WalkCommand.uniform(steps=steps, step_length=length, step_width=0.19,
                                       apex_velocity=0.08, first_swing=first) if steps else gait.WalkCommand([])
    joined, _ = classify("connections.regenerate", lambda: fast_generator.regenerate(walk, connection, command),
                         keywords + ["command", "steps", "first_swing", "swing", "step"])
    if joined is None:
        return
    check_pattern(joined, robot, fast_generator.config,
                  regenerated_swing_ceiling(walk, joined, point, fast_generator.config))
    # Equal to the walk before the connection (the regeneration keeps what was walked).
    k = point.sample
    np.testing.assert_array_equal(joined.q[:k], walk.q[:k])
    outcome("connections.regenerate", "valid pattern")


def regenerated_swing_ceiling(walk: gait.Pattern, joined: gait.Pattern, point: Any,
                              config: Dict[str, Any]) -> float:
    """The highest the regenerated swing foot may rise (m). It starts from the old foot's
    height z0, vertical velocity v0 and acceleration a0 at the connection and lands at rest
    after T (paper 5.1 C, C2 at the join), so a foot still rising when a later touchdown is
    asked for goes above the planned apex: the quintic to rest exceeds its start height by at
    most 0.198 |v0| T + 0.0173 |a0| T^2 (the maxima on [0, 1] of the quintic Hermite basis
    functions of the initial velocity and acceleration), 0.2 and 0.02 here."""
    dt = config["dt"]
    k = point.sample
    old = (walk.left_foot if point.swing == "left" else walk.right_foot)[:, 2]
    new = (joined.left_foot if point.swing == "left" else joined.right_foot)[:, 2]
    if not 1 <= k < len(old) - 1:
        return config["swing_height"]
    v0 = (old[k + 1] - old[k - 1]) / (2 * dt)
    a0 = (old[k + 1] - 2 * old[k] + old[k - 1]) / dt**2
    down = np.nonzero(new[k:] <= 1e-12)[0]
    t_rest = (down[0] if len(down) else len(new) - k) * dt
    return max(config["swing_height"], old[k]) + 0.2 * abs(v0) * t_rest + 0.02 * abs(a0) * t_rest**2


# ---- file paths ----


def _path_cases(tmp: Path) -> Dict[str, Path]:
    (tmp / "dir.toml").mkdir(exist_ok=True)
    (tmp / "empty.toml").write_text("")
    (tmp / "binary.toml").write_bytes(bytes(range(256)) * 4)
    (tmp / "latin1.toml").write_bytes("name = 'caf\xe9'\n".encode("latin-1"))
    (tmp / "text.toml").write_text("name = 'x'\n[feet]\nleft_sole = 3\n")
    (tmp / "urdf.toml").write_text("name = 'x'\nurdf = 'missing.urdf'\nbase_link = 'w'\n")
    (tmp / "regular").write_text("a regular file")
    return {p.name: p for p in tmp.iterdir()}


path_names = st.one_of(
    st.sampled_from(["gaitbot", "regular", "sudden_stop", "dir.toml", "empty.toml", "binary.toml", "latin1.toml", "text.toml", "urdf.toml",
                     "regular", "regular/x.toml", "missing.toml", "", ".", "..", "/", "a" * 300,
                     "x" * 5000 + ".toml", "nul\x00.toml", "sub/dir/none.toml", "~nobody/x.toml"]),
    st.text(min_size=0, max_size=40),
)


@pytest.fixture(scope="module")
def path_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("paths")
    _path_cases(tmp)
    return tmp


@settings(FUZZ, max_examples=400)
@given(name=path_names, absolute=st.booleans(), api=st.sampled_from(["robot", "scenario", "mcap"]))
def test_paths(path_dir: Path, walk: gait.Pattern, name: str, absolute: bool, api: str) -> None:
    if "\x00" not in name and Path(name).name == name and name.endswith(".fifo"):
        return  # FIFOs: test_fifo_does_not_hang
    target: Any = str(path_dir / name) if absolute and name else name
    shown = str(Path(target).resolve()) if target and "\x00" not in target else target
    if api == "robot":
        keywords = ["Robot.load", "model", "description", "urdf", "TOML", "toml", "file", name[:20], shown]
        robot, _ = classify("paths.robot", lambda: gait.Robot.load(target), keywords)
        if robot is not None:
            outcome("paths.robot", "loaded")
    elif api == "scenario":
        keywords = ["Scenario.load", "scenario", "file", name[:20], shown]
        scenario, _ = classify("paths.scenario", lambda: gait.Scenario.load(target), keywords)
        if scenario is not None:
            outcome("paths.scenario", "loaded")
    else:
        out = str(path_dir / "out" / name) if absolute else str(path_dir / name)
        keywords = ["save_mcap", "MCAP", "path", "write", name[:20]]
        _, exc = classify("paths.mcap", lambda: walk.save_mcap(out), keywords)
        if exc is None:
            outcome("paths.mcap", "written")
            assert Path(out).stat().st_size > 0


# ---- the command line ----

cli_argv = st.one_of(
    st.tuples(
        st.sampled_from(["generate"]),
        st.sampled_from(["no-such", "regular.toml", "", "-", "step_change/x", "sudden_stop"]),
        st.sampled_from([[], ["--dt", "0"], ["--dt", "nan"], ["--dt", "-0.01"], ["--dt", "1e9"],
                         ["--dt", "x"], ["--dt", "inf"], ["--dt", "0.5"]]),
        st.sampled_from([[], ["-o", ""], ["-o", "out.txt"], ["-o", "/dev/full"], ["-o", "/"],
                         ["-o", "{tmp}/regular/x.mcap"]]),
        st.sampled_from([[], ["--plot", ""], ["--plot", "f.bmp"], ["--plot", "f"], ["--plot", "{tmp}"]]),
        st.sampled_from([[], ["--robot", "nobot"], ["--robot", ""], ["--robot", "{tmp}/dir.toml"],
                         ["--robot", "{tmp}/binary.toml"]]),
    ).map(lambda parts: [parts[0], parts[1], *parts[2], *parts[3], *parts[4], *parts[5]]),
    st.lists(st.sampled_from(["generate", "scenarios", "simulate", "--version", "-h", "--dt", "-o", "--plot",
                              "x", "", "--mode", "fly", "--max-passes", "-1", "--nope", "a.npz"]),
             max_size=5),
)


@settings(FUZZ, max_examples=350)
@given(argv=cli_argv)
def test_cli(path_dir: Path, argv: List[str]) -> None:
    argv = [a.replace("{tmp}", str(path_dir)) for a in argv]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = cli.main(argv)
        except SystemExit as exc:  # argparse: --help, --version, usage errors
            status = exc.code if isinstance(exc.code, int) else 2
        except BaseException as exc:
            pytest.fail(f"gait {argv}: {type(exc).__name__}: {exc}")
    text = err.getvalue()
    assert status in (0, 2), (argv, status, text)
    if status == 2:
        lines = text.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in text, (argv, text)
        outcome("cli", "error: " + ("usage" if "(see gait" in text else "reported"))
    else:
        assert text == "", (argv, text)
        outcome("cli", "done")


# ---- the findings of this suite's first run (issue 18), each fixed: regression tests ----


def test_preview_horizon_error_names_the_keyword(robot: gait.Robot) -> None:
    with pytest.raises(gait.ParameterError, match="preview_horizon"):
        gait.Generator(robot, preview_horizon=0.0)


def test_unstable_weights_name_the_keyword(robot: gait.Robot) -> None:
    with pytest.raises(gait.ParameterError, match="qe"):
        gait.Generator(robot, qe=0.0)


def test_riccati_failure_names_the_keyword(robot: gait.Robot) -> None:
    with pytest.raises(gait.ParameterError, match="qx"):
        gait.Generator(robot, qx=1e300)


def test_tiny_sole_length_is_an_error_not_a_panic() -> None:
    # It panicked in stage 1's f64::clamp; the generator now refuses the sole (its start and
    # stop move the ZMP by a fraction of the sole length, which must be resolvable).
    robot = gait.Robot.from_urdf(GAITBOT_URDF, **{**ROBOT_BASE, "sole_length": 1e-6})
    with pytest.raises(gait.ParameterError, match="sole_length"):
        gait.Generator(robot, max_passes=0).generate(ROBOT_COMMAND)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs (POSIX)")
def test_fifo_does_not_hang(tmp_path: Path) -> None:
    fifo = tmp_path / "robot.toml"
    os.mkfifo(fifo)
    code = f"import gait\ntry:\n    gait.Robot.load({str(fifo)!r})\nexcept gait.GaitError as e:\n    print('refused', e)"
    try:
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=8)
    except subprocess.TimeoutExpired:
        pytest.fail("Robot.load on a FIFO still blocked after 8 s")
    assert done.stdout.startswith("refused"), done.stdout + done.stderr
