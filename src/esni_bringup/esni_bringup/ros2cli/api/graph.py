"""
The ROS graph as plain data: what every graph verb reads, from a daemon or a direct node.

A ``Graph`` is one snapshot: the nodes with their publishers, subscribers, service servers and
clients and action servers and clients; the topics, services and actions with their types;
and each topic's endpoints with their QoS. It is made of lists, strings and numbers only, so
that the daemon can send it as JSON (``to_json``/``from_json``) and the verbs' output can be
unit-tested without rclpy. ``graph_settled`` decides when discovery has filled it.
"""

from dataclasses import asdict, dataclass, field
import json
from typing import Optional, Sequence

NamesAndTypes = list[tuple[str, list[str]]]
"""``[(name, [type, ...]), ...]``, as rclpy's ``get_*_names_and_types`` return them."""


@dataclass(frozen=True)
class QosInfo:
    """An endpoint's QoS as the graph reports it (policy names as rclpy's enums spell them)."""

    reliability: str = 'RELIABLE'
    durability: str = 'VOLATILE'
    history: str = 'UNKNOWN'
    depth: int = 0
    lifespan_ns: Optional[int] = None
    """None: infinite (also for the deadline and the lease duration)."""
    deadline_ns: Optional[int] = None
    liveliness: str = 'AUTOMATIC'
    liveliness_lease_duration_ns: Optional[int] = None


@dataclass(frozen=True)
class Endpoint:
    """One publisher or subscription of a topic (rclpy's ``TopicEndpointInfo``)."""

    node_name: str
    node_namespace: str
    topic_type: str
    endpoint_type: str
    """``PUBLISHER`` or ``SUBSCRIPTION``."""
    gid: tuple[int, ...] = ()
    topic_type_hash: str = ''
    qos: QosInfo = field(default_factory=QosInfo)


@dataclass(frozen=True)
class NodeInfo:
    """One node of the graph and its endpoints, each ``(name, [types])``, sorted by name."""

    name: str
    namespace: str
    publishers: NamesAndTypes = field(default_factory=list)
    subscribers: NamesAndTypes = field(default_factory=list)
    service_servers: NamesAndTypes = field(default_factory=list)
    service_clients: NamesAndTypes = field(default_factory=list)
    action_servers: NamesAndTypes = field(default_factory=list)
    action_clients: NamesAndTypes = field(default_factory=list)

    @property
    def full_name(self) -> str:
        """Return ``/namespace/name`` (``/name`` in the root namespace)."""
        return full_node_name(self.name, self.namespace)


@dataclass(frozen=True)
class Graph:
    """A snapshot of the ROS graph; see the module docstring."""

    nodes: list[NodeInfo] = field(default_factory=list)
    topics: NamesAndTypes = field(default_factory=list)
    services: NamesAndTypes = field(default_factory=list)
    actions: NamesAndTypes = field(default_factory=list)
    endpoints: dict[str, list[Endpoint]] = field(default_factory=dict)
    """Topic name -> its publishers and subscriptions."""

    def node(self, full_name: str) -> Optional[NodeInfo]:
        """Return the node named ``full_name`` (``/ns/name``), or None."""
        return next((node for node in self.nodes if node.full_name == full_name), None)

    def topic_types(self, topic: str) -> Optional[list[str]]:
        """Return the types of ``topic``, or None when the graph does not have it."""
        return next((types for name, types in self.topics if name == topic), None)

    def publishers(self, topic: str) -> list[Endpoint]:
        """Return the publishers of ``topic``."""
        return [e for e in self.endpoints.get(topic, []) if e.endpoint_type == 'PUBLISHER']

    def subscriptions(self, topic: str) -> list[Endpoint]:
        """Return the subscriptions of ``topic``."""
        return [e for e in self.endpoints.get(topic, []) if e.endpoint_type == 'SUBSCRIPTION']

    def to_json(self) -> str:
        """Return the snapshot as JSON text (``from_json`` reads it back)."""
        return json.dumps(asdict(self))

    @classmethod
    def from_json(cls, text: str) -> 'Graph':
        """Read a snapshot written by ``to_json``."""
        data = json.loads(text)
        return cls(
            nodes=[NodeInfo(**{key: _names_and_types(value) if isinstance(value, list)
                               else value for key, value in node.items()})
                   for node in data['nodes']],
            topics=_names_and_types(data['topics']),
            services=_names_and_types(data['services']),
            actions=_names_and_types(data['actions']),
            endpoints={topic: [Endpoint(**{**endpoint, 'gid': tuple(endpoint['gid']),
                                           'qos': QosInfo(**endpoint['qos'])})
                               for endpoint in endpoints]
                       for topic, endpoints in data['endpoints'].items()})


def _names_and_types(items: Sequence) -> NamesAndTypes:
    return [(name, list(types)) for name, types in items]


def full_node_name(name: str, namespace: str) -> str:
    """Return a node's fully qualified name (``/ns`` + ``/`` + name)."""
    return namespace.rstrip('/') + '/' + name


def graph_settled(changes: Sequence[float], now: float, started: float,
                  minimum: float, quiet: float, cap: float) -> bool:
    """
    Return whether discovery has settled: the graph can be read now.

    Discovery of a participant's endpoints arrives in bursts, and a graph read too early
    misses whole nodes (ros2cli's fixed 0.5 s spin did: 6 topics of 12). Settled means at
    least ``minimum`` s since ``started`` and no change for ``quiet`` s, or ``cap`` s
    reached whatever happens.

    :param changes: the times the graph was seen to change [s, monotonic].
    """
    if now - started >= cap:
        return True
    last_change = max(changes, default=started)
    return now - started >= minimum and now - last_change >= quiet
