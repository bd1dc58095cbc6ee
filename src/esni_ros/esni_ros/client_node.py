"""
A node of this process in its own rclpy context, spun on its own executor.

For the ESNI sessions that talk to a running graph from outside (``esni say``, ``esni
demo``), the benches and the tests' clients: each needs a node apart from any other node of
its process, and one ``close`` that shuts all of it down in the right order.
"""

import threading
from typing import Any, Optional

from esni_ros.executors import SingleQueueExecutor
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node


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
