"""The pgt command: help on every subcommand, scenario tools, and the demo."""

from __future__ import annotations

import json

import pytest

from pushgraspthrow.cli import main


@pytest.mark.parametrize(
    "argv",
    [
        ["--help"],
        ["demo", "--help"],
        ["scenario", "--help"],
        ["scenario", "sample", "--help"],
        ["scenario", "check", "--help"],
        ["train", "--help"],
        ["eval", "--help"],
        ["teach", "--help"],
        ["report", "--help"],
    ],
)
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


def test_eval_rejects_unknown_policies_and_writes_json(tmp_path, capsys) -> None:
    assert main(["eval", "task2", "--algo", "sac,ppo"]) == 2
    assert "--algo" in capsys.readouterr().err
    summary = tmp_path / "k.json"
    assert (
        main(["eval", "task2", "--algo", "kernel", "--episodes", "3", "--json", str(summary), "--out", str(tmp_path)])
        == 0
    )
    data = json.loads(summary.read_text())
    assert data["suite"] == "task2" and data["algo"] == "kernel" and data["episodes"] == 3


def test_demo_places_into_a_near_basket(tmp_path, capsys) -> None:
    # the rule pushes: this checks the place path, which a learned push that fails to free the target never reaches
    args = ["demo", "--seed", "2", "--basket", "near", "--push-policy", "heuristic", "--no-video"]
    code = main([*args, "--out", str(tmp_path)])
    text = capsys.readouterr().out
    assert code == 0, text
    assert "place: ok" in text


@pytest.mark.slow
def test_demo_throws_with_the_shipped_policy_and_writes_video_and_picture(tmp_path, capsys) -> None:
    out = tmp_path / "demo"
    code = main(["demo", "--out", str(out), "--gif", "--render", "raycast"])  # the README's demo scene
    text = capsys.readouterr().out
    assert code == 0, text
    assert (out / "topdown.png").stat().st_size > 10_000
    assert (out / "demo.gif").stat().st_size > 10_000
    import imageio.v2 as imageio

    frame = imageio.get_reader(out / "demo.gif").get_data(0)
    assert frame.shape[:2] == (360, 480 + 720)  # camera view + perception panel (heightmap, grasp map)
    assert frame[:, 480:].std() > 10  # the panel shows something, not a blank
    assert text.strip().splitlines()[-1].startswith("success:")
    assert "throw (ddpg" in text and "throw ok" in text
    assert ("push 1:" in text or "drag 1:" in text) and "grasp: ok" in text
    moves = {kind: sum(f"-> {kind} " in line for line in text.splitlines()) for kind in ("push", "drag")}
    summary = text.strip().splitlines()[-1]  # the summary counts pushes and drags apart
    assert all(f"{n} {kind}" in summary for kind, n in moves.items() if n)


def test_push_eval_writes_the_design_json_fields(tmp_path) -> None:
    out = tmp_path / "task1.json"
    assert (
        main(["eval", "task1", "--algo", "heuristic", "--episodes", "1", "--json", str(out), "--out", str(tmp_path)])
        == 0
    )
    summary = json.loads(out.read_text())
    assert {"suite", "algo", "episodes", "success_rate", "avg_actions", "avg_pushes", "failures", "wall_s"} <= set(
        summary
    )
    assert summary["suite"] == "task1" and len(summary["rows"]) == 10
    assert set(summary["failures"]) >= {"target_out_of_workspace", "inaccurate_grasp", "push_budget_exhausted"}
    assert summary["environment"]["mujoco"] and summary["environment"]["cpu"]  # what the records replay on
    records = (tmp_path / "task1_heuristic_seed0.jsonl").read_text().splitlines()
    assert len(records) == 10
    assert {p.name for p in tmp_path.glob("*.png")} == {"task1_success.png", "task1_actions.png", "failures.png"}
    assert main(["eval", "cubic", "--algo", "heuristic,telepathy", "--episodes", "1"]) == 2


def _refused(argv: list[str], capsys) -> str:
    """Run pgt on bad input: exit code 2 and one line on stderr naming the problem, no traceback."""
    try:
        code = main(argv)
    except SystemExit as exit_:  # argparse's own refusals
        code = exit_.code
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert "Traceback" not in err
    return err.splitlines()[-1]


@pytest.mark.parametrize(
    "argv",
    [
        ["demo", "--seed", "-1"],
        ["scenario", "sample", "cubic", "--seed", "-1"],
        ["eval", "task2", "--seed", "x"],
        ["train", "throw", "--seed", "-3"],
    ],
)
def test_bad_seeds_are_refused(argv, capsys) -> None:
    assert "--seed: expected a non-negative integer" in _refused(argv, capsys)


