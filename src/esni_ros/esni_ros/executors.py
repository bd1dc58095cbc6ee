"""
A multithreaded executor that gives a waiting task to its thread pool only once.

rclpy's (Jazzy) ``MultiThreadedExecutor`` yields every task that is neither executing nor
done (a future's done-callback, an action server's goal request, …) at every wake-up, also
while that task is still queued for a pool thread, and queues it again. A node whose
threads are busy (a goal blocking one, answers arriving fast) then queues the same tasks
thousands of times; each spin walks the whole list of futures, and an answer waits seconds
for a thread. ESNI saw Move answers that the sim had sent in 3 ms arrive 5 s later.
"""

from concurrent.futures import Future as PoolFuture
import time
from typing import Any, Callable, Optional

from rclpy.executors import (ConditionReachedException, ExternalShutdownException,
                             MultiThreadedExecutor, ShutdownException, TimeoutException)

_REQUEUE_PAUSE = 0.001  # [s] let a pool thread take a task that is already queued


class SingleQueueExecutor(MultiThreadedExecutor):
    """``MultiThreadedExecutor`` that never queues a task the pool has not started yet."""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._in_pool: dict[Any, PoolFuture] = {}  # handler (a Task) -> its run in the pool

    def _spin_once_impl(self, timeout_sec: Optional[float] = None,
                        wait_condition: Callable[[], bool] = lambda: False) -> None:
        try:
            handler, _, _ = self.wait_for_ready_callbacks(timeout_sec, None, wait_condition)
        except (ExternalShutdownException, ShutdownException, TimeoutException,
                ConditionReachedException):
            return
        self._in_pool = {task: run for task, run in self._in_pool.items() if not run.done()}
        if handler in self._in_pool:
            time.sleep(_REQUEUE_PAUSE)  # queued or running: a pool thread has it
            return
        self._in_pool[handler] = self._executor.submit(handler)
        self._futures.append(handler)
        for future in self._futures[:]:
            if future.done():
                self._futures.remove(future)
                future.result()  # raise any exception of the callback
