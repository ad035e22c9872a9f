"""What the commands share about their outputs: an output is checked, and its place created,
before any simulation starts; a command that wrote something ends with one line saying what
(and how to look at it)."""

from __future__ import annotations

import pathlib
import sys

from sandbox.errors import UsageError
from sandbox.files import check_output_file


def output_file(path: str, option: str, suffix: str) -> pathlib.Path:
    """Check an output file's name and place (not a directory, in a writable directory)."""
    if not path.endswith(suffix):
        raise UsageError(f"{option} must name a {suffix} file, got {path!r}")
    check_output_file(path)
    return pathlib.Path(path)


def make_place(path: pathlib.Path) -> None:
    """Create the output's parent directories now, after every check and before the work."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create the directory of {path}: {exc.strerror}") from None


def wrote(message: str, json_mode: bool = False) -> None:
    """The closing line; with --json it goes to stderr, so that stdout stays one JSON document."""
    print(message, file=sys.stderr if json_mode else sys.stdout, flush=True)
