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
import time
from typing import Any, Callable, Iterable, Optional

# ClientNode lives in esni_ros.client_node (the esni CLI uses it too); tests take it from here.
from esni_ros.client_node import ClientNode  # noqa: F401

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
