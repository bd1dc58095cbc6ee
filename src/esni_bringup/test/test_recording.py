"""
Tests of ``esni record`` / ``esni replay`` over real DDS, read back with the mcap libraries.

A publisher node in this process publishes a known number of messages; the recorder runs
as ``python -m esni_bringup.cli record`` and is stopped with SIGINT, like a user's Ctrl-C.
"""

import os
import subprocess
import sys
import time

from esni_bringup.recording import default_topic_filter, message_definition, qos_profiles_yaml
from esni_bringup.ros2cli.direct import subscription_qos
from esni_interfaces.msg import SectionMap, TaskStatus
from esni_ros.conversions import grid_to_occupancy, labels_to_section_map, map_info
from esni_ros.qos import EVENTS, LATCHED
from esni_ros.testing import ClientNode, NodeProcess
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
import yaml

REPLIES = 5
STATUSES = 7
SECTION_MAPS = 2
SECTION_NAMES = ['kitchen', 'bedroom', 'bedroom_2']


# Pure parts --------------------------------------------------------------------------------

def test_definition_lists_nested_types_like_rosbag2():
    encoding, text = message_definition('esni_interfaces/msg/SectionMap')
    assert encoding == 'ros2msg'
    assert text.startswith('# A section (room kind)')
    sections = [line for line in text.splitlines() if line.startswith('MSG: ')]
    # Depth first, each type once, a file's dependencies in name order.
    assert sections == ['MSG: nav_msgs/MapMetaData', 'MSG: builtin_interfaces/Time',
                        'MSG: geometry_msgs/Pose', 'MSG: geometry_msgs/Point',
                        'MSG: geometry_msgs/Quaternion', 'MSG: std_msgs/Header']
    assert '\n' + '=' * 80 + '\nMSG: std_msgs/Header\n' in text
    _, status = message_definition('esni_interfaces/msg/TaskStatus')
    assert 'MSG: std_msgs/Header' in status and 'MSG: builtin_interfaces/Time' in status
    _, string = message_definition('std_msgs/msg/String')
    assert 'MSG:' not in string and 'string data' in string


def test_definition_of_unknown_type_fails():
    with pytest.raises(LookupError, match='no_such_pkg'):
        message_definition('no_such_pkg/msg/Thing')


def test_qos_yaml_and_adapted_subscription():
    profile = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    parsed = yaml.safe_load(qos_profiles_yaml([profile]))
    assert parsed[0]['history'] == 'keep_last' and parsed[0]['depth'] == 1
    assert parsed[0]['reliability'] == 'reliable'
    assert parsed[0]['durability'] == 'transient_local'
    assert set(parsed[0]['deadline']) == {'sec', 'nsec'}
    assert parsed[0]['avoid_ros_namespace_conventions'] is False
    assert qos_profiles_yaml([]) == '[]'
    volatile = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
    latched, notes = subscription_qos([profile], depth=100)
    assert latched.durability == DurabilityPolicy.TRANSIENT_LOCAL and latched.depth == 100
    assert latched.reliability == ReliabilityPolicy.RELIABLE and not notes
    mixed, notes = subscription_qos([profile, volatile])
    assert mixed.durability == DurabilityPolicy.VOLATILE
    assert mixed.reliability == ReliabilityPolicy.BEST_EFFORT
    assert len(notes) == 2  # ros2cli's lines for both fallbacks
    nobody, _ = subscription_qos([])
    assert nobody.reliability == ReliabilityPolicy.RELIABLE
    assert nobody.durability == DurabilityPolicy.VOLATILE


def test_default_topics():
    assert default_topic_filter('/map') and default_topic_filter('/esni/sim/map')
    assert default_topic_filter('/esni/task_status')
    assert not default_topic_filter('/rosout')
    assert not default_topic_filter('/parameter_events')
    assert not default_topic_filter('/esni/explore/_action/feedback')
    assert not default_topic_filter('/mapx')


# Over DDS ----------------------------------------------------------------------------------

def wait_until(predicate, timeout: float, what: str, recorder: NodeProcess = None) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            output = recorder.output() if recorder else ''
            raise TimeoutError(f'{what} not within {timeout:.0f} s\n{output}')
        time.sleep(0.05)


def grid() -> np.ndarray:
    occupancy = np.full((6, 8), -1, dtype=np.int8)
    occupancy[1:5, 1:7] = 0
    occupancy[:, 4] = 100
    return occupancy


def section_map(index: int) -> SectionMap:
    labels = np.full((6, 8), -1, dtype=np.int16)
    labels[1:5, 1:4] = 0
    labels[1:5, 5:7] = 1 + index % 2
    return labels_to_section_map(labels, SECTION_NAMES, map_info((6, 8), 0.25), 'voting')


