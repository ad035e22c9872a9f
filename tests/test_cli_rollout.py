"""`sandbox rollout` and `sandbox bench` from the command line: fields, files and bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest

from sandbox import cli
from sandbox.genome import Genomes, save_genome
from sandbox.sim.trajectory import Trajectory


def run_cli(*argv):
    return subprocess.run([sys.executable, "-m", "sandbox.cli", *argv], capture_output=True, text=True, timeout=300)


def test_rollout_json_and_trajectory_file(tmp_path, capsys):
    out = tmp_path / "traj.npz"
    assert cli.main(["rollout", "--gait", "sine", "--steps", "90", "--gravity", "moon", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["steps"] == 90 and summary["dt"] == pytest.approx(1 / 60) and summary["valid"] is True
    assert summary["sim"]["gravity"] == 1.62
    traj = Trajectory.load(out)
    assert traj.t.shape == (91,) and traj.torso_pos.shape == (91, 3) and traj.body_pos.shape == (91, 9, 3)
    assert traj.body_quat.shape == (91, 9, 4) and traj.joint_angle.shape == (91, 8) and traj.touch.shape == (91, 4)
    assert np.allclose(np.linalg.norm(traj.body_quat, axis=2), 1.0, atol=1e-5)
    assert np.allclose(traj.torso_pos[-1], summary["final_torso"])
    assert summary["distance"] == pytest.approx(np.linalg.norm(traj.torso_pos[-1, :2] - traj.torso_pos[0, :2]), abs=1e-5)


def test_rollout_of_a_genome_file_matches_the_library(tmp_path, capsys):
    from sandbox.sim.rollout import evaluate_genomes

    genomes = Genomes.random(np.random.default_rng(11), 1)
    path = tmp_path / "g.npz"
    save_genome(path, genomes)
    assert cli.main(["rollout", "--genome", str(path), "--steps", "60", "--json"]) == 0
    distance = json.loads(capsys.readouterr().out)["distance"]
    assert distance == float(evaluate_genomes(genomes, steps=60).distance[0])


def test_disabled_leg_reads_zero_and_goes_passive(tmp_path):
    from sandbox.sim.config import SimConfig
    from sandbox.sim.rollout import rollout

    result = rollout("sine", steps=120, sim=SimConfig(disabled_legs=("FR",)))
    q = result.trajectory.joint_angle
    assert np.ptp(q[:, 0]) > 0.3  # FL still driven
    assert np.ptp(q[:, 2]) < np.ptp(q[:, 0])  # FR only moved passively


@pytest.mark.parametrize("argv, needle", [
    (["rollout", "--mass-scale", "wing=2"], "unknown part"),
    (["rollout", "--mass-scale", "torso=-1"], "positive"),
    (["rollout", "--mass-scale", "torso=abc"], "not a number"),
    (["rollout", "--disable-leg", "XL"], "unknown leg"),
    (["rollout", "--friction", "abc"], "invalid float"),
    (["rollout", "--gravity", "pluto"], "gravity"),
    (["rollout", "--steps", "0"], "steps"),
    (["rollout", "--genome", "/nonexistent.npz"], "not found"),
    (["bench", "--population", "0"], "population"),
    (["nonsense"], "invalid choice"),
])
def test_bad_input_is_one_line_and_exit_2(argv, needle):
    result = run_cli(*argv)
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if line.strip() and "CUDA" not in line]
    assert len(lines) == 1 and needle in lines[0], result.stderr
    assert "Traceback" not in result.stderr


def test_rollout_out_is_atomic_when_it_fails(tmp_path):
    out = tmp_path / "traj.txt"
    result = run_cli("rollout", "--steps", "5", "--out", str(out))
    assert result.returncode == 2 and not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_bench_reports_throughput(capsys):
    assert cli.main(["bench", "--population", "4", "--steps", "20", "--repeats", "1", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["creature_seconds_per_second"] > 0
    assert report["creature_steps_per_second"] == pytest.approx(report["creature_seconds_per_second"] * 60, rel=1e-9)
    assert report["settings"]["population"] == 4


def _strict(text: str):
    def refuse(constant):
        raise AssertionError(f"non-standard JSON constant {constant}")

    return json.loads(text, parse_constant=refuse)


def test_json_output_is_strict_a_non_finite_number_is_null(monkeypatch, capsys):
    """A diverged rollout's NaN distance (or any non-finite number a command prints) is null, as
    strict parsers need; every command's --json goes through `sandbox.files.to_json`."""
    import pathlib

    from sandbox.sim import rollout as rollout_module
    from sandbox.studies.sweep import driver

    summary = rollout_module.RolloutResult.summary
    monkeypatch.setattr(rollout_module.RolloutResult, "summary", lambda self: {**summary(self), "distance": float("nan")})
    assert cli.main(["rollout", "--gait", "zero", "--steps", "3", "--json"]) == 0
    assert _strict(capsys.readouterr().out)["distance"] is None
    monkeypatch.setattr(driver, "report_sweep", lambda out_dir: {"wall_seconds": float("inf")})
    assert cli.main(["sweep", "--report", "unused", "--json"]) == 0
    assert _strict(capsys.readouterr().out) == {"wall_seconds": None}
    commands = pathlib.Path(cli.__file__).parent / "commands"
    assert not [p.name for p in commands.glob("*.py") if "json.dumps" in p.read_text()]
