"""
Serve ESNI topics live on the Foxglove WebSocket protocol, as ``esni record`` writes them.

Use it on a node that is spun (web_node does, when its parameter ``foxglove.enabled`` is
true)::

    from esni_web.foxglove_bridge import FoxgloveBridge

    bridge = FoxgloveBridge(node)          # DEFAULT_TOPICS, ws://127.0.0.1:8765
    bridge.start()                         # PortInUseError names the port if it is taken
    ...                                    # spin the node: messages flow as they arrive
    bridge.stop()                          # closes the server and frees the port

Then in Foxglove or Lichtblick: Open connection, Foxglove WebSocket, ``ws://127.0.0.1:8765``.

Each topic is subscribed with ``raw=True`` (the CDR bytes are passed on as received, never
deserialized) and the QoS its publishers use (``esni_ros.qos``), and becomes one channel:
the resolved topic name, message encoding ``cdr``, schema ``pkg/msg/Type`` in encoding
``ros2msg`` holding the full definition (``esni_ros.schemas``, the same text ``esni record``
writes into MCAP files).

Latched topics reach late clients as they reach late ROS subscribers: for every topic whose
QoS is transient local the bridge keeps the last ``depth`` messages (one for ``LATCHED``: the
map, sections, graph, objects, pose, plan; the last 200 for the sim's events) and, when a
client subscribes to the channel, logs them again from the server's ``on_subscribe``
callback, in which the new subscription is already in place. The Python SDK cannot address
one client (its ``Client`` has no sink id), so clients that were already subscribed get
that replay too: for a latched topic, the state they have once more.

The server runs on the SDK's own threads; ROS callbacks and ``on_subscribe`` share the kept
messages under one lock. Channels live in a ``foxglove.Context`` of the bridge's own, so no
other sink of the process (an MCAP writer on the default context) sees them.
"""

from collections import deque
from dataclasses import dataclass
import socket
import threading
import time
from typing import Any, Iterable, Optional, Union

from esni_interfaces.msg import (Object, ObjectArray, SectionGraph, SectionMap, TaskPlan,
                                 TaskStatus, Utterance, WorldEvent)
from esni_ros.qos import EVENTS, LATCHED, WORLD_EVENTS
from esni_ros.schemas import DefinitionNotFoundError, message_definition, type_name
import foxglove
from foxglove.websocket import ServerListener
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
from rclpy.qos import DurabilityPolicy, QoSProfile
from std_msgs.msg import String

DEFAULT_HOST = '127.0.0.1'
DEFAULT_PORT = 8765
MESSAGE_ENCODING = 'cdr'
SERVER_NAME = 'esni'
PORT_RELEASE_TIMEOUT = 2.0  # [s] how long stop() waits for the port to be free


@dataclass(frozen=True)
class BridgedTopic:
    """A topic the bridge serves: its name (relative, resolved on the node), type and QoS."""

    name: str
    msg_type: type
    qos: QoSProfile

    @property
    def replayed(self) -> int:
        """Return how many last messages a late client gets (transient local: the depth)."""
        if self.qos.durability != DurabilityPolicy.TRANSIENT_LOCAL:
            return 0
        return max(int(self.qos.depth), 1)


# The QoS of each is the one its publisher uses (sim, explorer, segmentation, navigator,
# commander, speech and task clients). Left out: esni/observation, the sim's per-step input
# of the explorer (large, and nothing a viewer draws).
DEFAULT_TOPICS = (
    BridgedTopic('map', OccupancyGrid, LATCHED),
    BridgedTopic('esni/sim/map', OccupancyGrid, LATCHED),
    BridgedTopic('esni/sections', SectionMap, LATCHED),
    BridgedTopic('esni/section_graph', SectionGraph, LATCHED),
    BridgedTopic('esni/objects', ObjectArray, LATCHED),
    BridgedTopic('esni/pose', PoseStamped, LATCHED),
    BridgedTopic('esni/plan', Path, LATCHED),
    BridgedTopic('esni/held', Object, LATCHED),
    BridgedTopic('esni/sim/events', WorldEvent, WORLD_EVENTS),
    BridgedTopic('esni/command', String, EVENTS),
    BridgedTopic('esni/heard', Utterance, EVENTS),
    BridgedTopic('esni/task_plan', TaskPlan, EVENTS),
    BridgedTopic('esni/task_status', TaskStatus, EVENTS),
    BridgedTopic('esni/reply', String, EVENTS),
)


