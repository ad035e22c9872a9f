"""sandbox.files' atomic writers: a temporary left by a killed writer is removed by the next writer
of the same target, one of a live writer is left alone, and a body that raises leaves no temporary
and the target as it was."""

import os
import subprocess
import sys

import pytest

from sandbox import files


def dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def temporary(target, pid) -> str:
    name = f".{target.name}{files.TEMP_MARK}{pid}-x1"
    (target.parent / name).write_text("half")
    return name


def test_a_dead_writers_temporary_is_removed_and_a_live_ones_kept(tmp_path):
    target = tmp_path / "a.json"
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        dead, alive = temporary(target, dead_pid()), temporary(target, live.pid)
        files.write_json(target, {"a": 1})
        assert sorted(os.listdir(tmp_path)) == sorted(["a.json", alive]) and dead not in os.listdir(tmp_path)
    finally:
        live.kill()
        live.wait()


def test_a_dead_writers_temporary_directory_is_removed_by_the_next_atomic_dir(tmp_path):
    target = tmp_path / "d"
    stale = tmp_path / f".d{files.TEMP_MARK}{dead_pid()}-x1"
    (stale / "inner").mkdir(parents=True)
    with files.atomic_dir(target) as tmp:
        (tmp / "x").write_text("x")
    assert sorted(os.listdir(tmp_path)) == ["d"]


@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt])
def test_a_body_that_raises_leaves_no_temporary_and_the_target_as_it_was(tmp_path, error):
    target = tmp_path / "a.txt"
    files.write_text(target, "before")
    with pytest.raises(error):
        with files.atomic_file(target) as handle:
            handle.write("half")
            raise error
    assert os.listdir(tmp_path) == ["a.txt"] and target.read_text() == "before"
    with pytest.raises(error):
        with files.atomic_dir(tmp_path / "d") as tmp:
            (tmp / "x").write_text("x")
            raise error
    assert os.listdir(tmp_path) == ["a.txt"]
