"""
Record ESNI topics into an MCAP file that Foxglove and ``ros2 bag`` open.

The file follows the MCAP ``ros2`` profile the way rosbag2's MCAP storage plugin (Jazzy)
writes it:

- messages are the serialized CDR bytes as received (``raw=True`` subscriptions), message
  encoding ``cdr``, log time = receive time, publish time = the publisher's source time;
- one schema per type, named ``pkg/msg/Type``, encoding ``ros2msg``, holding the full
  definition: the type's ``.msg`` text, then for each nested type (depth first, each once,
  sorted by name within a file) a line of 80 ``=``, a line ``MSG: pkg/Type`` and its text,
  read from ``share/<pkg>/msg/`` of the ament index (``AMENT_PREFIX_PATH``) by
  ``esni_ros.schemas``, which esni_web's Foxglove bridge shares;
- channel metadata ``offered_qos_profiles`` (the publishers' QoS as rosbag2 serializes it,
  YAML with policy names) and ``topic_type_hash`` (``RIHS01_...``).

Subscriptions ask for what every publisher offers, like ``ros2 bag record``: reliable if all
publishers are reliable, transient local if all are, so the last message of a latched topic
is recorded even when it was published before recording began. The graph is searched again
every ``DISCOVERY_PERIOD`` seconds, so topics that appear later are recorded too.
"""

import os
import threading
import time
from typing import Callable, Iterable, Optional

from esni_bringup.ros2cli.api import import_interface, is_hidden_name
from esni_bringup.ros2cli.direct import subscription_qos
from esni_ros.schemas import message_definition
from esni_ros.topic_snapshot import RosSession
from mcap.writer import CompressionType, Writer
from rclpy.qos import QoSProfile

PROFILE = 'ros2'
MESSAGE_ENCODING = 'cdr'
LIBRARY = 'esni-recorder/0.1.0'
ROSBAG2_METADATA = 'rosbag2'
DISCOVERY_PERIOD = 0.25  # [s] how often the graph is searched for new topics


# QoS -----------------------------------------------------------------------------------

def _duration_yaml(duration, indent: str) -> str:
    nanoseconds = int(duration.nanoseconds)
    seconds, rest = divmod(nanoseconds, 1_000_000_000)
    return f'{indent}  sec: {seconds}\n{indent}  nsec: {rest}'


def _policy_name(policy) -> str:
    """Return rmw's string for a QoS policy value (``keep_last``, ``transient_local``)."""
    return policy.short_key if hasattr(policy, 'short_key') else str(policy).lower()


def qos_profiles_yaml(profiles: Iterable[QoSProfile]) -> str:
    """
    Return QoS profiles as rosbag2 serializes ``offered_qos_profiles`` (metadata version 9).

    A YAML sequence of mappings: history, depth, reliability, durability, deadline,
    lifespan, liveliness, liveliness_lease_duration ({sec, nsec}) and
    avoid_ros_namespace_conventions; policies by name; ``[]`` for no profile.
    """
    entries = []
    for profile in profiles:
        entries.append('\n'.join([
            f'- history: {_policy_name(profile.history)}',
            f'  depth: {int(profile.depth)}',
            f'  reliability: {_policy_name(profile.reliability)}',
            f'  durability: {_policy_name(profile.durability)}',
            '  deadline:', _duration_yaml(profile.deadline, '  '),
            '  lifespan:', _duration_yaml(profile.lifespan, '  '),
            f'  liveliness: {_policy_name(profile.liveliness)}',
            '  liveliness_lease_duration:',
            _duration_yaml(profile.liveliness_lease_duration, '  '),
            '  avoid_ros_namespace_conventions: '
            f'{"true" if profile.avoid_ros_namespace_conventions else "false"}']))
    return '\n'.join(entries) if entries else '[]'


# Topic selection -----------------------------------------------------------------------

