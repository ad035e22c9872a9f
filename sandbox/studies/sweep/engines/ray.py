"""The Ray engine: each task is a Ray task; results come back to the driver as they finish.

With `address` ("auto" or HOST:PORT) it joins a running cluster (`ray start --head` on one machine,
`ray start --address=HEAD:6379` on the others); without it, it starts a local Ray instance of
`workers x threads_per_task` CPUs and stops it at the end. Every task asks for `threads_per_task`
CPUs, is not retried by Ray (a crash is recorded as a failed task, which the next re-run retries)
and returns its value to the driver, so the workers need the installed package but no shared disk.

Ray binds its services to every interface and talks over the machine's own address whatever
`_node_ip_address` says (measured with Ray 2.60), so on a machine that must stay on loopback start
it only inside a network namespace of its own (as root: `unshare --net`, then `ip link set lo up`);
the tests do exactly that. A local instance's workers inherit the driver's environment
(WARP_CACHE_PATH, so they load the kernels already compiled here; PYTHONPATH); on a cluster each
node's workers have the environment `ray start` had there.
"""

from __future__ import annotations

from sandbox.studies.sweep.engines import Task, TaskResult, execute


class RayEngine:
    name = "ray"

    def __init__(self, address: str | None = None, workers: int = 1, threads_per_task: int = 1,
                 temp_dir: str | None = None):
        self.address, self.workers, self.threads_per_task = address, workers, threads_per_task
        self.temp_dir = temp_dir  # None: Ray's default, /tmp/ray or $RAY_TMPDIR

    def run(self, tasks: list[Task], on_result) -> None:
        import ray

        started = self._init(ray)
        try:
            remote = ray.remote(execute).options(num_cpus=self.threads_per_task, max_retries=0)
            in_flight = {remote.remote(task): task for task in tasks}
            while in_flight:
                done, _ = ray.wait(list(in_flight), num_returns=1)
                for ref in done:
                    on_result(self._result(ray, ref, in_flight.pop(ref)))
        finally:
            if started:
                ray.shutdown()

    def _init(self, ray) -> bool:
        """Connect (or start a local instance); True if this call started Ray."""
        if ray.is_initialized():
            return False
        if self.address is not None:
            ray.init(address=self.address, log_to_driver=False)
        else:
            ray.init(num_cpus=self.workers * self.threads_per_task, include_dashboard=False, log_to_driver=False,
                     _temp_dir=self.temp_dir)
        return True

    @staticmethod
    def _result(ray, ref, task: Task) -> TaskResult:
        try:
            return ray.get(ref)
        except ray.exceptions.RayError as exc:  # the worker died or the task could not run
            return TaskResult(task.key, error=f"{type(exc).__name__}: {exc}".splitlines()[0], traceback=str(exc))
