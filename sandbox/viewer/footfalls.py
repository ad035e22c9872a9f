"""The footfall strip under a replay's scene: each foot's stance as bars over time, and a cursor
that follows the animation, so a viewer sees where the feet touch while the creature moves.

A strip is HTML and an inline SVG (no network); `CURSOR_SCRIPT`, run in the page's script, moves
every strip's cursor to the time of meshcat's animation (its first clip action, which every clip keys alike), read at
each browser frame. The bars are Hildebrand's footfall diagram, the one that `sandbox gait` draws.
"""

from __future__ import annotations

import html

from sandbox.sim.morphology import LEG_NAMES
from sandbox.sim.trajectory import Trajectory
from sandbox.viewer.plots import contact_intervals

ROW_PX = 12  # height of one foot's row
LABEL_PX = 28  # the width of the foot names' column
WIDTH = 1000  # the bars' drawing width in its own units; it scales to the page's width
BARS_PX = 2 + len(LEG_NAMES) * ROW_PX
STRIP_PX = BARS_PX + 14  # one strip: its rows and a caption line
LEG_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728")  # matplotlib's C0-C3, as plot_contacts
FONT = "font: 10px sans-serif; color: #222"

CURSOR_SCRIPT = """
(function () {
  function place() {
    var animator = viewer.animator, action = animator && animator.actions[0];
    if (action) {
      var x = %(width)d * action.time / Math.max(action._clip.duration, 1e-9);
      document.querySelectorAll(".sandbox-cursor").forEach(function (line) {
        line.setAttribute("x1", x); line.setAttribute("x2", x);
      });
    }
    requestAnimationFrame(place);
  }
  requestAnimationFrame(place);
})();
"""


def _number(value: float) -> str:
    return f"{value:.2f}".rstrip("0").rstrip(".")


def footfall_svg(traj: Trajectory, caption: str = "footfalls") -> str:
    """One strip: the foot names, a row of bars per foot (FL on top; the bars stretch to the page's
    width, the names and the caption do not), a cursor at the start, a caption."""
    t0, duration = float(traj.t[0]), float(traj.t[-1] - traj.t[0])
    scale = WIDTH / duration if duration > 0 else 0.0
    rows = []
    for leg in range(len(LEG_NAMES)):
        y = 2 + leg * ROW_PX
        for start, length in contact_intervals(traj.touch[:, leg], traj.t):
            x, width = _number((start - t0) * scale), _number(max(length * scale, 0.5))  # a sample's bar shows
            rows.append(f'<rect x="{x}" y="{y + 1}" width="{width}" height="{ROW_PX - 2}" fill="{LEG_COLOURS[leg]}"/>')
    cursor = (f'<line class="sandbox-cursor" x1="0" x2="0" y1="0" y2="{BARS_PX}" stroke="#000" stroke-width="2" '
              'vector-effect="non-scaling-stroke"/>')
    names = "<br>".join(LEG_NAMES)
    return (f'<div class="sandbox-footfalls" style="display: flex; {FONT}">'
            f'<div style="width: {LABEL_PX}px; line-height: {ROW_PX}px; padding-top: 2px">{names}</div>'
            f'<svg viewBox="0 0 {WIDTH} {BARS_PX}" preserveAspectRatio="none" height="{BARS_PX}" style="flex: 1">'
            f'{"".join(rows)}{cursor}</svg></div>'
            f'<div style="{FONT}; padding-left: {LABEL_PX}px">{html.escape(caption)}: bars are stance over the '
            f'{_number(duration)} s replay; the line is its time</div>')


def footfall_footer(trajectories: list[Trajectory], labels: list[str | None]) -> tuple[str, str, int]:
    """(HTML, its script, height in px) of the strips of every replay shown, one under another."""
    strips = [footfall_svg(traj, f"{label} footfalls" if label else "footfalls")
              for traj, label in zip(trajectories, labels)]
    body = "".join(f"<div>{strip}</div>" for strip in strips)
    script = CURSOR_SCRIPT % {"width": WIDTH}
    return f'<div id="sandbox-footer">{body}</div>', script, len(strips) * (STRIP_PX + 4)