def _wait_port_free(host: str, port: int, timeout: float) -> bool:
    """
    Wait until nothing listens on ``host:port``; return whether that happened in time.

    The SDK's ``WebSocketServer.stop`` returns before its listening socket is closed (about
    1 ms later, in half of 200 tries), so a restart on the same port could fail. Binding a
    probe socket (``SO_REUSEADDR``, as the SDK binds, so connections in TIME_WAIT do not
    count) succeeds exactly when the listener is gone; the OS tells no other way.
    """
    family = socket.AF_INET6 if ':' in host else socket.AF_INET
    deadline = time.monotonic() + timeout
    while True:
        try:
            with socket.create_server((host, port), family=family):
                return True
        except OSError:
            if time.monotonic() > deadline:
                return False
            time.sleep(0.001)  # the socket closes on an SDK thread, with nothing to wait on


class PortInUseError(OSError):
    """The bridge's TCP port is taken by another program."""

    def __init__(self, host: str, port: int):
        super().__init__(
            f'Foxglove bridge: port {port} on {host} is already in use (another Foxglove '
            f'bridge or esni web node?). Stop that program, or choose another port: the '
            f'web node parameter foxglove.port (e.g. --ros-args -p foxglove.port:={port + 1}).')
        self.host = host
        self.port = port


def _known_topic(topic: Union[BridgedTopic, str]) -> BridgedTopic:
    """Return a BridgedTopic as given, or the default one of that name (``/map`` or ``map``)."""
    if isinstance(topic, BridgedTopic):
        return topic
    name = str(topic).lstrip('/')
    for known in DEFAULT_TOPICS:
        if known.name == name:
            return known
    raise ValueError(f'no default Foxglove topic {topic!r}; known: '
                     f'{", ".join("/" + t.name for t in DEFAULT_TOPICS)} '
                     '(or pass a BridgedTopic with its type and QoS)')


class _Served:
    """One served topic while the bridge runs: channel, subscription, kept messages."""

    def __init__(self, topic: BridgedTopic, channel: foxglove.Channel):
        self.topic = topic
        self.channel = channel
        self.subscription: Any = None
        self.kept: deque = deque(maxlen=topic.replayed)  # (payload, log time [ns])
        self.received = 0
        self.clients: set[int] = set()


