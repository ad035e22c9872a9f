"""`sandbox.study_dir.study_directory`, the one home of "DIR is new, empty, or holds this study": it
refuses a foreign or differently-set directory before writing anything, names what differs, locks
DIR for the block and leaves no lock file behind."""

import json

import pytest

from sandbox import files, study_dir
from sandbox.errors import UsageError

SETTINGS = {"steps": 500, "pde": {"population": 30, "seed": 0}}


def hidden(directory):
    return [p.name for p in directory.iterdir() if p.name.startswith(".")]


def test_a_new_directory_is_created_locked_and_left_without_its_lock(tmp_path):
    out = tmp_path / "new" / "study"
    with study_dir.study_directory(out, "settings.json", SETTINGS, "a study") as study:
        assert study.stored is None and hidden(out)  # the lock's file, while held
        with pytest.raises(UsageError, match="in use by process"):
            with study_dir.study_directory(out, "settings.json", SETTINGS, "a study"):
                pass
        files.write_json(out / "settings.json", SETTINGS)
    assert [p.name for p in out.iterdir()] == ["settings.json"]


def test_the_same_settings_resume_and_the_lock_goes_even_on_an_error(tmp_path):
    files.write_json(tmp_path / "settings.json", {"settings": SETTINGS, "measured": 5.5})
    with pytest.raises(KeyboardInterrupt):
        with study_dir.study_directory(tmp_path, "settings.json", SETTINGS, "a study", key="settings") as study:
            assert study.stored["measured"] == 5.5
            raise KeyboardInterrupt
    assert hidden(tmp_path) == []


def test_other_settings_are_one_line_naming_the_directory_and_what_differs(tmp_path):
    files.write_json(tmp_path / "settings.json", SETTINGS)
    other = {"steps": 200, "pde": {"population": 30, "seed": 1}, "threads": 2}
    with pytest.raises(UsageError) as error:
        with study_dir.study_directory(tmp_path, "settings.json", other, "a study"):
            pass
    message = str(error.value)
    assert "\n" not in message and str(tmp_path) in message and "a study of other settings" in message
    assert "pde.seed 0 there, 1 here" in message and "steps 500 there, 200 here" in message
    assert "threads unset there, 2 here" in message and "population" not in message
    assert json.loads((tmp_path / "settings.json").read_text()) == SETTINGS and hidden(tmp_path) == []


def test_a_foreign_directory_is_refused_and_a_scratch_one_emptied(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "genomes").mkdir()
    with pytest.raises(UsageError, match="exists and is not a study directory"):
        with study_dir.study_directory(tmp_path, "settings.json", SETTINGS, "a study"):
            pass
    assert sorted(p.name for p in tmp_path.iterdir()) == ["genomes", "notes.txt"]
    with pytest.raises(UsageError, match="it holds notes.txt, which the sandbox did not write"):
        with study_dir.study_directory(tmp_path, "settings.json", SETTINGS, "a build", scratch=("genomes",)):
            pass
    assert sorted(p.name for p in tmp_path.iterdir()) == ["genomes", "notes.txt"]
    with study_dir.study_directory(tmp_path, "settings.json", SETTINGS, "a build", scratch=("genomes", "notes.txt")):
        assert hidden(tmp_path) == [p.name for p in tmp_path.iterdir()]  # only the lock is left


def test_a_reader_needs_an_existing_study_of_any_settings(tmp_path):
    with pytest.raises(UsageError, match="is not a study directory"):
        study_dir.check_study_dir(tmp_path, "settings.json", None, "a study")
    files.write_json(tmp_path / "settings.json", SETTINGS)
    assert study_dir.check_study_dir(tmp_path, "settings.json", None, "a study") == SETTINGS


def test_a_locked_directory_moves_with_its_lock(tmp_path):
    with study_dir.study_directory(tmp_path / "build", "settings.json", SETTINGS, "a build") as study:
        study.lock.move(tmp_path / "done")
        with pytest.raises(UsageError, match="in use by process"):
            with study_dir.DirectoryLock(tmp_path / "done"):
                pass
    assert sorted(p.name for p in tmp_path.iterdir()) == ["done"] and hidden(tmp_path / "done") == []
