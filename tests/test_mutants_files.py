"""Permissions: a result file or directory gets the ordinary 0666 / 0777 less the umask (not
tempfile's 0600 / 0700), and the checkpoint key is refused unless it is a regular file of this user's,
of exactly 32 bytes, that nobody else may read or write."""

import contextlib
import os
import stat

import numpy as np
import pytest

from sandbox import checkpoint, files
from sandbox.errors import UsageError


@contextlib.contextmanager
def umask(mask: int):
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


@pytest.mark.parametrize("mask", [0o022, 0o002, 0o077])
def test_written_files_and_directories_get_ordinary_permissions_under_the_umask(tmp_path, mask):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with umask(mask):
        files.write_json(tmp_path / "a.json", {"x": 1})
        files.write_text(tmp_path / "a.md", "text\n")
        files.write_bytes(tmp_path / "a.bin", b"\0")
        fig = plt.figure(figsize=(1, 1))
        files.save_figure(fig, tmp_path / "a.png")
        plt.close(fig)
        with files.atomic_dir(tmp_path / "cell") as tmp:
            np.save(tmp / "inner.npy", np.zeros(1))
    for name in ("a.json", "a.md", "a.bin", "a.png"):
        assert mode(tmp_path / name) == 0o666 & ~mask, name
    assert mode(tmp_path / "cell") == 0o777 & ~mask


@pytest.fixture
def key_file(tmp_path, monkeypatch):
    path = tmp_path / "key"
    monkeypatch.setenv(checkpoint.KEY_ENV, str(path))
    checkpoint.key()  # made, 0600
    return path


@pytest.mark.parametrize("bits", [0o640, 0o620, 0o604, 0o602, 0o610, 0o601])
def test_a_key_that_others_could_read_or_write_is_refused(key_file, bits):
    key_file.chmod(bits)
    with pytest.raises(UsageError, match="only you can read and write"):
        checkpoint.key()
    key_file.chmod(0o600)
    assert len(checkpoint.key()) == checkpoint.KEY_BYTES


@pytest.mark.parametrize("size", [0, 16, 31, 33, 64])
def test_a_key_of_another_length_than_32_bytes_is_refused(key_file, size):
    key_file.write_bytes(b"k" * size)
    with pytest.raises(UsageError, match="not a key of 32 bytes"):
        checkpoint.key()


def test_a_key_owned_by_someone_else_is_refused(key_file, monkeypatch):
    """As root the file is given to another user; otherwise the process claims another uid."""
    if os.getuid() == 0:
        os.chown(key_file, 12345, -1)
    else:
        other = os.stat(key_file).st_uid + 1
        monkeypatch.setattr(os, "getuid", lambda: other)
        monkeypatch.setattr(os, "geteuid", lambda: other)
    with pytest.raises(UsageError, match="must be a file of yours"):
        checkpoint.key()


def test_a_key_that_is_not_a_regular_file_is_refused_as_one(tmp_path, monkeypatch):
    """A private directory of this user's: the line says what a key must be, not a read error."""
    (tmp_path / "dir").mkdir(mode=0o700)
    monkeypatch.setenv(checkpoint.KEY_ENV, str(tmp_path / "dir"))
    with pytest.raises(UsageError, match="must be a file of yours"):
        checkpoint.key()


def test_a_checkpoint_signed_under_one_key_is_refused_under_another(key_file):
    data = checkpoint.dumps({"generation": 3})
    assert checkpoint.loads(data, "c.pkl", "start over") == {"generation": 3}
    key_file.write_bytes(os.urandom(checkpoint.KEY_BYTES))
    with pytest.raises(UsageError, match="signature does not match"):
        checkpoint.loads(data, "c.pkl", "start over")


def test_without_xdg_config_home_the_key_lives_in_the_home_directorys_config(monkeypatch, tmp_path):
    monkeypatch.delenv(checkpoint.KEY_ENV)
    monkeypatch.delenv("XDG_CONFIG_HOME", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    assert checkpoint.key_path() == tmp_path / ".config" / "sandbox" / "checkpoint.key"


def test_a_new_key_gets_its_missing_directories_private(tmp_path, monkeypatch):
    path = tmp_path / "a" / "b" / "key"
    monkeypatch.setenv(checkpoint.KEY_ENV, str(path))
    with umask(0o022):
        secret = checkpoint.key()
    assert len(secret) == checkpoint.KEY_BYTES and path.read_bytes() == secret
    assert mode(path) == 0o600 and mode(path.parent) == 0o700
    assert sorted(p.name for p in path.parent.iterdir()) == ["key"]  # no temporary left


def test_a_key_that_cannot_be_created_names_the_systems_reason(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("not a directory")
    monkeypatch.setenv(checkpoint.KEY_ENV, str(tmp_path / "file" / "key"))
    with pytest.raises(UsageError, match=r"checkpoint key .*/file/key: File exists; set SANDBOX_CHECKPOINT_KEY") as refused:
        checkpoint.key()
    assert "Errno" not in str(refused.value)  # the reason in words, not the exception's repr


def test_a_checkpoint_behind_another_magic_is_refused_even_when_signed(key_file):
    data = checkpoint.dumps({"generation": 3})
    other = b"x" * len(checkpoint.MAGIC) + data[len(checkpoint.MAGIC):]  # the same signature and payload
    with pytest.raises(UsageError, match="signature does not match"):
        checkpoint.loads(other, "c.pkl", "start over")


def test_a_signed_checkpoint_that_does_not_unpickle_names_another_version(key_file):
    payload = b"cno_such_module_of_sandbox\nThing\n."  # a global from a module this version lacks
    data = checkpoint.MAGIC + checkpoint._signature(checkpoint.key(), payload) + payload
    with pytest.raises(UsageError, match=r"^cannot resume from c.pkl: written by another version of sandbox "
                                         r"\(.*no_such_module_of_sandbox.*\); start over$"):
        checkpoint.loads(data, "c.pkl", "start over")
