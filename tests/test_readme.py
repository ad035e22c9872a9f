"""The README stays a guide: at most 250 lines, and every Python block in it runs (at a tiny size:
the episode and generation counts are cut down, the code is the README's)."""

from __future__ import annotations

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()
# README figure -> test figure; a block without them runs at the README's own size.
TINY = {"steps=500": "steps=20", "range(20)": "range(2)", "MaxGenerations(20)": "MaxGenerations(2)"}


def python_blocks() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", README, re.S | re.M)


def test_the_readme_is_at_most_250_lines():
    assert README.count("\n") <= 250


def test_every_python_block_of_the_readme_runs_in_order():
    """In one namespace, one after another, as a reader pastes them (a later block uses an earlier
    block's names); the last expression of the driver's block is the final generation's record."""
    blocks = python_blocks()
    assert len(blocks) >= 2
    namespace: dict = {}
    for block in blocks:
        for big, small in TINY.items():
            block = block.replace(big, small)
        exec(compile(block, "README.md", "exec"), namespace)
    final = namespace["final"]
    assert final.history[-1]["generation"] >= 1 and final.history[-1]["best_distance"] > 0
    assert len(final.method_state.X) == 30
