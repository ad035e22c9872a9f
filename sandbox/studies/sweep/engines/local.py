"""The local engine: a pool of spawned worker processes on this machine, one task at a time each.

A hand-kept pool rather than `concurrent.futures`: when a worker dies (a crash, the OOM killer),
`ProcessPoolExecutor` breaks every task in flight, while here the dead worker's task alone fails
("worker died") and a fresh worker takes its place. Workers are spawned, not forked (the parent's
threads and any Warp state stay out of them), and live for the whole `run`, so Warp's kernels are
loaded once per worker. A worker asks the kernel to kill it when the driver dies (Linux
PR_SET_PDEATHSIG), so a `kill -9` of the command leaves no orphan computing. When `run` ends,
idle workers are asked to exit and busy ones (an interruption, an error) are terminated, all at
once and then awaited with one shared deadline (`STOP_SECONDS`), so Ctrl-C stops the pool in about
a second whatever the worker count.
"""

from __future__ import annotations

import collections
import ctypes
import multiprocessing
import signal
import sys
import time
from multiprocessing.connection import wait

from sandbox.studies.sweep.engines import Task, TaskResult, execute

STOP_SECONDS = 1.0  # how long the stopped workers get, together, before they are killed


def _die_with_parent() -> None:
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass


def _worker_main(conn) -> None:
    _die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the driver's to handle
    while True:
        try:
            task = conn.recv()
        except EOFError:  # the driver is gone
            return
        if task is None:
            return
        result = execute(task)
        try:
            conn.send(result)
        except Exception as exc:  # e.g. an unpicklable return value
            conn.send(TaskResult(task.key, error=f"cannot send the result back: {type(exc).__name__}: {exc}",
                                 host=result.host, worker=result.worker, seconds=result.seconds))


class _Worker:
    def __init__(self, context):
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_worker_main, args=(child,), daemon=True)
        self.process.start()
        child.close()
        self.task: Task | None = None

    def stop(self) -> None:
        _stop_all([self])

    def _ask_to_stop(self) -> None:
        """An idle worker exits when told; a busy one's task is abandoned, so it is terminated."""
        if self.task is not None:
            self.process.terminate()
            return
        try:
            self.conn.send(None)
        except OSError:
            pass


def _stop_all(workers: list[_Worker]) -> None:
    """Stop every worker at once, then wait for them with one deadline; kill what is left."""
    for worker in workers:
        worker._ask_to_stop()
    deadline = time.monotonic() + STOP_SECONDS
    for worker in workers:
        worker.process.join(timeout=max(0.0, deadline - time.monotonic()))
    for worker in workers:
        if worker.process.is_alive():
            worker.process.kill()
            worker.process.join()
        worker.conn.close()


class LocalEngine:
    name = "local"

    def __init__(self, workers: int):
        self.workers = workers

    def run(self, tasks: list[Task], on_result) -> None:
        pending = collections.deque(tasks)
        context = multiprocessing.get_context("spawn")
        pool = [_Worker(context) for _ in range(min(self.workers, len(pending)))]
        try:
            pool = [_assign(worker, pending, context) for worker in pool]
            while any(w.task is not None for w in pool):
                busy = [w for w in pool if w.task is not None]
                ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy]))
                for worker in busy:
                    if worker.conn in ready or worker.process.sentinel in ready:
                        replacement = _assign(_collect(worker, on_result), pending, context)
                        pool[pool.index(worker)] = replacement
        finally:
            _stop_all(pool)


def _collect(worker: _Worker, on_result) -> _Worker:
    """Hand the worker's result on; a worker that died fails its task."""
    task, worker.task = worker.task, None
    try:
        result = worker.conn.recv() if worker.conn.poll() else None
    except (EOFError, OSError):
        result = None
    if result is None:
        worker.process.join()
        code = worker.process.exitcode
        how = f"signal {-code}" if code is not None and code < 0 else f"exit status {code}"
        result = TaskResult(task.key, error=f"worker died ({how})", worker=worker.process.pid)
        worker.stop()  # _assign replaces it if there is more to do
    on_result(result)
    return worker


def _assign(worker: _Worker, pending, context) -> _Worker:
    """Give the worker the next task, if any; one that died idle is replaced, the task kept."""
    if not pending:
        return worker
    if not worker.process.is_alive():
        worker.stop()
        worker = _Worker(context)
    task = pending.popleft()
    try:
        worker.conn.send(task)
    except OSError:
        pending.appendleft(task)
        worker.stop()
        return _assign(_Worker(context), pending, context)
    worker.task = task
    return worker
