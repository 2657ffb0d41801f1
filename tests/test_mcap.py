"""The MCAP file, read back with the independent ``mcap`` reader, and the ``gait`` command."""
from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

import gait
from gait import cli

mcap_reader = pytest.importorskip("mcap.reader")
decoder_zstd = pytest.importorskip("zstandard")

PER_SAMPLE = {
    "/tf": "foxglove.FrameTransforms",
    "/joint_states": "foxglove.JointStates",
    "/scene": "foxglove.SceneUpdate",
    "/com": "gait.Point3",
    "/zmp": "gait.Point3",
    "/zmp_reference": "gait.Point3",
    "/joint_torques": "gait.JointTorques",
    "/left_wrench": "gait.Wrench",
    "/right_wrench": "gait.Wrench",
}


@pytest.fixture(scope="module")
def robot() -> gait.Robot:
    return gait.Robot.load("gaitbot")


@pytest.fixture(scope="module")
def pattern(robot) -> gait.Pattern:
    g = gait.Generator(robot, max_passes=2)
    return g.generate(gait.WalkCommand.uniform(steps=2, step_length=0.15, step_width=0.19, apex_velocity=0.082))


@pytest.fixture(scope="module")
def recording(pattern, tmp_path_factory):
    path = tmp_path_factory.mktemp("mcap") / "walk.mcap"
    pattern.save_mcap(path)
    with open(path, "rb") as f:
        reader = mcap_reader.make_reader(f)
        summary = reader.get_summary()
        messages = defaultdict(list)
        for schema, channel, message in reader.iter_messages():
            messages[channel.topic].append((schema, channel, message, json.loads(message.data)))
        attachments = list(reader.iter_attachments())
        metadata = list(reader.iter_metadata())
    return summary, messages, attachments, metadata


def _ns(t: np.ndarray) -> list:
    return [int(round(x * 1e9)) for x in t]


def test_channels_and_schemas(recording) -> None:
    summary, messages, _, _ = recording
    topics = {c.topic: c for c in summary.channels.values()}
    assert set(topics) == set(PER_SAMPLE) | {"/robot_description"}
    for topic, channel in topics.items():
        schema = summary.schemas[channel.schema_id]
        assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
        assert schema.name == PER_SAMPLE.get(topic, "foxglove.RobotDescription")
        assert json.loads(schema.data)["title"] == schema.name


def test_one_message_per_sample_at_the_pattern_times(recording, pattern) -> None:
    _, messages, _, _ = recording
    expected = _ns(pattern.t)
    for topic in PER_SAMPLE:
        times = [m.log_time for _, _, m, _ in messages[topic]]
        assert times == expected, topic
        assert all(m.publish_time == m.log_time for _, _, m, _ in messages[topic])
        assert np.all(np.diff(times) > 0)
    assert len(messages["/robot_description"]) == 1


def test_values_equal_the_pattern(recording, pattern) -> None:
    _, messages, _, _ = recording

    def xyz(topic):
        return np.array([[d["x"], d["y"], d["z"]] for *_, d in messages[topic]])

    np.testing.assert_array_equal(xyz("/com"), pattern.com)
    np.testing.assert_array_equal(xyz("/zmp")[:, :2], pattern.zmp_multibody)
    np.testing.assert_array_equal(xyz("/zmp_reference")[:, :2], pattern.zmp_reference)
    states = [d for *_, d in messages["/joint_states"]]
    assert [j["name"] for j in states[0]["joints"]] == pattern.joint_names
    for key, arr, first in [("position", pattern.q, 7), ("velocity", pattern.v, 6), ("acceleration", pattern.a, 6)]:
        got = np.array([[j[key] for j in s["joints"]] for s in states])
        np.testing.assert_array_equal(got, arr[:, first:], err_msg=key)
    stamp = states[10]["timestamp"]
    assert stamp["sec"] * 10**9 + stamp["nsec"] == _ns(pattern.t)[10]


def _matrix(tr) -> np.ndarray:
    x, y, z, w = (tr["rotation"][k] for k in "xyzw")
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = [tr["translation"][k] for k in "xyz"]
    return m


