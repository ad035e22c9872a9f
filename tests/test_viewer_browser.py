"""The offline HTML page: nothing in it reaches the network, and in headless Chromium the creature
shows and moves. Chromium is required (setup.sh installs Debian's package); it is never skipped.
"""

import json
import re
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

from sandbox import cli
from sandbox.viewer import html
from sandbox.viewer.footfalls import STRIP_PX
from sandbox.viewer.synthetic import scripted_trot

pytestmark = pytest.mark.browser

CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
    "--hide-scrollbars", "--window-size=400,300",
]
# The only URLs in meshcat's bundle: the XHTML namespace, an identifier for createElementNS that
# is never fetched, and the default address of Viewer.connect(), which the page never calls.
ALLOWED_URLS = {"http://www.w3.org/1999/xhtml", "ws://${location.host}"}
GUI_ROWS = 30  # meshcat's "Open Controls" bar across the top
FOOTER_ROWS = STRIP_PX + 4  # the footfall strip under the scene (one replay)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """The page `sandbox view TRAJ.npz --html` writes for a scripted trot."""
    tmp = tmp_path_factory.mktemp("view")
    scripted_trot(steps=120).save(tmp / "trot.npz")
    assert cli.main(["view", str(tmp / "trot.npz"), "--html", str(tmp / "trot.html")]) == 0
    return tmp / "trot.html"


def chromium(tmp_path, url: str, budget_ms: int, name: str, netlog: bool = False):
    """Screenshot `url` after `budget_ms` of virtual time: (RGB array, net-log path or None)."""
    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    if binary is None:
        pytest.fail("chromium is not installed: run setup.sh (apt-get install chromium)")
    shot, log = tmp_path / f"{name}.png", tmp_path / f"{name}.netlog.json"
    args = [binary, *CHROMIUM_FLAGS, f"--user-data-dir={tmp_path / f'profile-{name}'}",
            f"--virtual-time-budget={budget_ms}", f"--screenshot={shot}"]
    if netlog:
        args.append(f"--log-net-log={log}")
    subprocess.run(args + [url], capture_output=True, timeout=90, check=True)
    return np.asarray(Image.open(shot).convert("RGB")).astype(int), (log if netlog else None)


def page_requests(netlog_path) -> list[str]:
    """URLs the page itself asked for (a file:// page's initiator is the opaque origin "null";
    Chromium's own update and account checks carry "not an origin")."""
    data = json.loads(netlog_path.read_text())
    start = data["constants"]["logEventTypes"]["URL_REQUEST_START_JOB"]
    return [
        e["params"]["url"] for e in data["events"]
        if e["type"] == start and "url" in e.get("params", {})
        and (e["params"].get("initiator") == "null" or e["params"].get("initiator", "").startswith("file:"))
    ]


def creature_mask(image: np.ndarray) -> np.ndarray:
    """Pixels that are not the sky-blue background or the blue-grey grid: boxes, contact lights."""
    scene = image[GUI_ROWS:-FOOTER_ROWS]
    r, g, b = scene[..., 0], scene[..., 1], scene[..., 2]
    return (b - np.maximum(r, g)) <= 12


def test_html_names_no_external_url(page):
    """No src/href/import/url() anywhere, no URL but two inert strings of meshcat's, no socket opened,
    and the embedded commands (meshes, materials, frames) hold no URL either."""
    text = page.read_text()
    markup = re.sub(r"(<script[^>]*>).*?(</script>)", r"\1\2", text, flags=re.S)  # meshcat's JS holds "<object>" paths
    assert markup.count("<script>") == 2
    assert not re.search(r"<(link|img|iframe|object|embed|source|base)\b|\b(src|href)\s*=", markup, re.I)
    assert not re.search(r"@import|url\((?!data:)", text)  # CSS; JavaScript's URL( is a constructor
    assert set(re.findall(r"(?:https?|wss?|ftp)://[^\s\"'`)<>]*", text)) - ALLOWED_URLS == set()
    assert "viewer.connect(" not in text  # meshcat's websocket connection is never opened
    commands = html.read_commands(text)
    assert {c["type"] for c in commands} >= {"set_object", "set_animation"}
    assert "://" not in repr(commands) and "'url'" not in repr(commands)


def test_chromium_net_log_sees_requests_of_a_planted_page(tmp_path):
    """The detector works: a page with an image, a fetch and a websocket shows all three."""
    planted = tmp_path / "planted.html"
    planted.write_text('<img src="http://planted.invalid/a.png"><script>fetch("https://planted.invalid/b")'
                       '.catch(() => 0); new WebSocket("ws://127.0.0.1:9/c");</script>')
    _, log = chromium(tmp_path, planted.as_uri(), 300, "planted", netlog=True)
    urls = page_requests(log)
    assert {u.split("/")[-1] for u in urls} == {"a.png", "b", "c"}


def test_chromium_shows_the_creature_moving_with_no_request(page, tmp_path):
    """Headless Chromium (SwiftShader WebGL): the boxes cover enough of the screen, two virtual
    times give different pictures, and the page makes no network request."""
    early, log = chromium(tmp_path, page.as_uri(), 600, "early", netlog=True)
    late, _ = chromium(tmp_path, page.as_uri(), 1000, "late")
    assert page_requests(log) == []
    for image in (early, late):
        assert creature_mask(image).mean() > 0.015, "the creature covers too little of the screenshot"
    scene = early[:-FOOTER_ROWS]
    r, g, b = scene[..., 0], scene[..., 1], scene[..., 2]
    orange, green = (r - b > 100) & (r > g + 30), (g > r + 40) & (g > b + 40)
    assert orange.sum() > 50 and green.sum() > 20, "the legs' MJCF colours (BR orange, BL green) do not show"
    changed = (np.abs(early[:-FOOTER_ROWS] - late[:-FOOTER_ROWS]).sum(axis=-1) > 30).mean()
    assert changed > 0.005, "the picture does not change over time: the animation is not playing"
    cursor = [np.flatnonzero((image[-FOOTER_ROWS:].sum(axis=-1) < 60).sum(axis=0) > 20) for image in (early, late)]
    # (the 2 s replay loops, so the later picture's cursor may be to the left)
    assert len(cursor[0]) and len(cursor[1]) and abs(cursor[1].mean() - cursor[0].mean()) > 5, \
        "the footfall strip's cursor does not follow the replay"
