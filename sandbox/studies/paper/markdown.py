"""The text of DIR/REPORT.md: the paper's words beside this sandbox's numbers, claim by claim."""

from __future__ import annotations

import math

from sandbox.studies.paper import claims, measures
from sandbox.studies.paper.config import smoke_test_note

PAPER = {
    1: "The best front member of a typical run walks almost 10 m in 500 steps with 4 hidden units; the "
       "0-hidden-unit member moves about 0.5 m and no further; 3 members between (1 to 3 hidden units) trade size "
       "for distance.",
    2: "Population 20 and 30 give no significant difference in quality (30 slightly better on average).",
    3: "Mutation 0.1-0.2 with crossover 0.1-0.5: high quality, low spread; mutation 1: lower quality, wider spread.",
    4: "The best controller shows far more strongly correlated limb pairs (> 0.7; the paper's best has 6) than "
       "the smaller front members (at most 3); the 1-hidden-unit member has 5 strongly negative pairs (< -0.8); "
       "touch counts per leg (Figure 3).",
    5: "Friction 0: no horizontal motion (only vertical); friction 5: less distance but a straighter path; 10 and "
       "15: more curvature and more distance as friction rises.",
    6: "Less successful than on Earth under every gravity; Moon: still functions, more vertical movement; Mars: the "
       "U-shaped path again; Jupiter: little motion after standing up.",
    7: "Mass doubled in the front legs: straighter heading; back legs: more curved, nearly a full circle; torso: "
       "heads more directly along one axis after the first turn; front-left + back-right: path about the same, "
       "smaller and turning less; front-right + back-left: the turn direction flips.",
    8: "Front-right leg disabled: no horizontal motion; back-left disabled: still moves, less far, the pattern "
       "(turn and shape) kept on a smaller scale.",
}
TITLES = {1: "the front of a typical run", 2: "population size", 3: "crossover and mutation rates",
          4: "limb coordination", 5: "friction", 6: "gravity", 7: "mass doubled", 8: "sensory-motor failure"}
CLAIM_FIGURES = {1: ["figure4.png"], 2: ["sweep_quality.png"], 3: ["sweep_spread.png", "sweep_quality_vs_spread.png"],
                 4: ["figure3.png"], 5: "friction", 6: "gravity", 7: "figure5", 8: "failure"}


def cell(text: str) -> str:
    """Text safe inside a Markdown table cell (a bare | would end the cell)."""
    return str(text).replace("|", "\\|")


def _f(value, digits: int = 2) -> str:
    return "n/a" if value is None or (isinstance(value, float) and not math.isfinite(value)) else f"{value:.{digits}f}"


