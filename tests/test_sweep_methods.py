"""A sweep grid with `method` as an axis: per-method axes in [grid.NAME], each cell's settings checked
against its method, and a tiny sweep of PDE and a hybrid whose cells are ordinary evolve runs."""

import json

import pandas as pd
import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.studies.sweep.grid import cell_evolve_config, grid_from_canonical, parse_grid

HYBRIDS = """\
seeds = 2
[grid]
method = ["pde", "lamarckian", "baldwinian"]
crossover = [0.1, 0.2]
[grid.lamarckian]
lr = [0.01, 0.05]
[grid.baldwinian]
lr = [0.02]
tune_count = [1]
"""


def test_per_method_axes_multiply_only_their_methods_cells():
    grid = parse_grid(HYBRIDS)
    cells = grid.cells()
    by_method = {m: [c for c in cells if c.settings["method"] == m] for m in ("pde", "lamarckian", "baldwinian")}
    assert [len(by_method[m]) for m in by_method] == [2 * 2, 2 * 2 * 2, 2 * 2]  # x 2 seeds
    assert {c.settings["lr"] for c in by_method["lamarckian"]} == {0.01, 0.05}
    assert all("lr" not in c.settings for c in by_method["pde"])
    assert "method=lamarckian_crossover=0.1_lr=0.05_seed=1" in {c.name for c in cells}
    config = cell_evolve_config(next(c for c in by_method["baldwinian"] if c.seed == 1), threads=1)
    assert (config.method, config.settings.lr, config.settings.tune_count, config.seed) == ("baldwinian", 0.02, 1, 1)
    assert config.settings.crossover in (0.1, 0.2)
    assert grid_from_canonical(json.loads(json.dumps(grid.to_dict()))) == grid  # what sweep.json records


def test_a_grid_without_method_keeps_its_canonical_form():
    assert set(parse_grid("seeds = 1\n[grid]\ncrossover = [0.1, 0.2]\n").to_dict()) == {"axes", "seeds", "exclude"}


@pytest.mark.parametrize("text, message", [
    ('seeds = 1\n[grid]\nmethod = ["nsga2"]\ncrossover = [0.1]\n', "nsga2 has no setting 'crossover'"),
    ('seeds = 1\n[grid]\nmethod = ["pde"]\n[grid.lamarckian]\nlr = [0.1]\n', "not on the method axis"),
    ('seeds = 1\n[grid]\nmethod = ["pde", "walk"]\n', "method must be one of"),
    ('seeds = 1\n[grid]\nmethod = ["lamarckian"]\n[grid.lamarckian]\nlr = [-1.0]\n', "lr must be a positive"),
    ('seeds = 1\n[grid]\nmethod = ["lamarckian"]\nlr = [0.1]\n[grid.lamarckian]\nlr = [0.2]\n', "on two axes"),
])
def test_a_setting_its_method_lacks_or_a_bad_value_is_refused_when_the_grid_is_read(text, message):
    with pytest.raises(UsageError, match=message):
        parse_grid(text)


@pytest.mark.slow
def test_a_sweep_of_pde_and_a_hybrid_writes_a_run_per_cell_with_its_method(tmp_path):
    (tmp_path / "grid.toml").write_text('seeds = 1\n[grid]\nmethod = ["pde", "lamarckian"]\npopulation = [4]\n'
                                        'generations = [2]\nsteps = [20]\n[grid.lamarckian]\n'
                                        'iterations = [1]\nhorizon = [10]\ntune_count = [1]\n')
    out = tmp_path / "sweep"
    assert cli.main(["sweep", "--grid", str(tmp_path / "grid.toml"), "--out", str(out)]) == 0
    table = pd.read_csv(out / "sweep.csv", keep_default_na=False)
    assert table["method"].tolist() == ["pde", "lamarckian"]
    assert table["iterations"].tolist() == ["", "1"]  # a method setting's column, empty for pde
    run = json.loads((out / "runs" / "method=lamarckian_seed=0" / "run.json").read_text())
    assert run["config"]["method"] == "lamarckian" and run["config"]["lamarckian"]["horizon"] == 10
    assert run["evaluations"] == table["simulations"].tolist()[1] and (out / "runs" / "method=lamarckian_seed=0" /
                                                                        "evaluations.csv").is_file()
