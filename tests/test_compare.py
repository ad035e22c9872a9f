"""`sandbox compare`: budget accounting, summary files, resumability, bad input."""

import json

import pytest

from sandbox import cli
from sandbox.studies.compare import compare, compare_config

TINY = compare_config(("pde", "lamarckian", "baldwinian"), seeds=2, budget=2400, population=4, steps=20,
                      tune_count=1, every=1, iterations=1, horizon=10, lr=0.02, grad_cost=4.0)


@pytest.mark.slow
def test_each_method_stays_within_the_budget_and_the_summary_is_written(tmp_path):
    summary = compare(TINY, tmp_path / "cmp")
    for cell in summary["cells"]:
        assert 0 < cell["simulations"] * TINY.steps <= TINY.budget
    cells = [json.loads(p.read_text()) for p in (tmp_path / "cmp" / "cells").glob("*.json")]
    assert len(cells) == 6
    for cell in cells:
        assert cell["forward_steps"] + 4.0 * cell["differentiated_steps"] == cell["spent"] <= TINY.budget
        assert (cell["differentiated_steps"] > 0) == (cell["method"] != "pde")
        assert cell["front_spread"] == len({p["hidden_units"] for p in cell["front"]})
        assert 0 <= cell["improved"] <= cell["tuned"] and (cell["tuned"] > 0) == (cell["method"] != "pde")
        assert 0 <= cell["non_finite"] <= cell["tuned"]
    for name in ("compare.json", "compare.md", "hypervolume_vs_budget.png", "final_metrics.png"):
        assert (tmp_path / "cmp" / name).stat().st_size > 0
    saved = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    assert set(saved["paired_vs_pde"]) == {"lamarckian", "baldwinian"}
    assert saved["grad_cost"] == 4.0
    counts = {m: (sum(c["improved"] for c in cells if c["method"] == m), sum(c["tuned"] for c in cells if c["method"] == m))
              for m in ("lamarckian", "baldwinian")}
    expected = ", ".join(f"{m} {improved} of {tuned}" for m, (improved, tuned) in counts.items())
    assert f"Fine-tunings that raised the {TINY.steps}-step distance: {expected}." in (tmp_path / "cmp" / "compare.md").read_text()
    assert not [p for p in (tmp_path / "cmp").iterdir() if p.name.startswith(".")]  # no lock left in a finished DIR