def test_transform_tree_places_the_links(recording, pattern) -> None:
    _, messages, _, _ = recording
    n_links = None
    for k in (0, len(pattern) // 2, len(pattern) - 1):
        tfs = messages["/tf"][k][3]["transforms"]
        n_links = n_links or len(tfs)
        assert len(tfs) == n_links
        parent = {t["child_frame_id"]: t for t in tfs}
        roots = [t for t in tfs if t["parent_frame_id"] == "world"]
        assert [t["child_frame_id"] for t in roots] == ["waist"]

        def world(frame: str) -> np.ndarray:
            tr = parent[frame]
            up = np.eye(4) if tr["parent_frame_id"] == "world" else world(tr["parent_frame_id"])
            return up @ _matrix(tr)

        q = pattern.q[k]
        np.testing.assert_allclose(world("waist")[:3, 3], q[:3], atol=1e-12)
        np.testing.assert_allclose(world("l_sole")[:3, 3], pattern.left_foot[k], atol=1e-9)
        np.testing.assert_allclose(world("r_sole")[:3, 3], pattern.right_foot[k], atol=1e-9)
        np.testing.assert_allclose(world("r_hand")[:3, 3], pattern.right_hand[k], atol=1e-9)
    urdf = (gait.models_dir() / "gaitbot.urdf").read_text()
    assert n_links == urdf.count("<link ")


def test_scene_urdf_and_metadata(recording, pattern) -> None:
    _, messages, attachments, metadata = recording
    urdf = (gait.models_dir() / "gaitbot.urdf").read_bytes()
    assert [(a.name, a.media_type) for a in attachments] == [("gaitbot.urdf", "application/xml")]
    assert attachments[0].data == urdf
    import base64

    desc = messages["/robot_description"][0][3]
    assert desc["format"] == "urdf" and base64.b64decode(desc["data"]) == urdf
    meta = {m.name: m.metadata for m in metadata}["gait"]
    assert meta["robot"] == "gaitbot" and int(meta["samples"]) == len(pattern)
    assert float(meta[f"pass{len(pattern.passes) - 1}.max_error"]) == pattern.passes[-1].max_error
    for k in (0, len(pattern) // 2):
        entities = {e["id"]: e for e in messages["/scene"][k][3]["entities"]}
        assert set(entities) == {"footprints", "support_polygon", "com", "zmp"}
        assert len(entities["footprints"]["cubes"]) == len(pattern.footsteps)
        polygon = entities["support_polygon"]["lines"][0]
        assert polygon["type"] == 1
        pts = np.array([[p["x"], p["y"]] for p in polygon["points"]])
        if pattern.phase[k] != "double":
            foot = pattern.left_foot if pattern.phase[k] == "left" else pattern.right_foot
            assert len(pts) == 4
            np.testing.assert_allclose(pts.mean(axis=0), foot[k, :2], atol=1e-12)
        else:
            assert len(pts) >= 4
        sphere = entities["com"]["spheres"][0]["pose"]["position"]
        assert [sphere[c] for c in "xyz"] == pattern.com[k].tolist()


def test_save_mcap_refuses_bad_paths_and_robots(pattern, tmp_path) -> None:
    with pytest.raises(gait.OutputError, match="cannot write"):
        pattern.save_mcap(tmp_path / "missing" / "x.mcap")
    with pytest.raises(OSError):
        pattern.save_mcap(tmp_path / "missing" / "x.mcap")
    with pytest.raises(gait.ParameterError, match="path must be"):
        pattern.save_mcap(3)  # type: ignore[arg-type]
    with pytest.raises(gait.ParameterError, match="robot must be"):
        pattern.save_mcap(tmp_path / "x.mcap", robot="gaitbot")  # type: ignore[arg-type]


def test_gait_generate_writes_mcap_and_png(tmp_path, capsys) -> None:
    out, png = tmp_path / "regular.mcap", tmp_path / "regular.png"
    assert cli.main(["generate", "regular", "-o", str(out), "--plot", str(png)]) == 0
    text = capsys.readouterr().out
    assert "scenario regular" in text and "unfiltered" in text
    row = next(line for line in text.splitlines() if line.strip().startswith("base "))
    assert row.split()[1] == "14"  # steps
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000
    with open(out, "rb") as f:
        summary = mcap_reader.make_reader(f).get_summary()
    counts = {summary.channels[c].topic: n for c, n in summary.statistics.channel_message_counts.items()}
    assert len({counts[t] for t in PER_SAMPLE}) == 1 and counts["/robot_description"] == 1


def test_gait_command_errors_are_one_line(tmp_path, capsys) -> None:
    assert cli.main(["generate", "no-such-scenario"]) == 2
    assert (
        "ParameterError: Scenario.load: unknown scenario 'no-such-scenario'; "
        "bundled scenarios: circle, regen_turn, regular, side_step, step_change, sudden_stop, "
        "turn_in_place, walk_and_turn" in capsys.readouterr().err
    )
    assert cli.main(["generate", "regular", "--robot", str(tmp_path / "none.toml")]) == 2
    assert "ModelNotFoundError" in capsys.readouterr().err
    assert cli.main(["generate", "regular", "--dt", "-1"]) == 2
    assert "ParameterError" in capsys.readouterr().err
    assert cli.main(["scenarios"]) == 0
    assert capsys.readouterr().out.startswith("circle")  # the bundled scenarios, sorted


def test_torques_and_wrenches_equal_the_pattern(recording, pattern, robot) -> None:
    _, messages, _, _ = recording
    names = pattern.joint_names
    for k, (_, _, _, m) in enumerate(messages["/joint_torques"]):
        assert [j["name"] for j in m["joints"]] == names
        assert np.array([j["effort"] for j in m["joints"]]).tolist() == pattern.tau[k].tolist()
        assert all(j["limit"] > 0 for j in m["joints"])
    for topic, wrench, cop, frame in (
        ("/left_wrench", pattern.left_wrench, pattern.left_cop, "l_sole"),
        ("/right_wrench", pattern.right_wrench, pattern.right_cop, "r_sole"),
    ):
        for k, (_, _, _, m) in enumerate(messages[topic]):
            assert m["frame_id"] == frame
            got = [m["force"][a] for a in "xyz"] + [m["torque"][a] for a in "xyz"]
            assert got == wrench[k].tolist()
            assert [m["cop"][a] for a in "xyz"] == cop[k].tolist()
