"""The pgt command: help on every subcommand, scenario tools, and the scripted demo."""

from __future__ import annotations

import json

import pytest

from pushgraspthrow.cli import main


@pytest.mark.parametrize("argv", [["--help"], ["demo", "--help"], ["scenario", "--help"],
                                  ["scenario", "sample", "--help"], ["scenario", "check", "--help"]])
def test_help(argv, capsys) -> None:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 0
    assert "usage: pgt" in capsys.readouterr().out


def test_scenario_sample_and_check(tmp_path, capsys) -> None:
    path = tmp_path / "s.json"
    assert main(["scenario", "sample", "cubic", "--seed", "3", "--out", str(path)]) == 0
    assert json.loads(path.read_text())["format"] == "pushgraspthrow-scenario"
    assert main(["scenario", "check", str(path)]) == 0
    assert "valid" in capsys.readouterr().out


def test_malformed_scenario_gives_a_clear_error_and_exit_code(tmp_path, capsys) -> None:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"objects": [{"name": "a", "shape": "box"}], "target": "a"}))
    assert main(["scenario", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "objects[0].size" in err and "pgt: error" in err


def test_scripted_demo_writes_video_and_picture(tmp_path, capsys) -> None:
    out = tmp_path / "demo"
    code = main(["demo", "--scripted", "--seed", "0", "--out", str(out), "--gif", "--render", "raycast"])
    text = capsys.readouterr().out
    assert code == 0, text
    assert (out / "topdown.png").stat().st_size > 10_000
    assert (out / "demo.gif").stat().st_size > 10_000
    assert text.strip().splitlines()[-1].startswith("success:")
