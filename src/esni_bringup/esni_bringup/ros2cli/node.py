"""The short-lived node the topic and action verbs run on (ros2cli's ``DirectNode``)."""

import os
import time
from typing import Any, Callable, Optional, Sequence

from esni_bringup.ros2cli import api
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future

# ros2cli's DirectNode spins this long after start-up so that discovery fills the graph.
DEFAULT_SPIN_TIME = 0.5
NODE_NAME_PREFIX = '_ros2cli'


def add_spin_time_argument(parser) -> None:
    """Add ``--spin-time`` (ros2cli's discovery wait without a daemon)."""
    parser.add_argument(
        '--spin-time', type=float, default=DEFAULT_SPIN_TIME, metavar='SECONDS',
        help='Spin time in seconds to wait for discovery (default: %(default)s)')


def add_qos_arguments(parser, verb: str) -> None:
    """Add ros2cli's ``--qos-depth/-history/-reliability/-durability`` options."""
    parser.add_argument('--qos-depth', type=int, metavar='N',
                        help=f'Queue size setting to {verb} with')
    parser.add_argument('--qos-history', choices=HistoryPolicy.short_keys(),
                        help=f'History of samples setting to {verb} with')
    parser.add_argument('--qos-reliability', choices=ReliabilityPolicy.short_keys(),
                        help=f'Quality of service reliability setting to {verb} with')
    parser.add_argument('--qos-durability', choices=DurabilityPolicy.short_keys(),
                        help=f'Quality of service durability setting to {verb} with')


def apply_qos_arguments(profile: QoSProfile, args) -> QoSProfile:
    """Override the policies of ``profile`` that the ``--qos-*`` options name."""
    if args.qos_history is not None:
        profile.history = HistoryPolicy.get_from_short_key(args.qos_history)
    if args.qos_depth is not None:
        profile.depth = args.qos_depth
    if args.qos_reliability is not None:
        profile.reliability = ReliabilityPolicy.get_from_short_key(args.qos_reliability)
    if args.qos_durability is not None:
        profile.durability = DurabilityPolicy.get_from_short_key(args.qos_durability)
    return profile


def subscription_qos(offered: Sequence[QoSProfile],
                     depth: int = 10) -> tuple[QoSProfile, list[str]]:
    """
    Return the QoS to subscribe with, given the publishers' offers, and ros2cli's notes.

    The choice is ``api.choose_qos_policies``: reliable (transient local) only when every
    publisher offers it, so a latched topic's last message arrives and no publisher is left
    unmatched. ``ros2 topic echo`` and ``esni record`` (as ``ros2 bag record``) both use it.

    :param offered: the QoS profile of each publisher of the topic.
    :param depth: the history depth [messages].
    """
    reliable, transient_local, notes = api.choose_qos_policies(
        [(profile.reliability == ReliabilityPolicy.RELIABLE,
          profile.durability == DurabilityPolicy.TRANSIENT_LOCAL) for profile in offered])
    profile = QoSProfile(
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if transient_local
                    else DurabilityPolicy.VOLATILE))
    return profile, notes


class DirectNode:
    """
    A hidden node in its own context, spun by hand; a context manager.

    rclpy's signal handlers are not installed: Ctrl-C stays Python's KeyboardInterrupt, raised
    between two ``spin_once`` calls, so that the verb can still use the node to clean up
    (``send_goal`` cancels its goal).
    """

    def __init__(self, node_name: Optional[str] = None,
                 spin_time: float = DEFAULT_SPIN_TIME):
        self.context = Context()
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        try:
            self.node = rclpy.create_node(node_name or f'{NODE_NAME_PREFIX}_{os.getpid()}',
                                          context=self.context,
                                          start_parameter_services=False)
            self.executor = SingleThreadedExecutor(context=self.context)
            self.executor.add_node(self.node)
        except BaseException:
            rclpy.try_shutdown(context=self.context)
            raise
        self.spin_for(spin_time)

    def spin_once(self, timeout: float = 0.1) -> None:
        """Handle the ready callbacks, waiting at most ``timeout`` s for one."""
        self.executor.spin_once(timeout_sec=timeout)

    def spin_for(self, seconds: float) -> None:
        """Spin for ``seconds``."""
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            self.spin_once(min(left, 0.1))

    def spin_until(self, predicate: Callable[[], bool],
                   timeout: Optional[float] = None) -> bool:
        """Spin until ``predicate()`` holds; return False if ``timeout`` s passed first."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while not predicate():
            if deadline is not None and time.monotonic() >= deadline:
                return False
            self.spin_once(0.1)
        return True

    def spin_until_future_complete(self, future: Future) -> Any:
        """Spin until ``future`` is done; return its result."""
        self.spin_until(future.done)
        return future.result()

    def close(self) -> None:
        """Destroy the node and shut its context down."""
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def __enter__(self) -> 'DirectNode':
        return self

    def __exit__(self, *exc) -> None:
        self.close()