def _path_words() -> list[tuple[str, str, str]]:
    """(word, measured as, threshold) of the words about paths and distances (claims 5 to 8)."""
    return [
        ("distance", "the paper's fitness: horizontal distance of the torso from its start at the end", "-"),
        ("smoothed path", f"torso x-y path, Gaussian average of sigma {measures.SMOOTHING_SIGMA_STEPS:g} control "
                          "steps (1 s; a stride is about 1.5 s), so the gait's sway is not counted as path", "-"),
        ("straightness", "displacement over length of the smoothed path (1: a straight line); none (n/a) for "
                         f"a path under {measures.MIN_SHAPE_M:g} m, which has only jitter",
         f"straighter: higher by more than {claims.STRAIGHTER_BY}"),
        ("still moving", f"displacement over the run's last {measures.LATE_FRACTION:.0%} of steps",
         "tested only as claim 1's \"unable to perform further locomotion\""),
        ("turn, turn direction", f"signed total heading change of the smoothed path resampled every "
                                 f"{measures.RESAMPLE_M} m (+ is left, counter-clockwise from above, in the "
                                 "direction of travel: a creature walking backwards turns to its body's right when "
                                 f"its path turns left); 0 for a path under {measures.MIN_SHAPE_M:g} m",
         f"left or right beyond {measures.TURN_MIN_DEG:g} deg, else straight"),
        ("curvature", "mean signed curvature: total turn over smoothed path length [1/m]",
         f"more: |curvature| above {claims.MORE:g} x the reference's"),
        ("nearly a full circle back to the start", "total turn; the final distance against the farthest the "
         "path got", f"at least {claims.NEARLY_FULL_CIRCLE_DEG:g} deg, and ending at most "
         f"{claims.BACK_TOWARDS_START:g} x as far out as the farthest (this second part added after a first look "
         "at full-size numbers: small loops alone reach 270 deg)"),
        ("heads more directly after the first turn", "straightness of the smoothed path's second half",
         f"higher by more than {claims.STRAIGHTER_BY}"),
        ("more vertical movement", "standard deviation of the torso height over the run",
         f"above {claims.MORE:g} x the reference's"),
        ("no horizontal motion", "distance", f"under {claims.NO_HORIZONTAL_MOTION_M:g} m"),
        ("little motion", "distance", f"under {claims.LITTLE_MOTION:g} x the unchanged world's"),
        ("less / more distance", "distance", f"below {claims.LESS:g} x / above {claims.MORE:g} x the reference's"),
        ("pattern kept, about the same path, the U-shaped path again", "pattern similarity with the unchanged "
         f"world's path: both smoothed paths resampled at {measures.PATTERN_POINTS} equal steps of their own arc, "
         "uncentred correlation of the points (1: same shape and orientation at any scale); n/a for a path under "
         f"{measures.MIN_SHAPE_M:g} m",
         f"at least {claims.PATTERN_KEPT:g}"),
        ("still able to function, able to move forwards", "distance", f"at least {claims.NO_HORIZONTAL_MOTION_M:g} m"),
        ("less turning", "absolute total turn", f"below {claims.LESS:g} x the reference's"),
        ("mainly along the vertical direction", "vertical share: the torso's raw path length along z over that "
         "along z and in x-y", f"above {claims.MAINLY:g}"),
        ("the most pronounced change in heading", "the change of total turn from the unchanged world's",
         "the largest of the five mass conditions"),
        ("the same turn direction (a pattern kept)", "turn direction", "the unchanged world's"),
        ("the same straightness (a pattern kept on a smaller scale)", "straightness",
         f"within {claims.STRAIGHTER_BY} of the unchanged world's"),
    ]


def _front_words() -> list[tuple[str, str, str]]:
    """(word, measured as, threshold) of the words of claims 1 and 4: the front and its coordination."""
    return [
        ("almost 10 m", "the typical run's best distance in its 500-step episode", f"at least {claims.ALMOST_10_M:g} m"),
        ("4 hidden units", "the typical run's best member's hidden units", f"exactly {claims.PAPER_BEST_HIDDEN}"),
        ("unable to perform further locomotion", "the 0-hidden-unit member's displacement over the long run's last "
         "fifth", f"at most {claims.STILL_MOVING_M:g} m"),
        ("about 0.5 m", "the 0-hidden-unit member's distance", f"{claims.ABOUT_HALF_M[0]:g} to {claims.ABOUT_HALF_M[1]:g} m"),
        ("members between", "distinct hidden-unit counts on the front between 0 and the best member's",
         f"at least {claims.MEMBERS_BETWEEN}"),
        ("far more strong pairs", "limb-angle correlations > 0.7 (`sandbox.studies.analysis`)",
         f"at least {claims.FAR_MORE_BY} more than, and twice, the most of any smaller member"),
        ("like the paper's 6", "the best member's strong positive pairs",
         f"within {claims.STRONG_POSITIVE_NEAR} of {claims.PAPER_STRONG_POSITIVE}"),
        ("at most 3 in the smaller members", "the most strong positive pairs of any smaller front member",
         f"at most {claims.PAPER_SMALLER_STRONG}"),
        ("5 strongly negative with 1 hidden unit", "the 1-hidden-unit member's limb-angle correlations < -0.8",
         f"within {claims.STRONG_POSITIVE_NEAR} of {claims.PAPER_ONE_UNIT_NEGATIVE}"),
    ]


def definitions() -> list[str]:
    """The report's table of every measured word, its measure and its threshold."""
    lines = ["| word | measured as | threshold |", "|---|---|---|"]
    lines += [f"| {cell(w)} | {cell(m)} | {cell(t)} |" for w, m, t in (*_path_words(), *_front_words())]
    return lines


def _measured(result: dict) -> str:
    """How many parts hold and which fail: the parts tables of the claim's section hold the numbers."""
    parts = result["parts"]
    if not parts or result["verdict"] == "cannot be tested":
        return result["reason"]
    central = next(p for p in parts if p["central"])
    text = (f"{sum(p['holds'] for p in parts)} of {len(parts)} parts hold, the central one "
            f"({central['words']}: {central['measured']}) {'holds' if central['holds'] else 'fails'}")
    failing = [p["words"] for p in parts if not p["holds"] and not p["central"]]
    return text + (f"; fails: {', '.join(failing)}" if failing else "")


