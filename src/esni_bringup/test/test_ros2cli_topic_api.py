"""
Unit tests of ``api.topic`` (ros2 topic info|type|find|hz|bw) and ``api.bag`` (ros2 bag info).

Exact texts, as ros2topic, rclpy's ``TopicEndpointInfo`` and rosbag2 (Jazzy) print them; the
hz and bw statistics against the definitions (hypothesis).
"""

import math
import os
import time

from esni_bringup.recording import McapTopicWriter, ros_distro
from esni_bringup.ros2cli.api import bag, topic
from esni_bringup.ros2cli.api.graph import Endpoint, Graph, QosInfo
from hypothesis import given, settings, strategies as st
from mcap.writer import CompressionType, MCAP0_MAGIC, Writer
import pytest
from rclpy.duration import Duration, Infinite
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.topic_endpoint_info import TopicEndpointInfo, TopicEndpointTypeEnum
from rclpy.type_hash import TypeHash

HASH = 'RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18'
GID = (1, 15, 120, 253, 169, 38, 108, 161, 0, 0, 0, 0, 0, 0, 7, 3)

PUBLISHER = Endpoint(node_name='talker', node_namespace='/esni', topic_type='std_msgs/msg/String',
                     endpoint_type='PUBLISHER', gid=GID, topic_type_hash=HASH,
                     qos=QosInfo(reliability='RELIABLE', durability='TRANSIENT_LOCAL',
                                 history='UNKNOWN', depth=0))
SUBSCRIPTION = Endpoint(node_name='listener', node_namespace='/', topic_type='std_msgs/msg/String',
                        endpoint_type='SUBSCRIPTION', gid=GID[:15] + (4,), topic_type_hash=HASH,
                        qos=QosInfo(reliability='BEST_EFFORT', durability='VOLATILE',
                                    history='KEEP_LAST', depth=7, lifespan_ns=2_000_000_000,
                                    deadline_ns=5, liveliness='MANUAL_BY_TOPIC',
                                    liveliness_lease_duration_ns=None))
GRAPH = Graph(topics=[('/chatter', ['std_msgs/msg/String']),
                      ('/mixed', ['std_msgs/msg/String', 'std_msgs/msg/Int32']),
                      ('/_hidden/x', ['std_msgs/msg/String']),
                      ('/map', ['nav_msgs/msg/OccupancyGrid'])],
              endpoints={'/chatter': [SUBSCRIPTION, PUBLISHER]})


# --- info -----------------------------------------------------------------------------------

def _rclpy_endpoint(endpoint: Endpoint, **qos) -> TopicEndpointInfo:
    return TopicEndpointInfo(
        node_name=endpoint.node_name, node_namespace=endpoint.node_namespace,
        topic_type=endpoint.topic_type,
        topic_type_hash=TypeHash(version=1, value=bytes.fromhex(HASH[len('RIHS01_'):])),
        endpoint_type=TopicEndpointTypeEnum[endpoint.endpoint_type],
        endpoint_gid=list(endpoint.gid), qos_profile=QoSProfile(**qos))


def test_endpoint_text_is_rclpys_topic_endpoint_info():
    expected_publisher = _rclpy_endpoint(
        PUBLISHER, history=HistoryPolicy.UNKNOWN, depth=0,
        reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL,
        lifespan=Infinite, deadline=Infinite, liveliness=LivelinessPolicy.AUTOMATIC,
        liveliness_lease_duration=Infinite)
    assert topic.endpoint_text(PUBLISHER) == str(expected_publisher)
    expected_subscription = _rclpy_endpoint(
        SUBSCRIPTION, history=HistoryPolicy.KEEP_LAST, depth=7,
        reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE,
        lifespan=Duration(seconds=2), deadline=Duration(nanoseconds=5),
        liveliness=LivelinessPolicy.MANUAL_BY_TOPIC, liveliness_lease_duration=Infinite)
    assert topic.endpoint_text(SUBSCRIPTION) == str(expected_subscription)


def test_info_text():
    assert topic.topic_info_text(GRAPH, '/chatter') == (
        'Type: std_msgs/msg/String\nPublisher count: 1\nSubscription count: 1\n')
    assert topic.topic_info_text(GRAPH, '/mixed') == (
        "Type: ['std_msgs/msg/String', 'std_msgs/msg/Int32']\n"
        'Publisher count: 0\nSubscription count: 0\n')


