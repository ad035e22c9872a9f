"""A gait card: one creature's gait criterion (`sandbox.sim.gait`) as text, JSON and a figure.

    card = gait_card(trajectory, source="assets/champion.npz", sim=config)
    print(card_text(card))                  # footfall strip, per-leg table, each part's verdict
    fig = plot_card(trajectory, card)       # footfall diagram, joint angles, the same verdicts

The card's dict is what `sandbox gait --json` prints: the gait's measures, the verdict of every
part of the criterion, the world it was simulated in and the versions that computed it.
"""

from __future__ import annotations

import numpy as np

from sandbox.sim.gait import judge, measure_gait
from sandbox.sim.morphology import LEG_NAMES
from sandbox.sim.trajectory import FIELDS, Trajectory

STRIP_SECONDS = 6.0  # [s] the footfall strip of the text card: the window's last six seconds
STRIP_CHARS_PER_S = 12  # five control steps a character: a stride of 1 Hz is twelve characters
EXCERPT_SECONDS = 10.0  # [s] the figure's close-up of footfalls and joint angles, at the window's end


def gait_card(traj: Trajectory, source: str, sim, valid: bool = True, extra: dict | None = None) -> dict:
    """The card of `traj` (a recording of the controller `source`, re-simulated in world `sim`, or
    as recorded, in a world unknown here, for `sim` None); an invalid creature (`valid` False) has no gait and
    fails every part."""
    from sandbox.files import versions

    gait = measure_gait(traj) if valid else None
    verdict = judge(gait)
    return {"controller": source, "recorded": sim is None, **(extra or {}), "steps": traj.steps, "valid": valid,
            "window": None if gait is None else [gait.begin, gait.end], "walks": verdict.walks,
            "gait": None if gait is None else gait.to_dict(), "criterion": verdict.to_dict()["parts"],
            "sim": None if sim is None else sim.to_dict(), "versions": versions()}


def _fails(card: dict) -> list[str]:
    return [part["name"] for part in card["criterion"] if not part["passed"]]


def headline(card: dict) -> str:
    """One line: walks, or which parts fail."""
    fails = _fails(card)
    verdict = "walks" if not fails else f"does not walk: {', '.join(fails)} fail{'s' * (len(fails) == 1)}"
    if card["gait"] is None:
        verdict = "does not walk: its state became invalid"
    return f"{card['controller']}: {verdict} (gait criterion, {len(card['criterion']) - len(fails)} of " \
           f"{len(card['criterion'])} parts hold)"


def footfall_strip(traj: Trajectory, end: int) -> list[str]:
    """One text row per foot over the STRIP_SECONDS before sample `end`: '#' in stance, '.' in swing."""
    dt = float(traj.t[1] - traj.t[0])
    per_char = max(1, int(round(1.0 / (STRIP_CHARS_PER_S * dt))))
    begin = max(0, end - int(round(STRIP_SECONDS / dt)))
    rows = []
    for leg, name in enumerate(LEG_NAMES):
        touch = traj.touch[begin:end, leg] > 0.5
        chars = ["#" if touch[k:k + per_char].mean() >= 0.5 else "." for k in range(0, len(touch), per_char)]
        rows.append(f"  {name} {''.join(chars)}")
    return rows


def _value(part: dict) -> str:
    value = part["value"]
    return "-" if value is None else f"{value:.3g}"


def card_text(card: dict, traj: Trajectory | None = None) -> str:
    """The card as text: headline, footfall strip (given the trajectory), legs, torso, parts."""
    lines = [headline(card)]
    gait = card["gait"]
    if gait is None:
        lines.append("  the creature's state became invalid: nothing to measure")
    else:
        kind = "recording" if card.get("recorded") else "re-simulation"
        lines.append(f"steps {gait['begin']}-{gait['end']} of a {card['steps']}-step {kind}")
        if traj is not None:
            lines += [f"footfalls, the last {STRIP_SECONDS:g} s ('#' stance, '.' swing):",
                      *footfall_strip(traj, gait["end"])]
        lines.append("leg  duty  stride [Hz]  hip span  knee span [rad]  strides  steps in  clearance [m]  slid [m]")
        for name, leg in zip(LEG_NAMES, gait["legs"]):
            lift = "-" if np.isnan(leg["step_share"]) else f"{leg['step_share']:.0%}"
            clear = "-" if np.isnan(leg["clearance_median"]) else f"{leg['clearance_median']:.3f}"
            lines.append(f"{name:<4} {leg['duty_factor']:.2f}  {leg['stride_frequency']:11.2f}  "
                         f"{leg['hip_span']:8.2f}  {leg['knee_span']:15.2f}  {leg['strides']:7d}  {lift:>8}  {clear:>13}  {leg['slid']:8.2f}")
        lines.append(f"torso: travel {gait['travel']:.2f} m, per 1000 steps "
                     f"{', '.join(f'{p:.2f}' for p in gait['pace'])} m; tilt at most {gait['tilt_max']:.1f} deg; "
                     f"lowest {gait['torso_lowest']:.3f} m; airborne {gait['airborne_share']:.1%}; "
                     f"Froude number {gait['froude']:.2g}")
    lines.append("part         value     must be    holds  what")
    for part in card["criterion"]:
        must = f"{part['relation']} {part['threshold']:g}"
        lines.append(f"{part['name']:<12} {_value(part):>8}  {must:<9}  {'yes' if part['passed'] else 'no ':<5}  "
                     f"{part['asks']}{' [' + part['unit'] + ']' if part['unit'] else ''}")
    return "\n".join(lines) + "\n"


def excerpt(traj: Trajectory, begin: int, end: int) -> Trajectory:
    """Samples [begin, end] of `traj`."""
    return Trajectory(**{name: getattr(traj, name)[begin:end + 1] for name in FIELDS})


def plot_card(traj: Trajectory, card: dict):
    """The card's figure: the window's footfall diagram, a close-up of footfalls and joint angles
    over its last EXCERPT_SECONDS, and the verdicts."""
    import matplotlib.pyplot as plt

    from sandbox.viewer.plots import plot_contacts, plot_joint_angles

    fig = plt.figure(figsize=(14, 8), layout="constrained")
    grid = fig.add_gridspec(3, 2, height_ratios=(1, 1.3, 1.1))
    end = traj.steps if card["gait"] is None else card["gait"]["end"]
    begin = 0 if card["gait"] is None else card["gait"]["begin"]
    dt = float(traj.t[1] - traj.t[0])
    close = excerpt(traj, max(begin, end - int(round(EXCERPT_SECONDS / dt))), end)
    plot_contacts(excerpt(traj, begin, end), ax=fig.add_subplot(grid[0, :])).set_title(
        f"footfall diagram, steps {begin}-{end} (bars: stance)")
    plot_contacts(close, ax=fig.add_subplot(grid[1, 0])).set_title(f"footfalls, the last {EXCERPT_SECONDS:g} s")
    plot_joint_angles(close, ax=fig.add_subplot(grid[1, 1])).set_title(f"joint angles, the last {EXCERPT_SECONDS:g} s")
    text = fig.add_subplot(grid[2, :])
    text.axis("off")
    text.text(0.0, 1.0, card_text(card), family="monospace", fontsize=8, va="top", transform=text.transAxes)
    fig.suptitle(headline(card))
    return fig

