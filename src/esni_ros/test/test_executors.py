"""SingleQueueExecutor gives a task that waits for a pool thread to the pool only once."""

import collections
import threading
import time

from esni_ros.executors import SingleQueueExecutor
import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.task import Future

TIMEOUT = 20.0


def wait_until(predicate, what: str) -> None:
    deadline = time.monotonic() + TIMEOUT
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError(f'{what} not within {TIMEOUT:g} s')
        time.sleep(0.01)


def submissions_of_a_task_queued_behind_busy_threads(executor_type) -> tuple[int, list]:
    """Busy both pool threads, queue a waiting task, wake the executor 200 times; count."""
    context = rclpy.Context()
    rclpy.init(context=context)
    executor = executor_type(num_threads=2, context=context)
    node = rclpy.create_node('executor_test', context=context)
    executor.add_node(node)
    submitted = collections.Counter()
    pool_submit = executor._executor.submit  # counted, then done as usual

    def counting_submit(handler, *args, **kwargs):
        submitted[id(handler)] += 1
        return pool_submit(handler, *args, **kwargs)

    executor._executor.submit = counting_submit
    release = threading.Event()
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        blockers = [executor.create_task(release.wait, TIMEOUT) for _ in range(2)]
        wait_until(lambda: all(blocker.executing() for blocker in blockers), 'busy threads')
        ran = []
        gate = Future()

        async def waiter():  # a coroutine task: rclpy polls it at every wake-up
            ran.append(await gate)

        queued = executor.create_task(waiter)
        for _ in range(200):
            executor.wake()  # as every new entity, task or finished callback does
            time.sleep(0.002)
        gate.set_result('ran')
        release.set()
        wait_until(queued.done, 'the queued task')
        return submitted[id(queued)], ran
    finally:
        release.set()
        executor.shutdown()
        spinner.join(5.0)
        node.destroy_node()
        rclpy.shutdown(context=context)


def test_a_queued_task_is_submitted_once_and_runs_once():
    count, ran = submissions_of_a_task_queued_behind_busy_threads(SingleQueueExecutor)
    assert ran == ['ran']
    assert count == 1


@pytest.mark.filterwarnings('ignore')
def test_rclpy_multithreaded_executor_queues_it_at_every_wake_up():
    # Why SingleQueueExecutor exists. Should an rclpy update fix this, this test fails:
    # then run_node can spin rclpy's executor again and this module can go.
    count, ran = submissions_of_a_task_queued_behind_busy_threads(MultiThreadedExecutor)
    assert ran == ['ran']
    assert count > 50
