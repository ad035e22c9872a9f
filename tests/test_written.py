"""Every command that writes ends with one line naming what it wrote (on stderr with --json, so
that stdout stays one JSON document), and where useful the command to look at it."""

import json
import pathlib

import pytest

from sandbox import cli

CHAMPION = str(pathlib.Path(__file__).resolve().parents[1] / "assets" / "champion.npz")


def _last_line(text: str) -> str:
    return [line for line in text.splitlines() if line.strip() and not line.startswith("Warp ")][-1]


@pytest.mark.parametrize("as_json", [False, True])
def test_rollout_out_names_the_file_and_the_command_to_watch_it(tmp_path, capsys, as_json):
    out = tmp_path / "sub" / "traj.npz"
    assert cli.main(["rollout", "--gait", "sine", "--steps", "20", "--out", str(out)] + ["--json"] * as_json) == 0
    captured = capsys.readouterr()
    assert out.is_file()
    where = captured.err if as_json else captured.out
    assert _last_line(where) == f"wrote {out} (21 samples); watch it with: sandbox view {out} --html {out.with_suffix('.html')}"
    if as_json:
        json.loads(captured.out)
    else:
        assert "(0.33 s simulated)" in captured.out


def test_view_html_names_the_page(tmp_path, capsys):
    page = tmp_path / "p.html"
    assert cli.main(["view", CHAMPION, "--steps", "10", "--html", str(page)]) == 0
    assert _last_line(capsys.readouterr().out) == f"wrote {page} (10 steps); open it in a browser (it plays offline)"
    assert page.is_file() and [p.name for p in tmp_path.iterdir()] == ["p.html"]


def test_robustness_out_says_where_it_wrote(tmp_path, capsys):
    out = tmp_path / "study"
    assert cli.main(["robustness", CHAMPION, "--steps", "10", "--out", str(out)]) == 0
    line = _last_line(capsys.readouterr().out)
    assert line == f"wrote {out}/ (robustness.json, robustness.md, paths.npz, paths.png); the table: {out / 'robustness.md'}"
    assert sorted(p.name for p in out.iterdir()) == ["paths.npz", "paths.png", "robustness.json", "robustness.md"]
