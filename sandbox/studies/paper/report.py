"""DIR/REPORT.md, its PNGs and DIR/paper.json, from the stages' output (`sandbox.studies.paper.stages`).

The report opens with how it was made (command, commit, versions, wall time), then one table row
per claim (the paper's words, the measured numbers, a verdict for the typical run and, for claims 4
to 8, for the shipped champion), the measured definition of every qualitative word, and a section
per claim with its figures. Plain Markdown and PNGs, so it reads on any Git host.
"""

from __future__ import annotations

import pathlib
import time

from sandbox.files import read_json, save_figure, versions, write_json, write_text
from sandbox.studies.paper import claims, evidence, figures
from sandbox.studies.paper.markdown import paper_report_markdown

SUBJECTS = {"typical": "the typical run's best member", "champion": "the shipped champion"}
GROUPS = {"friction": "friction", "gravity": "gravity", "mass": "figure5", "failure": "failure"}
GROUP_TITLES = {"friction": "ground friction (the paper's is 20)", "gravity": "gravity of the Moon, Mars, Jupiter",
                "mass": "Figure 5: mass doubled", "failure": "a leg's sensors and motor disabled"}
SWEEP_FIGURES = ("sweep_quality.png", "sweep_spread.png", "sweep_quality_vs_spread.png")


def figure_names() -> list[str]:
    """Every PNG the report links: a test checks each exists."""
    return ["figure3.png", "figure4.png", *SWEEP_FIGURES,
            *(f"{GROUPS[g]}_{s}.png" for s in SUBJECTS for g in GROUPS)]


def _member_title(member: dict, config) -> str:
    in_run = f"{member['distance']:.2f} m in {config.steps} steps, " if member["distance"] is not None else ""
    return f"{member['hidden_units']} hidden units\n{in_run}{member['distance_long']:.2f} m in {config.long_steps}"


def write_paper_report(out_dir: pathlib.Path, config, runs: dict, sweep_df, sweep_source: dict, made: dict) -> dict:
    """Compute every claim, draw every figure, write REPORT.md and paper.json; return paper.json's content."""
    from sandbox.studies.robustness import PAPER_CONDITIONS
    from sandbox.studies.sweep import claims as sweep_claims

    typical_info = read_json(out_dir / "typical" / "typical.json", "typical-run file", dict)
    members = evidence.members(out_dir / "typical", "typical")
    champion = evidence.members(out_dir / "champion", "champion")
    best = max(members, key=lambda m: m["distance"])
    smaller = [m for m in members if m is not best]
    worlds, paths = {}, {}
    for subject in SUBJECTS:
        worlds[subject], paths[subject] = evidence.worlds(out_dir / "robustness" / subject)
    results = {
        "typical": {1: claims.claim_1([{"hidden_units": m["hidden_units"], "distance": m["distance"],
                                        "late_distance": m["measures"]["late_distance"]} for m in members]),
                    2: claims.from_sweep(2, sweep_claims.claim_2(sweep_df)),
                    3: claims.from_sweep(3, sweep_claims.claim_3(sweep_df)),
                    **evidence.claims_of([best], smaller, worlds["typical"])},
        "champion": evidence.claims_of(champion, smaller, worlds["champion"]),
    }
    steps = config.long_steps
    save_figure(figures.figure_3([(_member_title(m, config), m) for m in members] +
                                 [(f"champion, {_member_title(champion[0], config)}", champion[0])]),
                out_dir / "figure3.png")
    save_figure(figures.figure_4([(_member_title(m, config), m["torso_path"]) for m in members]),
                out_dir / "figure4.png")
    _sweep_figures(out_dir, sweep_df)
    for subject in SUBJECTS:
        for group, stem in GROUPS.items():
            names = [c.name for c in PAPER_CONDITIONS if c.group == group]
            panels = [(f"{n}\n{worlds[subject][n]['distance']:.2f} m, turned {worlds[subject][n]['turn_deg']:.0f} deg",
                       paths[subject][n]) for n in names]
            save_figure(figures.paths_figure(panels, paths[subject]["unchanged"],
                                             f"{SUBJECTS[subject]}, {steps} steps: {GROUP_TITLES[group]}"),
                        out_dir / f"{stem}_{subject}.png")
    made = {**made, "wall_seconds": time.perf_counter() - made["start"]}  # the figures included
    del made["start"]
    sweep_source = {**sweep_source, "same_runs": same_runs_in_sweep(config, runs, sweep_df)}
    data = {"made": made, "config": config.to_dict(), "sweep": sweep_source, "typical": typical_info,
            "walkers": paper_walkers(typical_info, runs, sweep_df),
            "gait_walkers": paper_gait_walkers(typical_info, runs, sweep_df),
            "members": [_strip(m) for m in members], "champion": _strip(champion[0]),
            "worlds": worlds, "claims": {s: {str(k): v for k, v in r.items()} for s, r in results.items()},
            "versions": versions()}
    write_json(out_dir / "paper.json", _jsonable(data))
    write_text(out_dir / "REPORT.md", paper_report_markdown(data, results, runs, SUBJECTS))
    return data


