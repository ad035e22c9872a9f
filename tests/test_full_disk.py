"""A disk that cannot take a write (full, over quota) gives one line naming what could not be
written, exit status 2, no temporary left, and a run's resumable state kept: the same command
resumes once there is room, to the uninterrupted run's files."""

import errno
import os
import pathlib
import subprocess

import pytest

from sandbox import checkpoint, cli, files
from sandbox.evolution import evolve as evolve_module
from tests.test_checkpoint import ARGS, fake_simulator, one_error_line  # noqa: F401 (a fixture)

CHAMPION = pathlib.Path(__file__).resolve().parent.parent / "assets" / "champion.npz"


def full(*args):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_full_disk_in_an_atomic_write_is_one_line_and_leaves_the_target(tmp_path, monkeypatch):
    target = tmp_path / "a.json"
    files.write_json(target, {"old": 1})
    monkeypatch.setattr(files.os, "replace", full)
    with pytest.raises(files.UsageError, match=f"cannot write {target}: No space left on device"):
        files.write_json(target, {"new": 2})
    assert files.read_json(target) == {"old": 1} and os.listdir(tmp_path) == ["a.json"]
    monkeypatch.setattr(files.os, "rename", full)
    with pytest.raises(files.UsageError, match="cannot write"):
        with files.atomic_dir(tmp_path / "d") as tmp:
            (tmp / "x").write_text("x")
    assert os.listdir(tmp_path) == ["a.json"]


def test_other_os_errors_are_not_called_a_full_disk(tmp_path, monkeypatch):
    monkeypatch.setattr(files.os, "replace", lambda *a: (_ for _ in ()).throw(PermissionError(13, "denied")))
    with pytest.raises(PermissionError):
        files.write_text(tmp_path / "a.txt", "x")


@pytest.mark.slow
def test_evolve_on_a_full_disk_keeps_its_checkpoint_and_resumes(tmp_path, monkeypatch, capsys, fake_simulator):
    replace, calls = os.replace, []

    def fill_at_the_third_write(*args):
        calls.append(args)
        if len(calls) >= 3:
            full()
        replace(*args)

    monkeypatch.setattr(files.os, "replace", fill_at_the_third_write)
    assert cli.main([*ARGS, "--out", str(tmp_path / "run")]) == 2
    err = one_error_line(capsys)
    path = tmp_path / ".run.partial" / "checkpoint.pkl"
    assert f"cannot write {path}: No space left on device" in err
    assert checkpoint.loads(path.read_bytes(), path, "")["run"].generation == 2  # the last good one
    assert os.listdir(path.parent) == ["checkpoint.pkl"]  # no temporary, no lock
    monkeypatch.setattr(files.os, "replace", replace)  # room again
    assert cli.main([*ARGS, "--out", str(tmp_path / "run")]) == 0
    assert cli.main([*ARGS, "--out", str(tmp_path / "whole")]) == 0
    for name in ("evaluations.csv", "genomes"):
        a, b = tmp_path / "run" / name, tmp_path / "whole" / name
        assert (sorted(os.listdir(a)) == sorted(os.listdir(b))) if a.is_dir() else a.read_bytes() == b.read_bytes()


@pytest.fixture
def tiny_disk(tmp_path):
    """A 64 KiB tmpfs (root only: the `root` tier)."""
    disk = tmp_path / "disk"
    disk.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)], check=True)
    try:
        yield disk
    finally:
        subprocess.run(["umount", str(disk)], check=True)


@pytest.mark.root
def test_evolve_rollout_and_view_on_a_64_kib_disk_are_one_line(tiny_disk, capsys, fake_simulator):
    assert cli.main([*ARGS, "--out", str(tiny_disk / "run")]) == 2
    assert "No space left on device" in one_error_line(capsys)
    assert (tiny_disk / ".run.partial" / "checkpoint.pkl").is_file()  # the resumable state is kept
    for argv in (["rollout", "--steps", "3000", "--out", str(tiny_disk / "t.npz")],
                 ["view", str(CHAMPION), "--steps", "1000", "--html", str(tiny_disk / "c.html")]):
        assert cli.main(argv) == 2, argv
        err = one_error_line(capsys)
        assert "cannot write" in err and "No space left on device" in err
    assert not [p for p in tiny_disk.iterdir() if files.TEMP_MARK in p.name]
