"""The repository's text names no directory of a machine it was made on, and its docs, docstrings
and comments describe the system, not how the work went: a report copied into docs/ with its
absolute paths, or a page that cites an issue number, fails here rather than confusing a reader."""

from __future__ import annotations

import pathlib
import re

from repository_files import git_files

ROOT = pathlib.Path(__file__).resolve().parent.parent

# /work/..., /tmp/..., /root/..., /home/..., /Users/..., /mnt/..., and any absolute .venv.
MACHINE_PATH = re.compile(r"(?<![\w.~-])/(?:work|tmp|root|home|Users|mnt)/[\w.-]|(?<![\w.~-])/[\w./-]*/\.venv\b")
# Legitimate absolute paths, each with the file it may appear in.
ALLOWED_PATHS = {
    ("sandbox/studies/sweep/engines/ray.py", "/tmp/ray"),  # Ray's own default directory, documented
}
# Words of a development log: issue numbers, the people and branches of the work.
DEV_LOG = re.compile(r"\bissue[ -]\d+|\bissue's\b|\bthe lead\b|\bthis branch\b|\bthis session\b|\bother agents\b"
                     r"|\bworktree\b", re.I)
DEV_LOG_DIRS = ("docs/", "sandbox/", "scripts/", "notebooks/", "tests/", "README.md")
BINARY_SUFFIXES = {".png", ".npz", ".stl", ".obj", ".pyc"}


def tracked_files() -> list[str]:
    """The checkout's tracked files (git), or every file outside hidden and output directories."""
    names = git_files(ROOT)
    if not names:  # an unpacked source tree without .git
        names = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*") if p.is_file()
                 and not any(part.startswith(".") or part in ("runs", "__pycache__", "build")
                             for part in p.relative_to(ROOT).parts[:-1])]
    this = str(pathlib.Path(__file__).resolve().relative_to(ROOT))  # its examples match, by design
    return sorted(n for n in names if pathlib.Path(n).suffix not in BINARY_SUFFIXES and n != this)


def text(name: str) -> str | None:
    try:
        return (ROOT / name).read_text(encoding="utf-8")
    except (UnicodeDecodeError, FileNotFoundError):
        return None


def test_the_patterns_catch_what_they_are_for():
    assert MACHINE_PATH.search("made in /work/paper-report") and MACHINE_PATH.search("`/tmp/cg_bench.py`")
    assert MACHINE_PATH.search("/srv/x/.venv/bin/python") and MACHINE_PATH.search("see /home/a/b")
    for fine in ("#!/usr/bin/env bash", ".venv/bin/sandbox", "~/.cache/warp", "runs/tmp/x", 'dir="/tmp"'):
        assert not MACHINE_PATH.search(fine), fine
    assert DEV_LOG.search("the issue's 600") and DEV_LOG.search("issue 11's parts")
    assert DEV_LOG.search("commit of this branch") and not DEV_LOG.search("a session of its own")


def test_no_tracked_file_names_a_machine_directory():
    names = tracked_files()
    assert "README.md" in names and "sandbox/cli.py" in names
    found = [(name, m.group(0)) for name in names if (body := text(name)) is not None
             for m in MACHINE_PATH.finditer(body)
             if not any(name == allowed and body[m.start():].startswith(path) for allowed, path in ALLOWED_PATHS)]
    assert not found, found


def test_docs_docstrings_and_tests_hold_no_development_log():
    found = [(name, m.group(0)) for name in tracked_files() if name.startswith(DEV_LOG_DIRS)
             and (body := text(name)) is not None
             for m in DEV_LOG.finditer(body)]
    assert not found, found