def default_topic_filter(topic: str) -> bool:
    """Return whether ``esni record`` records a topic by default: ``/esni/*`` and ``/map``."""
    return (topic == '/map' or topic.startswith('/esni/')) and not is_hidden_name(topic)


# The MCAP side ---------------------------------------------------------------------------

def ros_distro() -> str:
    """Return the ROS distribution: ``ROS_DISTRO``, else the one the wheels are (jazzy)."""
    return os.environ.get('ROS_DISTRO') or 'jazzy'


class McapTopicWriter:
    """
    Write raw CDR messages of ROS 2 topics into an MCAP file (``ros2`` profile).

    Not thread-safe by itself: ``Recorder`` calls it from one executor thread.
    """

    def __init__(self, path: str, compression: Optional[CompressionType] = None,
                 prefixes: Optional[Iterable[str]] = None):
        """Open ``path`` for writing (its directory is created)."""
        directory = os.path.dirname(os.path.abspath(path))
        os.makedirs(directory, exist_ok=True)
        self.path = path
        self._prefixes = None if prefixes is None else list(prefixes)
        self._stream = open(path, 'wb')
        if compression is None:
            compression = _best_compression()
        self._writer = Writer(self._stream, compression=compression)
        self._writer.start(profile=PROFILE, library=LIBRARY)
        # As rosbag2's MCAP plugin writes it: `ros2 bag info` shows the distro from here.
        self._writer.add_metadata(ROSBAG2_METADATA, {'ROS_DISTRO': ros_distro()})
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self.types: dict[str, str] = {}
        self.counts: dict[str, int] = {}
        self.first_time: Optional[int] = None
        self.last_time: Optional[int] = None
        self._closed = False

    def add_topic(self, topic: str, type_name: str, offered_qos: str = '[]',
                  type_hash: str = '') -> None:
        """
        Register a topic (its channel, and its type's schema once per type).

        :raises esni_ros.schemas.DefinitionNotFoundError: if the type's definition is not in the
            ament index.
        """
        if topic in self._channels:
            return
        schema_id = self._schemas.get(type_name)
        if schema_id is None:
            encoding, text = message_definition(type_name, self._prefixes)
            schema_id = self._writer.register_schema(name=type_name, encoding=encoding,
                                                     data=text.encode('utf-8'))
            self._schemas[type_name] = schema_id
        metadata = {'offered_qos_profiles': offered_qos, 'topic_type_hash': type_hash}
        self._channels[topic] = self._writer.register_channel(
            topic=topic, message_encoding=MESSAGE_ENCODING, schema_id=schema_id,
            metadata=metadata)
        self.types[topic] = type_name
        self.counts[topic] = 0

    def write(self, topic: str, data: bytes, log_time: int,
              publish_time: Optional[int] = None) -> None:
        """Write one serialized message of a registered topic (times in ns since epoch)."""
        if self._closed:
            return
        sequence = self.counts[topic]
        self._writer.add_message(channel_id=self._channels[topic], log_time=int(log_time),
                                 data=bytes(data), sequence=sequence,
                                 publish_time=int(publish_time or log_time))
        self.counts[topic] = sequence + 1
        if self.first_time is None or log_time < self.first_time:
            self.first_time = log_time
        if self.last_time is None or log_time > self.last_time:
            self.last_time = log_time

    def close(self) -> None:
        """Write the summary and footer and close the file (idempotent)."""
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
        finally:
            self._stream.close()


def _best_compression() -> CompressionType:
    """Return zstd when the zstandard module is there (maps compress well), else none."""
    try:
        import zstandard  # noqa: F401
    except ImportError:
        return CompressionType.NONE
    return CompressionType.ZSTD


# The ROS side ------------------------------------------------------------------------------