def test_info_verbose_text():
    assert topic.topic_info_text(GRAPH, '/chatter', verbose=True) == f"""\
Type: std_msgs/msg/String

Publisher count: 1

Node name: talker
Node namespace: /esni
Topic type: std_msgs/msg/String
Topic type hash: {HASH}
Endpoint type: PUBLISHER
GID: 01.0f.78.fd.a9.26.6c.a1.00.00.00.00.00.00.07.03
QoS profile:
  Reliability: RELIABLE
  History (Depth): UNKNOWN
  Durability: TRANSIENT_LOCAL
  Lifespan: Infinite
  Deadline: Infinite
  Liveliness: AUTOMATIC
  Liveliness lease duration: Infinite

Subscription count: 1

Node name: listener
Node namespace: /
Topic type: std_msgs/msg/String
Topic type hash: {HASH}
Endpoint type: SUBSCRIPTION
GID: 01.0f.78.fd.a9.26.6c.a1.00.00.00.00.00.00.07.04
QoS profile:
  Reliability: BEST_EFFORT
  History (Depth): KEEP_LAST (7)
  Durability: VOLATILE
  Lifespan: 2000000000 nanoseconds
  Deadline: 5 nanoseconds
  Liveliness: MANUAL_BY_TOPIC
  Liveliness lease duration: Infinite

"""


@pytest.mark.parametrize('name', ['chatter', '/chatte', '/nothing'])
def test_info_of_an_unknown_topic(name):
    # The name is matched as given: ros2topic's info does not expand 'chatter'.
    with pytest.raises(topic.UnknownTopic) as raised:
        topic.topic_info_text(GRAPH, name)
    assert str(raised.value) == f"Unknown topic '{name}'"


def test_info_shows_hidden_topics():
    assert topic.topic_info_text(GRAPH, '/_hidden/x').startswith('Type: std_msgs/msg/String\n')


# --- type / find ----------------------------------------------------------------------------

def test_type():
    assert topic.topic_types(GRAPH.topics, '/chatter') == ['std_msgs/msg/String']
    assert topic.topic_types(GRAPH.topics, '/mixed') == ['std_msgs/msg/String',
                                                         'std_msgs/msg/Int32']
    assert topic.topic_types(GRAPH.topics, '/nothing') is None
    assert topic.topic_types(GRAPH.topics, '/_hidden/x') is None
    assert topic.topic_types(GRAPH.topics, '/_hidden/x', include_hidden=True) == [
        'std_msgs/msg/String']


def test_find():
    assert topic.find_topics(GRAPH.topics, 'std_msgs/msg/String') == ['/chatter', '/mixed']
    assert topic.find_topics(GRAPH.topics, 'std_msgs/msg/String', include_hidden=True) == [
        '/chatter', '/mixed', '/_hidden/x']
    assert topic.find_topics(GRAPH.topics, 'std_msgs/msg/Int32') == ['/mixed']
    # The full name only, as ros2topic compares it.
    assert topic.find_topics(GRAPH.topics, 'std_msgs/String') == []


# --- hz -------------------------------------------------------------------------------------

def _feed(window: topic.HzWindow, times: list[int]) -> list:
    """Add each time and ask for a report after it, as the verb does; return the reports."""
    reports = []
    for now in times:
        window.add(now)
        report = window.report()
        if report is not None:
            reports.append(report)
    return reports


def test_hz_reports_once_a_second_of_messages():
    start = 1_700_000_000 * 10**9
    times = [start + index * 100_000_000 for index in range(32)]  # 10 Hz for 3.1 s
    reports = _feed(topic.HzWindow(), times)
    # The first interval starts the 1 s clock (at message 2, t = 0.1 s): reports at 1.1 s,
    # 2.1 s and 3.1 s, over 11, 21 and 31 intervals.
    assert [report.window for report in reports] == [11, 21, 31]
    assert reports[0].text() == ('average rate: 10.000\n'
                                 '\tmin: 0.100s max: 0.100s std dev: 0.00000s window: 11')


def test_hz_text_of_uneven_intervals():
    report = topic.HzReport(rate=1e9 / 150_000_000, min_delta=100_000_000,
                            max_delta=200_000_000, std_dev=50_000_000.0, window=2)
    assert report.text() == ('average rate: 6.667\n'
                             '\tmin: 0.100s max: 0.200s std dev: 0.05000s window: 2')


def test_hz_window_keeps_the_last_intervals():
    window = topic.HzWindow(window_size=3)
    _feed(window, [10**9 * t for t in (1, 2, 4, 7, 11)])
    assert window.intervals == [2 * 10**9, 3 * 10**9, 4 * 10**9]


def test_hz_time_reset():
    window = topic.HzWindow()
    assert window.add(10**9) is None
    assert window.add(2 * 10**9) is None
    assert window.add(0) == 'time has reset, resetting counters'
    assert window.intervals == []
    assert window.add(0) is None  # nothing left to forget: no note
    # A time before the first message (a clock that jumped back) starts again from it.
    window.add(5 * 10**8)
    assert window.intervals == []


def test_hz_window_must_be_positive():
    with pytest.raises(ValueError, match='window_size must be positive'):
        topic.HzWindow(0)


