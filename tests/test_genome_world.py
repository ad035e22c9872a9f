"""A genome carries its world: every saved genome records the SimConfig it was evolved or tuned in,
and the commands replay it there unless world options say otherwise (and then say so)."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.genome import Genomes, load_genome, save_genome
from sandbox.sim.genome_files import load_genome_world
from sandbox.sim.config import SimConfig

MOON = ["--gravity", "moon"]
STEPS = 60


@pytest.fixture(scope="module")
def moon_run(tmp_path_factory):
    """A tiny evolve run on the moon: its directory, a front member's genome and its recorded distance."""
    out = tmp_path_factory.mktemp("runs") / "moon"
    assert cli.main(["evolve", *MOON, "--population", "5", "--generations", "2", "--steps", str(STEPS),
                     "--out", str(out)]) == 0
    member = json.loads((out / "run.json").read_text())["front"][0]
    return out, out / member["genome"], member["distance"]


def test_a_saved_world_loads_back_and_a_file_without_one_has_none(tmp_path):
    genomes = Genomes.random(np.random.default_rng(0), 1)
    world = SimConfig(gravity=3.71, mass_scale=(("torso", 2.0),), disabled_legs=("FR",))
    save_genome(tmp_path / "with.npz", genomes, sim=world)
    save_genome(tmp_path / "without.npz", genomes)
    assert load_genome_world(tmp_path / "with.npz") == world
    assert load_genome_world(tmp_path / "without.npz") is None
    np.testing.assert_array_equal(load_genome(tmp_path / "with.npz").w_ih, genomes.w_ih)


@pytest.mark.parametrize("entry, pattern", [
    (np.array("not json"), r"entry sim is not the JSON of a world"),
    (np.array("[1]"), r"entry sim is not the JSON of a world"),
    (np.array('{"gravity": -1}'), r"entry sim: gravity must be"),
    (np.array('{"wind": 3}'), r"entry sim: unknown simulator settings: wind"),
    (np.zeros(3), r"entry sim is not the JSON of a world"),
])
def test_a_damaged_world_entry_is_refused_naming_the_file(tmp_path, entry, pattern):
    genomes = Genomes.random(np.random.default_rng(0), 1)
    path = tmp_path / "g.npz"
    np.savez(path, w_ih=genomes.w_ih[0], w_ho=genomes.w_ho[0], rho=genomes.rho[0], sim=entry)
    with pytest.raises(UsageError, match=r"genome file .*g\.npz.*" + pattern):
        load_genome_world(path)


def test_every_genome_of_a_run_records_the_runs_world(moon_run):
    out, _, _ = moon_run
    worlds = {load_genome_world(p) for p in (out / "genomes").glob("*.npz")}
    assert worlds == {SimConfig(gravity=1.62)}


def test_rollout_replays_a_genome_in_its_own_world_and_matches_the_run(moon_run, capsys):
    _, genome, recorded = moon_run
    assert cli.main(["rollout", "--genome", str(genome), "--steps", str(STEPS), "--json"]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["sim"]["gravity"] == 1.62 and summary["distance"] == pytest.approx(recorded, abs=1e-6)
    assert "override" not in captured.err


def test_world_options_override_the_saved_world_and_say_so_in_one_line(moon_run, capsys):
    _, genome, _ = moon_run
    assert cli.main(["rollout", "--genome", str(genome), "--steps", str(STEPS), "--gravity", "earth",
                     "--friction", "5", "--json"]) == 0
    captured = capsys.readouterr()
    notes = [line for line in captured.err.splitlines() if "override" in line]
    assert notes == [f"sandbox: --gravity, --friction override the world saved with {genome} "
                     "(gravity 1.62 -> 9.81; friction 20 -> 5)"]
    summary = json.loads(captured.out)
    assert summary["sim"]["gravity"] == 9.81 and summary["sim"]["friction"] == 5.0
    # an option that repeats the saved world overrides nothing
    assert cli.main(["rollout", "--genome", str(genome), "--steps", "5", *MOON]) == 0
    assert "override" not in capsys.readouterr().err


def test_a_genome_without_a_world_replays_in_the_default_one_silently(tmp_path, capsys):
    path = tmp_path / "old.npz"
    save_genome(path, Genomes.random(np.random.default_rng(3), 1))
    assert cli.main(["rollout", "--genome", str(path), "--steps", "5", *MOON, "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["sim"]["gravity"] == 1.62 and "override" not in captured.err


def test_robustness_perturbs_the_genomes_own_world(moon_run, capsys):
    _, genome, _ = moon_run
    assert cli.main(["robustness", str(genome), "--steps", "20", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["base"]["gravity"] == 1.62
    assert record["worlds"]["unchanged"]["gravity"] == 1.62 and record["worlds"]["friction 5"]["gravity"] == 1.62


def test_grad_and_view_use_the_genomes_world(moon_run, tmp_path, capsys):
    _, genome, _ = moon_run
    assert cli.main(["grad", "--genome", str(genome), "--steps", "20", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["sim"]["gravity"] == 1.62
    from sandbox.commands import view

    args = cli.build_parser("view").parse_args(["view", str(genome), "--html", str(tmp_path / "p.html")])
    assert view.load_source(args).sim == SimConfig(gravity=1.62)


def test_finetune_replays_in_the_genomes_world_and_saves_it_with_the_tuned_genome(moon_run, tmp_path, capsys):
    _, genome, _ = moon_run
    out = tmp_path / "tuned.npz"
    assert cli.main(["finetune", "--genome", str(genome), "--steps", "20", "--iterations", "1", "--out", str(out),
                     "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["sim"]["gravity"] == 1.62
    assert load_genome_world(out) == SimConfig(gravity=1.62)
