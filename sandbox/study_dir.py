"""Study directories: one command at a time in a directory (`DirectoryLock`), and a study's
directory new, empty or holding that very study (`study_directory`: create or resume, its
settings must match the stored ones, the first differences named in the error).

The files a study writes go through `sandbox.files` (atomic, strict JSON); this module only decides
whether a directory may be written at all.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import pathlib
import typing

from sandbox.errors import NO_ROOM, UsageError
from sandbox.files import TEMP_MARK, cannot_write, check_output_dir, check_real, read_json, remove, to_json


class DirectoryLock:
    """An exclusive lock on an output directory, held for a command's lifetime.

    flock(2) on a hidden file in DIR: the kernel drops it when the holder exits, kill -9 included,
    so a stale lock never blocks a re-run. The holder's pid is written into the file for the error
    message, and the holder removes the file when it is done, so a finished output holds no lock
    file. Removing a lock file can let a waiter lock the removed file while a third process
    creates a new one; so a lock counts only when its file is still the one at the path. The
    file is opened without following a symbolic link (O_NOFOLLOW), since the lock truncates it.
    A disk too full for the pid removes what the lock made and is one line naming the file.
    """

    NAME = ".lock"

    def __init__(self, directory: str | os.PathLike):
        self.path = self.path_in(directory)
        self.handle = None

    @classmethod
    def path_in(cls, directory: str | os.PathLike) -> pathlib.Path:
        return pathlib.Path(directory) / cls.NAME

    def __enter__(self) -> DirectoryLock:
        check_real(self.path.parent)
        made = not self.path.parent.exists()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        while True:
            handle = self._open()
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                handle.seek(0)
                holder = handle.read().strip() or "another process"
                handle.close()
                raise UsageError(f"{self.path.parent} is in use by process {holder}; wait for it or use another "
                                 f"output") from None
            if self._current(handle):
                break
            handle.close()  # locked a file its holder had just removed: lock the one at the path
        self.handle = handle
        try:
            handle.seek(0)
            handle.truncate()
            handle.write(f"{os.getpid()}\n")
            handle.flush()
        except OSError as exc:
            self._undo(made)
            if exc.errno in NO_ROOM:
                raise cannot_write(self.path, exc) from None
            raise
        return self

    def _open(self):
        try:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o666)
        except OSError as exc:
            if exc.errno in NO_ROOM:
                raise cannot_write(self.path, exc) from None
            check_real(self.path, "lock file")  # ELOOP: a symbolic link planted as the lock
            raise
        return os.fdopen(fd, "r+", encoding="utf-8")

    def _undo(self, made: bool) -> None:
        """Release and remove the lock file, and the directory if the lock made it (it is empty)."""
        self.path.unlink(missing_ok=True)
        with contextlib.suppress(OSError):  # closing flushes the unwritten pid again
            self.handle.close()
        self.handle = None
        if made:
            with contextlib.suppress(OSError):
                self.path.parent.rmdir()

    def _current(self, handle) -> bool:
        try:
            return os.path.samestat(os.fstat(handle.fileno()), os.stat(self.path))
        except FileNotFoundError:
            return False

    def move(self, target: str | os.PathLike) -> None:
        """Rename the locked directory to `target` (new or empty), the lock moving with it."""
        target = pathlib.Path(target)
        os.rename(self.path.parent, target)
        self.path = self.path_in(target)

    def __exit__(self, *exc) -> None:
        if self.handle is not None:
            self.path.unlink(missing_ok=True)  # while still held, so no one is locking it now
            self.handle.close()  # releases the flock
            self.handle = None


def _flat(value, prefix: str = "") -> dict:
    if isinstance(value, dict):
        return {k: v for key in value for k, v in _flat(value[key], f"{prefix}{key}.").items()} or {prefix[:-1]: {}}
    if isinstance(value, list):
        return {k: v for i, item in enumerate(value) for k, v in _flat(item, f"{prefix}{i}.").items()} or {prefix[:-1]: []}
    return {prefix[:-1]: value}


def differences(stored, given, limit: int = 3) -> str:
    """What differs between two JSON-like values, in one line: `steps 500 there, 200 here`."""
    there, here = _flat(stored), _flat(given)
    keys = [k for k in sorted(set(there) | set(here), key=str) if there.get(k, ...) != here.get(k, ...)]

    def shown(side, key):
        return "unset" if key not in side else json.dumps(side[key])[:40]

    words = [f"{key or 'the whole'} {shown(there, key)} there, {shown(here, key)} here" for key in keys[:limit]]
    return "; ".join(words) + (f"; and {len(keys) - limit} more" if len(keys) > limit else "")


def _canonical(value):
    return json.loads(to_json(value))


def _stored_settings(directory: pathlib.Path, settings_file: str, what: str, key: str | None, load):
    path = directory / settings_file
    stored = load(path) if load is not None else read_json(path, f"{what}'s settings")
    if key is not None and not (isinstance(stored, dict) and key in stored):
        raise UsageError(f"{path} is incomplete (no {key}); use another output")
    return stored


def _foreign(directory: pathlib.Path, scratch: tuple[str, ...]) -> list[pathlib.Path]:
    """What DIR holds beside its lock that is not among the names `scratch` of a command's build
    (nor a temporary of one of them, `.NAME.tmp-...`)."""
    if not directory.is_dir():
        return []
    own = {DirectoryLock.NAME, *scratch}
    return [p for p in directory.iterdir()
            if p.name not in own and not any(p.name.startswith(f".{name}{TEMP_MARK}") for name in scratch)]


def check_study_dir(directory: str | os.PathLike, settings_file: str, settings, what: str, key: str | None = None,
                    load=None, scratch: tuple[str, ...] = ()):
    """DIR is new, empty, or holds `what` of these `settings` (which then resumes): returns the
    content of DIR/`settings_file` (None if there is none), or raises a one-line UsageError.

    The stored settings are the file's content, or its `key` entry; `load(path)` reads a file that
    is not JSON. `settings` None: DIR must hold `what` already, of any settings (a command that
    reads a study). `scratch`: DIR is a command's private build, and these are the names of what it
    writes there; such content without a settings file was left by a kill and is the command's own
    to remove (`study_directory` removes it). Anything else there the command did not make, and it
    is refused, never deleted.
    """
    directory = pathlib.Path(directory)
    check_output_dir(directory, allow_existing=True)
    check_real(directory / settings_file, f"{what}'s settings file")
    if not (directory / settings_file).is_file():
        if settings is None:
            raise UsageError(f"{directory} is not {what} directory (no {settings_file})")
        foreign = _foreign(directory, scratch)
        if foreign:
            raise UsageError(f"output {directory} exists and is not {what} directory (no {settings_file}; it holds "
                             f"{foreign[0].name}, which the sandbox did not write)")
        return None
    stored = _stored_settings(directory, settings_file, what, key, load)
    if settings is not None:
        there = _canonical(stored if key is None else stored[key])
        if there != _canonical(settings):
            raise UsageError(f"{directory} holds {what} of other settings ({differences(there, _canonical(settings))});"
                             f" use another output or the same settings")
    return stored


@contextlib.contextmanager
def study_directory(directory: str | os.PathLike, settings_file: str, settings, what: str, key: str | None = None,
                    load=None, scratch: tuple[str, ...] = ()):
    """Create or resume a study's directory, locked for the block (`check_study_dir` says what DIR
    may hold); yields an `OpenStudy`: DIR/`settings_file`'s content (None if new) and the lock.

    DIR is checked before the lock creates it, so bad input writes nothing, and again under the
    lock, since another command may have written it in between. Writing the settings file is the
    caller's (a study may measure some of them first).
    """
    check_study_dir(directory, settings_file, settings, what, key, load, scratch)
    with DirectoryLock(directory) as lock:
        stored = check_study_dir(directory, settings_file, settings, what, key, load, scratch)
        if stored is None and scratch:
            for leftover in (p for p in lock.path.parent.iterdir() if p != lock.path):
                remove(leftover)
        yield OpenStudy(stored, lock)


class OpenStudy(typing.NamedTuple):
    stored: typing.Any  # DIR's settings file as read, or None for a new study
    lock: DirectoryLock
