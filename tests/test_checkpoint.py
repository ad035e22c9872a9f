"""Checkpoints cannot run code, and a damaged or foreign one is refused in one line: a planted
`__reduce__` payload never runs, a garbled checkpoint never resumes to a different result, a
signed one of the wrong shape is one line, and the key is made once, private, atomically."""

import os
import pickle
import stat

import pytest

from sandbox import checkpoint, cli
from sandbox.errors import UsageError
from sandbox.evolution import evolve as evolve_module
from tests.test_evolve import FakeEvaluator

ARGS = ["evolve", "--population", "8", "--generations", "5", "--seed", "1"]


@pytest.fixture
def fake_simulator(monkeypatch):
    monkeypatch.setattr(evolve_module, "simulator_evaluator", lambda config: (FakeEvaluator(), {"fake": True}))


@pytest.fixture
def interrupted(tmp_path, monkeypatch, capsys, fake_simulator):
    """A run of ARGS interrupted (Ctrl-C) in its third generation: its checkpoint's path."""
    monkeypatch.setattr(evolve_module, "simulator_evaluator",
                        lambda config: (FakeEvaluator(interrupt_at=3), {"fake": True}))
    assert cli.main([*ARGS, "--out", str(tmp_path / "run")]) == 130
    assert capsys.readouterr().err.splitlines()[-1] == "sandbox: interrupted"  # as every command says it
    monkeypatch.setattr(evolve_module, "simulator_evaluator", lambda config: (FakeEvaluator(), {"fake": True}))
    return tmp_path / ".run.partial" / "checkpoint.pkl"


class Payload:
    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return os.system, (f"touch {self.marker}",)


def one_error_line(capsys) -> str:
    """The one line of stderr besides evolve's progress lines: an error, no traceback."""
    lines = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("evolve ")]
    assert len(lines) == 1 and lines[0].startswith("sandbox: error: "), lines
    return lines[0]


def test_a_planted_payload_is_refused_and_never_runs(tmp_path, capsys, fake_simulator):
    marker = tmp_path / "payload-ran"
    partial = tmp_path / ".evil.partial"
    partial.mkdir()
    (partial / "checkpoint.pkl").write_bytes(pickle.dumps({"config": {}, "run": Payload(marker)}))
    assert cli.main([*ARGS, "--out", str(tmp_path / "evil")]) == 2
    err = one_error_line(capsys)
    assert str(partial / "checkpoint.pkl") in err and f"remove {partial}" in err
    assert not marker.exists() and not (tmp_path / "evil").exists()


def test_a_payload_behind_the_magic_signed_with_another_key_is_refused(tmp_path, capsys, fake_simulator):
    marker = tmp_path / "payload-ran"
    payload = pickle.dumps(Payload(marker))
    forged = checkpoint.MAGIC + checkpoint._signature(b"k" * 32, payload) + payload
    (tmp_path / ".evil.partial").mkdir()
    (tmp_path / ".evil.partial" / "checkpoint.pkl").write_bytes(forged)
    assert cli.main([*ARGS, "--out", str(tmp_path / "evil")]) == 2
    one_error_line(capsys)
    assert not marker.exists()


def test_a_garbled_checkpoint_is_refused_not_resumed_to_another_result(interrupted, capsys):
    data = bytearray(interrupted.read_bytes())
    assert len(data) > 2100
    data[2000:2100] = bytes(100)
    interrupted.write_bytes(bytes(data))
    capsys.readouterr()
    assert cli.main([*ARGS, "--out", str(interrupted.parent.parent / "run")]) == 2
    assert "damaged" in one_error_line(capsys) and not (interrupted.parent.parent / "run").exists()
    interrupted.write_bytes(bytes(data[:len(checkpoint.MAGIC) + 10]))  # truncated: refused as well
    assert cli.main([*ARGS, "--out", str(interrupted.parent.parent / "run")]) == 2
    one_error_line(capsys)


