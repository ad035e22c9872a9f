"""The meshcat scene of one or more replays: boxes, contact lights, paths, labels, ground, camera.

Scene tree (meshcat paths, Z-up world; `/meshcat` itself is moved by the animation so that the
creatures stay in view, see `animation.py`):

    /meshcat/<name>/bodies/<body>          nine boxes, posed by the animation
    /meshcat/<name>/bodies/<leg>_lower/contact   a glowing shell, visible while the foot touches
    /meshcat/<name>/path                   the torso's path, a line just above the ground
    /meshcat/<name>/label                  a text sign riding above the torso (side by side only)
    /meshcat/ground                        a 1 m grid covering every path

The functions take a `meshcat.Visualizer`, live (`serve.py`) or recording (`html.py`), so both
outputs are built by the same code.
"""

from __future__ import annotations

import dataclasses
import io

import numpy as np

from sandbox.sim.morphology import BODY_NAMES, LEG_NAMES, Morphology
from sandbox.sim.trajectory import Trajectory
from sandbox.viewer.meshes import body_meshes, stl_bytes

PATH_COLOURS = (0xFFD700, 0xFF40FF, 0x40FFFF, 0xFFFFFF)  # gold, magenta, cyan, white
CONTACT_COLOUR = 0xFFFF66  # the lit-up foot
CONTACT_GROWTH = 1.08  # the contact shell is this much larger than the foot, so it shows around it
PATH_HEIGHT = 0.03  # [m] the path line floats this high, so the ground grid does not hide it
LABEL_HEIGHT = 3.5  # [m] above the torso centre
SIDE_BY_SIDE_SPACING = 8.0  # [m] between neighbouring creatures (the creature is 5 m wide)


@dataclasses.dataclass
class CreatureView:
    """One replay to show: its scene name, its frames, and how to draw it."""

    name: str  # meshcat path component, e.g. "creature" or "earth"
    trajectory: Trajectory
    colour: int = PATH_COLOURS[0]  # 0xRRGGBB of its path and label
    label: str | None = None  # text sign above it, or none
    offset: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))  # [m] (3,) added to every position
    tint: int | None = None  # 0xRRGGBB mixed half and half into every box's MJCF colour; None: the MJCF's


def creature_views(trajectories: list[Trajectory], labels: list[str] | None = None,
                   spacing: float = SIDE_BY_SIDE_SPACING) -> list[CreatureView]:
    """Views side by side along y, centred on the x axis, each with its own colour and label."""
    count = len(trajectories)
    labels = labels if labels is not None else [None] * count
    if len(labels) != count:
        raise ValueError(f"{count} trajectories but {len(labels)} labels")
    views = []
    for i, (traj, label) in enumerate(zip(trajectories, labels)):
        offset = np.array([0.0, (0.5 * (count - 1) - i) * spacing, 0.0])
        name = "creature" if count == 1 else f"creature_{i}"
        views.append(CreatureView(name, traj, PATH_COLOURS[i % len(PATH_COLOURS)], label, offset))
    return views


def rgb_hex(rgba: np.ndarray) -> int:
    """0xRRGGBB from an (r, g, b, a) colour in [0, 1], as three.js wants it."""
    r, g, b = (np.clip(np.asarray(rgba[:3]), 0.0, 1.0) * 255).round().astype(int)
    return int(r) << 16 | int(g) << 8 | int(b)


