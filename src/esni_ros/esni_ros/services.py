"""
Service calls from a node whose executor spins on other threads, with a deadline.

``wait_for_service()`` is true once the client has matched the server, but the server may
not have matched the client yet: rmw_fastrtps then waits 100 ms and drops the answer
("client will not receive response"). On a loaded machine discovery takes longer than
that, and the first call after start-up, or after the server restarted, goes unanswered.
``wait_for_answer`` sends a harmless request until one is answered; after that, answers
reach the client. ``wait_for_sim`` does so with ``Move.STAY`` for the robot's drivers.
"""

import threading
import time
from typing import Any, Callable, Optional

from esni_interfaces.srv import Move


def call_with_timeout(client: Any, request: Any, timeout: float) -> Optional[Any]:
    """
    Call ``client`` and block until its answer or ``timeout`` [s]; return the answer or None.

    The node must spin on another thread (a multithreaded executor and a callback group
    that lets the answer in while this thread waits). An unanswered request is forgotten.
    """
    done = threading.Event()
    future = client.call_async(request)
    future.add_done_callback(lambda _: done.set())
    if done.wait(timeout) and future.result() is not None:
        return future.result()
    client.remove_pending_request(future)
    return None


def wait_for_answer(client: Any, make_request: Callable[[], Any], timeout: float,
                    attempt_timeout: float = 1.0) -> Optional[Any]:
    """
    Wait until the server answers ``make_request()`` (a request with no effect); return it.

    :param timeout: the whole wait [s]; each request waits ``attempt_timeout`` [s] at most.
    :returns: the first answer, or None when there was none within ``timeout``.
    """
    deadline = time.monotonic() + timeout
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0 or not client.wait_for_service(timeout_sec=remaining):
            return None
        remaining = deadline - time.monotonic()
        answer = call_with_timeout(client, make_request(),
                                   max(min(attempt_timeout, remaining), 0.01))
        if answer is not None:
            return answer


def wait_for_sim(move_client: Any, timeout: float,
                 attempt_timeout: float = 1.0) -> Optional[Move.Response]:
    """
    Send ``Move.STAY`` (no step) until the sim answers; return its answer, the current view.

    A driver (explorer, navigator) calls it before its first move, so that the answer to a
    real move is not lost: a lost one would leave it not knowing whether the robot moved.
    """
    return wait_for_answer(move_client, lambda: Move.Request(direction=Move.Request.STAY),
                           timeout, attempt_timeout)
