"""The viewer's scene, animation, meshes, plots and notebook API, checked on the decoded commands."""

import numpy as np
import pytest
import trimesh

from sandbox.sim.morphology import BODY_NAMES, LEG_NAMES, load_morphology
from sandbox.viewer import animation, html, meshes, scene
from sandbox.viewer.synthetic import scripted_trot


@pytest.fixture(scope="module")
def trot():
    return scripted_trot(steps=120)


@pytest.fixture(scope="module")
def page(trot):
    return html.trajectory_html(trot)


@pytest.fixture(scope="module")
def commands(page):
    return html.read_commands(page)


def _objects(commands):
    return {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}


def test_mesh_assets_are_the_morphology_boxes(tmp_path):
    """assets/meshes/ is exactly what the morphology generates, and each STL box has the MJCF size."""
    written = meshes.export_meshes(tmp_path)
    for path in written:
        assert path.read_bytes() == (meshes.MESH_DIR / path.name).read_bytes(), f"stale asset {path.name}"
    morph = load_morphology()
    for name, half in zip(BODY_NAMES, morph.body_half_extents):
        box = trimesh.load(meshes.MESH_DIR / f"{name}.stl")
        np.testing.assert_allclose(box.extents, 2 * half, atol=1e-6)
        assert "http" not in (meshes.MESH_DIR / f"{name}.obj").read_text()


def mjcf_colours() -> dict[str, int]:
    """Each geom's rgba in assets/quadruped.xml, read with ElementTree (not the morphology loader), as
    the 0xRRGGBB number three.js takes: red in the high byte."""
    import xml.etree.ElementTree as ET

    colours = {}
    for geom in ET.parse(meshes.MESH_DIR.parent / "quadruped.xml").iter("geom"):
        if geom.get("rgba") is None:  # the ground
            continue
        r, g, b = (round(float(c) * 255) for c in geom.get("rgba").split()[:3])
        colours[geom.get("name")] = r * 65536 + g * 256 + b
    return colours


def test_mjcf_colours_are_read_red_first():
    """The front-left leg is red and the front-right blue in the MJCF, and so they are drawn."""
    colours = mjcf_colours()
    fl, fr = colours["FL_upper"], colours["FR_upper"]
    assert fl >> 16 > fl & 0xFF and fr & 0xFF > fr >> 16
    for name, rgba in zip(BODY_NAMES, load_morphology().body_rgba):
        assert scene.rgb_hex(rgba) == colours[name]


def test_first_frame_pose_is_the_trajectorys_quaternion_as_a_rotation_matrix(trot):
    """The pose sent before the animation (a 4 x 4 matrix) rotates as scipy reads each (x, y, z, w)
    quaternion and sits at the recorded position; random orientations exercise every matrix term."""
    import dataclasses

    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(0)
    quat = rng.standard_normal(trot.body_quat.shape)
    quat /= np.linalg.norm(quat, axis=-1, keepdims=True)
    turned = dataclasses.replace(trot, body_quat=quat)
    sent = {c["path"]: np.array(c["matrix"], dtype=np.float64).reshape(4, 4).T  # meshcat sends column-major
            for c in html.read_commands(html.trajectory_html(turned)) if c["type"] == "set_transform"}
    for b, name in enumerate(BODY_NAMES):
        matrix = sent[f"/meshcat/creature/bodies/{name}"]
        np.testing.assert_allclose(matrix[:3, :3], Rotation.from_quat(quat[0, b]).as_matrix(), atol=1e-6)
        np.testing.assert_allclose(matrix[:3, 3], trot.body_pos[0, b], atol=1e-6)
        np.testing.assert_array_equal(matrix[3], [0, 0, 0, 1])


def test_scene_has_nine_boxes_in_the_mjcf_colours(commands):
    """Every body is an STL mesh coloured as in the MJCF; the four legs' colours all differ."""
    objects = _objects(commands)
    morph = load_morphology()
    colours = {}
    for name, rgba in zip(BODY_NAMES, morph.body_rgba):
        obj = objects[f"/meshcat/creature/bodies/{name}"]
        assert obj["geometries"][0]["type"] == "_meshfile" and obj["geometries"][0]["format"] == "stl"
        assert obj["materials"][0]["color"] == mjcf_colours()[name], name
        colours[name] = obj["materials"][0]["color"]
    assert len({colours[f"{leg}_upper"] for leg in LEG_NAMES}) == 4
    for leg in LEG_NAMES:
        assert f"/meshcat/creature/bodies/{leg}_lower/contact" in objects
    assert objects["/meshcat/creature/path"]["object"]["type"] == "Line"
    assert objects["/meshcat/ground"]["object"]["type"] == "LineSegments"