@settings(max_examples=200, deadline=None)
@given(intervals=st.lists(st.integers(min_value=1, max_value=3 * 10**9), min_size=1,
                          max_size=60),
       window_size=st.integers(min_value=1, max_value=20))
def test_hz_statistics_are_over_the_window(intervals, window_size):
    times = [10**9]
    for interval in intervals:
        times.append(times[-1] + interval)
    reports = _feed(topic.HzWindow(window_size), times)
    # A report is due whenever 1 s or more passed since the last one (the first interval's
    # end starts the clock).
    last, due = times[1], []
    for index in range(2, len(times)):
        if times[index] >= last + 10**9:
            due.append(index)
            last = times[index]
    assert len(reports) == len(due)
    for report, index in zip(reports, due):
        window = intervals[:index][-window_size:]
        mean = sum(window) / len(window)
        assert report.window == len(window)
        assert report.rate == pytest.approx(1e9 / mean)
        assert (report.min_delta, report.max_delta) == (min(window), max(window))
        assert report.std_dev == pytest.approx(
            math.sqrt(sum((x - mean) ** 2 for x in window) / len(window)), abs=1e-3)


# --- bw -------------------------------------------------------------------------------------

@pytest.mark.parametrize('sizes, span, text', [
    ([16] * 10, 0.8, '200 B/s from 10 messages\n'
                     '\tMessage size mean: 16 B min: 16 B max: 16 B'),
    ([1000, 3000], 2.0, '2.00 KB/s from 2 messages\n'
                        '\tMessage size mean: 2.00 KB min: 1.00 KB max: 3.00 KB'),
    ([400_000, 900_000], 0.5, '2.60 MB/s from 2 messages\n'
                              '\tMessage size mean: 0.65 MB min: 0.40 MB max: 0.90 MB'),
])
def test_bw_text_and_units(sizes, span, text):
    window = topic.BwWindow()
    for index, size in enumerate(sizes):
        window.add(100.0 + index * 0.01, size)
    assert window.report(100.0 + span).text() == text


def test_bw_needs_two_messages_and_forgets_on_a_clock_jump():
    window = topic.BwWindow(window_size=2)
    window.add(10.0, 5)
    assert window.report(11.0) is None
    for now, size in ((11.0, 7), (12.0, 9)):
        window.add(now, size)
    assert (window.sizes, window.times) == ([7, 9], [11.0, 12.0])
    report = window.report(13.0)
    assert (report.bytes_per_s, report.messages, report.mean) == (8.0, 2, 8.0)
    assert window.report(11.0) is None  # now before the oldest: start again
    assert window.sizes == []


@given(size=st.floats(min_value=0, max_value=1e12, allow_nan=False))
def test_size_formatter_unit_follows_the_bandwidth(size):
    text = topic.size_formatter(size)(size)
    unit = 'B' if size < 1000 else 'KB' if size < 1e6 else 'MB'
    assert text.endswith(' ' + unit)


# --- bag info -------------------------------------------------------------------------------

@pytest.fixture
def utc(monkeypatch):
    """Print local times in UTC (rosbag2 prints local time)."""
    monkeypatch.setenv('TZ', 'UTC')
    time.tzset()
    yield
    monkeypatch.undo()
    time.tzset()


@pytest.mark.parametrize('size, text', [
    (0, '0 B'), (1023, '1023 B'), (1024, '1.0 KiB'), (1536, '1.5 KiB'),
    (5 * 1024**2 + 1, '5.0 MiB'), (3 * 1024**3, '3.0 GiB'), (2 * 1024**5, '2048.0 TiB'),
])
def test_file_size(size, text):
    assert bag.format_file_size(size) == text


def test_time_point(utc):
    assert bag.format_time_point(1717416309_000000123) == (
        'Jun  3 2024 12:05:09.000000123 (1717416309.000000123)')
    assert bag.format_seconds(1_249_999_877) == '1.249999877'


def test_bag_info_text(utc):
    metadata = bag.BagMetadata(
        relative_file_paths=['rec.mcap'], bag_size=5133, ros_distro='jazzy',
        starting_time_ns=1717416309_000000123, duration_ns=1_249_999_877, message_count=9,
        topics=[bag.TopicInformation('/map', 'nav_msgs/msg/OccupancyGrid', 'cdr', 1),
                bag.TopicInformation('/esni/segment/_service_event',
                                     'esni_interfaces/srv/Segment_Event', 'cdr', 4),
                bag.TopicInformation('/esni/reply', 'std_msgs/msg/String', 'cdr', 3),
                bag.TopicInformation('/a/_service_event', 'std_srvs/srv/Empty_Event', 'cdr',
                                     1)])
    assert bag.format_bag_metadata(metadata) == """
Files:             rec.mcap
Bag size:          5.0 KiB
Storage id:        mcap
ROS Distro:        jazzy
Duration:          1.249999877s
Start:             Jun  3 2024 12:05:09.000000123 (1717416309.000000123)
End:               Jun  3 2024 12:05:10.250000000 (1717416310.250000000)
Messages:          4
Topic information: Topic: /esni/reply | Type: std_msgs/msg/String | Count: 3 | \
Serialization Format: cdr
                   Topic: /map | Type: nav_msgs/msg/OccupancyGrid | Count: 1 | \
Serialization Format: cdr
Service:           2
Service information: Service: /a | Type: std_srvs/srv/Empty | Event Count: 1 | \
Serialization Format: cdr
                     Service: /esni/segment | Type: esni_interfaces/srv/Segment | \
Event Count: 4 | Serialization Format: cdr
"""
    assert bag.topic_names(metadata) == ['/esni/reply', '/map']


