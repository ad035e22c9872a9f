"""evolve's closing line calls the farthest member a walker only when the gait criterion says it
walks (a run of pushers used to end with "watch the farthest walker")."""

from sandbox import cli


def test_a_run_without_walkers_names_its_farthest_member_not_a_walker(tmp_path, capsys):
    out = tmp_path / "run"
    assert cli.main(["evolve", "--population", "6", "--generations", "2", "--steps", "50", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "0 of" in err and "walk by the gait criterion" in err
    assert "watch the farthest member: sandbox view" in err and "farthest walker" not in err
