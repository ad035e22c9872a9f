"""Live viewing: start a meshcat server, load the looping replay into it, print its URL, wait.

The server (`sandbox.viewer.meshcat_server`: meshcat's, with its web server bound to `host`,
127.0.0.1 unless told otherwise) runs as a child process in a new session, so a Ctrl-C in the
terminal does not reach it; `serve` kills and reaps it itself on every way out (Ctrl-C, SIGTERM, an
error), so no server is left behind. Ctrl-C prints "stopping the meshcat server" and is then an
interruption like any other command's (`sandbox: interrupted`, exit 130).
"""

from __future__ import annotations

import contextlib
import io
import signal
import subprocess
import sys
import time

from sandbox.errors import UsageError
from sandbox.sim.morphology import Morphology, load_morphology
from sandbox.viewer.scene import CreatureView


def _start_server(host: str) -> tuple[subprocess.Popen, str]:
    """The server process and its ZeroMQ address; a server that cannot start is a UsageError."""
    proc = subprocess.Popen([sys.executable, "-u", "-m", "sandbox.viewer.meshcat_server", "--host", host],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    for line in proc.stdout:
        if line.startswith("zmq_url="):
            return proc, line.strip().split("=", 1)[1]
    proc.wait()
    last = (proc.stderr.read().strip().splitlines() or ["no message"])[-1]
    _stop(proc)
    raise UsageError(f"cannot start the meshcat server on --host {host}: {last}")


@contextlib.contextmanager
def meshcat_server(host: str = "127.0.0.1"):
    """A `meshcat.Visualizer` on a fresh server listening on `host`; the server is stopped on exit."""
    import meshcat

    proc, zmq_url = _start_server(host)
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its URL; `serve` prints it once
            vis = meshcat.Visualizer(zmq_url=zmq_url)
        try:
            yield vis
        finally:
            vis.window.zmq_socket.close(linger=0)
    finally:
        _stop(proc)


def _stop(proc: subprocess.Popen, grace: float = 2.0) -> None:
    """SIGTERM, then SIGKILL if the server does not exit, and reap it."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    for stream in (proc.stdout, proc.stderr):
        if stream is not None:
            stream.close()


@contextlib.contextmanager
def _signals_as_interrupt():
    """SIGINT and SIGTERM raise KeyboardInterrupt, so Ctrl-C and `kill PID` both run the clean-up.

    SIGINT is set explicitly because a shell starts background jobs with it ignored, and Python
    then keeps it ignored.
    """
    def handler(signum, frame):
        raise KeyboardInterrupt

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def serve(views: list[CreatureView], morph: Morphology | None = None, duration: float | None = None,
          out=sys.stdout, host: str = "127.0.0.1") -> None:
    """Serve the replay of `views` on `host` until Ctrl-C, which is re-raised once the server is
    stopped (or for `duration` seconds); print the URL first."""
    from sandbox.viewer.animation import load

    with _signals_as_interrupt(), meshcat_server(host) as vis:
        load(vis, views, morph or load_morphology())
        print(f"meshcat viewer at {vis.url()}  (Ctrl-C to stop)", file=out, flush=True)
        deadline = None if duration is None else time.monotonic() + duration
        try:
            while deadline is None or time.monotonic() < deadline:
                time.sleep(0.2)
        except KeyboardInterrupt:
            print("stopping the meshcat server", file=sys.stderr)
            raise
