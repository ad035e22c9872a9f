"""`sandbox view --compare-engine mujoco`: one genome in both engines, one scene (`sandbox.viewer.engines`),
checked on the page's decoded meshcat commands, without a browser."""

import pathlib
import sys

import numpy as np
import pytest

from sandbox.cli import main
from sandbox.genome import load_genome
from sandbox.sim import mujoco_engine
from sandbox.sim.config import SimConfig
from sandbox.sim.morphology import BODY_NAMES, LEG_NAMES, load_morphology
from sandbox.viewer import engines, html, scene

CHAMPION = pathlib.Path(__file__).resolve().parents[1] / "assets" / "champion.npz"
SIM = SimConfig(touch="contact", hidden_activation="logistic")  # the readings the champion was evolved with
STEPS = 40


@pytest.fixture(scope="module")
def recorded():
    return engines.engine_trajectories(load_genome(CHAMPION), STEPS, SIM)


@pytest.fixture(scope="module")
def commands(recorded):
    return html.read_commands(html.views_html(engines.engine_views(*recorded)))


def test_mujocos_recording_is_in_the_sandboxs_layout_from_the_same_start(recorded):
    """Both start from one pose: box centres, orientations (x, y, z, w) and joint angles of sample 0
    agree; MuJoCo's distance is its recorded torso's, and it samples every control step."""
    sandbox, mujoco = recorded
    assert mujoco.body_pos.shape == sandbox.body_pos.shape == (STEPS + 1, len(BODY_NAMES), 3)
    np.testing.assert_array_equal(mujoco.t, sandbox.t)
    np.testing.assert_allclose(mujoco.body_pos[0], sandbox.body_pos[0], atol=1e-5)
    np.testing.assert_allclose(mujoco.body_quat[0], sandbox.body_quat[0], atol=1e-5)
    np.testing.assert_allclose(mujoco.joint_angle[0], sandbox.joint_angle[0], atol=1e-6)
    run = mujoco_engine.rollout(load_genome(CHAMPION), STEPS, SIM)
    np.testing.assert_array_equal(mujoco.torso_pos, run.torso_path)
    assert np.abs(mujoco.body_pos[-1] - mujoco.body_pos[0]).max() > 0.05  # it moved


def test_the_compare_scene_has_both_creatures_boxes_the_mujoco_one_tinted(commands):
    objects = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}
    morph = load_morphology()
    for b, body in enumerate(BODY_NAMES):
        colour = scene.rgb_hex(morph.body_rgba[b])
        assert objects[f"/meshcat/sandbox/bodies/{body}"]["materials"][0]["color"] == colour
        tinted = objects[f"/meshcat/mujoco/bodies/{body}"]["materials"][0]["color"]
        assert tinted == scene.tinted(colour, engines.MUJOCO_TINT) != colour
    for name in ("sandbox", "mujoco"):
        assert all(f"/meshcat/{name}/bodies/{leg}_lower/contact" in objects for leg in LEG_NAMES)
        assert objects[f"/meshcat/{name}/path"]["object"]["type"] == "Line"
        assert f"/meshcat/{name}/label/sign" in objects


def test_the_compare_animation_replays_both_engines_frames_in_step(recorded, commands):
    """Every body of both creatures is keyed with its own engine's recorded poses, sideways apart by
    ENGINE_SPACING, over the same frames."""
    tracks = html.animation_tracks(commands)
    for name, traj, y in (("sandbox", recorded[0], 0.5), ("mujoco", recorded[1], -0.5)):
        offset = np.array([0.0, y * engines.ENGINE_SPACING, 0.0])
        for b, body in enumerate(BODY_NAMES):
            track = tracks[f"/meshcat/{name}/bodies/{body}"]
            np.testing.assert_allclose(track["position"], traj.body_pos[:, b] + offset)
            np.testing.assert_allclose(track["quaternion"], traj.body_quat[:, b])
    lengths = {len(values) for clip in tracks.values() for values in clip.values()}
    assert lengths == {STEPS + 1}


def test_a_mujoco_replay_that_stops_early_holds_its_last_pose():
    sandbox, mujoco = engines.engine_trajectories(load_genome(CHAMPION), 5, SIM)
    short = engines.Trajectory(**{k: getattr(mujoco, k)[:3] for k in ("t", "torso_pos", "body_pos", "body_quat",
                                                                       "joint_angle", "touch")})
    held = engines.held_to(short, sandbox.t)
    np.testing.assert_array_equal(held.t, sandbox.t)
    np.testing.assert_array_equal(held.body_pos[2:], np.repeat(short.body_pos[2:3], 4, axis=0))


def test_view_compare_engine_writes_one_page_with_both_creatures(tmp_path):
    page = tmp_path / "both.html"
    assert main(["view", str(CHAMPION), "--compare-engine", "mujoco", "--steps", "10", "--touch", "contact",
                 "--hidden-activation", "logistic", "--html", str(page)]) == 0
    paths = {c["path"] for c in html.read_commands(page.read_text()) if c["type"] == "set_object"}
    assert {"/meshcat/sandbox/bodies/torso", "/meshcat/mujoco/bodies/torso"} <= paths


def test_view_compare_engine_refuses_a_trajectory_file_and_a_missing_mujoco(tmp_path, capsys, monkeypatch):
    from sandbox.viewer.synthetic import scripted_trot

    traj = tmp_path / "trot.npz"
    scripted_trot(steps=5).save(traj)
    assert main(["view", str(traj), "--compare-engine", "mujoco", "--html", str(tmp_path / "a.html")]) == 2
    assert "shown as recorded" in capsys.readouterr().err
    monkeypatch.setitem(sys.modules, "mujoco", None)  # `import mujoco` raises ImportError
    assert main(["view", str(CHAMPION), "--compare-engine", "mujoco", "--html", str(tmp_path / "b.html")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "pip install 'sandbox[mujoco]'" in err[0]
    assert not (tmp_path / "a.html").exists() and not (tmp_path / "b.html").exists()


def test_the_notebook_shows_both_engines_in_one_inline_scene_a_short_mujoco_replay_held(recorded):
    """show_engines() frames the compare page inline: both creatures labelled, keyed over the
    sandbox's samples even when MuJoCo's replay stopped early."""
    import html as html_escapes

    from sandbox.viewer import notebook

    sandbox, mujoco = recorded
    short = engines.Trajectory(**{k: getattr(mujoco, k)[:10] for k in ("t", "torso_pos", "body_pos", "body_quat",
                                                                        "joint_angle", "touch")})
    frame = notebook.show_engines(sandbox, short, labels=("here", "there"), height=250).data
    assert "<iframe srcdoc=" in frame and "height: 250px" in frame
    page = html_escapes.unescape(frame.split('srcdoc="', 1)[1].split('" style=', 1)[0])
    commands = html.read_commands(page)
    tracks = html.animation_tracks(commands)
    for name in ("sandbox", "mujoco"):
        assert len(tracks[f"/meshcat/{name}/bodies/torso"]["position"]) == STEPS + 1
    np.testing.assert_allclose(tracks["/meshcat/mujoco/bodies/torso"]["position"][-1],
                               short.body_pos[-1, 0] - [0.0, 0.5 * engines.ENGINE_SPACING, 0.0])
    labels = [c["object"]["textures"][0]["text"] for c in commands
              if c["type"] == "set_object" and c["path"].endswith("/label/sign")]
    assert sorted(labels) == ["here", "there"]
