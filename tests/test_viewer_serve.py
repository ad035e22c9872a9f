"""`sandbox view --serve`: the printed URL answers with meshcat's page, its servers listen on the
loopback only, and after Ctrl-C (SIGINT) the command says so and exits 130, as every command does,
with no server process left behind. Also the view command's input checks.
"""

import json
import signal
import subprocess
import sys
import urllib.request

import psutil
import pytest

from sandbox.errors import UsageError
from sandbox.viewer.synthetic import scripted_trot


@pytest.mark.slow
def test_serve_answers_and_leaves_no_process_after_ctrl_c(tmp_path):
    scripted_trot(steps=30).save(tmp_path / "trot.npz")
    proc = subprocess.Popen([sys.executable, "-m", "sandbox.cli", "view", str(tmp_path / "trot.npz"), "--serve"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        assert "http://" in line, proc.stderr.read() if proc.poll() is not None else line
        url = line.split()[3]
        children = psutil.Process(proc.pid).children(recursive=True)
        assert children, "meshcat's server should run as a child process"
        with urllib.request.urlopen(url, timeout=10) as response:
            assert response.status == 200 and "MeshCat.Viewer" in response.read().decode()
        listening = [c.laddr for p in children for c in p.net_connections(kind="inet")
                     if c.status == psutil.CONN_LISTEN]
        assert len(listening) >= 2, listening  # the web server and the ZeroMQ socket
        assert all(address.ip in ("127.0.0.1", "::1") for address in listening), listening
        proc.send_signal(signal.SIGINT)
        rest, err = proc.communicate(timeout=15)
        assert proc.returncode == 130
        assert err.splitlines()[-2:] == ["stopping the meshcat server", "sandbox: interrupted"], err
        assert (line + rest + err).count("http://") == 1, "the URL is printed once (meshcat's own print is kept)"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    gone, alive = psutil.wait_procs(children, timeout=5)
    assert alive == [], f"server processes left behind: {alive}"
    with pytest.raises(OSError):
        urllib.request.urlopen(url, timeout=2)


def _args(source, **extra):
    from sandbox.cli import build_parser

    argv = ["view", str(source), "--html", "out.html"] + [f"--{k.replace('_', '-')}={v}" for k, v in extra.items()]
    return build_parser("view").parse_args(argv)


def test_view_rejects_bad_sources(tmp_path):
    """A trajectory takes no simulator option; --member needs a run dir and a valid index."""
    from sandbox.commands.view import load_source

    scripted_trot(steps=10).save(tmp_path / "trot.npz")
    with pytest.raises(UsageError, match="recorded trajectory"):
        load_source(_args(tmp_path / "trot.npz", friction=0))
    with pytest.raises(UsageError, match="run directory"):
        load_source(_args(tmp_path / "trot.npz", member=0))
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "run.json").write_text(json.dumps({"front": [{"hidden_units": 3, "genome": "g.npz"}]}))
    with pytest.raises(UsageError, match="has 1 members"):
        load_source(_args(tmp_path / "run", member=1))


def test_front_member_sorts_by_hidden_units(tmp_path):
    from sandbox.commands.view import front_member

    front = [{"hidden_units": h, "distance": d, "genome": f"genomes/{i}.npz"}
             for i, (h, d) in enumerate([(5, 9.0), (2, 4.0), (5, 7.0), (0, 1.0)])]
    (tmp_path / "run.json").write_text(json.dumps({"config": {"steps": 100}, "front": front}))
    picked = [front_member(tmp_path, k)[0].name for k in range(4)]
    assert picked == ["3.npz", "1.npz", "0.npz", "2.npz"]
    assert front_member(tmp_path, 0)[1] == {"steps": 100}
