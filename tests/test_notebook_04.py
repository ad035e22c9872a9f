"""notebooks/04_sweep.ipynb runs headless at a tiny size: a real sweep from Python, its table,
the three figures and both claim tests."""

import nbformat
import pandas as pd
import pytest

from notebook_runner import NOTEBOOKS, execute_at_size, stdout_of

pytestmark = pytest.mark.slow

TINY_SIZES = ("SEEDS = 2\nPOPULATIONS = [(20, 2), (30, 2)]\nCROSSOVER = [0.1, 0.5]\nMUTATION = [0.2, 1.0]\n"
              "STEPS = 20\nWORKERS = 2\nOUT = 'sweep_notebook'\n")


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    path = tmp_path_factory.mktemp("nb04")
    nb = execute_at_size("04_sweep.ipynb", TINY_SIZES, path)
    return [c for c in nb.cells if c.cell_type == "code"], path


def test_stored_notebook_has_no_outputs():
    nb = nbformat.read(NOTEBOOKS / "04_sweep.ipynb", as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")


def test_runs_the_small_grid_and_shows_its_table_figures_and_claims(executed):
    cells, path = executed
    assert not [o for c in cells for o in c.outputs if o.output_type == "error"]
    text = "\n".join(stdout_of(c) for c in cells)
    assert "16 of 16 runs finished (16 now, 0 before, 0 failed)" in text and "20 steps each" in text
    table = pd.read_csv(path / "sweep_notebook" / "sweep.csv")
    assert len(table) == 16 and set(table["population"]) == {20, 30} and set(table["steps"]) == {20}
    html = [o["data"]["text/html"] for c in cells for o in c.outputs if "text/html" in o.get("data", {})]
    assert len(html) == 1 and "best_distance" in html[0]  # the table, shown
    assert sum("image/png" in o.get("data", {}) for c in cells for o in c.outputs) == 3
    assert "claim 2: Wilcoxon signed-rank on quality, 8 pairs" in text
    assert "claim 3, quality: one-sided Mann-Whitney U, n = [8, 8]" in text
    verdicts = [o["data"]["text/markdown"] for o in cells[-1].outputs if "text/markdown" in o.get("data", {})]
    assert len(verdicts) == 1 and "**Claim 2**" in verdicts[0] and "**Claim 3**" in verdicts[0]