def test_empty_bag_info_text(utc):
    assert bag.format_bag_metadata(bag.BagMetadata(['a.mcap'], 303)) == """
Files:             a.mcap
Bag size:          303 B
Storage id:        mcap
ROS Distro:        unknown
Duration:          0.000000000s
Start:             Jan  1 1970 00:00:00.000000000 (0.000000000)
End:               Jan  1 1970 00:00:00.000000000 (0.000000000)
Messages:          0
Topic information: 
Service:           0
Service information: """  # noqa: W291  rosbag2 ends the label lines with their space


STRING_CDR = b'\x00\x01\x00\x00\x03\x00\x00\x00hi\x00'


def _record(path: str, truncate: bool = False) -> None:
    """Write a small recording with esni's recorder (the recording module's writer)."""
    writer = McapTopicWriter(path, compression=CompressionType.NONE)
    writer.add_topic('/map', 'nav_msgs/msg/OccupancyGrid')
    writer.add_topic('/esni/reply', 'std_msgs/msg/String')
    writer.add_topic('/esni/never', 'std_msgs/msg/String')
    for index in range(3):
        writer.write('/esni/reply', STRING_CDR, 1717416309_000000123 + index * 500_000_000)
    writer.write('/map', bytes(60), 1717416310_250000000)
    writer.close()
    if truncate:
        with open(path, 'rb+') as stream:
            stream.truncate(os.path.getsize(path) - 200)  # the summary and footer lost


@pytest.mark.parametrize('truncate', [False, True])
def test_read_a_recording(tmp_path, truncate):
    path = str(tmp_path / 'rec.mcap')
    _record(path, truncate)
    metadata = bag.read_mcap_metadata(path)
    assert metadata.relative_file_paths == [path]
    assert metadata.bag_size == os.path.getsize(path)
    assert (metadata.storage_identifier, metadata.ros_distro) == ('mcap', ros_distro())
    assert metadata.starting_time_ns == 1717416309_000000123
    assert metadata.duration_ns == 1_249_999_877
    assert metadata.message_count == 4
    assert sorted(metadata.topics, key=lambda t: t.name) == [
        bag.TopicInformation('/esni/never', 'std_msgs/msg/String', 'cdr', 0),
        bag.TopicInformation('/esni/reply', 'std_msgs/msg/String', 'cdr', 3),
        bag.TopicInformation('/map', 'nav_msgs/msg/OccupancyGrid', 'cdr', 1)]


def test_ros_distro_from_the_rosbag2_metadata_record(tmp_path):
    path = tmp_path / 'rosbag2.mcap'
    with open(path, 'wb') as stream:
        writer = Writer(stream)
        writer.start(profile='ros2', library='test')
        writer.add_metadata('other', {'ROS_DISTRO': 'humble'})
        writer.add_metadata('rosbag2', {'ROS_DISTRO': 'jazzy'})
        writer.finish()
    metadata = bag.read_mcap_metadata(str(path))
    assert (metadata.ros_distro, metadata.message_count, metadata.topics) == ('jazzy', 0, [])


def test_not_an_mcap_file(tmp_path):
    path = tmp_path / 'x.mcap'
    path.write_text('hello\n')
    with pytest.raises(ValueError, match='is not a readable MCAP file'):
        bag.read_mcap_metadata(str(path))


@pytest.mark.parametrize('content', [
    MCAP0_MAGIC,  # the seek to the footer fails: [Errno 22] Invalid argument
    MCAP0_MAGIC + b'\x01\x05\x00',  # a record cut in its length
    MCAP0_MAGIC * 8,  # long enough for a footer, but none there
])
def test_a_file_with_only_the_mcap_magic_names_the_file(tmp_path, content):
    path = tmp_path / 'magic.mcap'
    path.write_bytes(content)
    with pytest.raises(ValueError, match=f"^'{path}' is not a readable MCAP file: .+"):
        bag.read_mcap_metadata(str(path))