class Recorder:
    """
    Subscribe every selected topic on a node (raw CDR) and write it to an MCAP file.

    Call ``discover()`` now and then (``esni record`` does it on a timer); each new topic
    with a single type is subscribed with the QoS its publishers offer.
    """

    def __init__(self, node, writer: McapTopicWriter,
                 topic_filter: Callable[[str], bool] = default_topic_filter,
                 log: Callable[[str], None] = print):
        """Record on ``node`` into ``writer`` the topics for which ``topic_filter`` holds."""
        self.node = node
        self.writer = writer
        self.topic_filter = topic_filter
        self.log = log
        self._subscriptions: dict[str, object] = {}
        self._skipped: set[str] = set()
        self._lock = threading.Lock()

    @property
    def topics(self) -> list[str]:
        """Return the topics subscribed so far."""
        return sorted(self._subscriptions)

    def discover(self) -> list[str]:
        """Subscribe every new matching topic that has a publisher; return the new ones."""
        new = []
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._subscriptions or topic in self._skipped:
                continue
            if not self.topic_filter(topic):
                continue
            if len(types) != 1:
                self.log(f'skipping {topic}: more than one type ({", ".join(types)})')
                self._skipped.add(topic)
                continue
            publishers = self.node.get_publishers_info_by_topic(topic)
            if not publishers:
                continue  # only subscribers so far: the offered QoS is not known yet
            if self._subscribe(topic, types[0], publishers):
                new.append(topic)
        return new

    def _subscribe(self, topic: str, type_name: str, publishers) -> bool:
        try:
            msg_type = import_interface(type_name)
            offered = [info.qos_profile for info in publishers]
            type_hash = str(publishers[0].topic_type_hash)
            self.writer.add_topic(topic, type_name, qos_profiles_yaml(offered),
                                  '' if type_hash == 'INVALID' else type_hash)
        except (ValueError, LookupError) as error:
            self.log(f'skipping {topic}: {error}')
            self._skipped.add(topic)
            return False
        qos, _ = subscription_qos(offered, depth=100)  # as ros2 bag record chooses
        self._subscriptions[topic] = self.node.create_subscription(
            msg_type, topic, self._callback(topic), qos, raw=True)
        self.log(f'recording {topic} ({type_name}, {_policy_name(qos.reliability)}, '
                 f'{_policy_name(qos.durability)})')
        return True

    def _callback(self, topic: str) -> Callable:
        def _on_message(data: bytes, info: dict) -> None:
            received = info.get('received_timestamp') or time.time_ns()
            with self._lock:
                self.writer.write(topic, data, received, info.get('source_timestamp'))
        return _on_message

    def stop(self) -> None:
        """Destroy the subscriptions (messages already taken are written)."""
        with self._lock:
            for subscription in self._subscriptions.values():
                self.node.destroy_subscription(subscription)


def summary(writer: McapTopicWriter) -> str:
    """Return a table of the recorded topics: name, type, message count; and the totals."""
    lines = []
    if writer.counts:
        width = max(len(topic) for topic in writer.counts)
        for topic in sorted(writer.counts):
            lines.append(f'  {topic:<{width}}  {writer.counts[topic]:>6}  {writer.types[topic]}')
    total = sum(writer.counts.values())
    span = 0.0
    if writer.first_time is not None:
        span = (writer.last_time - writer.first_time) / 1e9
    lines.append(f'{total} messages on {len(writer.counts)} topics over {span:.1f} s '
                 f'in {writer.path}')
    return '\n'.join(lines)


