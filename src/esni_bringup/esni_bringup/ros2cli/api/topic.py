"""
Pure logic of ``ros2 topic info|type|find|hz|bw``: text from a ``Graph``, and statistics.

Mirrors ros2cli's (Jazzy) ``ros2topic/ros2topic/verb/info.py``, ``type.py``, ``find.py``,
``hz.py`` and ``bw.py``, and rclpy's ``TopicEndpointInfo.__str__``
(``rclpy/topic_endpoint_info.py``), which ``ros2 topic info -v`` prints for each endpoint:

- info: ``Type: T`` (a Python list when the topic has several types), ``Publisher count: N``,
  ``Subscription count: N``; with ``-v`` a blank line after each of them and after each
  endpoint block. The name is matched as given (ros2cli does not expand it here);
  ``Unknown topic 'NAME'`` otherwise, hidden topics included.
- type: the topic's types, one a line (exit code 1 for an unknown topic, no text).
- find: the topics having the type among their types, in graph order.
- hz (``ROSTopicHz``): each receive time t [ns] after the first adds ``t - previous`` to a
  window of the last ``window_size`` intervals; a time of 0 (a reset ROS clock) empties it
  and one earlier than the first message restarts it. A report is due once the last message
  came 1 s or more after the one of the previous report (the first message with intervals
  only starts that clock): the rate is 1 / mean interval, with the min, max and population
  standard deviation of the intervals.
- bw (``ROSTopicBandwidth``): the sizes and receive times [s] of the last ``window_size``
  messages; bandwidth = total size / (now - oldest receive time), with the mean, min and max
  size; all printed in the unit the bandwidth calls for (B below 1000 B/s, KB below 1e6,
  else MB; decimal units, as ros2topic does).
"""

from dataclasses import dataclass
import math
from typing import Iterable, Optional, Sequence

from esni_bringup.ros2cli.api import is_hidden_name
from esni_bringup.ros2cli.api.graph import Endpoint, Graph, NamesAndTypes

# ros2topic's hz and bw default windows [messages].
HZ_DEFAULT_WINDOW = 10000
BW_DEFAULT_WINDOW = 100
# hz reports once the newest message is this much later than the one last reported [ns].
HZ_REPORT_PERIOD_NS = 1_000_000_000
TIME_RESET_NOTE = 'time has reset, resetting counters'


class UnknownTopic(ValueError):
    """The graph has no topic of that name (ros2topic's message)."""

    def __init__(self, topic: str):
        super().__init__(f"Unknown topic '{topic}'")
        self.topic = topic


# --- info / type / find ---------------------------------------------------------------------

def _duration_text(nanoseconds: Optional[int]) -> str:
    # rclpy's Duration.__str__: 'Infinite' or 'N nanoseconds'.
    return 'Infinite' if nanoseconds is None else f'{nanoseconds} nanoseconds'


def endpoint_text(endpoint: Endpoint) -> str:
    """Return one endpoint as ``ros2 topic info -v`` prints it (rclpy's TopicEndpointInfo)."""
    qos = endpoint.qos
    history = qos.history if qos.history != 'KEEP_LAST' else f'{qos.history} ({qos.depth})'
    return '\n'.join([
        f'Node name: {endpoint.node_name}',
        f'Node namespace: {endpoint.node_namespace}',
        f'Topic type: {endpoint.topic_type}',
        f'Topic type hash: {endpoint.topic_type_hash}',
        f'Endpoint type: {endpoint.endpoint_type}',
        'GID: ' + '.'.join(format(byte, '02x') for byte in endpoint.gid),
        'QoS profile:',
        f'  Reliability: {qos.reliability}',
        f'  History (Depth): {history}',
        f'  Durability: {qos.durability}',
        f'  Lifespan: {_duration_text(qos.lifespan_ns)}',
        f'  Deadline: {_duration_text(qos.deadline_ns)}',
        f'  Liveliness: {qos.liveliness}',
        f'  Liveliness lease duration: {_duration_text(qos.liveliness_lease_duration_ns)}',
    ])


def topic_info_text(graph: Graph, topic: str, verbose: bool = False) -> str:
    """
    Return what ``ros2 topic info [-v] TOPIC`` prints, newline-terminated.

    :raises UnknownTopic: when the graph has no topic named exactly ``topic``.
    """
    types = graph.topic_types(topic)
    if types is None:
        raise UnknownTopic(topic)
    end = '\n\n' if verbose else '\n'
    type_text = types[0] if len(types) == 1 else str(types)
    parts = [f'Type: {type_text}{end}']
    for label, endpoints in (('Publisher count', graph.publishers(topic)),
                             ('Subscription count', graph.subscriptions(topic))):
        parts.append(f'{label}: {len(endpoints)}{end}')
        if verbose:
            parts.extend(endpoint_text(endpoint) + end for endpoint in endpoints)
    return ''.join(parts)


def topic_types(names_and_types: NamesAndTypes, topic: str,
                include_hidden: bool = False) -> Optional[list[str]]:
    """Return the types ``ros2 topic type`` prints for ``topic``, or None if it is unknown."""
    for name, types in names_and_types:
        if name == topic and (include_hidden or not is_hidden_name(name)):
            return list(types)
    return None


