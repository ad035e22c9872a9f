"""Checkpoints that cannot run code when loaded: pickle, signed with a per-user secret key.

A checkpoint is a run's whole state (`sandbox.evolution.driver.RunState`: the method's state, the
random generator, the history), written after every generation so that a run resumes bit for bit.
Unpickling runs whatever code a file names, and a checkpoint lives in `.DIR.partial/`, beside the
output, where anyone who can write the output's parent could plant one. So a checkpoint is

    MAGIC | HMAC-SHA256(key, payload) (32 bytes) | payload (the pickle)

and `loads` checks the magic and the signature before it unpickles anything: a file this user's
sandbox did not write (planted, garbled, truncated, signed with another key) is refused, and its
bytes never reach pickle. The key is 32 random bytes in `$SANDBOX_CHECKPOINT_KEY` if set (tests,
a read-only home), else `$XDG_CONFIG_HOME/sandbox/checkpoint.key`, else
`~/.config/sandbox/checkpoint.key`; created on first use, mode 0600, atomically (a second process
creating it at the same moment reads the first one's key), as Jupyter signs its notebooks.

Why a signed pickle rather than a data-only format (arrays and JSON): every method's state
(PDE's records, the hybrids' and guided's, NSGA-II's pymoo algorithm object) pickles as it is, so
one mechanism covers them all, including a user's method from an entry point, and none of them
needs its own save and restore code that could drift from its state. The signature also serves as
the checksum: a damaged checkpoint is refused, never resumed to a different result.
"""

from __future__ import annotations

import hashlib
import hmac
import io
import os
import pathlib
import pickle
import secrets
import stat

from sandbox.errors import UsageError

MAGIC = b"sandbox checkpoint 1\n"
KEY_ENV = "SANDBOX_CHECKPOINT_KEY"  # a path to the key file, used instead of the default
KEY_BYTES = 32
DIGEST_BYTES = hashlib.sha256().digest_size
# (module, name) -> (module, name) of classes that moved, so a checkpoint of an earlier version still
# resumes: PDE's algorithm and settings joined its method's file
MOVED = {("sandbox.evolution.pde", name): ("sandbox.evolution.methods.pde", name)
         for name in ("PDEConfig", "PDEState", "Offspring")}


def key_path() -> pathlib.Path:
    if os.environ.get(KEY_ENV):
        return pathlib.Path(os.environ[KEY_ENV]).expanduser()
    config = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return pathlib.Path(config) / "sandbox" / "checkpoint.key"


def _create_key(path: pathlib.Path) -> None:
    """Write a new key to `path` unless one appears there first: written whole to a 0600 temporary,
    then hard-linked to the path, which fails if the path exists (no reader sees half a key)."""
    path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
    tmp = path.parent / f".{path.name}.tmp-{os.getpid()}-{secrets.token_hex(4)}"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(secrets.token_bytes(KEY_BYTES))
        try:
            os.link(tmp, path)
        except FileExistsError:
            pass  # another process made one: use it
    finally:
        tmp.unlink(missing_ok=True)


def key() -> bytes:
    """This user's checkpoint key, created on first use; a one-line UsageError if it cannot be
    created or read, or if others could read or replace it."""
    path = key_path()
    advice = f"set {KEY_ENV} to a file path of your own"
    try:
        if not path.exists():
            _create_key(path)
        info = path.stat()
        if not stat.S_ISREG(info.st_mode) or info.st_uid != os.getuid() or info.st_mode & 0o077:
            raise UsageError(f"checkpoint key {path} must be a file of yours that only you can read and write "
                             f"(chmod 600 it, or remove it and a new one is made)")
        secret = path.read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot create or read the checkpoint key {path}: {exc.strerror or exc}; {advice}") from None
    if len(secret) != KEY_BYTES:
        raise UsageError(f"checkpoint key {path} is not a key of {KEY_BYTES} bytes; remove it and a new one is made")
    return secret


class _Unpickler(pickle.Unpickler):
    def find_class(self, module: str, name: str):
        return super().find_class(*MOVED.get((module, name), (module, name)))


def _signature(secret: bytes, payload: bytes) -> bytes:
    return hmac.new(secret, payload, hashlib.sha256).digest()


def dumps(obj) -> bytes:
    payload = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    return MAGIC + _signature(key(), payload) + payload


def loads(data: bytes, path: os.PathLike | str, start_over: str):
    """The object of a checkpoint this user's sandbox wrote; anything else is a one-line UsageError
    naming `path` and ending in `start_over` (how to begin afresh). Nothing is unpickled before
    the signature is verified."""
    head = len(MAGIC) + DIGEST_BYTES
    signature, payload = data[len(MAGIC):head], data[head:]
    if not data.startswith(MAGIC) or len(data) <= head or not hmac.compare_digest(signature,
                                                                                  _signature(key(), payload)):
        raise UsageError(f"cannot resume from {path}: it is damaged or was not written by your sandbox "
                         f"(its signature does not match); {start_over}")
    try:
        return _Unpickler(io.BytesIO(payload)).load()
    except Exception as exc:  # signed by us, so written by another version of the code
        raise UsageError(f"cannot resume from {path}: written by another version of sandbox ({exc}); "
                         f"{start_over}") from None
