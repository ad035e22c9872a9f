"""The local engine: every task gets one result, streamed as it finishes; a raising task or a dying
worker fails alone and the others still run."""

import os

import pytest

from sandbox.errors import UsageError
from sandbox.studies.sweep.engines import Task, execute, make_engine
from sandbox.studies.sweep.engines.local import LocalEngine

import sweep_helpers


def run_all(engine, tasks):
    results = []
    engine.run(tasks, results.append)
    return results


@pytest.mark.slow
def test_every_task_gets_its_result_from_a_worker_process():
    tasks = [Task(f"t{x}", sweep_helpers.square, (x,)) for x in range(7)]
    results = run_all(LocalEngine(workers=2), tasks)
    assert sorted(r.key for r in results) == sorted(t.key for t in tasks)
    assert all(r.ok and r.value == int(r.key[1:]) ** 2 for r in results)
    workers = {r.worker for r in results}
    assert os.getpid() not in workers and 1 <= len(workers) <= 2
    assert all(r.host and r.seconds >= 0 for r in results)


@pytest.mark.slow
def test_a_raising_task_is_a_failed_result_and_the_others_finish():
    results = {r.key: r for r in run_all(LocalEngine(workers=2), [Task(str(x), sweep_helpers.raise_on_three, (x,))
                                                                     for x in range(6)])}
    assert len(results) == 6
    assert results["3"].error == "RuntimeError: planted failure" and "raise_on_three" in results["3"].traceback
    assert results["3"].value is None
    assert all(results[str(x)].ok and results[str(x)].value == x for x in (0, 1, 2, 4, 5))


@pytest.mark.slow
def test_a_worker_that_dies_fails_only_its_task_and_is_replaced():
    results = {r.key: r for r in run_all(LocalEngine(workers=2), [Task(str(x), sweep_helpers.die_on_three, (x,))
                                                                     for x in range(8)])}
    assert len(results) == 8
    assert results["3"].error == "worker died (exit status 7)"
    assert all(results[str(x)].ok and results[str(x)].value == x for x in range(8) if x != 3)


def test_execute_in_process_reports_the_exception():
    result = execute(Task("k", sweep_helpers.raise_on_three, (3,)))
    assert not result.ok and result.error.startswith("RuntimeError") and result.worker == os.getpid()


def test_no_tasks_means_no_workers_and_no_results():
    assert run_all(LocalEngine(workers=2), []) == []


def test_engine_options_are_checked():
    assert make_engine("local", threads_per_task=1).workers == len(os.sched_getaffinity(0))
    for bad in (dict(name="gpu"), dict(name="local", workers=0), dict(name="local", threads_per_task=0),
                dict(name="local", address="auto")):
        with pytest.raises(UsageError):
            make_engine(**bad)


@pytest.mark.slow
def test_ctrl_c_stops_four_busy_workers_at_once(tmp_path):
    """Every worker is stopped at once with one shared deadline, not one 5 s join after another:
    the bound is 2 s whatever the worker count (asserted at 4 s, for a loaded machine)."""
    import signal
    import threading
    import time

    engine, stopped = LocalEngine(workers=4), {}

    def interrupt_when_all_are_busy():
        while len(list(tmp_path.iterdir())) < 4:
            time.sleep(0.05)
        stopped["at"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt_when_all_are_busy, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        engine.run([Task(str(k), sweep_helpers.sleep_busy, (str(tmp_path),)) for k in range(4)], lambda r: None)
    seconds = time.monotonic() - stopped["at"]
    print(f"4 busy workers stopped in {seconds:.2f} s")
    assert seconds < 4
    for pid in (int(p.name) for p in tmp_path.iterdir()):
        with pytest.raises(ProcessLookupError):  # gone, and reaped
            os.kill(pid, 0)
