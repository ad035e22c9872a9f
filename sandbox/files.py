"""Files, directories and versions: the one home of every result's writing.

Everything the sandbox writes goes through here, so that
- nothing is ever half-written: a file is written to a temporary sibling and renamed over its
  target (`atomic_file`, `write_text`, `write_json`, `save_figure`); a directory is built in a
  temporary sibling and renamed when complete (`atomic_dir`), and a temporary left behind by a
  killed process is removed by the next writer of the same target;
- written files and directories get ordinary permissions (0666 / 0777 less the umask), not the
  0600 / 0700 of `tempfile`;
- output locations are checked before any work is done (`check_output_dir`, `check_output_file`),
  so a long run never ends in a lost result;
- nothing outside an output is touched: what the sandbox deletes or renames must be a real path,
  not a symbolic link (`check_real`, `remove`), and an output directory is never one inside a run
  directory (`check_output_dir`);
- (study directories, locked and resumed only with matching settings: `sandbox.study_dir`);
- a file that cannot be written for want of room (a full disk, a quota) or on a read-only or
  failing disk is a one-line UsageError naming it (`NO_ROOM`), the target left as it was;
- JSON is strict: non-finite floats become null (`to_json`), since strict parsers reject NaN;
- every result records the same `versions()`, and studies the code's commit (`source_state()`).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import pathlib
import platform
import shutil
import tempfile
import typing
from importlib import metadata

from sandbox.errors import NO_ROOM, UsageError

TEMP_MARK = ".tmp-"  # temporaries are hidden siblings: .NAME.tmp-PID-RANDOM


def cannot_write(path, exc: OSError) -> UsageError:
    return UsageError(f"cannot write {path}: {exc.strerror or exc}; what was there before is kept")


@contextlib.contextmanager
def _no_room_as_usage_error(path):
    """A write failing for want of room (NO_ROOM) becomes one line naming `path`."""
    try:
        yield
    except OSError as exc:
        if exc.errno in NO_ROOM:
            raise cannot_write(path, exc) from None
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _ordinary(path: pathlib.Path, directory: bool) -> None:
    os.chmod(path, (0o777 if directory else 0o666) & ~_umask())


def _temp_prefix(path: pathlib.Path) -> str:
    return f".{path.name}{TEMP_MARK}{os.getpid()}-"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def check_real(path: str | os.PathLike, what: str = "output") -> None:
    """Refuse (one line) a symbolic link where the sandbox would delete or rename: following one
    would delete another folder's files, or move the result out of the output directory."""
    if os.path.islink(path):
        raise UsageError(f"{what} {path} is a symbolic link; the sandbox deletes and renames only paths it made, "
                         "so remove the link or name another output")


def remove(path: str | os.PathLike, what: str = "leftover") -> None:
    """Delete a file or a directory tree the sandbox made; a symbolic link is refused, not followed
    (rmtree itself removes links inside the tree without following them)."""
    path = pathlib.Path(path)
    check_real(path, what)
    shutil.rmtree(path) if path.is_dir() else path.unlink(missing_ok=True)


def remove_orphans(path: pathlib.Path) -> None:
    """Delete temporaries of `path` whose writing process is gone (killed mid-write)."""
    parent = path.parent
    if not parent.is_dir():
        return
    for sibling in parent.glob(f".{path.name}{TEMP_MARK}*"):
        pid = sibling.name[len(f".{path.name}{TEMP_MARK}"):].split("-", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _pid_alive(int(pid)):
            remove(sibling, "temporary")


@contextlib.contextmanager
def atomic_file(path: str | os.PathLike, mode: str = "w"):
    """Open a temporary sibling of `path` for writing; rename it over `path` on success."""
    path = pathlib.Path(path)
    with _no_room_as_usage_error(path):
        path.parent.mkdir(parents=True, exist_ok=True)
        remove_orphans(path)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=_temp_prefix(path), suffix=path.suffix)
        try:
            with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as handle:
                yield handle
            _ordinary(pathlib.Path(tmp), directory=False)
            os.replace(tmp, path)
        except BaseException:  # Ctrl-C included: no temporary left behind
            pathlib.Path(tmp).unlink(missing_ok=True)
            raise