def verdict_table(results: dict) -> list[str]:
    lines = ["| claim | the paper | measured: typical run | verdict | measured: champion | verdict |",
             "|---|---|---|---|---|---|"]
    for n in range(1, 9):
        typical = results["typical"][n]
        champion = results["champion"].get(n)
        lines.append(f"| {n}. {TITLES[n]} | {cell(PAPER[n])} | {cell(_measured(typical))} | **{typical['verdict']}** | "
                     + (f"{cell(_measured(champion))} | **{champion['verdict']}** |" if champion else "- | - |"))
    return lines


def parts_table(result: dict) -> list[str]:
    """The claim's verdict, then one row per part: the paper's words, the measure, the threshold,
    the measured number and whether it holds; the central part first in bold."""
    lines = [f"Verdict: **{result['verdict']}**; {result['reason']}.", ""]
    if result["parts"]:
        lines += ["| part | the paper's words | measure | threshold | measured | holds |", "|---|---|---|---|---|---|"]
        for p in sorted(result["parts"], key=lambda p: not p["central"]):
            name = f"**{cell(p['words'])}** (central)" if p["central"] else cell(p["words"])
            lines.append(f"| {name} | \"{cell(p['quote'])}\" | {cell(p['measure'])} | {cell(p['threshold'])} | "
                         f"{cell(p['measured'])} | {'yes' if p['holds'] else 'no'} |")
    return lines


def grading_lines() -> list[str]:
    """The rule every verdict follows from its parts (`claims.grade`)."""
    return ["Each claim is a table of parts, each a statement of the paper (quoted) with its measure and threshold; "
            "one part is central, the statement the paper draws the claim's conclusion from. The verdict follows "
            "from the parts by a rule fixed before any claim was graded by it:", "",
            "| verdict | when |", "|---|---|", "| holds | every part holds |",
            "| mostly | the central part holds, and at least half of the other parts hold |",
            "| partly | the central part holds, and fewer than half of the other parts hold |",
            "| does not hold | the central part fails (a reversed comparison fails), whatever the others do |",
            "| cannot be tested | the sweep lacks the runs the claim compares |"]


def seeds_table(runs: dict, typical: dict) -> list[str]:
    """One row per seed: its best member's distance and size, its front, and whether its best member
    walks (gait criterion) and still moves, as the typical-run rule saw them."""
    gait, motion = typical.get("best_gait") or {}, typical.get("best_motion") or {}
    lines = ["| seed | best distance [m] | its hidden units | sizes on the front | 0-unit member [m] | best walks "
             "(gait criterion) | best still moving |", "|---:|---:|---:|---|---:|---|---|"]
    for seed in sorted(runs):
        front = runs[seed]["front"]
        best = max(front, key=lambda m: m["distance"])
        zero = [m["distance"] for m in front if m["hidden_units"] == 0]
        mark = " (typical)" if seed == typical["seed"] else ""
        walks = gait.get(str(seed))
        walks = "-" if walks is None else "yes" if walks["walks"] else "no (" + ", ".join(walks["gait_fails"]) + ")"
        moving = motion.get(str(seed))
        moving = "-" if moving is None else "yes" if moving["still_moving"] else "no"
        lines.append(f"| {seed}{mark} | {best['distance']:.2f} | {best['hidden_units']} | "
                     f"{' '.join(str(s) for s in sorted({m['hidden_units'] for m in front}))} | "
                     f"{_f(max(zero)) if zero else '-'} | {walks} | {moving} |")
    return lines


def typical_pool_line(typical: dict) -> str:
    """Which seeds the typical run was the median of: a reader must see when it fell back."""
    pool = typical.get("pool")
    if pool == "walks":
        return "The typical run is the median of the seeds whose best member walks by the gait criterion."
    if pool == "still moving":
        fell = "No seed's best member walks by the gait criterion, so the" if typical.get("typical") == "walker" else "The"
        return f"{fell} typical run is the median of the seeds whose best member still moves."
    if pool == "all":
        return "The typical run is the median of all seeds (no seed's best member qualified, or the rule takes all)."
    return "The typical run's directory predates the record of its pool."


