"""notebooks/01_explore.ipynb runs headless at a tiny size and shows what it promises."""


import nbformat
import pytest

from notebook_runner import NOTEBOOKS, execute_at_size, stdout_of

pytestmark = pytest.mark.slow

NOTEBOOK = NOTEBOOKS / "01_explore.ipynb"
TINY_SIZES = "POPULATION = 5\nGENERATIONS = 3\nSTEPS = 40\nSEED = 0\nTHREADS = 1\n"


def images_of(cell) -> int:
    return sum("image/png" in o.get("data", {}) for o in cell.get("outputs", []))


@pytest.fixture(scope="module")
def executed():
    nb = execute_at_size("01_explore.ipynb", TINY_SIZES)
    return nb


def test_stored_notebook_is_small_and_has_no_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")
    assert NOTEBOOK.stat().st_size < 20_000


def test_runs_without_error_and_shows_creature_rollout_evolution_and_plots(executed):
    code = [c for c in executed.cells if c.cell_type == "code"]
    assert not [o for c in code for o in c.outputs if o.output_type == "error"]
    text = "\n".join(stdout_of(c) for c in code)
    assert "torso" in text and "total mass" in text  # the creature's table
    assert "random genome: distance" in text and "sine gait: distance" in text
    assert [f"generation {g}:" in text for g in range(3)] == [True] * 3
    assert "generation 3:" not in text  # the size cell was honoured
    assert sum(images_of(c) for c in code) == 2  # the torso paths; the front and the distance plot
    summary = next(line for line in text.splitlines() if line.startswith("summary"))
    assert "'generations': 3" in summary and "'front': [(" in summary
