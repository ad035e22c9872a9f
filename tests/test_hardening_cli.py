"""The command line as a new user meets it: the shipped controller by name from any directory, no
silent abbreviations but a suggestion of the nearest option, and a resumed run that says so."""

import os

import pytest

from sandbox import cli
from sandbox.evolution import evolve as evolve_module
from tests.test_checkpoint import ARGS, fake_simulator, one_error_line  # noqa: F401 (a fixture)
from tests.test_evolve import FakeEvaluator


def test_genome_champion_names_the_shipped_controller_from_any_directory(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["rollout", "--genome", "champion", "--steps", "20", "--json"]) == 0
    assert '"controller"' in capsys.readouterr().out


def test_a_file_named_champion_here_is_read_as_that_file(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "champion").write_text("not a genome\n")
    assert cli.main(["rollout", "--genome", "champion", "--steps", "20"]) == 2
    assert "cannot read genome file champion" in one_error_line(capsys)


def test_a_missing_genome_file_points_to_the_shipped_one(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["rollout", "--genome", "assets/champion.npz"]) == 2
    assert one_error_line(capsys).endswith("(the shipped controller: --genome champion)")


@pytest.mark.parametrize("argv, suggestion", [
    (["evolve", "--seeed", "1", "--out", "x"], "unrecognized arguments: --seeed 1; did you mean --seed?"),
    (["evolve", "--gen", "2", "--out", "x"], "unrecognized arguments: --gen 2; did you mean --generations?"),
    (["evolve", "--pop", "8", "--out", "x"], "unrecognized arguments: --pop 8; did you mean --population?"),
    (["rollout", "--frictoin=3"], "unrecognized arguments: --frictoin=3; did you mean --friction?"),
])
def test_an_abbreviated_or_misspelt_option_is_refused_with_the_nearest_one(tmp_path, monkeypatch, capsys, argv,
                                                                           suggestion):
    monkeypatch.chdir(tmp_path)
    assert cli.main(argv) == 2
    assert one_error_line(capsys) == f"sandbox: error: {suggestion}"
    assert os.listdir(tmp_path) == []


def test_a_resumed_run_says_where_it_resumes(tmp_path, monkeypatch, capsys, fake_simulator):
    monkeypatch.setattr(evolve_module, "simulator_evaluator",
                        lambda config: (FakeEvaluator(interrupt_at=3), {"fake": True}))
    out = tmp_path / "run"
    assert cli.main([*ARGS, "--out", str(out)]) == 130
    assert "resuming" not in capsys.readouterr().err  # a new run says nothing of the kind
    monkeypatch.setattr(evolve_module, "simulator_evaluator", lambda config: (FakeEvaluator(), {"fake": True}))
    assert cli.main([*ARGS, "--out", str(out)]) == 0
    err = capsys.readouterr().err.splitlines()
    assert f"sandbox: resuming {out} from generation 3 of 5 (2 done before it stopped)" in err


def test_robustness_takes_the_shipped_champion_by_name(tmp_path, monkeypatch):
    from sandbox.commands import robustness
    from sandbox.sim.morphology import ASSETS_DIR

    monkeypatch.chdir(tmp_path)
    assert robustness._labelled("champion") == ("champion", str(ASSETS_DIR / "champion.npz"), False)
    assert robustness._labelled("plain=champion") == ("plain", str(ASSETS_DIR / "champion.npz"), True)
