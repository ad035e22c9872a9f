"""Execute a notebook headless at a tiny size: the one cell tagged 'parameters' is replaced."""

import pathlib

import nbformat
from nbclient import NotebookClient

NOTEBOOKS = pathlib.Path(__file__).resolve().parent.parent / "notebooks"


def execute_at_size(name: str, sizes: str, path: pathlib.Path | None = None):
    """The executed notebook `name` with its parameters cell set to `sizes`, run in `path`."""
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    cells = [c for c in nb.cells if "parameters" in c.get("metadata", {}).get("tags", [])]
    assert len(cells) == 1, "the notebook takes its sizes from one cell tagged 'parameters'"
    cells[0].source = sizes
    NotebookClient(nb, kernel_name="python3", timeout=300,
                   resources={"metadata": {"path": str(path or NOTEBOOKS)}}).execute()
    return nb


def stdout_of(cell) -> str:
    return "".join(o.get("text", "") for o in cell.get("outputs", []) if o.get("name") == "stdout")
