"""What `sandbox paper` runs: one dataclass of settings, saved in DIR/config.json.

The paper's settings (Teo & Abbass 2002, "Experimental Setup" and "Operational Dynamics"):
- the parameter study: the built-in `paper` sweep grid (480 runs) for claims 2 and 3;
- the "typical run" for claims 1 and 4 to 8: `seeds` runs at population 30, 20 generations,
  crossover 0.2, mutation 0.1, 15 hidden units at most, 500-step episodes (`sandbox evolve`'s
  defaults, inside the paper's high-quality group of mutation 0.1-0.2 with crossover 0.1-0.5);
- the analyses over `long_steps` = 5000 timesteps.
`QUICK` is the same pipeline at a tiny size, for tests and a first look.
"""

from __future__ import annotations

import dataclasses
import pathlib

from sandbox.sim.morphology import BASE_DIR
from sandbox.evolution.methods.pde import PDEConfig
from sandbox.evolution.methods.settings import config_dict
from sandbox.studies.sweep.grid import PAPER_TOML

# Relative, as the MJCF default is, so that config.json names no directory of the machine: a relative
# path that does not exist from the working directory is read from the directory holding assets/.
CHAMPION = "assets/champion.npz"

# Populations 20 and 30 and both mutation groups, so that claims 2 and 3 are tested, at a toy size.
QUICK_TOML = """\
# sandbox paper --quick: the paper grid's shape at a toy size (claims 2 and 3 run, prove nothing).
seeds = 2

[grid]
budget = [{population = 20, generations = 2}, {population = 30, generations = 2}]
crossover = [0.2]
mutation = [0.1, 1]
steps = [40]
hidden_max = [15]
"""


@dataclasses.dataclass(frozen=True)
class PaperConfig:
    seeds: int = 10  # runs at the paper's settings; the typical run is one of them
    pde: PDEConfig = PDEConfig(population=30, crossover=0.2, mutation=0.1, hidden_max=15)
    generations: int = 20  # of every run at the paper's settings, the initial population included
    steps: int = 500  # [control steps] of the runs' episodes (the paper's fitness window)
    long_steps: int = 5000  # [control steps] of every analysis (paths, correlations, robustness)
    sweep_grid: str = PAPER_TOML  # TOML of the parameter study, unless an existing sweep is given
    champion: str = CHAMPION  # the shipped champion's genome, analysed beside the typical run
    # Which run is "typical" (stages.TYPICAL_RULES): "walker", the median run among those whose best
    # member walks by the gait criterion (sandbox.sim.gait; the paper analyses a walking controller:
    # its Figure 4 paths are sustained), falling back to "moving" if none does; "moving", the median
    # run among those whose best member still moves at step 5000; "median", the median of all runs.
    typical: str = "walker"

    def champion_path(self) -> pathlib.Path:
        """The champion's genome file (see CHAMPION)."""
        path = pathlib.Path(self.champion)
        return path if path.is_absolute() or path.exists() else BASE_DIR / path

    def to_dict(self) -> dict:
        """config.json's form: the runs' generations (and seed 0, which the seeds replace) under "pde"."""
        record = {k: v for k, v in dataclasses.asdict(self).items() if k != "generations"}
        return {**record, "pde": {**config_dict(self.pde), "generations": self.generations, "seed": 0}}


QUICK = PaperConfig(seeds=3, pde=PDEConfig(population=8, crossover=0.2, mutation=0.1, hidden_max=15), generations=3,
                    steps=60, long_steps=400, sweep_grid=QUICK_TOML)


def smoke_test_note(config: dict) -> str | None:
    """For a study at other run settings than the paper's (`--quick`, `QUICK`): one sentence saying that
    its verdicts test the pipeline, not the paper's claims; None for the paper's settings (any seeds)."""
    paper = PaperConfig().to_dict()
    if all(config[key] == paper[key] for key in ("pde", "steps", "long_steps")):
        return None
    pde = config["pde"]
    return (f"smoke test, not the paper's study: population {pde['population']}, {pde['generations']} generations, "
            f"{config['steps']}-step episodes (the paper's: {paper['pde']['population']}, "
            f"{paper['pde']['generations']}, {paper['steps']}); its verdicts show that the pipeline runs, "
            "not whether the paper's claims hold")
