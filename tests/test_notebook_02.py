"""notebooks/02_evolution_vs_gradients.ipynb runs top to bottom at a tiny size, headless."""

import pytest

from notebook_runner import execute_at_size

pytestmark = pytest.mark.slow

TINY = """GENOMES = 2
HORIZONS = [10, 20]
FD_STEPS = 15
FT_ITERATIONS, FT_HORIZON, FT_LR = 2, 10, 0.02
STEPS = 20
CMP_SEEDS, CMP_BUDGET, CMP_POPULATION = 2, 2000, 4
CMP_GRAD_COST = 5.0  # fixed, so the tiny budget does not depend on the machine's load
SHOW_VIEWER = True
ESTIMATOR_STUDY = "tiny"
"""


def test_notebook_runs_at_a_tiny_size(tmp_path):
    nb = execute_at_size("02_evolution_vs_gradients.ipynb", TINY, tmp_path)
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    assert any("before" in o.get("text", "") for o in outputs)
    assert any("ref. rel. error" in o.get("data", {}).get("text/markdown", "") for o in outputs)
