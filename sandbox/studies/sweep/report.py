"""The paper's analysis of a sweep (finished or partial): DIR/report.md and its figures.

heatmap_quality.png, heatmap_spread.png  per population size, the median over seeds of quality
                                         (mean front distance, m) and of spread (distinct
                                         hidden-unit counts on the final front) over
                                         (crossover, mutation)
heatmap_walkers.png                      per population size, the share of runs whose farthest
                                         member still moves over steps 4000-5000 of a 5000-step
                                         re-simulation (`sandbox.sim.motion`); runs without that
                                         measurement (older cells) are left out and counted
heatmap_walks.png                        the same share for runs whose farthest member walks by the
                                         gait criterion (`sandbox.sim.gait`), when some run was judged
quality_vs_spread.png                    every run, coloured by mutation rate
report.md                                the same medians as tables, the claim-2 and claim-3 tests
                                         (`sandbox.studies.sweep.claims`) and one verdict line per claim
Everything is read from DIR/sweep.csv, so it can be redone at any time (`sandbox sweep --report DIR`).
"""

from __future__ import annotations

import math
import pathlib

import numpy as np

from sandbox.files import read_json, save_figure, write_text
from sandbox.studies.sweep import claims

FIGURES = ("heatmap_quality.png", "heatmap_spread.png", "quality_vs_spread.png")
WALKER_FIGURE = "heatmap_walkers.png"  # only when some run's sustained motion was measured
GAIT_FIGURE = "heatmap_walks.png"  # only when some run's best member was judged by the gait criterion
LABELS = {"quality": "median quality [m]", "spread": "median spread [hidden-unit counts]",
          "walkers": "share of runs with a sustained walker", "walks": "share of runs whose best walks"}


def load_table(out_dir):
    """DIR/sweep.csv as a pandas DataFrame (empty text stays text, not NaN)."""
    import pandas as pd

    return pd.read_csv(pathlib.Path(out_dir) / "sweep.csv", keep_default_na=False)


def with_rates(df):
    """The runs that have a crossover and a mutation rate (PDE's; a method axis may add runs of
    methods without them, whose cells are empty): the rows the heat maps and claims are over, the
    two columns as numbers."""
    import pandas as pd

    crossover = pd.to_numeric(df["crossover"], errors="coerce")
    mutation = pd.to_numeric(df["mutation"], errors="coerce")
    rated = crossover.notna() & mutation.notna()
    return df[rated].assign(crossover=crossover[rated], mutation=mutation[rated])


def populations(df) -> list[tuple[int, int]]:
    """The (population, generations) pairs of the table, in increasing population."""
    return sorted({(int(p), int(g)) for p, g in zip(df["population"], df["generations"])})


def median_grid(df, value: str, population: int, generations: int):
    """Median of `value` over seeds: a DataFrame indexed by crossover, columns mutation (NaN: no run);
    for "walkers", the share of measured runs whose best member still moves; for "walks", of judged
    runs whose best member walks by the gait criterion."""
    part = df[(df["population"] == population) & (df["generations"] == generations)]
    if value in ("walkers", "walks"):
        flags = walker_flags(part) if value == "walkers" else gait_flags(part)
        part = part.assign(**{value: flags}).dropna(subset=[value])
        return part.pivot_table(index="crossover", columns="mutation", values=value, aggfunc="mean",
                                dropna=False).reindex(index=sorted(set(df["crossover"])),
                                                      columns=sorted(set(df["mutation"])))
    return part.pivot_table(index="crossover", columns="mutation", values=value, aggfunc="median")


def walker_flags(df):
    """1.0 / 0.0 per run for whether its best member still moves; NaN where not measured (or no column)."""
    import pandas as pd

    if "best_still_moving" not in df:
        return pd.Series(np.nan, index=df.index)
    return pd.to_numeric(df["best_still_moving"], errors="coerce")


def gait_flags(df):
    """1.0 / 0.0 per run for whether its best member walks by the gait criterion; NaN where not
    judged (cells written before it, or no column)."""
    import pandas as pd

    if "best_walks" not in df:
        return pd.Series(np.nan, index=df.index)
    return pd.to_numeric(df["best_walks"], errors="coerce")