def test_a_rerun_skips_finished_cells_and_rejects_other_settings(tmp_path, capsys):
    args = ["compare", "--methods", "pde", "--seeds", "1", "--budget", "400", "--population", "4", "--steps", "20",
            "--grad-cost", "4", "--out", str(tmp_path / "c")]
    assert cli.main(args) == 0
    capsys.readouterr()
    assert cli.main(args) == 0
    assert "skipped (done)" in capsys.readouterr().err
    assert cli.main(args[:-2] + ["--population", "5", "--out", str(tmp_path / "c")]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_bad_input_exits_non_zero_with_one_line(tmp_path, capsys):
    for bad in (["--methods", "pde,magic"], ["--seeds", "0"], ["--lr", "-1"]):
        assert cli.main(["compare", *bad, "--out", str(tmp_path / "x")]) == 2
        assert capsys.readouterr().err.count("\n") == 1


@pytest.mark.slow
def test_a_new_method_is_one_class_and_one_registry_line(tmp_path, monkeypatch):
    """The proof that adding a method to `compare` needs nothing else: the README's toy 'mutate only'
    PDE, with a setting of its own."""
    import dataclasses

    from sandbox.evolution.methods import pde
    from sandbox.evolution.methods import METHODS
    from sandbox.evolution.methods.base import MethodConfig
    from sandbox.evolution.methods.pde import PDE

    class MutateOnly(PDE):  # crossover off: variation by mutation alone
        name = "mutate_only"

        @dataclasses.dataclass(frozen=True)
        class Config(MethodConfig):
            mutation: float = 0.5  # MR, probability and noise std, [0, 1]

        @classmethod
        def build(cls, config, seed):
            return cls(pde.PDEConfig(population=config.population, hidden_max=config.hidden_max, crossover=0.0,
                                     mutation=config.mutation))

    monkeypatch.setitem(METHODS, "mutate_only", MutateOnly)
    config = compare_config(("pde", "mutate_only", "random_search"), seeds=2, budget=600, population=4, steps=20,
                            grad_cost=4.0)
    summary = compare(config, tmp_path / "cmp")
    assert summary["methods"] == ["pde", "mutate_only", "random_search"]
    assert set(summary["paired_vs_pde"]) == {"mutate_only", "random_search"}
    cells = {(c["method"], c["seed"]): c for c in summary["cells"]}
    assert cells[("mutate_only", 0)]["front"] != cells[("pde", 0)]["front"]
    for cell in summary["cells"]:
        assert 0 < cell["simulations"] * config.steps <= config.budget


def test_compare_rescores_with_the_configured_episode_length(tmp_path):
    """Pure PDE's final population re-scored at the run's own 20 steps gives the run's own distances."""
    config = compare_config(("pde",), seeds=1, budget=400, population=4, steps=20, grad_cost=4.0)
    compare(config, tmp_path / "cmp")
    cell = json.loads((tmp_path / "cmp" / "cells" / "pde-0.json").read_text())
    assert cell["best_distance"] == cell["history"][-1]["best_distance"]
    assert cell["hypervolume"] == cell["history"][-1]["hypervolume"]


@pytest.mark.parametrize("bad", [["--every", "0"], ["--tune-count", "0"], ["--budget", "nan"], ["--budget", "inf"],
                                 ["--grad-cost", "inf"], ["--steps", "100000000"], ["--methods", ""]])
def test_invalid_settings_are_refused_before_anything_is_written(tmp_path, capsys, bad):
    assert cli.main(["compare", *bad, "--out", str(tmp_path / "x")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "x").exists()


def test_a_corrupt_settings_file_or_cell_is_a_one_line_error_naming_the_file(tmp_path, capsys):
    args = ["compare", "--methods", "pde", "--seeds", "1", "--budget", "400", "--population", "4", "--steps", "20",
            "--grad-cost", "4", "--out", str(tmp_path / "c")]
    assert cli.main(args) == 0
    cell = tmp_path / "c" / "cells" / "pde-0.json"
    text = cell.read_text()
    cell.write_text(text[: len(text) // 2])
    capsys.readouterr()
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pde-0.json" in err
    cell.write_text(text.replace('"seed": 0', '"seed": 5'))
    assert cli.main(args) == 2 and "pde-0.json" in capsys.readouterr().err
    (tmp_path / "c" / "settings.json").write_text("{")
    assert cli.main(args) == 2 and "settings.json" in capsys.readouterr().err


def test_a_foreign_non_empty_directory_is_refused(tmp_path, capsys):
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "notes.txt").write_text("mine")
    assert cli.main(["compare", "--methods", "pde", "--seeds", "1", "--grad-cost", "4", "--out",
                     str(tmp_path / "c")]) == 2
    assert "no settings.json" in capsys.readouterr().err


@pytest.mark.slow
def test_the_local_engine_gives_the_serial_cells(tmp_path, capsys):
    """Cells run in worker processes and written by the driver equal the cells run here, apart from
    wall times and where they ran."""
    base = ["compare", "--methods", "pde,lamarckian,random_search", "--seeds", "2", "--budget", "2400",
            "--population", "4", "--steps", "20", "--tune-count", "1", "--every", "1", "--iterations", "1",
            "--horizon", "10", "--grad-cost", "4"]
    assert cli.main([*base, "--out", str(tmp_path / "serial")]) == 0
    assert cli.main([*base, "--engine", "local", "--workers", "2", "--out", str(tmp_path / "local")]) == 0

    def cells(d):
        def strip(cell):
            cell = {k: v for k, v in cell.items() if k not in ("wall_seconds", "host")}
            cell["history"] = [{k: v for k, v in h.items() if k != "wall_seconds"} for h in cell["history"]]
            return cell
        return {p.name: strip(json.loads(p.read_text())) for p in (d / "cells").glob("*.json")}

    serial, local = cells(tmp_path / "serial"), cells(tmp_path / "local")
    assert len(serial) == 6 and serial == local
    assert "host" in json.loads((tmp_path / "local" / "cells" / "pde-0.json").read_text())
    assert cli.main([*base, "--workers", "2", "--out", str(tmp_path / "x")]) == 2  # --workers needs an engine


@pytest.mark.slow
def test_grad_cost_defaults_to_the_measured_constant_and_is_measured_only_when_asked_and_needed(tmp_path, monkeypatch):
    """Same command, same budgets: no --grad-cost means GRAD_COST; 'measure' measures, but not for
    methods that never take a gradient."""
    from sandbox.grad.timing import GRAD_COST
    from sandbox.studies.compare import study as compare_study

    def no_measuring(*args):
        raise AssertionError("measured")

    monkeypatch.setattr(compare_study, "measure_grad_cost", no_measuring)
    small = ["--seeds", "1", "--budget", "400", "--population", "4", "--steps", "20"]
    assert cli.main(["compare", "--methods", "pde", *small, "--out", str(tmp_path / "a")]) == 0
    saved = json.loads((tmp_path / "a" / "settings.json").read_text())
    assert saved["grad_cost"] == GRAD_COST and saved["bench"] is None and "given" in saved["grad_cost_source"]
    assert cli.main(["compare", "--methods", "pde,random_search", *small, "--grad-cost", "measure", "--out",
                     str(tmp_path / "b")]) == 0
    assert "not measured" in json.loads((tmp_path / "b" / "settings.json").read_text())["grad_cost_source"]
    monkeypatch.setattr(compare_study, "measure_grad_cost", lambda sim, steps: {"grad_cost": 3.0, "bench": {}})
    config = compare_config(("lamarckian",), seeds=1, budget=2000, population=4, steps=20,
                            tune_count=1, iterations=1, horizon=10, grad_cost=None)
    assert compare(config, tmp_path / "c")["grad_cost"] == 3.0


def test_a_method_option_none_of_the_compared_methods_takes_is_refused(tmp_path, capsys):
    assert cli.main(["compare", "--methods", "pde,random_search", "--lr", "0.1", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--lr is a setting of none of the methods compared" in err
    assert not (tmp_path / "x").exists()


def test_each_method_gets_its_own_settings_and_a_resume_must_keep_them(tmp_path, capsys):
    args = ["compare", "--methods", "pde,lamarckian", "--seeds", "1", "--budget", "1200", "--population", "4",
            "--steps", "20", "--tune-count", "1", "--iterations", "1", "--horizon", "10", "--grad-cost", "4"]
    assert cli.main([*args, "--out", str(tmp_path / "c")]) == 0
    settings = json.loads((tmp_path / "c" / "settings.json").read_text())["method_settings"]
    assert settings["lamarckian"]["horizon"] == 10 and "horizon" not in settings["pde"]
    capsys.readouterr()
    assert cli.main([*args[:-2], "--lr", "0.5", "--grad-cost", "4", "--out", str(tmp_path / "c")]) == 2
    assert "other settings of lamarckian" in capsys.readouterr().err
