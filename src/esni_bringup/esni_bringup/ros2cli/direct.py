"""
The short-lived node the verbs run on (ros2cli's ``ros2cli/node/direct.py``), and its graph.

``graph_of`` reads a node's view of the graph into an ``api.graph.Graph``; ``DirectNode.settle``
spins until discovery has filled that view (``api.graph.graph_settled``).
"""

import os
import time
from typing import Any, Callable, Optional, Sequence

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli.api.graph import Endpoint, Graph, graph_settled, NodeInfo, QosInfo
import rclpy
from rclpy.context import Context
from rclpy.duration import Duration, Infinite
from rclpy.exceptions import InvalidTopicNameException
from rclpy.executors import SingleThreadedExecutor
from rclpy.expand_topic_name import expand_topic_name
from rclpy.node import Node, NodeNameNonExistentError
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future
from rclpy.validate_full_topic_name import validate_full_topic_name

# ros2cli's DirectNode spins this long after start-up so that discovery fills the graph.
DEFAULT_SPIN_TIME = 0.5
NODE_NAME_PREFIX = '_ros2cli'
# A new node reads the graph no earlier than this after start [s]. Fast DDS announces each
# participant every 3 s, and a running participant may wait for its next announcement before
# a new one learns of it: measured with the five ESNI nodes up, a new node saw the first of
# them after 0.1 s and the last (sim) after 3.0 s; after 1 s it missed whole nodes.
SETTLE_MINIMUM = 3.5
# Then discovery has settled once no endpoint appeared for this long [s]; the graph is read
# at the latest after SETTLE_CAP [s] (a graph that keeps changing is read as it is then).
SETTLE_QUIET = 0.5
SETTLE_CAP = 8.0


def add_spin_time_argument(parser) -> None:
    """Add ``--spin-time`` (ros2cli's discovery wait without a daemon)."""
    parser.add_argument(
        '--spin-time', type=float, default=DEFAULT_SPIN_TIME, metavar='SECONDS',
        help='Spin time in seconds to wait for discovery (default: %(default)s)')


def add_graph_arguments(parser) -> None:
    """Add ``--spin-time`` and ``--no-daemon`` for verbs that read the graph."""
    parser.add_argument(
        '--spin-time', type=float, default=SETTLE_MINIMUM, metavar='SECONDS',
        help='Spin time in seconds to wait for discovery, only when not using a running '
             f'daemon; the graph is then read once no endpoint appeared for {SETTLE_QUIET:g} '
             f's, at most {SETTLE_CAP:g} s after start (default: %(default)s)')
    parser.add_argument('--no-daemon', action='store_true',
                        help='Do not spawn nor use an already running daemon')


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


def offers_of(profiles: Sequence[Any]) -> list[tuple[bool, bool]]:
    """
    Return ``(reliable, transient_local)`` for each publisher's QoS.

    :param profiles: rclpy ``QoSProfile``s or the graph's ``api.graph.QosInfo``s.
    """
    def named(policy: Any) -> str:
        return policy if isinstance(policy, str) else policy.name

    return [(named(profile.reliability) == 'RELIABLE',
             named(profile.durability) == 'TRANSIENT_LOCAL') for profile in profiles]


def subscription_qos(offered: Sequence[Any], depth: int = 10) -> tuple[QoSProfile, list[str]]:
    """
    Return the QoS to subscribe with, given the publishers' offers, and ros2cli's notes.

    The choice is ``api.choose_qos_policies``: reliable (transient local) only when every
    publisher offers it, so a latched topic's last message arrives and no publisher is left
    unmatched. ``ros2 topic echo`` and ``esni record`` (as ``ros2 bag record``) both use it.

    :param offered: the QoS of each publisher of the topic (see ``offers_of``).
    :param depth: the history depth [messages].
    """
    reliable, transient_local, notes = api.choose_qos_policies(offers_of(offered))
    profile = QoSProfile(
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if transient_local
                    else DurabilityPolicy.VOLATILE))
    return profile, notes


def _duration_ns(duration: Duration) -> Optional[int]:
    return None if duration == Infinite else duration.nanoseconds


