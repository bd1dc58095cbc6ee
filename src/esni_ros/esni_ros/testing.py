"""
Helpers for tests over real DDS: an own ROS domain, deadlines, client nodes, node processes.

Call ``claim_domain_id()`` before ``rclpy.init`` (each package's ``test/conftest.py`` does it
at import): it gives the test process a ROS_DOMAIN_ID no other running test process holds,
and keeps discovery on this machine, so packages tested in parallel never see each other.
"""

import fcntl
import multiprocessing
import os
import pathlib
import signal
import subprocess
import tempfile
import threading
import time
from typing import Any, Callable, Iterable, Optional

from esni_ros.executors import SingleQueueExecutor
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

_LOCK_DIR = pathlib.Path(tempfile.gettempdir()) / 'esni-ros-domains'
_held_lock = None


def claim_domain_id(first: int = 20, last: int = 100) -> int:
    """
    Set ROS_DOMAIN_ID to an id no other live process holds, and LOCALHOST discovery.

    The claim is an flock on a file per id, released when this process exits (also when it
    is killed), so a crashed test never blocks an id. Calling it again returns the same id.
    """
    global _held_lock
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    if _held_lock is not None:
        return int(os.environ['ROS_DOMAIN_ID'])
    _LOCK_DIR.mkdir(exist_ok=True)
    for domain_id in range(first, last + 1):
        handle = open(_LOCK_DIR / f'{domain_id}.lock', 'w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _held_lock = handle
        os.environ['ROS_DOMAIN_ID'] = str(domain_id)
        return domain_id
    raise RuntimeError(f'every ROS domain id from {first} to {last} is held by a test process')


def isolate_test_process() -> int:
    """
    Make this test process safe to share a machine and to fork; return its ROS domain id.

    Claims a ROS domain (``claim_domain_id``) and makes ``multiprocessing`` start workers
    from a clean fork server: a child forked from a process that has run DDS threads (the
    node tests) crashes while collecting rclpy objects, and the ament_flake8 test's worker
    pool would then restart crashed workers forever.
    """
    multiprocessing.set_start_method('forkserver', force=True)
    return claim_domain_id()


def wait_for(predicate: Callable[[], bool], timeout: float, spin: Callable[[], None],
             what: str = 'condition') -> None:
    """
    Call ``spin`` until ``predicate()`` is true.

    :raises TimeoutError: naming ``what`` after ``timeout`` seconds.
    """
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError(f'{what} not reached within {timeout:.0f} s')
        spin()


def call_service(client: Any, request: Any, timeout: float, spin: Callable[[], None]) -> Any:
    """
    Call a service through ``client`` and ``spin`` until the reply arrives; return it.

    :raises TimeoutError: naming the service after ``timeout`` seconds.
    """
    future = client.call_async(request)
    wait_for(future.done, timeout, spin, f'a reply from {client.srv_name}')
    return future.result()


class ClientNode:
    """
    A node of this process in its own rclpy context, to talk to the nodes under test.

    Its own context keeps it apart from any other node of the process, and ``close`` (or the
    end of a ``with``) shuts all of it down. Spin it with ``spin`` (once, for ``wait_for``
    and ``call_service``) or ``spin_in_background``. Test clients, the bench and the
    ``esni say`` / ``esni demo`` sessions build on it; ``esni_ros.task_client.TaskClient``
    on its ``node`` sends commands and follows them.
    """

    def __init__(self, name: str, num_threads: int = 1, **node_kwargs: Any):
        """
        Create the context, the node and its executor.

        :param name: the node's name.
        :param num_threads: 1: a ``SingleThreadedExecutor``; more: a ``SingleQueueExecutor``
            with that many threads, for callbacks that block (an action server's execute
            loop, a node under test that waits for other nodes' answers).
        :param node_kwargs: passed to ``rclpy.create_node`` (``namespace``,
            ``start_parameter_services``, ...).
        """
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context, **node_kwargs)
        if num_threads == 1:
            self.executor = SingleThreadedExecutor(context=self.context)
        else:
            self.executor = SingleQueueExecutor(num_threads=num_threads, context=self.context)
        self.executor.add_node(self.node)
        self._hosted: list[Node] = []
        self._thread: Optional[threading.Thread] = None

    def add_node(self, node: Node) -> Node:
        """
        Spin ``node`` with this one, destroy it at ``close``, and return it.

        For a node under test run in this process: build it with ``context=self.context``.
        """
        self.executor.add_node(node)
        self._hosted.append(node)
        return node

    def spin(self) -> None:
        """Handle what is ready, waiting 50 ms at most."""
        self.executor.spin_once(timeout_sec=0.05)

    def spin_in_background(self) -> None:
        """Spin on a daemon thread until ``close``: callbacks then run by themselves."""
        self._thread = threading.Thread(target=self.executor.spin, daemon=True)
        self._thread.start()

    def close(self) -> None:
        """
        Shut the executor, the nodes and the context down.

        The spin thread is joined before any node goes: a thread still inside the executor
        at interpreter exit aborts the process ("terminate called without an active
        exception"). ``try_shutdown``: after a Ctrl-C rclpy has shut the context down itself.
        """
        self.executor.shutdown()
        if self._thread is not None:
            self._thread.join(5.0)
        for node in reversed(self._hosted):
            node.destroy_node()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def __enter__(self) -> 'ClientNode':
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def assert_start_refused(command: list[str], words: Iterable[str], timeout: float) -> str:
    """
    Run a node ``command`` that must refuse to start, and check how it refuses.

    The process must exit with code 1, print a ``FATAL`` line saying ``cannot start`` that
    contains every one of ``words``, and print no traceback.

    :returns: the fatal line.
    :raises AssertionError: showing the process output.
    """
    with NodeProcess(command) as process:
        code = process.process.wait(timeout)
        output = process.output()
    if code != 1:
        raise AssertionError(f'exit code {code}, expected 1:\n{output}')
    fatal = [line for line in output.splitlines() if 'FATAL' in line]
    if not fatal or 'cannot start' not in fatal[0]:
        raise AssertionError(f'no FATAL line saying "cannot start":\n{output}')
    missing = [word for word in words if word not in fatal[0]]
    if missing:
        raise AssertionError(f'the fatal line does not name {missing}:\n{output}')
    if 'Traceback' in output:
        raise AssertionError(f'a traceback:\n{output}')
    return fatal[0]


class NodeProcess:
    """
    A node executable started as its own process, stopped with SIGINT (then SIGKILL).

    Output goes to a temporary file so that a failing test can show it (``output()``).
    """

    def __init__(self, command: list[str], env: Optional[dict] = None):
        self._log = tempfile.TemporaryFile(mode='w+')
        self.command = command
        self.process = subprocess.Popen(command, stdout=self._log, stderr=subprocess.STDOUT,
                                        env={**os.environ, **(env or {})},
                                        start_new_session=True)

    def output(self) -> str:
        """Return everything the process printed so far."""
        self._log.flush()
        self._log.seek(0)
        return self._log.read()

    def alive(self) -> bool:
        """Return whether the process is still running."""
        return self.process.poll() is None

    def kill(self) -> None:
        """SIGKILL the process (fault tests)."""
        if self.alive():
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()

    def stop(self, timeout: float = 10.0) -> int:
        """Send SIGINT, wait up to ``timeout`` s, then SIGKILL; return the exit code."""
        if self.alive():
            os.killpg(self.process.pid, signal.SIGINT)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.kill()
        return self.process.returncode

    def __enter__(self) -> 'NodeProcess':
        return self

    def __exit__(self, *exc) -> None:
        self.stop()
        self._log.close()
