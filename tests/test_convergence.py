"""`sandbox convergence`: the study runs end to end at a tiny size, resumes to the same files, and
its measures and targets say what they should on known motions."""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.sim.config import SimConfig
from sandbox.sim.morphology import load_morphology
from sandbox.sim.rollout import rollout
from sandbox.studies.convergence import measure
from sandbox.studies.convergence.cells import SANDBOX
from sandbox.studies.convergence.config import TINY, ConvergenceConfig
from sandbox.studies.convergence.report import ensemble, targets

MORPH = load_morphology()


def test_standing_creature_carries_its_whole_weight_on_its_feet():
    """The corners' spring forces of a standing creature add up to its weight, all of it on the feet."""
    cfg = SimConfig()
    traj = rollout("zero", steps=120, sim=cfg).trajectory
    loads = measure.spring_loads(traj, MORPH.body_half_extents, cfg.contact_stiffness)[60:]  # settled
    weight = MORPH.total_mass * cfg.gravity
    assert abs(loads.sum(1).mean() / weight - 1.0) < 0.01
    assert loads[:, 4].max() == 0.0 and np.allclose(loads[:, :4].mean(0) / weight, 0.25, atol=0.02)


def test_the_trot_kneels_on_its_back_upper_limbs_and_the_measure_says_so():
    """The sine trot folds its back legs until their upper limbs touch the ground (docs/studies/convergence.md):
    part of the weight on boxes that are not feet; a resting creature has none of that."""
    half, weight = MORPH.body_half_extents, MORPH.total_mass * 9.81
    trot = rollout("sine", steps=600).trajectory
    loads = measure.spring_loads(trot, half, SimConfig().contact_stiffness)
    figures = measure.measure(trot, loads, weight, half, 200, True)
    assert figures["other_load"] > 0.1 and len(figures["windows"]) == 3 and figures["still_moving"]
    rest = rollout("off", steps=600).trajectory  # folded onto its lower limbs, at rest
    figures = measure.measure(rest, measure.spring_loads(rest, half, SimConfig().contact_stiffness), weight, half,
                              200, True)
    assert figures["other_load"] == 0.0 and not figures["still_moving"] and abs(figures["feet_load"] - 1) < 0.05


def _cell(distances, moving, sine=5.0, windows=(5.0, 5.0)):
    motions = {f"seed_{k:03d}": {"distance_episode": d, "distance": d, "still_moving": m, "slide_ratio": 0.1,
                                 "feet_load": 1.0} for k, (d, m) in enumerate(zip(distances, moving))}
    motions["champion"] = {"distance_episode": 1.0}
    motions["sine"] = {"distance_episode": sine, "windows": list(windows)}
    return {"motions": motions}


def test_ensemble_change_ratio_and_agreement_on_synthetic_cells():
    names = [f"seed_{k:03d}" for k in range(4)]
    default = _cell([2.0, 4.0, 6.0, 8.0], [True, True, False, False])
    finer = _cell([2.2, 4.0, 5.4, 8.8], [True, False, False, False])
    row = ensemble(finer, default, names)
    assert row["median_abs_change"] == pytest.approx(0.1)  # changes 0.1, 0, 0.1, 0.1
    assert row["moving_agreement"] == 0.75 and row["spearman"] == pytest.approx(1.0)
    assert row["median_ratio"] == pytest.approx(1.05)


def test_targets_pass_and_fail_where_the_figures_say():
    config = ConvergenceConfig(substeps=(8, 32), mujoco=False, fine_runs=0)
    names = ["champion"] + [f"seed_{k:03d}" for k in range(4)]
    default = _cell([2.0, 4.0, 6.0, 8.0], [True] * 4, sine=5.0, windows=(5.0, 5.0))
    good = _cell([2.0, 4.1, 6.1, 8.1], [True] * 4, sine=5.2, windows=(5.2, 5.1))
    met = {t["target"]: t["met"] for t in targets(config, {(SANDBOX, 8): default, (SANDBOX, 32): good}, [], [], names)}
    assert all(met.values()), met
    bad = _cell([3.0, 6.0, 9.0, 12.0], [False] * 4, sine=2.5, windows=(5.0, 6.0))
    met = {t["target"]: t["met"] for t in targets(config, {(SANDBOX, 8): default, (SANDBOX, 32): bad}, [], [], names)}
    assert not any(met.values()), met


def test_config_refuses_a_list_without_the_default_and_4x_finer_step():
    with pytest.raises(Exception, match="substeps must include"):
        ConvergenceConfig(substeps=(8, 16))


@pytest.mark.parametrize("runs", [0, 1, -3, True])
def test_too_few_reference_runs_are_one_line_before_any_file(runs, tmp_path, capsys):
    with pytest.raises(Exception, match="runs must be an integer of at least 2"):
        ConvergenceConfig(runs=runs, fine_runs=0)
    if not isinstance(runs, bool):
        assert cli.main(["convergence", "--tiny", "--runs", str(runs), "--out", str(tmp_path / "c")]) == 2
        assert "runs must be" in capsys.readouterr().err and not (tmp_path / "c").exists()


@pytest.mark.slow
def test_tiny_study_runs_resumes_to_the_same_report_and_refuses_other_settings(tmp_path, capsys):
    out = tmp_path / "conv"
    assert cli.main(["convergence", "--tiny", "--out", str(out), "--threads", "1"]) == 0
    summary = json.loads((out / "convergence.json").read_text())
    assert [t["target"] for t in summary["targets"]][0].startswith("sine trot")
    cells = sorted(p.name for p in (out / "cells").iterdir())
    assert len(cells) == len(TINY.substeps) + 1 + len(TINY.mujoco_substeps) + 3  # + the perturbed world
    assert (out / "convergence.png").stat().st_size > 0 and (out / "reference" / "champion.npz").exists()
    first = {p.name: p.read_bytes() for p in (out / "cells").iterdir()}
    (out / "convergence.md").unlink()
    assert cli.main(["convergence", "--tiny", "--out", str(out), "--threads", "1"]) == 0  # resumes: no cell re-run
    assert {p.name: p.read_bytes() for p in (out / "cells").iterdir()} == first
    assert (out / "convergence.md").exists()
    assert cli.main(["convergence", "--tiny", "--no-mujoco", "--out", str(out)]) == 2
    assert "other settings" in capsys.readouterr().err
    assert cli.main(["convergence", "--tiny", "--substeps", "4", "--out", str(tmp_path / "x")]) == 2
