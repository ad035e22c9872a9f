"""The evolve-vs-random benchmark at a tiny size: same simulation budget, a complete report."""

import json

import pytest

from sandbox import cli
from sandbox.studies import benchmarks


@pytest.mark.slow
def test_evolve_vs_random_gives_random_search_the_runs_own_budget(tmp_path, capsys):
    out = tmp_path / "bench"
    argv = ["evolve-vs-random", "--seeds", "2", "--population", "5", "--generations", "3", "--steps", "30",
            "--random-count", "40", "--threads", "1", "--out", str(out)]
    assert cli.main(["benchmark", *argv]) == 0
    result = json.loads((out / "benchmark.json").read_text())
    assert [r["seed"] for r in result["rows"]] == [0, 1]
    for row in result["rows"]:
        run = json.loads((out / "runs" / f"seed-{row['seed']:02d}" / "run.json").read_text())
        assert row["simulations"] == run["evaluations"] < 40
        assert row["pde_best"] == max(m["distance"] for m in run["front"])
        # the same-budget sample is the first `simulations` of the 40, so it cannot do better
        assert row["random_same_best"] <= row["random_40_best"]
        # measured apart (time inside the simulator, inside PDE's ask and tell), so they fit in the run
        assert 0 < row["simulation_seconds"] and 0 < row["bookkeeping_seconds"]
        assert row["simulation_seconds"] + row["bookkeeping_seconds"] <= row["run_seconds"]
    assert set(result["summary"]["pde_best"]) == {"median", "q25", "q75", "iqr", "min", "max"}
    same = sum(r["pde_best"] > r["random_same_best"] for r in result["rows"])
    at_40 = sum(r["pde_best"] > r["random_40_best"] for r in result["rows"])
    assert result["pde_beats_random_same"] == same and result["pde_beats_random_40"] == at_40
    assert (f"PDE beats random search (same simulations) in {same} of 2 seeds, random search (40) in {at_40} of 2"
            in capsys.readouterr().out)


def test_random_search_is_a_fixed_stream_of_the_papers_initial_distribution():
    a = benchmarks.random_search(3, 6, steps=20, sim=None, threads=1)
    b = benchmarks.random_search(3, 6, steps=20, sim=None, threads=1)
    assert a.shape == (6,) and list(a) == list(b)
    assert list(benchmarks.random_search(4, 6, steps=20, sim=None, threads=1)) != list(a)
