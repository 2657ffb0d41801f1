"""The ``gait`` command: its version, help text, the output options refused before any
computation, one-line errors, and the explanation of ``converged``.

"Before the computation" is checked by the summary table (printed right after the patterns
are generated) being absent from standard output when an option is refused.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import List, Tuple

import pytest

import gait
from gait import cli


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> Tuple[int, str, str]:
    status = cli.main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        cli.main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.strip() == f"gait {gait.__version__}"
    assert gait.__version__.count(".") == 2


@pytest.mark.parametrize("command", [[], ["generate"], ["scenarios"], ["simulate"]])
def test_help_has_no_markup(capsys: pytest.CaptureFixture[str], command: List[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        cli.main(command + ["--help"])
    assert exit_.value.code == 0
    text = capsys.readouterr().out
    assert text.startswith("usage: gait")
    for markup in ("``", ":func:", ":class:", "`gait"):
        assert markup not in text, (markup, text)


def test_generate_help_explains_converged(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        cli.main(["generate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "converged: the returned pass's maximum multibody ZMP error is within" in text
    assert "returned: the pass the pattern is" in text
    assert "1 mm by default" in text and "outside the join window" in text


def test_empty_output_refused_up_front(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(capsys, "generate", "regular", "-o", "")
    assert status == 2 and out == ""
    assert one_line(err) == "gait: -o/--output '': empty; expected a file path ending in .mcap"


def test_output_suffix_refused_up_front(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    status, out, err = run(capsys, "generate", "regular", "-o", str(tmp_path / "walk.png"))
    assert status == 2 and out == ""
    assert "'.png'; expected a file name ending in .mcap" in one_line(err)


def test_unknown_plot_extension_refused_up_front(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    status, out, err = run(capsys, "generate", "regular", "--plot", str(tmp_path / "walk.xyz"))
    assert status == 2 and out == ""
    line = one_line(err)
    assert line.startswith("gait: --plot ") and "'.xyz'; expected a file name ending in" in line
    assert ".png" in line and ".pdf" in line and ".svg" in line


def test_output_under_a_regular_file_refused_up_front(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    some_file = tmp_path / "some_file"
    some_file.write_text("not a directory")
    for option in ("-o", "--plot"):
        suffix = ".mcap" if option == "-o" else ".png"
        status, out, err = run(capsys, "generate", "regular", option, str(some_file / f"x{suffix}"))
        assert status == 2 and out == ""
        line = one_line(err)
        assert f"'{some_file}' is a file, not a directory" in line
        assert "File exists" not in line
    assert some_file.read_text() == "not a directory"


def test_output_that_is_a_directory_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    (tmp_path / "d.mcap").mkdir()
    status, out, err = run(capsys, "generate", "regular", "-o", str(tmp_path / "d.mcap"))
    assert status == 2 and out == "" and "is a directory" in one_line(err)


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (Linux)")
def test_full_device_is_an_error(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # /dev/full accepts the open and fails every write with ENOSPC; the symbolic links give
    # it the suffixes the options admit.
    png, mcap = tmp_path / "full.png", tmp_path / "full.mcap"
    png.symlink_to("/dev/full")
    mcap.symlink_to("/dev/full")
    status, out, err = run(capsys, "generate", "regular", "--plot", str(png))
    assert status == 2
    assert "wrote" not in out
    line = one_line(err)
    assert line.startswith(f"gait: --plot '{png}': cannot write: No space left on device"), line
    status, out, err = run(capsys, "generate", "regular", "-o", str(mcap))
    assert status == 2 and "wrote" not in out
    line = one_line(err)
    assert line.startswith(f"gait: -o/--output '{mcap}': "), line


def test_plot_without_suffix_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(capsys, "generate", "regular", "--plot", "/dev/full")
    assert status == 2 and out == "" and "no suffix; expected" in one_line(err)


def test_converged_is_explained(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run(capsys, "generate", "sudden_stop")
    assert status == 0
    text = " ".join(out.split())
    assert "converged: the returned pass's maximum multibody ZMP error is within the generator's " \
        "tolerance (1 mm)" in text
    assert "outside the join window (the first 0.4 s after the join" in text
    assert "within 3 mm in that window" in text
    # The regenerated pattern's passes show the join window apart, and the returned pass.
    assert "join (0.4 s)" in out and "<- returned" in out
    assert "after the filter's passes (at most 10)" in text


def test_bad_argument_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        cli.main(["generate", "regular", "--dt", "fast"])
    assert exit_.value.code == 2
    line = one_line(capsys.readouterr().err)
    assert line == "gait generate: argument --dt: invalid float value: 'fast' (see gait generate --help)"


def test_errors_are_one_line_without_traceback(tmp_path: Path) -> None:
    """Through the interpreter, as a user runs it: standard error holds one line."""
    bad_scenario = tmp_path / "bad.toml"
    bad_scenario.write_text("[walk]\nsteps = 'many'\n")
    env = {k: v for k, v in os.environ.items() if k != "GAIT_TRACEBACK"}
    cases = [
        ["generate", "no-such-scenario"],
        ["generate", str(bad_scenario)],
        ["generate", "regular", "--dt", "-1"],
        ["generate", "regular", "--robot", str(tmp_path / "none.toml")],
        ["generate", "regular", "-o", ""],
        ["simulate", "regular", "--plot", "x.bmp2"],
        ["frobnicate"],
    ]
    for argv in cases:
        done = subprocess.run([sys.executable, "-m", "gait.cli", *argv], capture_output=True,
                              text=True, env=env, timeout=120)
        assert done.returncode == 2, (argv, done.stderr)
        assert done.stdout == "", (argv, done.stdout)
        line = one_line(done.stderr)
        assert line.startswith("gait"), line
