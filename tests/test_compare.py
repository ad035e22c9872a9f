"""`sandbox compare`: budget accounting, summary files, resumability, bad input."""

import json

from sandbox import cli
from sandbox.compare import CompareConfig, compare
from sandbox.finetune import FinetuneConfig

TINY = CompareConfig(methods=("pde", "lamarckian", "baldwinian"), seeds=2, budget=2400, population=4, steps=20,
                     tune_count=1, every=1, finetune=FinetuneConfig(iterations=1, horizon=10, lr=0.02), grad_cost=4.0)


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
    assert set(saved["mann_whitney_vs_pde"]) == {"lamarckian", "baldwinian"}
    assert saved["grad_cost"] == 4.0
    counts = {m: (sum(c["improved"] for c in cells if c["method"] == m), sum(c["tuned"] for c in cells if c["method"] == m))
              for m in ("lamarckian", "baldwinian")}
    expected = ", ".join(f"{m} {improved} of {tuned}" for m, (improved, tuned) in counts.items())
    assert f"Fine-tunings that raised the 500-step distance: {expected}." in (tmp_path / "cmp" / "compare.md").read_text()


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