def heatmap_figure(df, value: str):
    import matplotlib.figure

    pops = populations(df)
    grids = [median_grid(df, value, p, g) for p, g in pops]
    low = min(np.nanmin(g.to_numpy(np.float64)) for g in grids)  # one colour scale: panels compare
    high = max(np.nanmax(g.to_numpy(np.float64)) for g in grids)
    if value in ("walkers", "walks"):  # a share: the full scale, so 0 everywhere reads as 0
        low, high = 0.0, 1.0
    fig = matplotlib.figure.Figure(figsize=(4.6 * len(pops), 4.0), layout="constrained")
    axes = fig.subplots(1, len(pops), squeeze=False)[0]
    for ax, (population, generations), grid in zip(axes, pops, grids):
        image = ax.imshow(grid.to_numpy(np.float64), origin="lower", cmap="viridis", aspect="auto", vmin=low, vmax=high)
        for (i, j), v in np.ndenumerate(grid.to_numpy(np.float64)):
            if math.isfinite(v):
                light = high > low and (v - low) / (high - low) > 0.6  # viridis is light at the top
                ax.text(j, i, f"{v:.2f}" if value in ("quality", "walkers", "walks") else f"{v:g}", ha="center", va="center",
                        color="black" if light else "white", fontsize=8)
        ax.set_xticks(range(grid.shape[1]), [f"{m:g}" for m in grid.columns])
        ax.set_yticks(range(grid.shape[0]), [f"{c:g}" for c in grid.index])
        ax.set_xlabel("mutation rate")
        ax.set_ylabel("crossover rate")
        ax.set_title(f"population {population}, {generations} generations")
        fig.colorbar(image, ax=ax, label=LABELS[value])
    return fig


def scatter_figure(df):
    """Quality against spread, one point per run; spreads are jittered (seeded) so points separate."""
    import matplotlib.figure

    fig = matplotlib.figure.Figure(figsize=(6.4, 4.4), layout="constrained")
    ax = fig.subplots()
    jitter = np.random.default_rng(0).uniform(-0.2, 0.2, len(df))
    rates = sorted(df["mutation"].unique())
    colours = matplotlib.colormaps["plasma"](np.linspace(0.0, 0.85, max(1, len(rates))))
    for rate, colour in zip(rates, colours):
        mask = (df["mutation"] == rate).to_numpy()
        ax.scatter(df["spread"].to_numpy()[mask] + jitter[mask], df["quality"].to_numpy()[mask], s=12,
                   color=colour, alpha=0.8, label=f"mutation {rate:g}")
    ax.set_xlabel("spread: distinct hidden-unit counts on the final front")
    ax.set_ylabel("quality: mean distance of the final front [m]")
    ax.legend(fontsize=8)
    return fig