@pytest.fixture(scope='module')
def recording(tmp_path_factory):
    """Record what a publisher node sends; return (path, recorder output)."""
    path = str(tmp_path_factory.mktemp('rec') / 'test.mcap')
    with ClientNode('recording_test_publisher') as publisher:
        node = publisher.node
        # Latched and published before the recorder exists: recorded through transient local.
        map_pub = node.create_publisher(OccupancyGrid, '/map', LATCHED)
        map_pub.publish(grid_to_occupancy(grid(), 0.25))
        reply_pub = node.create_publisher(String, '/esni/reply', EVENTS)
        status_pub = node.create_publisher(TaskStatus, '/esni/task_status', EVENTS)
        ignored_pub = node.create_publisher(String, '/chatter', EVENTS)
        with NodeProcess([sys.executable, '-m', 'esni_bringup.cli', 'record', '-o', path],
                         env={'PYTHONUNBUFFERED': '1'}) as recorder:
            wait_until(lambda: reply_pub.get_subscription_count() > 0
                       and status_pub.get_subscription_count() > 0, 30,
                       'recorder subscribed to /esni/reply and /esni/task_status', recorder)
            for index in range(REPLIES):
                reply_pub.publish(String(data=f'reply {index}'))
                ignored_pub.publish(String(data='not an ESNI topic'))
            for index in range(STATUSES):
                status_pub.publish(TaskStatus(task_id=1, state=TaskStatus.RUNNING,
                                              step_index=index, step_count=STATUSES,
                                              current_step=f'step({index})',
                                              message=f'status {index}'))
            # A topic that appears while recording is recorded too.
            sections_pub = node.create_publisher(SectionMap, '/esni/sections', LATCHED)
            wait_until(lambda: sections_pub.get_subscription_count() > 0, 15,
                       'recorder subscribed to the late /esni/sections', recorder)
            for index in range(SECTION_MAPS):
                sections_pub.publish(section_map(index))
                time.sleep(0.3)  # depth 1: let the first one be acknowledged
            time.sleep(0.5)
            code = recorder.stop()
            output = recorder.output()
        assert code == 0, output
    return path, output


def read_all(path: str):
    with open(path, 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        decoded = [(channel.topic, message) for _, channel, _, message
                   in reader.iter_decoded_messages()]
    return header, summary, decoded


def test_recording_has_every_topic_schema_and_count(recording):
    path, output = recording
    header, summary, decoded = read_all(path)
    assert header.profile == 'ros2'
    channels = {channel.topic: channel for channel in summary.channels.values()}
    assert set(channels) == {'/map', '/esni/reply', '/esni/task_status', '/esni/sections'}
    counts = {channels_topic: summary.statistics.channel_message_counts[channel.id]
              for channels_topic, channel in channels.items()}
    assert counts == {'/map': 1, '/esni/reply': REPLIES, '/esni/task_status': STATUSES,
                      '/esni/sections': SECTION_MAPS}, output
    expected_types = {'/map': 'nav_msgs/msg/OccupancyGrid', '/esni/reply': 'std_msgs/msg/String',
                      '/esni/task_status': 'esni_interfaces/msg/TaskStatus',
                      '/esni/sections': 'esni_interfaces/msg/SectionMap'}
    nested = {'/map': ['std_msgs/Header', 'nav_msgs/MapMetaData', 'geometry_msgs/Pose'],
              '/esni/reply': [],
              '/esni/task_status': ['std_msgs/Header', 'builtin_interfaces/Time'],
              '/esni/sections': ['std_msgs/Header', 'nav_msgs/MapMetaData']}
    for topic, channel in channels.items():
        assert channel.message_encoding == 'cdr'
        schema = summary.schemas[channel.schema_id]
        assert schema.name == expected_types[topic]
        assert schema.encoding == 'ros2msg'
        text = schema.data.decode()
        for type_name in nested[topic]:
            assert f'\nMSG: {type_name}\n' in text, (topic, type_name)
        qos = yaml.safe_load(channel.metadata['offered_qos_profiles'])
        assert len(qos) == 1 and qos[0]['reliability'] == 'reliable'
        latched = topic in ('/map', '/esni/sections')
        assert qos[0]['durability'] == ('transient_local' if latched else 'volatile')
        assert channel.metadata['topic_type_hash'].startswith('RIHS01_')
    assert '/esni/reply' in output and 'messages on 4 topics' in output


def test_recording_decodes_to_published_values(recording):
    path, _ = recording
    _, _, decoded = read_all(path)
    by_topic = {}
    for topic, message in decoded:
        by_topic.setdefault(topic, []).append(message)
    assert [m.data for m in by_topic['/esni/reply']] == [f'reply {i}' for i in range(REPLIES)]
    statuses = by_topic['/esni/task_status']
    assert [m.step_index for m in statuses] == list(range(STATUSES))
    assert statuses[-1].message == f'status {STATUSES - 1}'
    assert statuses[0].state == TaskStatus.RUNNING
    grid_msg = by_topic['/map'][0]
    assert (grid_msg.info.width, grid_msg.info.height) == (8, 6)
    assert grid_msg.info.resolution == pytest.approx(0.25)
    assert np.array_equal(np.asarray(grid_msg.data, dtype=np.int8), grid().ravel())
    sections = by_topic['/esni/sections']
    assert [list(m.names) for m in sections] == [SECTION_NAMES] * SECTION_MAPS
    for index, message in enumerate(sections):
        assert message.method == 'voting'
        assert np.array_equal(np.asarray(message.data, dtype=np.int16),
                              np.asarray(section_map(index).data, dtype=np.int16))


def test_replay_prints_counts_and_renders(recording, tmp_path):
    path, _ = recording
    result = subprocess.run([sys.executable, '-m', 'esni_bringup.cli', 'replay', path,
                             '-o', str(tmp_path)], capture_output=True, text=True,
                            timeout=60, env=os.environ)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    assert any(line.split()[:2] == ['/esni/reply', str(REPLIES)] for line in lines), lines
    assert any(line.split()[:2] == ['/esni/task_status', str(STATUSES)] for line in lines)
    assert f'{1 + REPLIES + STATUSES + SECTION_MAPS} messages on 4 topics' in result.stdout
    assert (tmp_path / 'final.png').is_file()
