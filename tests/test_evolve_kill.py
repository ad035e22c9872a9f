"""A real `sandbox evolve` killed with SIGKILL mid-way resumes, when run again, to the files of an
uninterrupted run (apart from wall times), and a second process on the same DIR is refused."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from sandbox import checkpoint

pytestmark = pytest.mark.slow

ARGS = ["evolve", "--population", "6", "--generations", "150", "--steps", "60", "--seed", "5"]


def sandbox(*argv, **kwargs):
    return subprocess.run([sys.executable, "-m", "sandbox.cli", *argv], capture_output=True, text=True, timeout=600,
                          **kwargs)


def without_wall(path):
    return [line for line in path.read_text().splitlines() if "wall_seconds" not in line]


def test_a_killed_run_resumes_to_the_uninterrupted_files(tmp_path):
    out = tmp_path / "run"
    partial = tmp_path / ".run.partial"
    proc = subprocess.Popen([sys.executable, "-m", "sandbox.cli", *ARGS, "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    generation = 0
    while time.monotonic() < deadline and proc.poll() is None:
        path = partial / "checkpoint.pkl"
        if path.exists():
            try:
                generation = checkpoint.loads(path.read_bytes(), path, "")["run"].generation
            except Exception:  # replaced while we read it: try again
                generation = 0
            if generation >= 5:
                break
        time.sleep(0.01)
    assert proc.poll() is None, "the run finished before it could be killed; make it longer"
    busy = sandbox(*ARGS, "--out", str(out))  # while the first one holds the lock
    assert busy.returncode == 2 and f"in use by process {proc.pid}" in busy.stderr
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not out.exists() and (partial / "checkpoint.pkl").exists()
    earlier = checkpoint.loads((partial / "checkpoint.pkl").read_bytes(), partial, "")["run"].wall_seconds
    resumed = sandbox(*ARGS, "--out", str(out))
    assert resumed.returncode == 0, resumed.stderr
    whole = sandbox(*ARGS, "--out", str(tmp_path / "whole"))
    assert whole.returncode == 0, whole.stderr
    assert without_wall(out / "run.json") == without_wall(tmp_path / "whole" / "run.json")
    assert json.loads((out / "run.json").read_text())["wall_seconds"] >= earlier  # the killed part counts
    assert (out / "evaluations.csv").read_bytes() == (tmp_path / "whole" / "evaluations.csv").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run", "whole"]  # no partial, no temporary left
