"""Nothing outside the output directory is touched: a symbolic link where the sandbox would delete
or rename is a one-line refusal with nothing written, an output is never a directory inside a run,
and a disk too full for the lock file leaves nothing behind and names the file."""

import errno
import os
import pathlib
import subprocess

import pytest

from sandbox import cli, files, study_dir
from sandbox.studies.sweep import cells as sweep_cells
from tests.test_checkpoint import ARGS, fake_simulator, one_error_line  # noqa: F401 (a fixture)

CHAMPION = pathlib.Path(__file__).resolve().parents[1] / "assets" / "champion.npz"


def listing(root):
    """Every path under `root` (links not followed), with a file's content: what a command changed."""
    seen = {}
    for base, dirs, names in os.walk(root):
        for name in dirs + names:
            path = os.path.join(base, name)
            seen[os.path.relpath(path, root)] = (open(path, "rb").read() if os.path.isfile(path)
                                                 and not os.path.islink(path) else os.path.islink(path))
    return seen


@pytest.fixture
def victim(tmp_path):
    """Someone's folder with a result in it."""
    folder = tmp_path / "victim"
    folder.mkdir()
    (folder / "thesis.txt").write_text("years of work\n")
    (folder / ".hidden").write_text("also theirs\n")
    return folder


def test_a_symlinked_partial_directory_is_refused_and_its_target_kept(tmp_path, victim, capsys, fake_simulator):
    (tmp_path / ".X.partial").symlink_to(victim)
    before = listing(tmp_path)
    assert cli.main([*ARGS, "--out", str(tmp_path / "X")]) == 2
    assert "symbolic link" in one_error_line(capsys)
    assert listing(tmp_path) == before and not (tmp_path / "X").exists()


def test_an_out_that_is_a_symlink_to_an_empty_folder_is_refused_before_the_work(tmp_path, capsys, fake_simulator):
    (tmp_path / "empty").mkdir()
    (tmp_path / "X").symlink_to(tmp_path / "empty")
    assert cli.main([*ARGS, "--out", str(tmp_path / "X")]) == 2
    assert f"output {tmp_path / 'X'} is a symbolic link" in one_error_line(capsys)
    assert sorted(os.listdir(tmp_path)) == ["X", "empty"] and not os.listdir(tmp_path / "empty")


