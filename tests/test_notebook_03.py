"""notebooks/03_gait_viewer.ipynb runs headless at a tiny size and shows what it promises: the
shipped champion inline, each of the paper's perturbations side by side with Earth, path plots."""


import html as html_escapes

import nbformat
import pytest

from sandbox.viewer import html

from notebook_runner import NOTEBOOKS, execute_at_size, stdout_of

pytestmark = pytest.mark.slow

NOTEBOOK = NOTEBOOKS / "03_gait_viewer.ipynb"
TINY_SIZES = "STEPS = 20\nPATH_STEPS = 30\nHEIGHT = 200\n"
PERTURBATIONS = ("friction 0", "friction 5", "the Moon", "Jupiter", "front-right leg disabled")


def outputs_with(cell, mime: str) -> list[str]:
    return [o["data"][mime] for o in cell.get("outputs", []) if mime in o.get("data", {})]


def creatures_in(viewer: str) -> list[str]:
    """The creatures whose torso the inline viewer's page (the iframe's srcdoc) animates."""
    page = html_escapes.unescape(viewer.split('srcdoc="', 1)[1].split('" style=', 1)[0])
    tracks = html.animation_tracks(html.read_commands(page))
    return sorted(path.split("/")[2] for path in tracks if path.endswith("/bodies/torso"))


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    return tmp_path_factory.mktemp("gait_pages")


@pytest.fixture(scope="module")
def executed_notebook(pages):
    return execute_at_size("03_gait_viewer.ipynb", TINY_SIZES + f"PAGES = {str(pages)!r}\n")


@pytest.fixture(scope="module")
def executed(executed_notebook):
    return [c for c in executed_notebook.cells if c.cell_type == "code"]


def test_stored_notebook_is_small_and_has_no_outputs():
    """Stored without outputs: each inline viewer would add about 1 MB."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")
    assert NOTEBOOK.stat().st_size < 20_000


def test_runs_without_error(executed):
    assert not [o for c in executed for o in c.outputs if o.output_type == "error"]


def test_shows_the_champion_inline_then_every_perturbation_beside_earth_from_its_page(executed, pages):
    """One inline viewer of the champion alone; each perturbation beside Earth is its own offline page,
    written into PAGES, labelled, and framed from the file."""
    viewers = [html for c in executed for html in outputs_with(c, "text/html") if "srcdoc=" in html]
    assert len(viewers) == 1
    assert "MeshCat.Viewer" in viewers[0] and "height: 200px" in viewers[0]
    assert creatures_in(viewers[0]) == ["creature"]
    framed = [html for c in executed for html in outputs_with(c, "text/html") if "<iframe" in html and "srcdoc=" not in html]
    assert len(framed) == len(PERTURBATIONS)
    for label, frame in zip(PERTURBATIONS, framed):
        page = pages / (label.replace(" ", "-") + ".html")
        assert f'src="{page}"' in frame
        commands = html.read_commands(page.read_text())
        tracks = html.animation_tracks(commands)
        assert sorted(p.split("/")[2] for p in tracks if p.endswith("/bodies/torso")) == ["creature_0", "creature_1"]
        texts = [c["object"]["textures"][0]["text"] for c in commands
                 if c["type"] == "set_object" and c["path"].endswith("/label/sign")]
        assert texts == ["Earth", label]
    notes = "\n".join(md for c in executed for md in outputs_with(c, "text/markdown"))
    assert all(f"**{label}**" in notes for label in PERTURBATIONS)


def test_executed_notebook_stays_small(executed_notebook):
    """Saved executed it holds one inline viewer (meshcat's 850 KB script once), not six (13 MB)."""
    assert len(nbformat.writes(executed_notebook)) < 2_000_000


def test_prints_distances_and_draws_the_plots(executed):
    text = "\n".join(stdout_of(c) for c in executed)
    assert "champion:" in text and "evolved by: sandbox evolve" in text
    assert "Earth: distance" in text and "after 20 steps" in text  # the size cell was honoured
    assert "distance after 30 steps" in text
    assert all(label in text for label in ("Earth", *PERTURBATIONS))
    # the replay summary (path, joints, contacts), the three path panels, the two gait diagrams,
    # the robustness study's four path panels
    assert sum(len(outputs_with(c, "image/png")) for c in executed) == 4


def test_runs_the_whole_robustness_study(executed):
    table = outputs_with(executed[-1], "text/markdown")[0]
    assert "30 control steps" in table and "| FR+BL legs mass x2 |" in table and "| BL leg disabled |" in table
