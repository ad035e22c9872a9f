"""The footfall strip under the replay's scene (sandbox.viewer.footfalls): one bar per stance of
each foot, where the recording puts it, on the offline page and in the notebook cell."""

import re

from sandbox.viewer import html
from sandbox.viewer.footfalls import BARS_PX, STRIP_PX, WIDTH, footfall_svg
from sandbox.viewer.plots import contact_intervals
from sandbox.viewer.synthetic import scripted_trot


def bars(svg: str) -> list[tuple[float, float, str]]:
    return [(float(x), float(w), fill) for x, w, fill in
            re.findall(r'<rect x="([\d.]+)" y="[\d.]+" width="([\d.]+)" height="\d+" fill="(#\w+)"/>', svg)]


def test_a_strip_has_one_bar_per_stance_at_its_time():
    traj = scripted_trot(steps=240)
    svg = footfall_svg(traj)
    expected = [interval for leg in range(4) for interval in contact_intervals(traj.touch[:, leg], traj.t)]
    found = bars(svg)
    assert len(found) == len(expected) > 4
    scale = WIDTH / (traj.t[-1] - traj.t[0])
    for (x, width, _), (start, length) in zip(found, expected):
        assert abs(x - start * scale) < 0.01 and abs(width - length * scale) < 0.01
    assert ">FL<br>FR<br>BL<br>BR<" in svg
    assert 'class="sandbox-cursor"' in svg and f'viewBox="0 0 {WIDTH} {BARS_PX}"' in svg


def test_a_foot_that_never_touches_has_no_bar():
    traj = scripted_trot(steps=120)
    traj.touch[:, 2] = 0.0
    colours = {fill for _, _, fill in bars(footfall_svg(traj))}
    assert len(colours) == 3  # BL's colour is gone


def test_the_page_shows_a_strip_per_replay_under_the_scene_and_keeps_its_commands():
    first, second = scripted_trot(steps=60), scripted_trot(steps=60)
    second.touch[:] = 1.0
    page = html.trajectory_html([first, second], labels=["earth", "moon"])
    assert page.count('class="sandbox-footfalls"') == 2 and "earth footfalls" in page and "moon footfalls" in page
    assert f"height: calc(100vh - {2 * (STRIP_PX + 4)}px)" in page  # the scene leaves the strips room
    assert page.index('id="meshcat-pane"') < page.index('id="sandbox-footer"')
    assert "viewer.animator" in page and page.count("<script>") == 2
    assert {c["type"] for c in html.read_commands(page)} >= {"set_object", "set_animation"}


def test_the_notebook_cell_shows_the_strip_too():
    from sandbox.viewer.notebook import show

    cell = show(scripted_trot(steps=60))
    assert "sandbox-footfalls" in cell.data and "sandbox-cursor" in cell.data


def test_the_same_replay_gives_the_same_strip():
    """(meshcat's own commands carry fresh object ids; the strip is a function of the recording)"""
    traj = scripted_trot(steps=60)
    footer = [re.search(r'<div id="sandbox-footer">.*?</div></div>(?=\n)', html.trajectory_html(traj)).group(0)
              for _ in range(2)]
    assert footer[0] == footer[1] == f'<div id="sandbox-footer"><div>{footfall_svg(traj)}</div></div>'