@pytest.mark.parametrize("content", [[1], {"config": {}}, {"config": {}, "run": 5}, {"config": 1, "run": None}])
def test_a_signed_checkpoint_of_the_wrong_shape_is_one_line(interrupted, capsys, content):
    interrupted.write_bytes(checkpoint.dumps(content))
    capsys.readouterr()
    assert cli.main([*ARGS, "--out", str(interrupted.parent.parent / "run")]) == 2
    assert str(interrupted) in one_error_line(capsys)


def test_an_interrupted_run_still_resumes(interrupted, capsys):
    assert cli.main([*ARGS, "--out", str(interrupted.parent.parent / "run")]) == 0
    assert (interrupted.parent.parent / "run" / "run.json").is_file() and not interrupted.parent.exists()


def test_the_key_is_made_once_private_and_reused(tmp_path, monkeypatch):
    monkeypatch.setenv(checkpoint.KEY_ENV, str(tmp_path / "sub" / "key"))
    first = checkpoint.key()
    assert stat.S_IMODE((tmp_path / "sub" / "key").stat().st_mode) == 0o600 and len(first) == 32
    assert checkpoint.key() == first and os.listdir(tmp_path / "sub") == ["key"]
    assert checkpoint.loads(checkpoint.dumps({"a": 1}), "x", "") == {"a": 1}
    (tmp_path / "sub" / "key").chmod(0o644)  # readable by others: anyone could forge a checkpoint
    with pytest.raises(UsageError, match="only you can read"):
        checkpoint.key()


def test_the_default_key_lives_in_the_user_config(monkeypatch, tmp_path):
    monkeypatch.delenv(checkpoint.KEY_ENV)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    assert checkpoint.key_path() == tmp_path / "sandbox" / "checkpoint.key"


def test_an_uncreatable_key_is_refused_before_any_work(tmp_path, monkeypatch, capsys, fake_simulator):
    (tmp_path / "ro").write_text("a file, so no key can be made under it (as a read-only home, root included)")
    monkeypatch.setenv(checkpoint.KEY_ENV, str(tmp_path / "ro" / "key"))
    assert cli.main([*ARGS, "--out", str(tmp_path / "run")]) == 2
    assert checkpoint.KEY_ENV in one_error_line(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ro"]


def test_a_checkpoint_of_the_version_before_pde_moved_resumes_to_the_same_run(interrupted, tmp_path):
    """Such a checkpoint names `sandbox.evolution.pde.PDEState` and `PDEConfig`, and that config held
    the run's generations and seed too; it resumes, to the files an uninterrupted run writes."""
    stored = checkpoint.loads(interrupted.read_bytes(), interrupted, "")
    config = stored["run"].method_state.config
    for name, value in (("generations", 5), ("seed", 1)):  # the old config's two extra fields
        object.__setattr__(config, name, value)
    payload = pickle.dumps(stored, protocol=2)  # GLOBAL opcodes: module names as plain text lines
    old = payload.replace(b"csandbox.evolution.methods.pde\n", b"csandbox.evolution.pde\n")
    assert old.count(b"csandbox.evolution.pde\nPDEState\n") == 1 and b"methods.pde" not in old
    interrupted.write_bytes(checkpoint.MAGIC + checkpoint._signature(checkpoint.key(), old) + old)
    assert not hasattr(checkpoint.loads(interrupted.read_bytes(), interrupted, "")["run"].method_state.config,
                       "generations")
    assert cli.main([*ARGS, "--out", str(tmp_path / "run")]) == 0
    assert cli.main([*ARGS, "--out", str(tmp_path / "whole")]) == 0
    for name in ("evaluations.csv", "run.json"):
        resumed, whole = (json_or_text(tmp_path / d / name) for d in ("run", "whole"))
        assert resumed == whole


def json_or_text(path):
    import json

    if path.suffix != ".json":
        return path.read_text()
    run = json.loads(path.read_text())
    run.pop("wall_seconds")
    return run