def endpoint_of(info: Any) -> Endpoint:
    """Return rclpy's ``TopicEndpointInfo`` as the graph's plain ``Endpoint``."""
    qos = info.qos_profile
    return Endpoint(
        node_name=info.node_name, node_namespace=info.node_namespace,
        topic_type=info.topic_type, endpoint_type=info.endpoint_type.name,
        gid=tuple(info.endpoint_gid), topic_type_hash=str(info.topic_type_hash),
        qos=QosInfo(reliability=qos.reliability.name, durability=qos.durability.name,
                    history=qos.history.name, depth=qos.depth,
                    lifespan_ns=_duration_ns(qos.lifespan),
                    deadline_ns=_duration_ns(qos.deadline), liveliness=qos.liveliness.name,
                    liveliness_lease_duration_ns=_duration_ns(qos.liveliness_lease_duration)))


def _node_info(node: Node, name: str, namespace: str) -> NodeInfo:
    # Imported here: rclpy.action brings action_msgs and numpy, which a verb that asks the
    # daemon for the graph never needs (a fifth of its start-up).
    from rclpy.action import get_action_client_names_and_types_by_node
    from rclpy.action import get_action_server_names_and_types_by_node

    def listed(names_and_types) -> list:
        return sorted((topic, list(types)) for topic, types in names_and_types)

    return NodeInfo(
        name=name, namespace=namespace,
        publishers=listed(node.get_publisher_names_and_types_by_node(name, namespace)),
        subscribers=listed(node.get_subscriber_names_and_types_by_node(name, namespace)),
        service_servers=listed(node.get_service_names_and_types_by_node(name, namespace)),
        service_clients=listed(node.get_client_names_and_types_by_node(name, namespace)),
        action_servers=listed(get_action_server_names_and_types_by_node(node, name, namespace)),
        action_clients=listed(get_action_client_names_and_types_by_node(node, name, namespace)))


def graph_of(node: Node) -> Graph:
    """
    Return ``node``'s view of the graph.

    A node that leaves while it is read is left out (rclpy raises for its per-node queries).
    """
    from rclpy.action import get_action_names_and_types  # see _node_info
    nodes = []
    for name, namespace in sorted(node.get_node_names_and_namespaces(),
                                  key=lambda pair: (pair[1], pair[0])):
        try:
            nodes.append(_node_info(node, name, namespace))
        except (NodeNameNonExistentError, RuntimeError):
            continue
    topics = sorted((name, list(types)) for name, types in node.get_topic_names_and_types())
    endpoints = {name: [endpoint_of(info)
                        for info in [*node.get_publishers_info_by_topic(name),
                                     *node.get_subscriptions_info_by_topic(name)]]
                 for name, _ in topics}
    return Graph(
        nodes=nodes, topics=topics,
        services=sorted((name, list(types))
                        for name, types in node.get_service_names_and_types()),
        actions=sorted((name, list(types)) for name, types in get_action_names_and_types(node)),
        endpoints=endpoints)


def full_topic_name(name: str, node_name: str = NODE_NAME_PREFIX, namespace: str = '/') -> str:
    """
    Return a topic or action name expanded as the verb's node (in ``namespace``) would.

    :raises RuntimeError: with rclpy's reason for a name that is not valid.
    """
    try:
        expanded = expand_topic_name(name, node_name, namespace)
        validate_full_topic_name(expanded)
    except (ValueError, InvalidTopicNameException) as error:
        raise RuntimeError(str(error)) from error
    return expanded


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

    def settle(self, minimum: float = SETTLE_MINIMUM, quiet: float = SETTLE_QUIET,
               cap: float = SETTLE_CAP) -> Graph:
        """
        Spin until discovery has settled (``api.graph.graph_settled``); return the graph.

        :param minimum: the earliest time to read the graph, from now [s].
        """
        started = time.monotonic()
        changes: list[float] = []
        graph = graph_of(self.node)
        while not graph_settled(changes, time.monotonic(), started, minimum, quiet,
                                max(cap, minimum)):
            self.spin_once(0.1)
            latest = graph_of(self.node)
            if latest != graph:
                changes.append(time.monotonic())
                graph = latest
        return graph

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