def test_wrong_kind_of_model_file_is_named(tmp_path, capsys) -> None:
    from pushgraspthrow.weights import shipped_path

    throw_sac, push_ddpg = str(shipped_path("throw", "sac")), str(shipped_path("push", "ddpg"))
    line = _refused(["eval", "task2", "--algo", "ddpg", "--policy", f"ddpg={throw_sac}", "--episodes", "1"], capsys)
    assert "throw_sac.zip: a SAC model, not DDPG" in line
    line = _refused(
        ["eval", "task2", "--algo", "ddpg", "--policy", f"ddpg={push_ddpg}", "--episodes", "1", "--out", str(tmp_path)],
        capsys,
    )
    assert "push_ddpg.zip: a model for observations" in line and "Throw-v0" in line
    line = _refused(
        ["eval", "task1", "--algo", "sac", "--policy", f"sac={throw_sac}", "--episodes", "1", "--out", str(tmp_path)],
        capsys,
    )
    assert "throw_sac.zip: a model for observations (10,)" in line
    loose = tmp_path / "loose.zip"  # the shipped map, away from the provenance that says how it sees
    loose.write_bytes(shipped_path("push", "qmap").read_bytes())
    line = _refused(["eval", "task1", "--algo", "qmap", "--policy", f"qmap={loose}", "--episodes", "1"], capsys)
    assert "loose.zip: a model for observations (5, 32, 32)" in line and "no provenance found" in line


def test_a_policy_file_for_an_algo_not_evaluated_is_refused(capsys) -> None:
    from pushgraspthrow.weights import shipped_path

    line = _refused(["eval", "task2", "--algo", "kernel", "--policy", f"sac={shipped_path('throw', 'sac')}"], capsys)
    assert "sac is not evaluated" in line


def test_resume_of_no_run_leaves_no_folder(tmp_path, capsys) -> None:
    assert "no checkpoint" in _refused(["train", "throw", "--resume", "--out", str(tmp_path / "r")], capsys)
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize(
    "change, message",
    [
        (
            lambda objects: objects[1].update(pos=[objects[0]["pos"][0] + 0.01, *objects[0]["pos"][1:]]),
            "objects overlap or float",
        ),
        (lambda objects: objects[2].update(pos=[2.0, 0.0, objects[2]["pos"][2]]), "outside the workspace"),
    ],
)
def test_scenario_check_refuses_overlapping_and_outside_objects(change, message, tmp_path, capsys) -> None:
    path = tmp_path / "s.json"
    assert main(["scenario", "sample", "cubic", "--seed", "3", "--out", str(path)]) == 0
    data = json.loads(path.read_text())
    change(data["objects"])
    path.write_text(json.dumps(data))
    assert message in _refused(["scenario", "check", str(path)], capsys)


def test_slow_motion_throws_film_the_flight_more_often_and_restore_the_rate() -> None:
    from types import SimpleNamespace

    from pushgraspthrow.viz import SlowMotionThrows

    cell = SimpleNamespace(record_fps=12.5)
    during = []
    thrower = SimpleNamespace(kernel="k", throw=lambda skills, basket, latency=0.0: during.append(cell.record_fps))
    slow = SlowMotionThrows(thrower, factor=4)
    slow.throw(SimpleNamespace(cell=cell), basket=None, latency=0.01)
    assert during == [50.0] and cell.record_fps == 12.5 and slow.kernel == "k"


def test_corrupt_grasp_weights_are_named_without_torchs_advice(tmp_path, capsys) -> None:
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not weights")
    line = _refused(
        ["eval", "grasp-isolated", "--weights", str(bad), "--episodes", "1", "--out", str(tmp_path)], capsys
    )
    assert "bad.pt: not pushgraspthrow grasp network weights" in line and "weights_only" not in line


def test_robustness_writes_the_design_json_fields(tmp_path, capsys) -> None:
    """``pgt eval robustness``: nominal_success_rate, per perturbation success_rate and drop, max_drop;
    every run on the same episodes; bad perturbations and several policies refused."""
    summary = tmp_path / "r.json"
    argv = ["eval", "robustness", "--over", "cubic", "--algo", "heuristic", "--episodes", "2", "--out", str(tmp_path)]
    assert main([*argv, "--perturb", "control,mass=3", "--json", str(summary)]) == 0
    data = json.loads(summary.read_text())
    assert data["suite"] == "robustness" and data["over"] == "cubic" and data["episodes"] == 2
    assert set(data["perturbations"]) == {"control", "mass"} and data["perturbations"]["mass"]["levels"] == {
        "mass": 3.0
    }
    drops = [row["drop"] for row in data["perturbations"].values()]
    assert data["max_drop"] == max(drops)
    assert all(
        row["drop"] == data["nominal_success_rate"] - row["success_rate"] for row in data["perturbations"].values()
    )
    seeds = {
        name: [json.loads(line)["seed"] for line in (tmp_path / f"cubic_heuristic_{name}_seed0.jsonl").open()]
        for name in ("nominal", "control", "mass")
    }
    assert seeds["nominal"] == seeds["control"] == seeds["mass"] == [0, 1]
    capsys.readouterr()
    assert main([*argv, "--perturb", "fog"]) == 2 and "unknown perturbation" in capsys.readouterr().err
    assert (
        main(["eval", "robustness", "--algo", "heuristic,random"]) == 2 and "one push policy" in capsys.readouterr().err
    )
    assert main(["eval", "grasp-isolated", "--perturb", "control"]) == 2 and "--perturb" in capsys.readouterr().err