def find_topics(names_and_types: Iterable[tuple[str, Sequence[str]]], type_name: str,
                include_hidden: bool = False) -> list[str]:
    """Return the topics with ``type_name`` among their types (``ros2 topic find``)."""
    return [name for name, types in names_and_types
            if type_name in types and (include_hidden or not is_hidden_name(name))]


# --- hz -------------------------------------------------------------------------------------

@dataclass(frozen=True)
class HzReport:
    """One ``ros2 topic hz`` report; intervals in nanoseconds."""

    rate: float
    """[Hz]"""
    min_delta: int
    max_delta: int
    std_dev: float
    window: int
    """The number of intervals the figures are over."""

    def text(self) -> str:
        """Return the report as ros2topic prints it (two lines, no final newline)."""
        return ('average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %s'
                % (self.rate, self.min_delta * 1e-9, self.max_delta * 1e-9,
                   self.std_dev * 1e-9, self.window))


class HzWindow:
    """
    Receive times of a topic and the rate over the last ``window_size`` intervals.

    ros2topic's ``ROSTopicHz`` for one topic; see the module docstring. Not thread-safe: the
    verb feeds it from its one executor thread.
    """

    def __init__(self, window_size: int = HZ_DEFAULT_WINDOW):
        """:param window_size: how many intervals the rate is computed over (> 0)."""
        if window_size <= 0:
            raise ValueError(f'window_size must be positive, not {window_size}')
        self.window_size = window_size
        self.intervals: list[int] = []
        self._first = -1
        self._last = 0
        self._last_reported = 0

    def add(self, now_ns: int) -> Optional[str]:
        """
        Take one message received at ``now_ns`` [ns]; return a note to print, if any.

        A time of 0 (a ROS clock that was reset) empties the window, with ros2topic's note
        when there was something to forget.
        """
        if now_ns == 0:
            note = TIME_RESET_NOTE if self.intervals else None
            self.intervals = []
            return note
        if self._first < 0 or self._first > now_ns:
            self._first = self._last = now_ns
            self.intervals = []
        else:
            self.intervals.append(now_ns - self._last)
            self._last = now_ns
        if len(self.intervals) > self.window_size:
            self.intervals.pop(0)
        return None

    def report(self) -> Optional[HzReport]:
        """Return the report due now, or None (no interval yet, or less than 1 s since)."""
        if not self.intervals:
            return None
        if self._last_reported == 0:
            self._last_reported = self._last
            return None
        if self._last < self._last_reported + HZ_REPORT_PERIOD_NS:
            return None
        self._last_reported = self._last
        count = len(self.intervals)
        mean = sum(self.intervals) / count
        std_dev = math.sqrt(sum((x - mean) ** 2 for x in self.intervals) / count)
        # As ros2topic: 1 / mean in 1/ns, then scaled (the same float rounding).
        rate = 1. / mean if mean > 0. else 0.0
        return HzReport(rate=rate * 1e9, min_delta=min(self.intervals),
                        max_delta=max(self.intervals), std_dev=std_dev, window=count)


# --- bw -------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BwReport:
    """One ``ros2 topic bw`` report; sizes in bytes."""

    bytes_per_s: float
    messages: int
    mean: float
    min_size: int
    max_size: int

    def text(self) -> str:
        """Return the report as ros2topic prints it (two lines, no final newline)."""
        formatter = size_formatter(self.bytes_per_s)
        mean, min_size, max_size = map(formatter, (self.mean, self.min_size, self.max_size))
        return (f'{formatter(self.bytes_per_s)}/s from {self.messages} messages\n'
                f'\tMessage size mean: {mean} min: {min_size} max: {max_size}')


def size_formatter(bytes_per_s: float):
    """
    Return the function that writes sizes in the unit a bandwidth calls for.

    ros2topic keeps one unit for a whole report: ``B`` (no decimals) below 1000 B/s, ``KB``
    below 1 000 000 B/s, else ``MB`` (two decimals; 1 KB = 1000 B).
    """
    if bytes_per_s < 1000:
        return lambda size: f'{size:.0f} B'
    if bytes_per_s < 1000000:
        return lambda size: f'{size / 1000:.2f} KB'
    return lambda size: f'{size / 1000 / 1000:.2f} MB'


class BwWindow:
    """
    Sizes and receive times of the last ``window_size`` messages of a topic.

    ros2topic's ``ROSTopicBandwidth``; see the module docstring.
    """

    def __init__(self, window_size: int = BW_DEFAULT_WINDOW):
        """:param window_size: how many messages the bandwidth is computed over (> 0)."""
        if window_size <= 0:
            raise ValueError(f'window_size must be positive, not {window_size}')
        self.window_size = window_size
        self.times: list[float] = []
        self.sizes: list[int] = []

    def add(self, now: float, size: int) -> None:
        """Take one message of ``size`` bytes received at ``now`` [s, monotonic]."""
        self.times.append(now)
        self.sizes.append(size)
        if len(self.times) > self.window_size:
            self.times.pop(0)
            self.sizes.pop(0)

    def report(self, now: float) -> Optional[BwReport]:
        """Return the report at ``now`` [s], or None (fewer than two messages, or a clock jump)."""
        if len(self.times) < 2:
            return None
        if now <= self.times[0]:
            self.times, self.sizes = [], []
            return None
        total = sum(self.sizes)
        return BwReport(bytes_per_s=total / (now - self.times[0]), messages=len(self.times),
                        mean=total / len(self.sizes), min_size=min(self.sizes),
                        max_size=max(self.sizes))
