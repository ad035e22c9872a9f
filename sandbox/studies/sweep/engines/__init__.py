"""Engines run independent tasks and stream their results back as they finish.

    engine = make_engine("local", workers=2)            # or "ray", address="auto"
    engine.run([Task(key, fn, args), ...], on_result)    # on_result(TaskResult) in the caller's thread

A `Task` is picklable: `fn` a module-level function, `args` its picklable arguments, `key` any
name the caller uses to match results. `engine.run` returns when every task has a result; each
`TaskResult` carries the value or, when the task raised or its worker died, `error` (one line)
and `traceback`, plus where it ran (host, worker pid) and its wall seconds in the worker. A failed
task never stops the others. Workers only compute: the caller writes whatever comes back, so
workers on other machines need the installed package but no shared disk.

`local` (`engines.local`) is a pool of spawned processes on this machine; `ray` (`engines.ray`)
sends each task to a Ray cluster, or to a local Ray instance it starts and stops. `sandbox sweep`
and `sandbox compare` run their cells through these.
"""

from __future__ import annotations

import dataclasses
import os
import socket
import time
import traceback as traceback_module
from collections.abc import Callable

ENGINES = ("local", "ray")


@dataclasses.dataclass(frozen=True)
class Task:
    key: str
    fn: Callable
    args: tuple = ()


@dataclasses.dataclass(frozen=True)
class TaskResult:
    key: str
    value: object = None  # fn's return value; None on failure
    error: str | None = None  # one line: "ExceptionType: message" or "worker died: ..."
    traceback: str = ""
    host: str = ""
    worker: int | str = ""  # pid of the worker process
    seconds: float = 0.0  # wall time of fn in the worker

    @property
    def ok(self) -> bool:
        return self.error is None


def execute(task: Task) -> TaskResult:
    """Run one task where it lands, turning an exception into a failed result."""
    start = time.perf_counter()
    where = {"host": socket.gethostname(), "worker": os.getpid()}
    try:
        value = task.fn(*task.args)
    except BaseException as exc:  # KeyboardInterrupt in a worker is a failure of that task too
        return TaskResult(task.key, error=f"{type(exc).__name__}: {exc}".splitlines()[0],
                          traceback=traceback_module.format_exc(), seconds=time.perf_counter() - start, **where)
    return TaskResult(task.key, value=value, seconds=time.perf_counter() - start, **where)


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def make_engine(name: str, workers: int | None = None, threads_per_task: int = 1, address: str | None = None):
    """An engine by name; `workers` defaults to the cores divided by `threads_per_task`."""
    from sandbox.errors import UsageError

    if name not in ENGINES:
        raise UsageError(f"engine must be one of {', '.join(ENGINES)}, not {name!r}")
    if threads_per_task < 1:
        raise UsageError(f"threads per run must be >= 1, not {threads_per_task}")
    if workers is not None and workers < 1:
        raise UsageError(f"workers must be >= 1, not {workers}")
    if address is not None and name != "ray":
        raise UsageError("--address is for --engine ray")
    workers = workers or max(1, available_cores() // threads_per_task)
    if name == "local":
        from sandbox.studies.sweep.engines.local import LocalEngine

        return LocalEngine(workers)
    from sandbox.studies.sweep.engines.ray import RayEngine

    return RayEngine(address=address, workers=workers, threads_per_task=threads_per_task)
