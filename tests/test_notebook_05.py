"""notebooks/05_robust_and_transfer.ipynb runs headless at a tiny size and shows what it promises: a
plain and a robust run with one seed, the robustness table of both and the champion over the
paper's conditions with its heat map, and the robust run's farthest member in both engines, its
distances, paths and the compare-engine scene."""

import html
import html.parser
import json
import math
import re

import nbformat
import pytest

from sandbox.sim.worlds import PAPER_CONDITIONS, load_world_set
from sandbox.viewer.html import animation_tracks, read_commands

from notebook_runner import NOTEBOOKS, execute_at_size, stdout_of

pytestmark = pytest.mark.slow

NOTEBOOK = NOTEBOOKS / "05_robust_and_transfer.ipynb"
CONTROLLERS = ["champion", "plain", "robust"]


def tiny_sizes(out) -> str:
    return ("POPULATION = 6\nGENERATIONS = 2\nSTEPS = 30\nTRAINING_WORLDS = 'random:3'\nAGGREGATE = 'min'\n"
            f"TEST_STEPS = 60\nENGINE_STEPS = 40\nSEED = 1\nTHREADS = 2\nHEIGHT = 200\nOUT = {str(out)!r}\n")


class TableCells(html.parser.HTMLParser):
    """The text of every row of an HTML table (pandas' to_html), header cells included; `body`: the
    rows below the column names and the index's name."""

    def __init__(self, page: str):
        super().__init__()
        self.rows, self._cell = [], None
        self.feed(page)

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self.rows.append([])
        elif tag in ("th", "td"):
            self._cell = ""

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag in ("th", "td"):
            self.rows[-1].append(self._cell.strip())
            self._cell = None

    @property
    def header(self) -> list[str]:
        return self.rows[0]

    @property
    def body(self) -> dict[str, list[str]]:
        assert self.rows[1][0] and not any(self.rows[1][1:])  # the index's name
        return {row[0]: row[1:] for row in self.rows[2:]}


def outputs_with(cells, mime: str) -> list[str]:
    return [o["data"][mime] for c in cells for o in c.get("outputs", []) if mime in o.get("data", {})]


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    out = tmp_path_factory.mktemp("nb05") / "runs"
    nb = execute_at_size("05_robust_and_transfer.ipynb", tiny_sizes(out))
    return [c for c in nb.cells if c.cell_type == "code"], out


def test_stored_notebook_is_small_and_has_no_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") and c.get("execution_count") is None for c in nb.cells if c.cell_type == "code")
    assert NOTEBOOK.stat().st_size < 20_000


def test_runs_without_error(executed):
    cells, _ = executed
    assert not [o for c in cells for o in c.outputs if o.output_type == "error"]


def test_evolves_a_plain_and_a_robust_run_with_one_seed_the_robust_one_over_its_drawn_worlds(executed):
    cells, out = executed
    plain, robust = (json.loads((out / name / "run.json").read_text()) for name in ("plain", "robust"))
    assert plain["config"]["pde"] == robust["config"]["pde"] and plain["config"]["pde"]["seed"] == 1
    assert plain["config"]["pde"]["population"] == 6 and len(robust["history"]) == 2  # the sizes were honoured
    assert "worlds" not in plain["config"]
    assert robust["config"]["worlds"] == {**load_world_set("random:3", 1).record(), "aggregate": "min"}
    text = "\n".join(stdout_of(c) for c in cells)
    assert f"plain: {plain['evaluations']} genomes x 1 world(s) of 30 steps" in text
    assert f"robust: {robust['evaluations']} genomes x 3 world(s) of 30 steps, best aggregate distance" in text
    drawn = [TableCells(t) for t in outputs_with(cells, "text/html") if "motor torque x" in t]
    assert len(drawn) == 1 and list(drawn[0].body) == ["random 1", "random 2", "random 3"]
    assert float(drawn[0].body["random 2"][0]) == robust["config"]["worlds"]["worlds"][1]["friction"]


def test_the_robustness_table_shows_each_controllers_shares_and_kept_count_over_the_papers_conditions(executed):
    """The DataFrame shown is the written study's: a column per controller, the unchanged distance,
    a share per perturbed condition, the count kept."""
    cells, out = executed
    study = json.loads((out / "robustness" / "robustness.json").read_text())
    assert [r["label"] for r in study["controllers"]] == CONTROLLERS and study["steps"] == 60
    assert study["conditions"] == [c.name for c in PAPER_CONDITIONS]
    tables = [TableCells(t) for t in outputs_with(cells, "text/html") if "kept (of 14)" in t]
    assert len(tables) == 1 and tables[0].header[1:] == CONTROLLERS
    body = tables[0].body
    assert list(body) == ["unchanged [m]", *study["conditions"][1:], "kept (of 14)"]
    for k, controller in enumerate(study["controllers"]):
        assert float(body["unchanged [m]"][k]) == pytest.approx(controller["distance"]["unchanged"], abs=0.006)
        for name in study["conditions"][1:]:
            share = controller["share"][name]
            assert body[name][k] == "-" if share is None else float(body[name][k]) == pytest.approx(share, abs=0.006)
        assert body["kept (of 14)"][k] == str(controller["kept"])


def test_draws_the_heat_map_and_the_two_engines_paths(executed):
    cells, _ = executed
    assert len(outputs_with(cells, "image/png")) == 2


def test_the_robust_members_distances_in_both_engines_are_finite_and_printed(executed):
    cells, out = executed
    text = "\n".join(stdout_of(c) for c in cells)
    assert "skipped" not in text  # mujoco is installed here: the section ran
    robust = json.loads((out / "robust" / "run.json").read_text())
    farthest = max(robust["front"], key=lambda m: m["distance"])["genome"]
    line = re.search(rf"robust/{farthest}, 40 steps: sandbox (\S+) m, MuJoCo (\S+) m \(valid (\w+)\), "
                     r"MuJoCo / sandbox (\S+)", text)
    assert line is not None, text
    sandbox, mujoco = float(line[1]), float(line[2])
    assert math.isfinite(sandbox) and math.isfinite(mujoco) and sandbox > 0 and line[3] == "True"
    # the distances are printed to 3 decimals: the ratio of the printed ones is off by at most that rounding
    rounding = (mujoco / sandbox) * (5e-4 / sandbox + 5e-4 / max(mujoco, 5e-4)) + 5e-4
    assert float(line[4]) == pytest.approx(mujoco / sandbox, abs=rounding)


def test_shows_the_compare_engine_scene_inline_with_both_creatures(executed):
    cells, _ = executed
    frames = [t for t in outputs_with(cells, "text/html") if "srcdoc=" in t]
    assert len(frames) == 1 and "height: 200px" in frames[0] and "MeshCat.Viewer" in frames[0]
    page = html.unescape(frames[0].split('srcdoc="', 1)[1].split('" style=', 1)[0])
    tracks = animation_tracks(read_commands(page))
    torsos = {p.split("/")[2]: clip for p, clip in tracks.items() if p.endswith("/bodies/torso")}
    assert sorted(torsos) == ["mujoco", "sandbox"]
    assert {len(clip["position"]) for clip in torsos.values()} == {41}