def write_text(path: str | os.PathLike, text: str) -> None:
    with atomic_file(path) as handle:
        handle.write(text)


def write_bytes(path: str | os.PathLike, data: bytes) -> None:
    with atomic_file(path, "wb") as handle:
        handle.write(data)


def _finite(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def to_json(data, indent: int | None = 2) -> str:
    """Strict JSON, keys sorted: NaN and infinities become null (the field's meaning says why)."""
    return json.dumps(_finite(data), sort_keys=True, indent=indent, allow_nan=False)


def write_json(path: str | os.PathLike, data) -> None:
    write_text(path, to_json(data) + "\n")


NUMBER = (int, float)
MAYBE_NUMBER = (int, float, type(None))  # a non-finite float is written as null


class Items(typing.NamedTuple):
    """A shape: a JSON array of at least `least` items, each of shape `item`."""

    item: typing.Any
    least: int = 0


def shape_problem(value, shape, where: str = "") -> str | None:
    """What in `value` does not have `shape` (None if all does). A shape is a type or a tuple of
    types (`isinstance`), a dict (an object with at least those keys, each of its shape), or
    `Items`; a bool is not an int here."""
    if isinstance(shape, dict):
        if not isinstance(value, dict):
            return f"{where or 'the whole'} is {type(value).__name__}, not an object"
        missing = [key for key in shape if key not in value]
        if missing:
            return f"{where or 'the whole'} has no {missing[0]}"
        problems = (shape_problem(value[key], sub, f"{where}.{key}" if where else key) for key, sub in shape.items())
        return next((p for p in problems if p is not None), None)
    if isinstance(shape, Items):
        if not isinstance(value, list) or len(value) < shape.least:
            return f"{where or 'the whole'} is not an array of at least {shape.least} items"
        problems = (shape_problem(item, shape.item, f"{where}[{k}]") for k, item in enumerate(value))
        return next((p for p in problems if p is not None), None)
    types = shape if isinstance(shape, tuple) else (shape,)
    if not isinstance(value, types) or (isinstance(value, bool) and int in types and bool not in types):
        return f"{where or 'the whole'} is {type(value).__name__}, not {' or '.join(t.__name__ for t in types)}"
    return None


def read_json(path: str | os.PathLike, what: str = "file", shape=None):
    """Parse a JSON file the sandbox wrote; a missing or corrupt one, or one not of `shape`
    (`shape_problem`), is a one-line UsageError naming it."""
    try:
        data = json.loads(pathlib.Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise UsageError(f"{what} {path} not found") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise UsageError(f"{what} {path} is unreadable or corrupt: {exc}") from None
    return data if shape is None else check_shape(data, shape, path, what)


def check_shape(data, shape, path, what: str = "file"):
    """`data` (read from `path`) if it has `shape`, else a one-line UsageError naming the file."""
    problem = shape_problem(data, shape)
    if problem is not None:
        raise UsageError(f"{what} {path} is not one the sandbox wrote: {problem}")
    return data


def file_sha256(path: str | os.PathLike) -> str:
    """The SHA-256 of a file a study reads, recorded so that a resume after it changed is refused."""
    import hashlib

    try:
        return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()
    except OSError as exc:
        raise UsageError(f"cannot read {path}: {exc.strerror or exc}") from None


def save_figure(fig, path: str | os.PathLike, dpi: int = 100) -> None:
    with atomic_file(path, "wb") as handle:
        fig.savefig(handle, dpi=dpi, format=pathlib.Path(path).suffix.lstrip(".") or "png")


@contextlib.contextmanager
def atomic_dir(path: str | os.PathLike):
    """Build a directory in a temporary sibling (yielded) and rename it to `path` when complete.

    `path` must be new or an empty directory (rename(2) replaces an empty one).
    """
    path = pathlib.Path(path)
    check_output_dir(path)
    with _no_room_as_usage_error(path):  # the body's writes into the temporary (np.savez) included
        path.parent.mkdir(parents=True, exist_ok=True)
        remove_orphans(path)
        tmp = pathlib.Path(tempfile.mkdtemp(dir=path.parent, prefix=_temp_prefix(path)))
        try:
            _ordinary(tmp, directory=True)
            yield tmp
            os.rename(tmp, path)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise


def _nearest_existing(path: pathlib.Path) -> pathlib.Path:
    path = path.absolute()
    while not path.exists():
        path = path.parent
    return path


def _check_parent(path: pathlib.Path) -> None:
    base = _nearest_existing(path.parent)
    if not base.is_dir():
        raise UsageError(f"cannot write {path}: {base} is not a directory")
    if not os.access(base, os.W_OK | os.X_OK):
        raise UsageError(f"cannot write {path}: {base} is not writable")


RUN_MARK = "run.json"  # what makes a directory a run directory (sandbox.evolution.results)


def _enclosing_run(path: pathlib.Path) -> pathlib.Path | None:
    """The run directory that `path` would lie inside, if any (its nearest existing ancestor up)."""
    for parent in _nearest_existing(path.parent).resolve(strict=False).joinpath("x").parents:
        if (parent / RUN_MARK).is_file():
            return parent
    return None


def check_output_dir(path: str | os.PathLike, allow_existing: bool = False) -> None:
    """An output directory must be new or empty (or, with `allow_existing`, any directory), in a
    writable place; checked before the work starts. Such a directory is built beside it and renamed
    into place, so it must not be the current directory or one that holds it: the rename would pull
    the directory out from under the shell (and `.` has no name to build a sibling from). It must
    be a real path, not a symbolic link (`check_real`), and not inside a run directory, whose
    readers take every file there as the run's."""
    text = os.fspath(path)
    path = pathlib.Path(path)
    check_real(path)
    run = _enclosing_run(path)
    if run is not None:
        raise UsageError(f"output {text} is inside the run directory {run}; name a directory outside it")
    if not allow_existing:
        here = pathlib.Path.cwd().resolve()
        if not text.strip() or path.resolve() == here or path.resolve() in here.parents:
            raise UsageError(f"output {text!r} is the current directory or holds it; name a new directory, "
                             "e.g. runs/NAME")
    if path.exists():
        if not path.is_dir():
            raise UsageError(f"output {path} exists and is not a directory")
        if not allow_existing and any(path.iterdir()):
            raise UsageError(f"output {path} already exists and is not an empty directory")
        if not os.access(path, os.W_OK | os.X_OK):
            raise UsageError(f"output {path} is not writable")
        return
    _check_parent(path)


def check_output_file(path: str | os.PathLike) -> None:
    """An output file may be replaced, but must not be a directory, and its place must be writable."""
    path = pathlib.Path(path)
    if path.is_dir():
        raise UsageError(f"output {path} is a directory")
    _check_parent(path)


def _distribution_version(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def versions() -> dict:
    """The versions that made a result; the same keys in every file the sandbox writes."""
    import numpy as np

    import sandbox

    return {"package": sandbox.__version__, "warp": _distribution_version("warp-lang"), "numpy": np.__version__,
            "python": platform.python_version()}


def source_state() -> dict:
    """The git commit and whether the working tree differs, so the figures trace back to code."""
    import subprocess

    root = pathlib.Path(__file__).resolve().parent.parent  # a checkout; in a wheel git finds none: None

    def git(*args):
        try:
            return subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return None

    status = git("status", "--porcelain", "--", "sandbox")
    return {"commit": git("rev-parse", "HEAD"), "dirty": None if status is None else sorted(status.splitlines())}
