"""The estimator diagnostics at a tiny size: every (set, horizon, estimator) row, costs as counted,
cosines in range, the same seed the same rows, and the script writes its directory or one error line."""

import json
import math
import subprocess
import sys

import pytest

from sandbox.studies import estimator_study

pytestmark = pytest.mark.slow


def test_tiny_study_has_every_row_with_counted_costs_and_repeats_bit_for_bit():
    config = estimator_study.EstimatorStudyConfig.tiny()
    rows = estimator_study.study(config)
    assert len(rows) == 2 * len(config.horizons) * len(config.estimators)  # random and champion sets
    for r in rows:
        assert -1 <= r["cosine_q1"] <= r["cosine_median"] <= r["cosine_q3"] <= 1
        per_step = {"pathwise": config.grad_cost, "smoothed": r["samples"] * config.grad_cost,
                    "zeroth": 2 * r["samples"], "alpha": 2 * r["samples"] * config.grad_cost}[r["estimator"]]
        assert math.isclose(r["cost"], per_step * r["steps"])
        assert (r["alpha_median"] is not None) == (r["estimator"] == "alpha")
    assert estimator_study.study(config) == rows
    table = estimator_study.estimator_markdown(rows, config)
    assert table.count("\n") == 2 + 2 * len(config.horizons)


def test_script_writes_its_directory_and_rejects_a_used_one(tmp_path):
    out = tmp_path / "study"
    script = ["scripts/gradient_estimators.py", "--size", "tiny", "--threads", "1", "--out", str(out)]
    assert subprocess.run([sys.executable, *script], capture_output=True).returncode == 0
    saved = json.loads((out / "study.json").read_text())
    assert saved["rows"] and (out / "study.png").stat().st_size > 0 and "| genomes |" in (out / "study.md").read_text()
    again = subprocess.run([sys.executable, *script], capture_output=True, text=True)
    assert again.returncode == 2 and again.stderr.count("\n") == 1