def markdown_grid(grid, digits: int) -> str:
    header = "| crossover \\ mutation | " + " | ".join(f"{m:g}" for m in grid.columns) + " |"
    lines = [header, "|---:|" + "---:|" * grid.shape[1]]
    for cr, values in grid.iterrows():
        cells = ["" if not math.isfinite(v) else f"{v:.{digits}f}" for v in values]
        lines.append(f"| {cr:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _p(value: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{value:.3g}"


def sweep_walker_lines(df) -> list[str]:
    """The sustained-walker tables, or one line saying no run was measured."""
    from sandbox.sim.motion import STILL_MOVING_M

    flags = walker_flags(df)
    measured = int(flags.notna().sum())
    head = (f"A sustained walker: the run's farthest member, re-simulated for 5000 steps, moves its torso more "
            f"than {STILL_MOVING_M} m over steps 4000-5000 (`sandbox.sim.motion`).")
    if measured == 0:
        return ["## Sustained walkers", "", head + f" Not measured in any of the {len(df)} runs (cells written "
                "before the measurement existed).", ""]
    lines = ["## Sustained walkers", "", head + f" {int(flags.sum())} of {measured} measured runs have one" +
             (f"; {len(df) - measured} runs were not measured (older cells) and are left out." if measured < len(df)
              else "."), ""]
    for population, generations in populations(df):
        lines += [f"### Share of runs with a sustained walker, population {population}, {generations} generations",
                  "", markdown_grid(median_grid(df, "walkers", population, generations), 2), ""]
    return lines + sweep_gait_lines(df)


def sweep_gait_lines(df) -> list[str]:
    """The tables of runs whose best member walks by the gait criterion; none where no run was judged."""
    flags = gait_flags(df)
    judged = int(flags.notna().sum())
    if judged == 0:
        return []
    lines = ["## Walkers by the gait criterion", "",
             "The run's farthest member, re-simulated for 5000 steps, walks: every part of the gait criterion "
             "holds over steps 1000-5000 (`sandbox.sim.gait`, docs/reference/gait.md). "
             f"{int(flags.sum())} of {judged} judged runs" + (f"; {len(df) - judged} runs were not judged (older "
                                                                "cells) and are left out." if judged < len(df) else "."), ""]
    for population, generations in populations(df):
        lines += [f"### Share of runs whose best walks, population {population}, {generations} generations",
                  "", markdown_grid(median_grid(df, "walks", population, generations), 2), ""]
    return lines


def sweep_report_markdown(df, total_cells: int | None, failures: int) -> str:
    lines = ["# Sweep report", "",
             f"{len(df)} runs finished" + (f" of {total_cells}" if total_cells else "") +
             (f"; {failures} failed (DIR/failures/, retried on a re-run)" if failures else "") + ".",
             "Quality: mean distance of the final front [m]; spread: distinct hidden-unit counts on it.", ""]
    rated = with_rates(df)
    if len(rated) < len(df):
        others = df[~df.index.isin(rated.index)]
        names = ", ".join(sorted(set(others["method"]))) if "method" in others else "no rates recorded"
        lines += [f"{len(others)} runs are of methods without crossover and mutation rates ({names}); they are in "
                  f"sweep.csv, and the tables, heat maps and claims below are over the other {len(rated)}.", ""]
    if not len(rated):
        return "\n".join(lines)
    return "\n".join(lines + _rated_lines(rated))


def _rated_lines(df) -> list[str]:
    c2, c3 = claims.claim_2(df), claims.claim_3(df)
    t2 = c2["test"]
    lines = []
    for population, generations in populations(df):
        for value, digits in (("quality", 3), ("spread", 1)):
            lines += [f"## Median {value}, population {population}, {generations} generations", "",
                      markdown_grid(median_grid(df, value, population, generations), digits), ""]
    lines += sweep_walker_lines(df)
    lines += ["![median quality](heatmap_quality.png)", "![median spread](heatmap_spread.png)",
              *(["![sustained walkers](heatmap_walkers.png)"] if walker_flags(df).notna().any() else []),
              *(["![walkers by the gait criterion](heatmap_walks.png)"] if gait_flags(df).notna().any() else []),
              "![quality against spread](quality_vs_spread.png)", "",
              "## Claim 2: population 20 against 30", "",
              f"Two-sided Wilcoxon signed-rank on quality, {t2['n']} pairs (same other settings and seed): "
              f"p = {_p(t2['p'])}, effect size (matched-pairs rank-biserial, positive: 30 better) "
              f"{_p(t2['effect_size'])}, mean quality {_p(c2['mean_quality']['20'])} m (20) and "
              f"{_p(c2['mean_quality']['30'])} m (30), mean difference {_p(t2['mean_difference'])} m.", "",
              "## Claim 3: mutation 0.1-0.2 with crossover 0.1-0.5 against mutation 1", ""]
    for value, test, direction in (("quality", c3["quality"], "first group higher"),
                                   ("spread", c3["spread"], "mutation 1 wider")):
        lines.append(f"- {value}: one-sided Mann-Whitney U ({direction}), n = {test['n'][0]} and {test['n'][1]}: "
                     f"p = {_p(test['p'])}, effect size (rank-biserial) {_p(test['effect_size'])}, medians "
                     f"{_p(test['medians'][0])} and {_p(test['medians'][1])}.")
    lines += ["", "## Verdicts", "",
              f"- Claim 2 (population 20 and 30 give no significant difference, 30 slightly better): {c2['verdict']}.",
              f"- Claim 3 (mutation 0.1-0.2 with crossover 0.1-0.5: high quality, low spread; mutation 1: lower "
              f"quality, much wider spread): {c3['verdict']}.", ""]
    return lines


def write_sweep_report(out_dir) -> pathlib.Path:
    """report.md and the figures from DIR/sweep.csv; returns the report's path."""
    out_dir = pathlib.Path(out_dir)
    df = load_table(out_dir)
    manifest = out_dir / "sweep.json"
    total = read_json(manifest, "sweep file", {"cells": int})["cells"] if manifest.is_file() else None
    failures = len(list((out_dir / "failures").glob("*.json"))) if (out_dir / "failures").is_dir() else 0
    rated = with_rates(df) if len(df) else df
    if len(rated):  # the figures are over (crossover, mutation): the runs that have both
        for value, name in (("quality", FIGURES[0]), ("spread", FIGURES[1])):
            save_figure(heatmap_figure(rated, value), out_dir / name)
        if walker_flags(rated).notna().any():
            save_figure(heatmap_figure(rated, "walkers"), out_dir / WALKER_FIGURE)
        if gait_flags(rated).notna().any():
            save_figure(heatmap_figure(rated, "walks"), out_dir / GAIT_FIGURE)
        save_figure(scatter_figure(rated), out_dir / FIGURES[2])
    if len(df):
        text = sweep_report_markdown(df, total, failures)
    else:
        text = f"# Sweep report\n\nNo run has finished yet ({failures} failed).\n"
    write_text(out_dir / "report.md", text)
    return out_dir / "report.md"
