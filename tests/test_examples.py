"""examples/evolve_front.py: the reader's first path through the API runs, and its front is the
one `sandbox evolve` finds with the same settings (the example is the same algorithm, not a toy)."""

import pathlib
import re
import subprocess
import sys

from sandbox.evolution.evolve import EvolveConfig, evolve
from sandbox.evolution.methods import pde

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "evolve_front.py"


def test_the_example_is_short():
    assert EXAMPLE.read_text().count("\n") <= 150


def test_the_example_prints_the_front_that_evolve_finds():
    done = subprocess.run([sys.executable, str(EXAMPLE), "--population", "6", "--generations", "3", "--steps", "30",
                           "--watch-steps", "60", "--threads", "1"], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    rows = re.findall(r"^\s+(\d+)\s+(\d+\.\d+)$", done.stdout, re.M)
    assert rows, done.stdout
    settings = pde.PDEConfig(population=6, crossover=0.2, mutation=0.1)
    run = evolve(EvolveConfig(settings=settings, generations=3, seed=0, steps=30)).run
    front = sorted((m["hidden_units"], round(m["distance"], 3)) for m in run["front"])
    assert sorted((int(h), float(d)) for h, d in rows) == sorted(dict(front).items())
    assert "the farthest member over 60 steps" in done.stdout
