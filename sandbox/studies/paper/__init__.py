"""The paper, claim by claim: every experiment of Teo & Abbass (2002) and one report with a verdict per claim.

    from sandbox.studies.paper import QUICK, run_paper
    from sandbox.studies.sweep import make_engine
    run_paper(QUICK, "runs/paper-quick", make_engine("local"))      # DIR/REPORT.md

`config` says what runs (`PaperConfig`, `QUICK`), `stages` simulates into DIR resumably (the sweep,
the runs at the paper's settings, the typical run's members, the champion, the robustness study),
`measures` gives the paper's qualitative words measured definitions, `claims` tests them part by
part and grades each claim from its parts, `evidence` turns the stages' output into the claims'
numbers, `figures` redraws the paper's figures, `report` and `markdown` write DIR/REPORT.md and
DIR/paper.json.
"""

from __future__ import annotations

import os
import pathlib
import time

from sandbox.studies.paper.config import QUICK, PaperConfig

__all__ = ["PaperConfig", "QUICK", "run_paper"]


def run_paper(config: PaperConfig, out_dir, engine, sweep_dir=None, threads: int = 1, progress: bool = True,
              command: str = "") -> dict:
    """Run every stage not yet in DIR, then write DIR/REPORT.md; return paper.json's content."""
    from sandbox.files import read_json, source_state, write_json
    from sandbox.study_dir import study_directory
    from sandbox.studies.paper import stages
    from sandbox.studies.paper.report import write_paper_report

    out_dir = pathlib.Path(out_dir)
    start = time.perf_counter()
    load = os.getloadavg()
    if sweep_dir is not None:
        stages.check_sweep(sweep_dir)  # before DIR is created: a bad --sweep writes nothing
    stages.check_fits(config, engine, sweep_dir)  # so is a study the machine cannot hold
    with study_directory(out_dir, "config.json", config.to_dict(), "a paper report"):
        write_json(out_dir / "config.json", config.to_dict())
        df, sweep_source = stages.sweep_table(config, out_dir, engine, sweep_dir, progress)
        runs = stages.seed_runs(config, out_dir, engine, progress)
        typical = read_json(stages.typical_stage(config, out_dir, runs, threads) / "typical.json", "typical-run file",
                            {"seed": int})["seed"]
        best = max(runs[typical]["front"], key=lambda m: m["distance"])
        stages.champion_stage(config, out_dir, threads)
        stages.robustness_stage("typical", stages.run_dir(out_dir, typical) / best["genome"], config, out_dir, threads)
        stages.robustness_stage("champion", config.champion_path(), config, out_dir, threads, name=config.champion)
        made = {"command": command, "source": source_state(), "start": start,
                "load_average": " ".join(f"{x:.2f}" for x in load), "stage_seconds": _stage_seconds(out_dir, df, runs)}
        return write_paper_report(out_dir, config, runs, df, sweep_source, made)


def _stage_seconds(out_dir: pathlib.Path, df, runs: dict) -> dict:
    """Each stage's own time when it was computed: for the runs, the sum of their wall times."""
    from sandbox.files import MAYBE_NUMBER, read_json

    seconds = {"sweep (sum of its runs)": float(df["wall_seconds"].sum()) if len(df) else 0.0,
               "runs at the paper's settings (sum)": sum(r["wall_seconds"] for r in runs.values())}
    for name, path in (("typical run's members", "typical/typical.json"), ("champion", "champion/champion.json"),
                       ("robustness, typical", "robustness/typical/robustness.json"),
                       ("robustness, champion", "robustness/champion/robustness.json")):
        seconds[name] = read_json(out_dir / path, "stage file", {"seconds": MAYBE_NUMBER})["seconds"]
    return seconds