def test_robustness_into_a_symlinked_out_is_refused_before_the_simulation(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    (tmp_path / "X").symlink_to(tmp_path / "empty")
    assert cli.main(["robustness", str(CHAMPION), "--out", str(tmp_path / "X")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("sandbox: error: ") and "symbolic link" in err and "\n" not in err


# a checkpoint that is a symlink to a directory, and any other symlink left in a partial directory
@pytest.mark.parametrize("name", ["checkpoint.pkl", "genomes"])
def test_a_symlink_in_a_partial_directory_is_refused_in_one_line_not_followed(tmp_path, victim, capsys,
                                                                               fake_simulator, name):
    partial = tmp_path / ".X.partial"
    partial.mkdir()
    (partial / name).symlink_to(victim)
    before = listing(tmp_path)
    assert cli.main([*ARGS, "--out", str(tmp_path / "X")]) == 2
    assert "symbolic link" in one_error_line(capsys)
    assert listing(tmp_path) == before


def test_a_lock_file_planted_as_a_symlink_never_truncates_its_target(tmp_path, victim):
    out = tmp_path / "study"
    out.mkdir()
    (out / ".lock").symlink_to(victim / "thesis.txt")
    with pytest.raises(files.UsageError, match="lock file .* is a symbolic link"):
        with study_dir.DirectoryLock(out):
            pass
    assert (victim / "thesis.txt").read_text() == "years of work\n"


def test_a_sweeps_runs_directory_as_a_symlink_is_refused_before_deleting(tmp_path, victim):
    (tmp_path / "sweep").mkdir()
    (tmp_path / "sweep" / "runs").symlink_to(victim)
    with pytest.raises(files.UsageError, match="symbolic link"):
        sweep_cells.remove_temporaries(tmp_path / "sweep")
    assert (victim / ".hidden").exists()


@pytest.mark.parametrize("inner", ["inner", "genomes/inner"])
def test_a_run_is_never_written_inside_another_run(tmp_path, capsys, fake_simulator, inner):
    assert cli.main([*ARGS, "--out", str(tmp_path / "RUN")]) == 0
    capsys.readouterr()
    before = listing(tmp_path)
    assert cli.main([*ARGS, "--out", str(tmp_path / "RUN" / inner)]) == 2
    assert f"inside the run directory {tmp_path / 'RUN'}" in one_error_line(capsys)
    assert listing(tmp_path) == before


class _FullDiskHandle:
    """A text handle whose writes fail as on a full disk (the 0-byte lock file's case)."""

    def __init__(self, handle):
        self.handle = handle

    def __getattr__(self, name):
        return getattr(self.handle, name)

    def write(self, text):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_lock_that_cannot_be_written_leaves_nothing_and_names_the_file(tmp_path, monkeypatch, capsys,
                                                                         fake_simulator):
    fdopen = os.fdopen
    monkeypatch.setattr(study_dir.os, "fdopen", lambda *a, **k: _FullDiskHandle(fdopen(*a, **k)))
    assert cli.main([*ARGS, "--out", str(tmp_path / "run")]) == 2
    lock = tmp_path / ".run.partial" / ".lock"
    assert one_error_line(capsys) == f"sandbox: error: cannot write {lock}: No space left on device; what was " \
                                     "there before is kept"
    assert os.listdir(tmp_path) == []


@pytest.mark.root
def test_evolve_on_a_disk_with_no_room_at_all_leaves_nothing(tmp_path, capsys, fake_simulator):
    disk = tmp_path / "disk"
    disk.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)], check=True)
    try:
        filler = disk / "filler"
        with open(filler, "wb", buffering=0) as handle:  # fill it to the last byte
            try:
                while True:
                    handle.write(b"x" * 4096)
            except OSError:
                pass
        assert cli.main([*ARGS, "--out", str(disk / "run")]) == 2
        assert "No space left on device" in one_error_line(capsys)
        assert os.listdir(disk) == ["filler"]
    finally:
        subprocess.run(["umount", str(disk)], check=True)


def test_a_partial_directory_holding_what_evolve_never_writes_is_refused_not_emptied(tmp_path, capsys,
                                                                                    fake_simulator):
    partial = tmp_path / ".X.partial"
    partial.mkdir()
    (partial / "thesis.txt").write_text("years of work\n")
    (partial / "run.json").write_text("{}")  # a leftover of a kill would be the run's own files
    before = listing(tmp_path)
    assert cli.main([*ARGS, "--out", str(tmp_path / "X")]) == 2
    assert "it holds thesis.txt, which the sandbox did not write" in one_error_line(capsys)
    assert listing(tmp_path) == before


def test_a_partial_directory_left_by_a_kill_in_the_final_write_is_emptied_and_rerun(tmp_path, capsys,
                                                                                   fake_simulator):
    partial = tmp_path / ".X.partial"
    (partial / "genomes").mkdir(parents=True)
    (partial / "run.json").write_text("{}")
    (partial / ".run.json.tmp-1-abc").write_text("{")
    (partial / ".checkpoint.pkl.tmp-1-abc").write_bytes(b"half")  # a kill in the first checkpoint's write
    assert cli.main([*ARGS, "--out", str(tmp_path / "X")]) == 0
    assert not partial.exists() and (tmp_path / "X" / "run.json").stat().st_size > 100


def test_a_sweep_removes_only_its_own_half_built_cells(tmp_path):
    runs = tmp_path / "sweep" / "runs"
    (runs / ".cell_a.tmp-1-x").mkdir(parents=True)
    (runs / ".notes").write_text("someone's\n")
    sweep_cells.remove_temporaries(tmp_path / "sweep")
    assert [p.name for p in runs.iterdir()] == [".notes"]
