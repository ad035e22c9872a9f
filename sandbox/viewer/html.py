"""One self-contained HTML file of a replay, built without a meshcat server and with no network use.

meshcat's `static_html()` asks a running server for the scene. Here a `CommandRecorder` stands in
for the server connection: the same scene code drives a `meshcat.Visualizer` whose commands are
kept, packed exactly as meshcat packs them, and written into the page with meshcat's bundled
`main.min.js` (three.js included, about 850 KB). Unlike meshcat's export, which replays each
command through `fetch("data:...")`, the page decodes them synchronously from base64 strings, so
it makes no request of any kind and applies the commands in order.
"""

from __future__ import annotations

import base64
import json
import os
import pathlib
import re

from sandbox.sim.morphology import Morphology, load_morphology
from sandbox.sim.trajectory import Trajectory
from sandbox.viewer.scene import CreatureView, creature_views

_TEMPLATE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: calc(100vh - {footer_px}px); overflow: hidden; }}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{main_js}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var sandboxCommands = {commands};
sandboxCommands.forEach(function (text) {{
  var raw = atob(text), bytes = new Uint8Array(raw.length);
  for (var i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
  viewer.handle_command_bytearray(bytes);
}});
{footer_js}
</script>
{footer}
</body>
</html>
"""
_COMMANDS = re.compile(r"var sandboxCommands = (\[.*?\]);", re.S)


class CommandRecorder:
    """A meshcat `ViewerWindow` stand-in that keeps each command's msgpack bytes in order."""

    def __init__(self):
        self.commands: list[bytes] = []

    def send(self, command) -> None:
        import umsgpack

        self.commands.append(umsgpack.packb(command.lower()))


def recording_visualizer():
    """(visualizer, recorder): a `meshcat.Visualizer` whose commands go to the recorder."""
    import meshcat

    recorder = CommandRecorder()
    return meshcat.Visualizer(window=recorder), recorder


def meshcat_js() -> str:
    """meshcat's bundled viewer (three.js, msgpack, dat.gui), as shipped with the package."""
    import meshcat

    path = pathlib.Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    return path.read_text(encoding="utf-8")


def commands_html(commands: list[bytes], title: str = "sandbox gait viewer", footer: tuple[str, str, int] = ("", "", 0)) -> str:
    """The page that loads meshcat's viewer and applies `commands` (msgpack bytes) in order;
    `footer` (HTML, a script run after the commands, its height in px) goes under the scene."""
    main_js = meshcat_js()
    if "</script" in main_js.lower():  # would end the inline script early
        raise RuntimeError("meshcat's main.min.js contains '</script'; it cannot be inlined")
    encoded = json.dumps([base64.b64encode(c).decode("ascii") for c in commands])
    footer_html, footer_js, footer_px = footer
    return _TEMPLATE.format(title=title, main_js=main_js, commands=encoded, footer=footer_html, footer_js=footer_js,
                            footer_px=footer_px)


def views_html(views: list[CreatureView], morph: Morphology | None = None, title: str = "sandbox gait viewer",
               edit=None) -> str:
    """The page of a looping replay of `views`, with each one's footfall strip under the scene
    (`sandbox.viewer.footfalls`); `edit(vis)`, if given, runs after the scene is built."""
    from sandbox.viewer.animation import load
    from sandbox.viewer.footfalls import footfall_footer

    vis, recorder = recording_visualizer()
    load(vis, views, morph or load_morphology())
    if edit is not None:
        edit(vis)
    footer = footfall_footer([v.trajectory for v in views], [v.label for v in views])
    return commands_html(recorder.commands, title, footer)


def trajectory_html(trajectories: Trajectory | list[Trajectory], labels: list[str] | None = None, **kwargs) -> str:
    """The page of one replay, or of several side by side (each with its path and label)."""
    if isinstance(trajectories, Trajectory):
        trajectories = [trajectories]
    return views_html(creature_views(list(trajectories), labels), **kwargs)


def write_html(path: str | os.PathLike, html: str) -> pathlib.Path:
    """Write the page atomically (a temporary sibling, then rename; removed if the write fails)."""
    from sandbox.files import write_text

    write_text(path, html)
    return pathlib.Path(path)


def read_commands(html: str) -> list[dict]:
    """The meshcat commands a page written by this module applies, decoded (for tests and checks)."""
    import umsgpack

    match = _COMMANDS.search(html)
    if match is None:
        raise ValueError("not a page written by sandbox.viewer.html")
    return [umsgpack.unpackb(base64.b64decode(text)) for text in json.loads(match.group(1))]


def animation_tracks(commands: list[dict]) -> dict[str, dict[str, list]]:
    """{meshcat path: {track name: [values per frame]}} of the page's (last) animation."""
    animations = [c for c in commands if c["type"] == "set_animation"]
    if not animations:
        raise ValueError("the page has no animation")
    return {
        entry["path"]: {track["name"].lstrip("."): [key["value"] for key in track["keys"]] for track in entry["clip"]["tracks"]}
        for entry in animations[-1]["animations"]
    }
