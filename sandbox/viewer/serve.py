"""Live viewing: start a meshcat server, load the looping replay into it, print its URL, wait.

meshcat starts its server as a child process in a new session (so a Ctrl-C in the terminal does not
reach it) and only kills it at interpreter exit. `serve` kills and reaps it itself on every way out
(Ctrl-C, SIGTERM, an error), so no server is left behind.
"""

from __future__ import annotations

import contextlib
import io
import signal
import subprocess
import sys
import time

from sandbox.sim.morphology import Morphology, load_morphology
from sandbox.viewer.scene import CreatureView


@contextlib.contextmanager
def meshcat_server():
    """A `meshcat.Visualizer` on a fresh server; the server process is stopped on exit."""
    import meshcat

    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its URL; `serve` prints it once
        vis = meshcat.Visualizer()
    proc = vis.window.server_proc
    try:
        yield vis
    finally:
        vis.window.zmq_socket.close(linger=0)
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
          out=sys.stdout) -> None:
    """Serve the replay of `views` until Ctrl-C (or for `duration` seconds); print the URL first."""
    from sandbox.viewer.animation import load

    with _signals_as_interrupt(), meshcat_server() as vis:
        load(vis, views, morph or load_morphology())
        print(f"meshcat viewer at {vis.url()}  (Ctrl-C to stop)", file=out, flush=True)
        deadline = None if duration is None else time.monotonic() + duration
        try:
            while deadline is None or time.monotonic() < deadline:
                time.sleep(0.2)
        except KeyboardInterrupt:
            print("stopping the meshcat server", file=sys.stderr)