def paper_walkers(typical_info: dict, runs: dict, df) -> dict:
    """Who still moves over steps 4000-5000 of a 5000-step re-simulation (`sandbox.sim.motion`): the
    typical run's front, each paper-setting seed's best member, the sweep's runs' best members; each
    (still moving, measured, of), with measured 0 where older directories lack the measurement."""
    from sandbox.studies.sweep.report import walker_flags

    front = typical_info.get("front_motion") or []
    bests = [max(r["front"], key=lambda m: m["distance"]) for r in runs.values()]
    bests = [m for m in bests if "still_moving" in m]
    flags = walker_flags(df).dropna() if len(df) else []
    return {"typical_front": [int(sum(m["still_moving"] for m in front)), len(front), len(front)],
            "seeds": [int(sum(m["still_moving"] for m in bests)), len(bests), len(runs)],
            "sweep": [int(sum(flags)), len(flags), len(df)]}


def paper_gait_walkers(typical_info: dict, runs: dict, df) -> dict:
    """Who walks by the gait criterion (`sandbox.sim.gait`), counted as `paper_walkers` counts the
    still moving: each (walking, judged, of), judged 0 where directories predate the criterion."""
    from sandbox.studies.sweep.report import gait_flags

    front = typical_info.get("front_motion") or []
    judged_front = [m for m in front if "walks" in m]
    bests = [max(r["front"], key=lambda m: m["distance"]) for r in runs.values()]
    judged = [m for m in bests if "walks" in m]
    flags = gait_flags(df).dropna() if len(df) else []
    return {"typical_front": [int(sum(m["walks"] for m in judged_front)), len(judged_front), len(front)],
            "seeds": [int(sum(m["walks"] for m in judged)), len(judged), len(runs)],
            "sweep": [int(sum(flags)), len(flags), len(df)]}


def same_runs_in_sweep(config, runs: dict, df) -> dict:
    """The sweep's cells with the runs' settings and seeds, and whether each gave the same best distance
    (one seed, one run: a check that the two stages agree bit for bit)."""
    pde = config.pde
    match = df[(df["population"] == pde.population) & (df["generations"] == config.generations) &
               (df["crossover"] == pde.crossover) & (df["mutation"] == pde.mutation) &
               (df["hidden_max"] == pde.hidden_max) & (df["steps"] == config.steps)]
    found = {int(seed): float(best) for seed, best in zip(match["seed"], match["best_distance"]) if int(seed) in runs}
    same = [s for s, best in found.items() if best == runs[s]["history"][-1]["best_distance"]]
    return {"found": len(found), "identical": len(same)}


def _sweep_figures(out_dir: pathlib.Path, df) -> None:
    from sandbox.studies.sweep.report import heatmap_figure, scatter_figure

    save_figure(heatmap_figure(df, "quality"), out_dir / SWEEP_FIGURES[0])
    save_figure(heatmap_figure(df, "spread"), out_dir / SWEEP_FIGURES[1])
    save_figure(scatter_figure(df), out_dir / SWEEP_FIGURES[2])


def _strip(member: dict) -> dict:
    """A member without its arrays (paper.json keeps numbers; the paths stay in records.npz)."""
    return {k: v for k, v in member.items() if k != "torso_path"}


def _jsonable(data):
    import json

    import numpy as np

    def default(value):
        if isinstance(value, np.generic):
            return value.item()
        if isinstance(value, np.ndarray):
            return value.tolist()
        if isinstance(value, tuple):
            return list(value)
        raise TypeError(type(value).__name__)

    return json.loads(json.dumps(data, default=default))  # NaN stays a float here; write_json makes it null
