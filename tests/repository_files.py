"""The checkout's files as git tracks them, for the tests that read every file of the repository."""

from __future__ import annotations

import pathlib
import subprocess


def git_files(root: pathlib.Path) -> list[str]:
    """`git ls-files` of `root`, relative paths; [] where there is no git or no repository (an
    unpacked source tree), for the caller to fall back on its own walk."""
    try:
        done = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return []
    return [n for n in done.stdout.decode().split("\0") if n]
