"""`sandbox compare` takes the world options as `evolve` does: every cell evolves in that world,
and the comparison records it."""

import json

from sandbox import cli


def test_compare_evolves_in_the_world_its_options_give_and_records_it(tmp_path):
    out = tmp_path / "cmp"
    assert cli.main(["compare", "--methods", "random_search", "--seeds", "1", "--budget", "400", "--steps", "20",
                     "--population", "4", "--no-motion", "--friction", "5", "--gravity", "moon",
                     "--integrator", "semi_implicit", "--out", str(out), "--json"]) == 0
    world = json.loads((out / "settings.json").read_text())["config"]["sim"]
    assert (world["friction"], world["gravity"], world["integrator"]) == (5.0, 1.62, "semi_implicit")
    # the cell was evolved there: the same seed in the default world scores otherwise
    cell = json.loads((out / "cells" / "random_search-0.json").read_text())
    default = tmp_path / "default"
    assert cli.main(["compare", "--methods", "random_search", "--seeds", "1", "--budget", "400", "--steps", "20",
                     "--population", "4", "--no-motion", "--out", str(default), "--json"]) == 0
    assert json.loads((default / "cells" / "random_search-0.json").read_text())["best_distance"] != cell["best_distance"]


def test_a_world_option_out_of_its_bounds_is_one_line_before_any_file(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert cli.main(["compare", "--methods", "pde", "--seeds", "1", "--friction", "-1", "--out", str(out)]) == 2
    assert "--friction" in capsys.readouterr().err and not out.exists()