def tinted(colour: int, tint: int | None) -> int:
    """0xRRGGBB halfway between `colour` and `tint` (channel by channel, rounded down); `colour` if no tint."""
    if tint is None:
        return colour
    return sum(((colour >> shift & 0xFF) + (tint >> shift & 0xFF)) // 2 << shift for shift in (16, 8, 0))


def add_creature(vis, morph: Morphology, name: str, tint: int | None = None) -> None:
    """The nine boxes from the morphology's meshes, in the MJCF colours (mixed with `tint`, if
    given), and the feet's shells."""
    import meshcat.geometry as g

    for body, mesh in body_meshes(morph).items():
        geometry = g.StlMeshGeometry.from_stream(io.BytesIO(stl_bytes(mesh)))
        colour = tinted(rgb_hex(morph.body_rgba[BODY_NAMES.index(body)]), tint)
        vis[f"{name}/bodies/{body}"].set_object(geometry, g.MeshPhongMaterial(color=colour))
    for leg in LEG_NAMES:
        foot = BODY_NAMES.index(f"{leg}_lower")
        shell = g.Box(list(2.0 * CONTACT_GROWTH * morph.body_half_extents[foot]))
        # Unlit, so a touching foot glows whatever the lighting and the angle.
        material = g.MeshBasicMaterial(color=CONTACT_COLOUR, opacity=0.6)
        vis[f"{name}/bodies/{leg}_lower/contact"].set_object(shell, material)


def add_path(vis, view: CreatureView) -> None:
    """The torso's whole path as a line on the ground, in the view's colour."""
    import meshcat.geometry as g

    points = view.trajectory.torso_pos + view.offset
    points = np.column_stack([points[:, 0], points[:, 1], np.full(len(points), PATH_HEIGHT)])
    line = g.Line(g.PointsGeometry(points.T.astype(np.float32)), g.LineBasicMaterial(color=view.colour))
    vis[f"{view.name}/path"].set_object(line)


class _TextTexture:
    """meshcat's own "_text" texture (drawn on a 256 x 256 canvas in the page): no image, no URL."""

    field = "textures"

    def __init__(self, text: str, font_size: int = 64):
        import uuid

        self.uuid, self.text, self.font_size = str(uuid.uuid4()), text, font_size

    def lower_in_object(self, object_data):
        object_data.setdefault(self.field, []).append(
            {"uuid": self.uuid, "type": "_text", "text": self.text, "font_size": self.font_size, "font_face": "sans-serif"}
        )
        return self.uuid


class _Plane:
    """three.js PlaneGeometry (meshcat 0.3.2 has no Python class for it): in x-y, facing +z."""

    field = "geometries"

    def __init__(self, width: float, height: float):
        import uuid

        self.uuid, self.width, self.height = str(uuid.uuid4()), width, height

    def intrinsic_transform(self):
        return np.eye(4)

    def lower_in_object(self, object_data):
        object_data.setdefault(self.field, []).append(
            {"uuid": self.uuid, "type": "PlaneGeometry", "width": self.width, "height": self.height}
        )
        return self.uuid


def add_label(vis, view: CreatureView) -> None:
    """A sign with the view's label; the animation carries it above the torso."""
    import meshcat.geometry as g

    material = g.MeshBasicMaterial(map=_TextTexture(view.label), transparent=True, color=0xFFFFFF)
    vis[f"{view.name}/label/sign"].set_object(g.Mesh(_Plane(6.0, 6.0), material))
    # Stand the plane up, facing the camera's side (-y): a quarter turn about x.
    turn = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)
    vis[f"{view.name}/label/sign"].set_transform(turn)


def add_ground_grid(vis, views: list[CreatureView], margin: float = 12.0, spacing: float = 1.0) -> None:
    """Grid lines every `spacing` metres over the box that holds every path, plus a margin."""
    import meshcat.geometry as g

    xy = np.concatenate([v.trajectory.torso_pos[:, :2] + v.offset[:2] for v in views])
    lo = np.floor((xy.min(axis=0) - margin) / spacing) * spacing
    hi = np.ceil((xy.max(axis=0) + margin) / spacing) * spacing
    segments = []
    for x in np.arange(lo[0], hi[0] + 0.5 * spacing, spacing):
        segments += [(x, lo[1], 0.0), (x, hi[1], 0.0)]
    for y in np.arange(lo[1], hi[1] + 0.5 * spacing, spacing):
        segments += [(lo[0], y, 0.0), (hi[0], y, 0.0)]
    points = np.array(segments, dtype=np.float32).T
    vis["ground"].set_object(g.LineSegments(g.PointsGeometry(points), g.LineBasicMaterial(color=0x9099A8)))


def set_camera(vis, views: list[CreatureView]) -> None:
    """Look from behind-left and above; farther back when several creatures stand side by side."""
    # meshcat's own 20 m grid and axes are sized for 1 m robots; ours replace them.
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)
    width = max(v.offset[1] for v in views) - min(v.offset[1] for v in views)
    # Side by side, creatures stand one behind the other as seen from the side: look from higher.
    world_offset = np.array([-5.0, -11.0, 6.0]) if width == 0 else np.array([-6.0, -10.0, 10.0]) * (1.0 + width / 12.0)
    # The camera sits in meshcat's Y-up "rotated" frame: world (x, y, z) is local (x, z, -y).
    local = [world_offset[0], world_offset[2], -world_offset[1]]
    vis["/Cameras/default/rotated/<object>"].set_property("position", [float(c) for c in local])


def build_scene(vis, views: list[CreatureView], morph: Morphology) -> None:
    """Every static object of the scene; `animation.build_animation` then moves them."""
    add_ground_grid(vis, views)
    for view in views:
        add_creature(vis, morph, view.name, view.tint)
        add_path(vis, view)
        if view.label:
            add_label(vis, view)
    set_camera(vis, views)
