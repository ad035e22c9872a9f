"""`sandbox gait`: the gait card of a genome, a run directory's farthest member or a built-in gait,
as text, JSON and a PNG; bad input is one line and exit status 2."""

import json
import shutil

import numpy as np
import pytest

from sandbox.cli import main
from sandbox.genome import Genomes, load_genome, save_genome

CHAMPION = "assets/champion.npz"


def card_json(capsys, *argv) -> dict:
    assert main(["gait", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_json_card_records_the_gait_the_verdict_and_its_configuration(capsys):
    card = card_json(capsys, CHAMPION)
    assert card["controller"] == CHAMPION and card["steps"] == 5000 and card["window"] == [1000, 5000]
    assert len(card["genome_sha256"]) == 64 and card["sim"]["touch"] and "numpy" in card["versions"]
    names = [part["name"] for part in card["criterion"]]
    assert names == ["legs_cycle", "feet_step", "feet_grip", "pace", "upright", "torso_clear", "grounded"]
    assert card["walks"] == all(part["passed"] for part in card["criterion"])
    legs = card["gait"]["legs"]
    assert len(legs) == 4 and {"duty_factor", "stride_frequency", "slid"} <= set(legs[0])


def test_a_run_directory_means_its_farthest_front_member(tmp_path, capsys):
    champion = load_genome(CHAMPION)
    run = tmp_path / "run"
    (run / "genomes").mkdir(parents=True)
    shutil.copy(CHAMPION, run / "genomes" / "far.npz")
    near = Genomes.random(np.random.default_rng(0), 1, hidden_max=champion.w_ih.shape[2])
    save_genome(run / "genomes" / "near.npz", near)
    (run / "run.json").write_text(json.dumps({
        "config": {"steps": 500, "threads": 1, "method": "pde"}, "evaluations": 1, "wall_seconds": 1.0,
        "history": [{"best_distance": 8.0, "hypervolume": 1.0}],
        "front": [{"hidden_units": 1, "distance": 1.0, "genome": "genomes/near.npz"},
                  {"hidden_units": 4, "distance": 8.0, "genome": "genomes/far.npz"}]}))
    card = card_json(capsys, str(run))
    assert card["genome"] == str(run / "genomes" / "far.npz")
    assert card["gait"] == card_json(capsys, CHAMPION)["gait"]


def test_the_text_card_and_the_png_are_the_same_for_the_same_input(tmp_path, capsys):
    assert main(["gait", "--gait", "sine", "--out", str(tmp_path / "a.png")]) == 0
    text = capsys.readouterr().out
    assert text.startswith("gait sine: ") and "footfalls" in text and "legs_cycle" in text
    assert f"wrote {tmp_path / 'a.png'}" in text
    assert main(["gait", "--gait", "sine", "--out", str(tmp_path / "b.png")]) == 0
    assert capsys.readouterr().out.replace("b.png", "a.png") == text
    png = (tmp_path / "a.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png == (tmp_path / "b.png").read_bytes()


def test_a_world_option_changes_the_world_the_card_records(capsys):
    assert card_json(capsys, "--gait", "zero", "--friction", "5")["sim"]["friction"] == 5.0


@pytest.mark.parametrize("argv, message", [
    ([], "name one controller: a genome file, a run directory, or --gait"),
    ([CHAMPION, "--gait", "sine"], "name one controller"),
    (["absent.npz"], "no genome file or run directory absent.npz"),
    ([CHAMPION, "--out", "card.jpg"], "--out must name a .png file"),
    (["README.md"], "cannot read genome file README.md"),
    (["--gait", "trot"], "invalid choice: 'trot'"),
    (["{tmp}"], "run.json"),
])
def test_bad_input_is_one_line_and_exit_status_2(argv, message, tmp_path, capsys):
    assert main(["gait", *[a.replace("{tmp}", str(tmp_path)) for a in argv]]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sandbox: error: ") and message in err and err.count("\n") == 1


def test_an_invalid_creatures_card_says_so_and_fails_every_part():
    import matplotlib

    matplotlib.use("Agg")
    from sandbox.sim.config import SimConfig
    from sandbox.studies.gait_card import card_text, gait_card, plot_card
    from tests.gait_synthetic import trot

    traj = trot()
    card = gait_card(traj, "broken", SimConfig(), valid=False)
    assert card["gait"] is None and not card["walks"] and not any(p["passed"] for p in card["criterion"])
    assert "became invalid" in card_text(card, traj) and "0 of 7 parts hold" in card_text(card)
    plot_card(traj, card)  # draws the whole recording's footfalls
    good = gait_card(traj, "trot", SimConfig())
    assert good["walks"] and "walks (gait criterion, 7 of 7 parts hold)" in card_text(good, traj)


def test_a_recorded_trajectory_is_judged_as_recorded(tmp_path, capsys):
    assert main(["rollout", "--gait", "sine", "--steps", "5000", "--out", str(tmp_path / "sine.npz")]) == 0
    capsys.readouterr()
    recorded = card_json(capsys, str(tmp_path / "sine.npz"))
    simulated = card_json(capsys, "--gait", "sine")
    assert recorded["recorded"] and not simulated["recorded"] and recorded["sim"] is None
    assert recorded["gait"] == simulated["gait"] and recorded["criterion"] == simulated["criterion"]
    assert main(["gait", str(tmp_path / "sine.npz")]) == 0
    assert "of a 5000-step recording" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["--steps", "500"], "has 500 steps; the gait criterion reads steps 1000-5000"),
    (["--steps", "5000", "--friction", "5"], "a trajectory file is judged as recorded: drop --friction"),
])
def test_a_short_recording_or_a_world_option_on_one_is_refused(argv, message, tmp_path, capsys):
    steps, extra = argv[1], argv[2:]
    assert main(["rollout", "--gait", "zero", "--steps", steps, "--out", str(tmp_path / "t.npz")]) == 0
    capsys.readouterr()
    assert main(["gait", str(tmp_path / "t.npz"), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sandbox: error: ") and message in err and err.count("\n") == 1