def record(output: str, duration: Optional[float] = None,
           topics: Optional[list[str]] = None, log: Callable[[str], None] = print,
           session: Optional[RosSession] = None,
           on_ready: Optional[Callable[[], None]] = None) -> McapTopicWriter:
    """
    Record until ``duration`` seconds passed, or Ctrl-C / SIGTERM; return the closed writer.

    :param output: the MCAP file to write.
    :param topics: record exactly these topics (when they appear); default: every ``/esni/*``
        topic and ``/map``.
    :param session: the ROS session to record in (default: a new one, closed at the end).
    :param on_ready: called once the file is open, before the first discovery.
    """
    wanted = None if not topics else {t if t.startswith('/') else '/' + t for t in topics}
    topic_filter = default_topic_filter if wanted is None else (lambda name: name in wanted)
    if session is None:
        with RosSession('esni_record') as own:
            return record(output, duration, topics, log, own, on_ready)
    writer = McapTopicWriter(output)
    try:
        recorder = Recorder(session.node, writer, topic_filter, log)
        if on_ready is not None:
            on_ready()
        recorder.discover()
        timer = session.node.create_timer(DISCOVERY_PERIOD, recorder.discover)
        session.spin_until(None if duration is None else time.monotonic() + duration)
        session.node.destroy_timer(timer)
        session.drain()  # what is already delivered is written too
        recorder.stop()
    finally:
        writer.close()
    return writer


# Reading back ----------------------------------------------------------------------------

def _summary(stream):
    """Return the summary of an MCAP stream, or None if it has none (a recording cut short)."""
    from mcap.reader import make_reader
    try:
        return make_reader(stream).get_summary()
    except Exception:  # noqa: B902  the reader raises its own and struct errors on a bad end
        return None
    finally:
        stream.seek(0)


def _scan(stream):
    """Yield ``(schema, channel, message)`` in file order, up to where a cut file ends."""
    from mcap.reader import NonSeekingReader
    iterator = NonSeekingReader(stream).iter_messages()
    while True:
        try:
            item = next(iterator)
        except StopIteration:
            return
        except Exception:  # noqa: B902  a truncated last record ends the file
            return
        yield item


def topic_counts(path: str) -> dict[str, tuple[str, int]]:
    """
    Return ``topic -> (type, message count)`` of an MCAP file, from its summary.

    Files without a readable summary (a recording cut short) are scanned up to their end.

    :raises OSError: if the file cannot be read; ``mcap`` errors if it is no MCAP file.
    """
    with open(path, 'rb') as stream:
        summary_record = _summary(stream)
        if summary_record is not None and summary_record.statistics is not None:
            counts = summary_record.statistics.channel_message_counts
            return {channel.topic: (summary_record.schemas[channel.schema_id].name
                                    if channel.schema_id in summary_record.schemas else '',
                                    counts.get(channel_id, 0))
                    for channel_id, channel in summary_record.channels.items()}
        from mcap.reader import read_magic, ReadDataStream
        read_magic(ReadDataStream(stream))  # no MCAP at all: raise
        stream.seek(0)
        result: dict[str, tuple[str, int]] = {}
        for schema, channel, _ in _scan(stream):
            name, count = result.get(channel.topic, (schema.name if schema else '', 0))
            result[channel.topic] = (name, count + 1)
    return result


def iter_recording(path: str, topics: Optional[Iterable[str]] = None):
    """
    Yield ``(topic, type name, log time [ns], message)`` from an MCAP file in log-time order.

    Messages are deserialized with the installed ROS types (``rclpy.serialization``);
    messages of a type that cannot be imported are yielded as their raw CDR bytes. A file cut
    short (no summary) is read in file order up to its end.
    """
    from mcap.reader import make_reader
    from rclpy.serialization import deserialize_message
    classes: dict[str, object] = {}
    wanted = None if topics is None else set(topics)
    with open(path, 'rb') as stream:
        if _summary(stream) is not None:
            items = make_reader(stream).iter_messages(topics=topics)
        else:
            items = _scan(stream)
        for schema, channel, message in items:
            if wanted is not None and channel.topic not in wanted:
                continue
            name = schema.name if schema is not None else ''
            if name not in classes:
                try:
                    classes[name] = import_interface(name)
                except ValueError:
                    classes[name] = None
            msg_type = classes[name]
            value = message.data if msg_type is None else \
                deserialize_message(message.data, msg_type)
            yield channel.topic, name, message.log_time, value