def test_grasp_error_reaches_every_policys_env_and_bad_values_are_refused(tmp_path, capsys) -> None:
    """``--grasp-error M,DEG`` sets the arm error the executed grasp is picked to withstand in the
    evaluated configuration (by default the arm's, 3 mm and 2 deg; 0,0 the best-rated clear grasp); a
    malformed or out-of-range value, or a throw suite, is a one-line error."""
    summary = tmp_path / "s.json"
    argv = ["eval", "cubic", "--algo", "heuristic", "--episodes", "1", "--out", str(tmp_path)]
    for given, expected in (
        ([], (0.003, 2.0)),
        (["--grasp-error", "0.005,3"], (0.005, 3.0)),
        (["--grasp-error", "0,0"], (0.0, 0.0)),
    ):
        assert main([*argv, *given, "--json", str(summary)]) == 0
        env = json.loads(summary.read_text())["env"]
        assert (env["grasp_error_m"], env["grasp_error_deg"], env["jaw_check"]) == (*expected, True)
    capsys.readouterr()
    for value, message in (("0.003", "expected M,DEG"), ("0.05,2", "M in [0, 0.02]"), ("nan,1", "--grasp-error")):
        assert message in _refused([*argv, "--grasp-error", value], capsys)
    assert "not task2" in _refused(["eval", "task2", "--grasp-error", "0.003,2"], capsys)


def test_robustness_over_task2_throws_under_what_throw_v0_perturbs(tmp_path, capsys) -> None:
    """Over task2 the policy is a throw policy and the default runs are friction, mass and latency, on the
    nominal run's throws; a camera perturbation is refused (Throw-v0 has no camera)."""
    summary = tmp_path / "r.json"
    argv = ["eval", "robustness", "--over", "task2", "--algo", "kernel", "--episodes", "3", "--out", str(tmp_path)]
    assert main([*argv, "--json", str(summary)]) == 0
    data = json.loads(summary.read_text())
    assert data["over"] == "task2" and set(data["perturbations"]) == {"friction", "mass", "latency"}
    nominal = [json.loads(line) for line in (tmp_path / "task2_kernel_nominal_seed0.jsonl").open()]
    latency = [json.loads(line) for line in (tmp_path / "task2_kernel_latency_seed0.jsonl").open()]
    assert [r["basket"] for r in nominal] == [r["basket"] for r in latency]  # the same throws
    assert [r["latency"] for r in nominal] != [r["latency"] for r in latency]
    capsys.readouterr()
    assert main([*argv, "--perturb", "depth_noise"]) == 2 and "Throw-v0 perturbs only" in capsys.readouterr().err
    assert main([*argv, "--algo", "heuristic"]) == 2 and "'heuristic'" in capsys.readouterr().err  # not a thrower
    assert main([*argv[:-2], "--out", str(tmp_path / "hh"), "--objects", "household", "--perturb", "mass"]) == 0
    assert sorted(p.name for p in (tmp_path / "hh").iterdir()) == [
        "task2-household_kernel_mass_seed0.jsonl",
        "task2-household_kernel_nominal_seed0.jsonl",
    ]


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["eval", "task1"], "qmap,sac,ddpg,random,heuristic"),
        (["eval", "task2"], "sac,ddpg,kernel,ballistic"),
        (["eval", "robustness"], "qmap"),
        (["eval", "robustness", "--over", "task2"], "ddpg"),
    ],
)
def test_eval_without_algo_runs_the_suites_policies(argv, expected) -> None:
    """Without --algo a push suite shows the learned map first, and robustness over task2 a throw policy."""
    from pushgraspthrow.cli import build_parser, default_eval_algos

    assert default_eval_algos(build_parser().parse_args(argv)) == expected


def test_resume_continues_with_the_runs_own_config(tmp_path, capsys) -> None:
    """``--resume`` reads the run's config.yaml, not today's shipped one; --steps extends it, a new seed is refused."""
    import yaml

    from pushgraspthrow.rl.config import TrainConfig

    tiny = TrainConfig.default("throw", "ddpg").replace(
        total_timesteps=50, learning_starts=40, batch_size=16, eval_every=50, eval_episodes=2, net_arch=[16, 16]
    )
    (tmp_path / "tiny.yaml").write_text(yaml.safe_dump(tiny.to_dict()))
    out = tmp_path / "run"
    assert main(["train", "throw", "--config", str(tmp_path / "tiny.yaml"), "--out", str(out), "--no-progress"]) == 0
    assert main(["train", "throw", "--resume", "--out", str(out), "--steps", "60", "--no-progress"]) == 0
    resumed = TrainConfig.load(out / "config.yaml")
    assert resumed == tiny.replace(total_timesteps=60)  # the shipped throw config has 2 x 256 layers
    assert json.loads((out / "meta.json").read_text())["env_steps"] == 60
    line = _refused(["train", "throw", "--resume", "--out", str(out), "--seed", "3", "--no-progress"], capsys)
    assert "started with seed 0" in line