class FoxgloveBridge:
    """
    Serve topics of a node on the Foxglove WebSocket protocol (ROS 2 schemas, raw CDR).

    Construct, ``start()``, spin the node, ``stop()``. The node's executor delivers the
    messages; the server runs on the SDK's threads.
    """

    def __init__(self, node, topics: Optional[Iterable[Union[BridgedTopic, str]]] = None,
                 host: str = DEFAULT_HOST, port: int = DEFAULT_PORT):
        """
        Prepare a bridge; nothing is subscribed or bound before ``start``.

        :param node: the rclpy node to subscribe on (its namespace resolves relative names).
        :param topics: ``BridgedTopic`` entries, or names of ``DEFAULT_TOPICS`` (``/map``,
            ``esni/pose``); default all of ``DEFAULT_TOPICS``.
        :param host: the address to listen on; ``0.0.0.0`` for other machines.
        :param port: the TCP port; 0 lets the system choose a free one (see ``port``).
        :raises ValueError: for a name that is not among ``DEFAULT_TOPICS``, or one given twice.
        """
        self.node = node
        self.host = host
        self.requested_port = int(port)
        self._topics = [_known_topic(topic) for topic in
                        (DEFAULT_TOPICS if topics is None else topics)]
        names = [topic.name.lstrip('/') for topic in self._topics]
        if len(set(names)) != len(names):
            raise ValueError(f'a topic is given twice: {", ".join(sorted(names))}')
        self.skipped: dict[str, str] = {}  # resolved topic -> why it is not served
        self._served: dict[str, _Served] = {}  # resolved topic -> its state
        self._by_channel: dict[int, _Served] = {}
        self._lock = threading.Lock()  # guards kept messages, counts and client sets
        self._server: Any = None
        self._context: Any = None

    # Life cycle ----------------------------------------------------------------------------

    @property
    def running(self) -> bool:
        """Return whether the server is up."""
        return self._server is not None

    @property
    def port(self) -> int:
        """Return the port the server listens on (the chosen one for port 0), 0 if stopped."""
        return int(self._server.port) if self._server is not None else 0

    @property
    def url(self) -> str:
        """Return the address a Foxglove client connects to, ``ws://host:port``."""
        return f'ws://{self.host}:{self.port or self.requested_port}'

    @property
    def topics(self) -> list[str]:
        """Return the resolved names of the topics served (empty before ``start``)."""
        return sorted(self._served)

    def start(self) -> None:
        """
        Bind the server, create the channels and subscribe the topics (nothing if running).

        A topic whose message definition is not in the ament index is left out, logged and
        listed in ``skipped``.

        :raises PortInUseError: if the port is taken.
        :raises RuntimeError: for another failure of the SDK's server (its message).
        """
        if self._server is not None:
            return
        self._context = foxglove.Context()
        try:
            self._server = foxglove.start_server(
                name=SERVER_NAME, host=self.host, port=self.requested_port,
                server_listener=_Listener(self), context=self._context)
        except RuntimeError as error:
            self._context = None
            if 'in use' in str(error).lower():
                raise PortInUseError(self.host, self.requested_port) from None
            raise
        for topic in self._topics:
            self._serve(topic)
        self.node.get_logger().info(
            f'Foxglove bridge on {self.url}: {len(self._served)} topics'
            + (f', skipped {", ".join(sorted(self.skipped))}' if self.skipped else ''))

    def _serve(self, topic: BridgedTopic) -> None:
        resolved = self.node.resolve_topic_name(topic.name)
        try:
            name = type_name(topic.msg_type)
            encoding, text = message_definition(name)
        except (ValueError, DefinitionNotFoundError) as error:
            self.skipped[resolved] = str(error)
            self.node.get_logger().warning(f'Foxglove bridge: not serving {resolved}: {error}')
            return
        schema = foxglove.Schema(name=name, encoding=encoding, data=text.encode('utf-8'))
        channel = foxglove.Channel(resolved, schema=schema, message_encoding=MESSAGE_ENCODING,
                                   context=self._context)
        served = _Served(topic, channel)
        with self._lock:
            self._served[resolved] = served
            self._by_channel[channel.id()] = served
        served.subscription = self.node.create_subscription(
            topic.msg_type, topic.name, self._callback(served), topic.qos, raw=True)

    def stop(self) -> None:
        """Unsubscribe, close the channels and the server, and free the port (idempotent)."""
        server, self._server = self._server, None
        with self._lock:
            served, self._served, self._by_channel = list(self._served.values()), {}, {}
        for entry in served:
            if entry.subscription is not None:
                self.node.destroy_subscription(entry.subscription)
        if server is not None:
            port = int(server.port)
            server.stop()
            if not _wait_port_free(self.host, port, PORT_RELEASE_TIMEOUT):
                self.node.get_logger().warning(
                    f'Foxglove bridge: port {port} still taken {PORT_RELEASE_TIMEOUT} s '
                    'after the server stopped')
        for entry in served:
            entry.channel.close()
        self._context = None
        self.skipped = {}

    def __enter__(self) -> 'FoxgloveBridge':
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    # State ---------------------------------------------------------------------------------

    def received(self, topic: str) -> int:
        """Return how many messages of a topic (resolved name) came from ROS so far."""
        with self._lock:
            served = self._served.get(topic)
            return served.received if served is not None else 0

    def subscribers(self, topic: str) -> int:
        """Return how many Foxglove clients are subscribed to a topic (resolved name)."""
        with self._lock:
            served = self._served.get(topic)
            return len(served.clients) if served is not None else 0

    # Messages ------------------------------------------------------------------------------

    def _callback(self, served: _Served):
        def _on_message(data: bytes, info: dict) -> None:
            payload = bytes(data)
            log_time = info.get('received_timestamp') or time.time_ns()
            with self._lock:
                if served.channel.id() not in self._by_channel:
                    return  # stopped while the message was on its way
                served.received += 1
                if served.kept.maxlen:
                    served.kept.append((payload, log_time))
            # Logged outside the lock, so that this thread never holds it while inside the
            # SDK: a client subscribing now either gets this message here or in the replay
            # (the kept messages already include it), never only an older one.
            served.channel.log(payload, log_time=log_time)
        return _on_message

    def _on_subscribe(self, client_id: int, channel_id: int) -> None:
        """Log the kept messages of a channel again, for a client that just subscribed."""
        with self._lock:
            served = self._by_channel.get(channel_id)
            if served is None:
                return
            served.clients.add(client_id)
            # Under the lock: a newer message cannot be logged before this older replay
            # reaches the client and leave it with the older state.
            for data, log_time in served.kept:
                served.channel.log(data, log_time=log_time)

    def _on_unsubscribe(self, client_id: int, channel_id: int) -> None:
        with self._lock:
            served = self._by_channel.get(channel_id)
            if served is not None:
                served.clients.discard(client_id)


class _Listener(ServerListener):
    """The SDK's ``ServerListener``: subscriptions to the bridge (called on SDK threads)."""

    def __init__(self, bridge: FoxgloveBridge):
        self._bridge = bridge

    def on_subscribe(self, client, channel) -> None:
        """Replay a latched channel's kept messages to the new subscriber."""
        self._bridge._on_subscribe(client.id, channel.id)

    def on_unsubscribe(self, client, channel) -> None:
        """Forget the client's subscription (also called when it disconnects)."""
        self._bridge._on_unsubscribe(client.id, channel.id)