def members_table(members: list[dict], champion: dict) -> list[str]:
    lines = ["| controller | distance in the run [m] | distance, long run [m] | over its last fifth [m] | strong + | "
             "strong - | pairs | touch-downs FL, FR, BL, BR |", "|---|---:|---:|---:|---:|---:|---|---|"]
    for name, m in [*((f"{m['hidden_units']} hidden units", m) for m in members), ("champion", champion)]:
        pairs = ", ".join(f"{a}-{b} {r:.2f}" for (a, b), r in ((p["limbs"], p["r"]) for p in m["strong_pairs"]))
        touches = ", ".join(str(m["touchdowns"][leg]) for leg in ("FL", "FR", "BL", "BR"))
        lines.append(f"| {name} | {_f(m['distance'])} | {m['distance_long']:.2f} | "
                     f"{m['measures']['late_distance']:.2f} | {m['strong_positive']} | "
                     f"{m['strong_negative']} | {pairs or '-'} | {touches} |")
    return lines


def worlds_table(worlds: dict) -> list[str]:
    lines = ["| condition | distance [m] | over the last fifth [m] | smoothed path [m] | straightness | turn [deg] | "
             "curvature [1/m] | 2nd-half straightness | height std [m] | vertical share | similarity |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, w in worlds.items():
        lines.append(f"| {name} | {w['distance']:.2f} | {w['late_distance']:.2f} | {w['path_length']:.2f} | "
                     f"{_f(w['straightness'])} | "
                     f"{w['turn_deg']:.0f} ({w['turn']}) | {w['curvature']:.4f} | "
                     f"{_f(w['second_half_straightness'])} | {w['height_std']:.3f} | {_f(w['vertical_share'])} | "
                     f"{_f(w['similarity'])} |")
    return lines


def _sweep_lines(n: int, result: dict, sweep: dict) -> list[str]:
    test = result["test"]
    source = f"From the sweep `{sweep['dir']}` ({sweep['finished']} of {sweep['cells']} runs finished)."
    if n == 2:
        t = test["test"]
        return [source, f"Two-sided Wilcoxon signed-rank on quality over {t['n']} pairs: p = {_f(t['p'], 3)}, "
                f"effect size {_f(t['effect_size'])}, mean quality {_f(test['mean_quality']['20'])} m (population "
                f"20) and {_f(test['mean_quality']['30'])} m (30).", ""]
    lines = [source]
    low, high = "mutation 0.1-0.2 with crossover 0.1-0.5", "mutation 1"
    for value, first, second in (("quality", low, high), ("spread", high, low)):
        t = test[value]
        lines.append(f"- {value}, is it larger with {first} than with {second}? One-sided Mann-Whitney U, n = "
                     f"{t['n'][0]} and {t['n'][1]}: p = {_f(t['p'], 3)}, effect size {_f(t['effect_size'])}, medians "
                     f"{_f(t['medians'][0])} ({first}) and {_f(t['medians'][1])} ({second}).")
    return lines + [""]


def _same_runs(same: dict) -> str:
    if not same["found"]:
        return "The sweep holds none of these runs (its settings differ), so they cannot be checked against it."
    return (f"The sweep holds {same['found']} of these runs (the same settings and seed): {same['identical']} of them "
            f"gave the same best distance to the last bit.")


def paper_walker_lines(data: dict) -> list[str]:
    """Which runs produce walkers, not only distance at the episode's end (`sandbox.sim.motion`)."""
    from sandbox.sim.motion import STILL_MOVING_M

    walkers, gait = data.get("walkers") or {}, data.get("gait_walkers") or {}
    rows = (("the typical run's final front", "typical_front"), ("each paper-setting seed's best member", "seeds"),
            ("each sweep run's best member", "sweep"))
    lines = ["### Sustained walkers", "",
             f"Re-simulated for 5000 steps; still moving: the torso moves more than {STILL_MOVING_M} m over steps "
             "4000-5000 (`sandbox.sim.motion`); walks: every part of the gait criterion holds over steps 1000-5000 "
             "(`sandbox.sim.gait`, docs/reference/gait.md).", "", "| controllers | still moving | walks (gait criterion) |",
             "|---|---|---|"]
    for label, key in rows:
        lines.append(f"| {label} | {_count(walkers.get(key, (0, 0, 0)), 'measured')} | "
                     f"{_count(gait.get(key, (0, 0, 0)), 'judged')} |")
    front = (data.get("typical") or {}).get("front_motion")
    if front:
        lines += ["", "| typical run's member | distance in the run [m] | 5000-step distance [m] | "
                  "steps 4000-5000 [m] | still moving | walks (failing parts) |", "|---:|---:|---:|---:|---|---|"]
        lines += [f"| {m['hidden_units']} hidden units | {m['distance']:.2f} | {m['distance_5000']:.2f} | "
                  f"{m['last_fifth']:.3f} | {'yes' if m['still_moving'] else 'no'} | {_walks(m)} |" for m in front]
    return lines


def _count(counts, measured: str) -> str:
    """"k of n" of a (yes, measured, of) count; "not measured" (or judged) where none was."""
    yes, done, of = counts
    return f"not {measured}" if done == 0 else f"{yes} of {done}" + (f" ({of - done} not {measured})" if done < of else "")


def _walks(member: dict) -> str:
    if "walks" not in member:
        return "not judged"
    return "yes" if member["walks"] else "no (" + ", ".join(member["gait_fails"]) + ")"


def paper_report_markdown(data: dict, results: dict, runs: dict, subjects: dict) -> str:
    made, config = data["made"], data["config"]
    typical = data["typical"]
    stages = ", ".join(f"{k} {_f(v, 1)} s" for k, v in made["stage_seconds"].items())
    lines = ["# The paper, claim by claim", "",
             "Teo & Abbass (2002), *Multi-Objectivity for Brain-Behavior Evolution of a Physically-Embodied "
             "Organism*, results section: every claim with the paper's words, this sandbox's measured numbers and "
             "a verdict graded from its parts (holds / mostly / partly / does not hold; cannot be tested only when a sweep "
             "lacks the runs).", "",
             *([f"> **{note[0].upper()}{note[1:]}.**", ""] if (note := smoke_test_note(config)) else []),
             f"- command: `{made['command']}`, run in the directory holding this report's directory (every "
             f"other path below is relative to this report's directory)",
             f"- commit: {made['source']['commit']}" + (f" (changed files: {', '.join(made['source']['dirty'])})"
                                                      if made['source'].get('dirty') else ""),
             f"- versions: " + ", ".join(f"{k} {v}" for k, v in data["versions"].items()),
             f"- wall time: {made['wall_seconds']:.0f} s for this invocation (stages found complete are not redone); "
             f"each stage when it was computed: {stages}; load average at the start {made['load_average']}",
             f"- the typical run: seed {typical['seed']} of {config['seeds']} runs at population "
             f"{config['pde']['population']}, {config['pde']['generations']} generations, crossover "
             f"{config['pde']['crossover']}, mutation {config['pde']['mutation']}, {config['steps']}-step episodes; "
             f"every analysis over {config['long_steps']} steps", "",
             "## Verdicts", "", *grading_lines(), "", *verdict_table(results), "", *paper_walker_lines(data), "",
             "## How the words are measured", "",
             "Thresholds chosen before any typical-run number was seen (the champion's robustness table in "
             "docs/studies/champion-robustness.md was known), as named constants in `sandbox/studies/paper/claims.py` and "
             "`sandbox/studies/paper/measures.py`. The reference of every robustness comparison is the same controller in "
             "the unchanged world (friction 20, Earth).", "", *definitions(), "",
             "## The typical run", "",
             f"Rule: {typical['rule']}. {typical_pool_line(typical)} Seed {typical['seed']}'s run directory: "
             f"`{typical['run']}`.", "",
             *seeds_table(runs, typical), "",
             _same_runs(data["sweep"]["same_runs"]), ""]
    for n in range(1, 9):
        lines += [f"## Claim {n}: {TITLES[n]}", "", f"The paper: {PAPER[n]}", ""]
        if n in (2, 3):
            lines += _sweep_lines(n, results["typical"][n], data["sweep"])
        for subject in ("typical", "champion"):
            if n in results[subject]:
                label = [f"**{subjects[subject].capitalize()}.**", ""] if n >= 4 else []
                lines += [*label, *parts_table(results[subject][n]), ""]
        if n == 4:
            lines += members_table(data["members"], data["champion"]) + [""]
        names = CLAIM_FIGURES[n]
        names = names if isinstance(names, list) else [f"{names}_{s}.png" for s in subjects]
        lines += [f"![claim {n}]({name})" for name in names] + [""]
    lines += ["## The robustness study in numbers", ""]
    for subject in subjects:
        lines += [f"### {subjects[subject].capitalize()}", "", *worlds_table(data["worlds"][subject]), ""]
    return "\n".join(lines)
