"""Replay determinism: the frames `sandbox view` animates are exactly those `sandbox rollout --out`
records for the same genome and options, for a genome file and for a `sandbox evolve` run member.

No rounding stands between them: the simulator computes in float32 and records those values
widened to float64; the page's keys are the same float64 values, packed by umsgpack as IEEE doubles
(its default), so the decoded keys equal the recording bit for bit, and three.js's Float32Array
keyframe buffers hold the simulator's own float32 values.
"""

import json

import numpy as np
import pytest

from sandbox import cli
from sandbox.genome import Genomes, save_genome
from sandbox.sim.morphology import ASSETS_DIR, BODY_NAMES, LEG_NAMES
from sandbox.sim.trajectory import Trajectory
from sandbox.viewer import html

STEPS = 40
PERTURBED = ["--friction", "5", "--gravity", "moon", "--mass-scale", "front_legs=2", "--disable-leg", "FR"]


def view_tracks(tmp_path, args: list[str]) -> dict:
    """The decoded animation tracks of the page `sandbox view ARGS --html` writes."""
    page = tmp_path / "view.html"
    assert cli.main(["view", *args, "--html", str(page)]) == 0
    return html.animation_tracks(html.read_commands(page.read_text()))


def rollout_trajectory(tmp_path, args: list[str]) -> Trajectory:
    """The trajectory `sandbox rollout ARGS --out` records."""
    out = tmp_path / "traj.npz"
    assert cli.main(["rollout", *args, "--out", str(out)]) == 0
    return Trajectory.load(out)


def rollout_distance(capsys, args: list[str]) -> float:
    """The distance `sandbox rollout ARGS --json` prints."""
    capsys.readouterr()
    assert cli.main(["rollout", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)["distance"]


def assert_same_frames(tracks: dict, traj: Trajectory) -> None:
    """Every body's position and quaternion keys are the recorded ones, exactly; so are the contacts."""
    for recorded in (traj.body_pos, traj.body_quat):  # float32 values, so float32 keys lose nothing
        np.testing.assert_array_equal(recorded.astype(np.float32).astype(np.float64), recorded)
    for b, body in enumerate(BODY_NAMES):
        track = tracks[f"/meshcat/creature/bodies/{body}"]
        position, quaternion = np.array(track["position"]), np.array(track["quaternion"])
        assert position.dtype == np.float64 and position.shape == traj.body_pos[:, b].shape
        np.testing.assert_array_equal(position, traj.body_pos[:, b])
        np.testing.assert_array_equal(quaternion, traj.body_quat[:, b])
    for l, leg in enumerate(LEG_NAMES):
        assert tracks[f"/meshcat/creature/bodies/{leg}_lower/contact"]["visible"] == list(traj.touch[:, l] > 0.5)


@pytest.fixture(scope="module")
def genome_file(tmp_path_factory):
    """A random genome (the paper's initial distribution) with a few hidden units."""
    path = tmp_path_factory.mktemp("genome") / "g.npz"
    save_genome(path, Genomes.random(np.random.default_rng(7), 1))
    return path


@pytest.mark.parametrize("options", [[], PERTURBED], ids=["default", "perturbed"])
def test_view_shows_the_frames_rollout_records(tmp_path, genome_file, options):
    """`sandbox view G --steps N OPTS --html` animates `sandbox rollout --genome G --steps N OPTS --out`."""
    steps = ["--steps", str(STEPS)]
    tracks = view_tracks(tmp_path, [str(genome_file), *steps, *options])
    traj = rollout_trajectory(tmp_path, ["--genome", str(genome_file), *steps, *options])
    assert len(traj.t) == STEPS + 1
    assert_same_frames(tracks, traj)
    if options:  # the options reached the simulator: the perturbed run differs from the default one
        default = rollout_trajectory(tmp_path, ["--genome", str(genome_file), *steps])
        assert not np.array_equal(default.body_pos, traj.body_pos)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A real tiny `sandbox evolve` run: population 6, 2 generations, 40 steps."""
    out = tmp_path_factory.mktemp("evolve") / "run"
    assert cli.main(["evolve", "--population", "6", "--generations", "2", "--steps", str(STEPS),
                     "--seed", "3", "--threads", "2", "--out", str(out)]) == 0
    return out


def test_run_json_has_the_keys_view_reads(run_dir):
    """run.json's front entries carry hidden_units, distance and a relative genome path; its config
    carries the steps and the simulator settings that `view RUN_DIR` re-simulates with."""
    run = json.loads((run_dir / "run.json").read_text())
    assert run["config"]["steps"] == STEPS and isinstance(run["config"]["sim"], dict)
    assert run["front"]
    for entry in run["front"]:
        assert {"hidden_units", "distance", "genome"} <= set(entry)
        assert not entry["genome"].startswith("/") and (run_dir / entry["genome"]).is_file()


@pytest.mark.parametrize("options", [[], ["--gravity", "jupiter"]], ids=["run_settings", "jupiter"])
def test_view_of_a_run_member_is_that_genomes_rollout(tmp_path, run_dir, capsys, options):
    """`view RUN_DIR --member K [OPTS]` replays the K-th front member by hidden units, with the run's
    steps and simulator settings changed by OPTS; unperturbed, it re-scores to the distance evolution
    recorded."""
    run = json.loads((run_dir / "run.json").read_text())
    front = sorted(run["front"], key=lambda entry: entry["hidden_units"])
    member = len(front) - 1
    genome = run_dir / front[member]["genome"]
    tracks = view_tracks(tmp_path, [str(run_dir), "--member", str(member), *options])
    traj = rollout_trajectory(tmp_path, ["--genome", str(genome), "--steps", str(STEPS), *options])
    assert_same_frames(tracks, traj)
    if options:
        return
    # A batched evaluation (one world per genome) and a lone rollout agree to the last bit.
    assert rollout_distance(capsys, ["--genome", str(genome), "--steps", str(STEPS)]) == front[member]["distance"]


WORLD_OPTION_VALUES = {  # one valid value of every world option of `add_sim_arguments`
    "--friction": "5", "--friction-model": "box", "--friction-reference-load": "10", "--gravity": "moon",
    "--mass-scale": "torso=2", "--disable-leg": "FR", "--drop-height": "0.1", "--substeps": "4",
    "--contact-smoothing": "0.001", "--touch": "force", "--hidden-activation": "tanh", "--angle-encoding": "unit",
    "--joint-orientation": "both", "--sensor-delay": "2", "--clock-frequency": "1",
    "--touch-filter": "0.05", "--motor-targets": "position", "--position-gain": "5",
    "--mjcf": str(ASSETS_DIR / "quadruped.xml"), "--integrator": "semi_implicit",
}


def test_every_world_option_given_with_a_trajectory_file_is_refused_by_name(tmp_path, capsys):
    """A recorded trajectory is shown as recorded: any world option (or --steps) would be silently
    ignored, so each is refused in one line that names it, and no page is written."""
    import argparse

    from sandbox.sim.config import add_sim_arguments

    probe = argparse.ArgumentParser()
    add_sim_arguments(probe)
    assert set(WORLD_OPTION_VALUES) == {a.option_strings[0] for a in probe._actions if a.dest != "help"}
    rollout_trajectory(tmp_path, ["--gait", "sine", "--steps", "5"])
    page = tmp_path / "p.html"
    for option, value in [*WORLD_OPTION_VALUES.items(), ("--steps", "5")]:
        capsys.readouterr()
        assert cli.main(["view", str(tmp_path / "traj.npz"), option, value, "--html", str(page)]) == 2, option
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "recorded trajectory" in err and f" {option} apply" in err, err
    assert not page.exists()
