"""A contributor's new method with one setting is two files, the README's recipe verbatim (its
`mutate_only.py` block) and the line that registers it (here an installed package's entry point,
which spawned sweep workers find too), and then runs everywhere a method runs: `sandbox evolve`,
`sandbox compare` beside pde and random_search, and a sweep whose `method` axis mixes the three."""

import json
import os
import pathlib
import re
import subprocess
import sys

import pandas as pd
import pytest

pytestmark = pytest.mark.slow

ROOT = pathlib.Path(__file__).resolve().parents[1]
TINY = ("--population", "4", "--steps", "20")


def readme_method() -> str:
    """The README's `sandbox/evolution/methods/mutate_only.py` block, as a contributor copies it."""
    blocks = re.findall(r"^```python\n(.*?)^```", (ROOT / "README.md").read_text(), re.S | re.M)
    return next(b for b in blocks if b.startswith("# sandbox/evolution/methods/mutate_only.py"))


@pytest.fixture(scope="module")
def env(tmp_path_factory) -> dict:
    """The two files in a site directory (the module and its registration), and an environment finding them."""
    site = tmp_path_factory.mktemp("site")
    (site / "mutate_only.py").write_text(readme_method())
    info = site / "mutate_only-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: mutate-only\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[sandbox.methods]\nmutate_only = mutate_only:MutateOnly\n")
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), str(ROOT), os.environ.get("PYTHONPATH", "")])}


def sandbox(env, *args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sandbox.cli", *args], env=env, capture_output=True, text=True,
                          timeout=900)


def test_the_new_method_evolves_with_its_one_setting_recorded(env, tmp_path):
    done = sandbox(env, "evolve", "--method", "mutate_only", "--mutation", "0.3", *TINY, "--generations", "2",
                   "--motion", "none", "--out", str(tmp_path / "run"))
    assert done.returncode == 0, done.stderr
    config = json.loads((tmp_path / "run" / "run.json").read_text())["config"]
    assert config["method"] == "mutate_only" and config["mutate_only"]["mutation"] == 0.3
    assert "crossover" not in config["mutate_only"] and config["mutate_only"]["generations"] == 2
    rows = (tmp_path / "run" / "evaluations.csv").read_text().splitlines()
    assert len(rows) > 1 + 4  # PDE's records: the initial population and children bred by mutation alone


def test_the_new_method_is_compared_with_pde_and_random_search(env, tmp_path):
    done = sandbox(env, "compare", "--methods", "pde,mutate_only,random_search", "--seeds", "1", "--budget", "400",
                   *TINY, "--mutation", "0.3", "--out", str(tmp_path / "cmp"), "--json")
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["methods"] == ["pde", "mutate_only", "random_search"]
    settings = summary["settings"]["method_settings"]
    assert settings["mutate_only"]["mutation"] == settings["pde"]["mutation"] == 0.3  # one option, both methods
    assert "mutation" not in settings["random_search"]


# The sweep's own report over such an axis (heat maps over crossover and mutation, which
# random_search's cells lack) is the report's concern and has its own tests; the cells and the
# table are what a method must give.
SWEEP = """import sys
from sandbox.studies.sweep import load_grid, make_engine, run_sweep
run_sweep(load_grid(sys.argv[1]), sys.argv[2], make_engine("local", workers=2), progress=False, report=False)
"""


def test_a_sweep_mixes_the_new_method_with_pde_and_random_search_on_its_method_axis(env, tmp_path):
    grid = tmp_path / "grid.toml"
    grid.write_text('seeds = 1\n[grid]\nmethod = ["mutate_only", "pde", "random_search"]\n'
                    'population = [4]\ngenerations = [2]\nsteps = [20]\n[grid.mutate_only]\nmutation = [0.3, 0.6]\n')
    done = subprocess.run([sys.executable, "-c", SWEEP, str(grid), str(tmp_path / "sweep")], env=env,
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    runs = tmp_path / "sweep" / "runs"
    methods = sorted(json.loads((cell / "run.json").read_text())["config"]["method"] for cell in runs.iterdir())
    assert methods == ["mutate_only", "mutate_only", "pde", "random_search"]
    table = pd.read_csv(tmp_path / "sweep" / "sweep.csv", keep_default_na=False)
    by_method = {m: table[table["method"] == m] for m in ("mutate_only", "pde", "random_search")}
    # text columns, since the methods without a setting leave its cell empty
    assert sorted(by_method["mutate_only"]["mutation"]) == ["0.3", "0.6"]
    assert list(by_method["pde"]["mutation"]) == ["0.1"] and list(by_method["pde"]["crossover"]) == ["0.2"]
    assert list(by_method["random_search"]["crossover"]) == [""]  # a setting its method does not have
    assert set(by_method["mutate_only"]["crossover"]) == {""}
