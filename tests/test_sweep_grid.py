"""Sweep grids: the paper's 480 runs exactly, the TOML format, and every malformed grid refused
with one line and exit status 2 before any cell runs."""

import json

import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.studies.sweep.grid import cell_evolve_config, grid_from_canonical, load_grid, parse_grid

from sweep_helpers import TINY_TOML, write_grid


def test_the_paper_grid_is_its_480_runs():
    """Population 20 for 30 generations and 30 for 20, crossover and mutation in {0, 0.1, 0.2, 0.5, 1}
    without (0, 0), 10 seeds, 500 steps, 15 hidden units."""
    cells = load_grid("paper").cells()
    assert len(cells) == 480
    configs = [cell_evolve_config(c, threads=1) for c in cells]
    rates = {0.0, 0.1, 0.2, 0.5, 1.0}
    seen = {(c.settings.population, c.generations, c.settings.crossover, c.settings.mutation, c.seed) for c in configs}
    expected = {(p, g, cr, mr, s) for p, g in ((20, 30), (30, 20)) for cr in rates for mr in rates
                for s in range(10) if (cr, mr) != (0.0, 0.0)}
    assert seen == expected
    assert {(c.steps, c.settings.hidden_max) for c in configs} == {(500, 15)}
    assert len({c.name for c in cells}) == 480


def test_cells_are_seed_by_seed_and_named_by_what_varies():
    cells = parse_grid(TINY_TOML).cells()
    assert [c.seed for c in cells] == [0] * 6 + [1] * 6
    assert cells[0].name == "population=4_generations=2_crossover=0_mutation=1_seed=0"
    assert all("steps" not in c.name for c in cells)  # one value: not part of the name


def test_settings_and_world_options_reach_the_evolve_config():
    grid = parse_grid("""
seeds = [3, 7]
[grid]
hidden-max = [4]
friction = [5, 20]
gravity = ["moon"]
mass_scale = [{front_legs = 2}]
disabled_legs = [["fr"]]
step = ["child"]
""")
    config = cell_evolve_config(grid.cells()[0], threads=2)
    assert (config.settings.hidden_max, config.settings.step, config.seed, config.threads) == (4, "child", 3, 2)
    assert (config.sim.friction, config.sim.gravity) == (5.0, 1.62)
    assert config.sim.mass_scale == (("front_legs", 2.0),) and config.sim.disabled_legs == ("FR",)
    assert [c.seed for c in grid.cells()] == [3, 3, 7, 7]


def test_the_canonical_form_round_trips_through_json():
    for grid in (load_grid("paper"), parse_grid('seeds = 1\n[grid]\nmass_scale = [{torso = 2}, {legs = 0.5}]\n')):
        again = grid_from_canonical(json.loads(json.dumps(grid.to_dict(), sort_keys=True)))
        assert [c.name for c in again.cells()] == [c.name for c in grid.cells()]
        assert again.cells() == grid.cells()


@pytest.mark.parametrize("text, message", [
    ("seeds = 2\n[grid]\ncrossing = [0.1]\n", "unknown setting 'crossing'"),
    ("seeds = 2\n[grid]\ncrossover = []\n", "non-empty list"),
    ("seeds = 2\n[grid]\ncrossover = 0.1\n", "non-empty list"),
    ("seeds = 2\n[grid]\ncrossover = [1.5]\n", "crossover must be in [0, 1]"),
    ("seeds = 2\n[grid]\npopulation = [\"many\"]\n", "population must be an integer"),
    ("seeds = 2\n[grid]\nfriction = [-1]\n", "friction must be a non-negative number"),
    ("seeds = 2\n[grid]\ngravity = [\"pluto\"]\n", "gravity must be a number or one of"),
    ("seeds = 2\n[grid]\nstep = [\"sideways\"]\n", "step must be one of"),
    ("seeds = 0\n", "seeds must be"),
    ("[grid]\ncrossover = [0.1]\n", "needs seeds"),
    ("seeds = 1\ncolour = 3\n", "unknown grid key 'colour'"),
    ("seeds = 1\n[grid]\nb = [{population = 4}, {generations = 3}]\n", "must name the same settings"),
    ("seeds = 1\n[grid]\nb = [{population = 4}]\npopulation = [5]\n", "on two axes"),
    ("seeds = 1\n[grid]\ncrossover = [0]\nmutation = [0]\n[[exclude]]\ncrossover = 0\n", "no cells"),
    ("seeds = 1\n[grid\n", "not valid TOML"),
])
def test_a_malformed_grid_is_a_usage_error(text, message):
    with pytest.raises(UsageError, match=message.replace("[", r"\[").replace("(", r"\(")):
        parse_grid(text)


def test_the_command_refuses_a_bad_grid_with_one_line_before_any_cell_runs(tmp_path, capsys):
    bad = write_grid(tmp_path, "seeds = 2\n[grid]\nmutation = [0.1, 2]\n")
    assert cli.main(["sweep", "--grid", str(bad), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "out").exists()
    for args in (["--grid", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "o")],
                 ["--grid", "paper"],  # no --out
                 ["--grid", "paper", "--out", str(tmp_path / "o"), "--workers", "0"],
                 ["--grid", "paper", "--out", str(tmp_path / "o"), "--address", "auto"]):  # local engine
        assert cli.main(["sweep", *args]) == 2
        assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "o").exists()


def test_an_existing_directory_of_another_kind_or_grid_is_refused(tmp_path, capsys):
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    grid = write_grid(tmp_path)
    assert cli.main(["sweep", "--grid", str(grid), "--out", str(other)]) == 2
    assert "not a sweep directory" in capsys.readouterr().err
    sweep_dir = tmp_path / "sweep"
    sweep_dir.mkdir()
    (sweep_dir / "sweep.json").write_text(json.dumps({"grid": parse_grid(TINY_TOML.replace("seeds = 2", "seeds = 3"))
                                                     .to_dict()}))
    assert cli.main(["sweep", "--grid", str(grid), "--out", str(sweep_dir)]) == 2
    assert "a sweep of other settings" in capsys.readouterr().err
    assert sorted(p.name for p in sweep_dir.iterdir()) == ["sweep.json"]


def test_report_of_a_directory_without_a_readable_sweep_is_one_line(tmp_path, capsys):
    for content in (None, "{", json.dumps({"grid": {"axes": [["crossover", [{"crossover": 0.1}]]]}})):
        target = tmp_path / f"r{len(content or '')}"
        target.mkdir()
        if content is not None:
            (target / "sweep.json").write_text(content)
        assert cli.main(["sweep", "--report", str(target)]) == 2
        assert capsys.readouterr().err.count("\n") == 1