def test_animation_replays_the_trajectory_at_real_time_and_loops(trot, commands):
    """Body keys are the recorded poses, one per sample at 1/dt fps; it loops more than once."""
    (command,) = [c for c in commands if c["type"] == "set_animation"]
    assert command["options"]["repetitions"] == animation.LOOP_COUNT > 1 and command["options"]["play"]
    clips = {entry["path"]: entry["clip"] for entry in command["animations"]}
    assert clips["/meshcat/creature/bodies/torso"]["fps"] == pytest.approx(60.0)
    tracks = html.animation_tracks(commands)
    for b, name in enumerate(BODY_NAMES):
        np.testing.assert_array_equal(tracks[f"/meshcat/creature/bodies/{name}"]["position"], trot.body_pos[:, b])
        np.testing.assert_array_equal(tracks[f"/meshcat/creature/bodies/{name}"]["quaternion"], trot.body_quat[:, b])
    for l, leg in enumerate(LEG_NAMES):
        lit = tracks[f"/meshcat/creature/bodies/{leg}_lower/contact"]["visible"]
        assert lit == list(trot.touch[:, l] > 0.5) and any(lit) and not all(lit)
    durations = {len(track["keys"]) for clip in clips.values() for track in clip["tracks"]}
    assert durations == {len(trot.t)}, "clips of unequal length would loop out of step"


def test_camera_follows_the_creature(trot, commands):
    """The world moves opposite to the torso, so the creature stays in view as it walks away."""
    world = np.array(html.animation_tracks(commands)["/meshcat"]["position"])
    travelled = trot.torso_pos[-1, 0] - trot.torso_pos[0, 0]
    assert travelled > 1.0
    assert world[0, 0] - world[-1, 0] == pytest.approx(travelled, rel=0.15)
    np.testing.assert_allclose(world[:, 2], -animation.FOLLOW_HEIGHT)


def test_side_by_side_has_two_paths_labels_and_a_sideways_offset(trot):
    """Two replays in one scene: each its own boxes, path colour and label, apart along y."""
    short = scripted_trot(steps=60)
    commands = html.read_commands(html.trajectory_html([trot, short], labels=["Earth", "Moon"]))
    objects = _objects(commands)
    paths = [objects[f"/meshcat/creature_{i}/path"] for i in range(2)]
    assert paths[0]["materials"][0]["color"] != paths[1]["materials"][0]["color"]
    texts = [objects[f"/meshcat/creature_{i}/label/sign"]["textures"][0]["text"] for i in range(2)]
    assert texts == ["Earth", "Moon"]
    tracks = html.animation_tracks(commands)
    torso = [np.array(tracks[f"/meshcat/creature_{i}/bodies/torso"]["position"]) for i in range(2)]
    assert len(torso[0]) == len(torso[1]) == len(trot.t), "the shorter replay is held to the longer's end"
    assert abs(torso[0][0, 1] - torso[1][0, 1]) == pytest.approx(scene.SIDE_BY_SIDE_SPACING)


def test_contact_intervals_and_plots(trot):
    """Contact runs are found exactly; the summary figure has its three panels."""
    t = np.arange(6) / 60
    from sandbox.viewer import plots

    assert plots.contact_intervals(np.array([0, 1, 1, 0, 1, 1]), t) == [(t[1], 2 / 60), (t[4], 2 / 60)]
    fig = plots.plot_replay(trot, "trot")
    assert [ax.get_title() for ax in fig.axes] == ["torso path (top view)", "joint angles", "foot contacts"]
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_notebook_show_embeds_a_self_contained_frame(trot):
    """show() and show_side_by_side() give an iframe whose srcdoc is the offline page."""
    from sandbox.viewer import notebook

    one = notebook.show(trot, height=300).data
    assert "<iframe srcdoc=" in one and "height: 300px" in one and "MeshCat.Viewer" in one
    two = notebook.show_side_by_side(trot, trot, labels=("a", "b")).data
    assert "sandboxCommands" in two and len(two) > len(one)
