"""
``ros2 topic info|type|find|hz|bw`` and ``ros2 bag info`` as users run them: processes over DDS.

The publishers are ``ros2 topic pub -r 10`` of the stand-in itself and a node of this process;
every command runs as ``python -m esni_bringup.ros2cli.main`` (test/conftest.py gave this
process its own ROS domain; the children inherit it). The exact texts are checked in
test_ros2cli_topic_api.py; here, that the verbs see the real graph and the real rate.
"""

import os
import re
import subprocess
import sys
import time

from esni_bringup.recording import ros_distro
from esni_bringup.ros2cli.api import bag
from esni_ros.client_node import ClientNode
from esni_ros.qos import LATCHED
from esni_ros.testing import NodeProcess
import pytest
from rclpy.serialization import serialize_message
from std_msgs.msg import String
from test_ros2cli_processes import daemon_graph_until, ros2_all

ROS2 = [sys.executable, '-m', 'esni_bringup.ros2cli.main']
ENV = {**os.environ, 'PYTHONUNBUFFERED': '1'}
CHATTER = '/esni_test/verbs/chatter'
RATE = 10.0  # [Hz] of the chatter publisher
RETRY_PAUSE = 0.2  # between runs of ros2_until [s]


def ros2(*args, timeout=60.0, env=None):
    """Run the stand-in to completion; return the CompletedProcess (text output)."""
    return subprocess.run([*ROS2, *args], capture_output=True, text=True, timeout=timeout,
                          env={**ENV, **(env or {})})


def wait_output(process, text, timeout=30.0):
    """Wait until ``process`` printed ``text``; return its output."""
    deadline = time.monotonic() + timeout
    while text not in process.output():
        assert process.alive(), process.output()
        assert time.monotonic() < deadline, f'no {text!r} in:\n{process.output()}'
        time.sleep(0.05)
    return process.output()


def ros2_until(predicate, *args, timeout=30.0):
    """
    Run the stand-in again until ``predicate(result)`` holds (discovery takes its time).

    With a pause of ``RETRY_PAUSE`` s between runs: back to back, the runs would load the
    machine (two cores) that the nodes under test run on.
    """
    deadline = time.monotonic() + timeout
    while True:
        result = ros2(*args)
        if predicate(result) or time.monotonic() > deadline:
            return result
        time.sleep(RETRY_PAUSE)


@pytest.fixture(scope='module')
def chatter():
    """Publish 'data: hi' on CHATTER at RATE Hz with the stand-in's pub, in its own process."""
    with NodeProcess([*ROS2, 'topic', 'pub', '-r', f'{RATE:g}', CHATTER, 'std_msgs/msg/String',
                      'data: hi'], env={'PYTHONUNBUFFERED': '1'}) as pub:
        wait_output(pub, 'publishing #2')
        yield pub


# --- hz / bw --------------------------------------------------------------------------------

# Each only listens to CHATTER: they run at once (``rate_reports``), their start-ups and
# report windows overlapping, and each test checks its own.
RATE_COMMANDS = {
    'hz': ('topic', 'hz', '--reports', '3', '--timeout', '45', CHATTER),
    'hz_window': ('topic', 'hz', '-w', '5', '--filter', "m.data == 'hi'", '--wall-time',
                  '--reports', '2', '--timeout', '45', CHATTER),
    'hz_filtered_out': ('topic', 'hz', '--filter', "m.data == 'other'", '--timeout', '4',
                        CHATTER),
    'bw': ('topic', 'bw', '--reports', '2', '--timeout', '45', CHATTER),
}


@pytest.fixture(scope='module')
def rate_reports(chatter):
    """Return the result of each of RATE_COMMANDS, by name: all run at once, to completion."""
    return dict(zip(RATE_COMMANDS, ros2_all(*RATE_COMMANDS.values(), timeout=60.0)))


HZ_REPORT = re.compile(r'average rate: (\d+\.\d{3})\n'
                       r'\tmin: (\d+\.\d{3})s max: (\d+\.\d{3})s std dev: (\d+\.\d{5})s '
                       r'window: (\d+)\n')


def test_hz_reports_the_publishing_rate(rate_reports):
    result = rate_reports['hz']
    assert result.returncode == 0, result.stdout + result.stderr
    reports = HZ_REPORT.findall(result.stdout)
    assert len(reports) == 3, result.stdout
    assert HZ_REPORT.sub('', result.stdout).replace(
        f'WARNING: topic [{CHATTER}] does not appear to be published yet\n', '') == ''
    windows = [int(report[4]) for report in reports]
    assert windows == sorted(windows) and windows[0] >= 2
    # The publisher's timer on a loaded shared machine: about the rate, not exactly.
    rate = float(reports[-1][0])
    assert 0.6 * RATE < rate < 1.4 * RATE, result.stdout
    # min and max are printed to 3 decimals, the rate too: allow half a unit of each.
    low, high = float(reports[-1][1]), float(reports[-1][2])
    assert low - 0.0006 <= 1 / rate <= high + 0.0006, result.stdout


def test_hz_window_and_filter(rate_reports):
    result = rate_reports['hz_window']
    assert result.returncode == 0, result.stdout + result.stderr
    reports = HZ_REPORT.findall(result.stdout)
    assert [int(report[4]) for report in reports] == [5, 5]
    # A filter that nothing passes: no report, and the stand-in's --timeout ends it.
    result = rate_reports['hz_filtered_out']
    assert result.returncode == 1
    assert 'average rate' not in result.stdout
    assert result.stderr == f'No report on {CHATTER} within 4 s\n'


def test_bw_reports_the_message_size(rate_reports):
    size = len(serialize_message(String(data='hi')))
    result = rate_reports['bw']
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.replace(
        f'WARNING: topic [{CHATTER}] does not appear to be published yet\n', '').splitlines()
    assert lines[0] == f'Subscribed to [{CHATTER}]'
    assert len(lines) == 5, result.stdout
    rates = []
    for first, second in (lines[1:3], lines[3:5]):
        match = re.fullmatch(r'(\d+) B/s from (\d+) messages', first)
        assert match, result.stdout
        rates.append(int(match.group(1)))
        # The size on the wire: the CDR bytes, padded to 4 bytes by the rmw.
        wire = re.fullmatch(r'\tMessage size mean: (\d+) B min: \1 B max: \1 B', second)
        assert wire and size <= int(wire.group(1)) <= size + 3, result.stdout
    # The first report can be over a fraction of a second (a few messages); the second is
    # over more than a second of them.
    wire_size = int(wire.group(1))
    assert 0.5 * RATE * wire_size < rates[-1] < 1.5 * RATE * wire_size, result.stdout


def test_hz_waits_for_a_publisher():
    result = ros2('topic', 'hz', '--timeout', '2', '/esni_test/verbs/nobody')
    assert result.returncode == 1
    assert result.stdout == ('WARNING: topic [/esni_test/verbs/nobody] does not appear to be '
                             'published yet\n')
    assert result.stderr == 'No publisher of /esni_test/verbs/nobody appeared within 2 s\n'


@pytest.mark.parametrize('verb', ['hz', 'bw'])
def test_window_must_be_positive(verb):
    result = ros2('topic', verb, '-w', '0', CHATTER)
    assert result.returncode == 2
    assert 'value must be a positive integer' in result.stderr


# --- info / type / find ---------------------------------------------------------------------

@pytest.fixture(scope='module')
def latched():
    """Run a node in this process with a latched publisher and a subscription of a topic."""
    with ClientNode('verbs_test_node', namespace='/esni_test') as client:
        node = client.node
        publisher = node.create_publisher(String, '/esni_test/verbs/latched', LATCHED)
        subscription = node.create_subscription(String, '/esni_test/verbs/latched',
                                                lambda msg: None, 7)
        hidden = node.create_publisher(String, '/esni_test/_verbs_hidden', 10)
        yield client
        for entity in (publisher, hidden):
            node.destroy_publisher(entity)
        node.destroy_subscription(subscription)


def test_info(latched):
    topic = '/esni_test/verbs/latched'
    result = ros2_until(lambda r: 'Subscription count: 1' in r.stdout, 'topic', 'info', topic)
    assert result.returncode == 0, result.stderr
    assert result.stdout == ('Type: std_msgs/msg/String\nPublisher count: 1\n'
                             'Subscription count: 1\n')


def test_info_verbose_prints_what_rclpy_prints(latched):
    topic = '/esni_test/verbs/latched'
    result = ros2_until(lambda r: 'Subscription count: 1' in r.stdout,
                        'topic', 'info', '-v', topic)
    assert result.returncode == 0, result.stderr
    node = latched.node
    # This process's own view of the same endpoints, printed by rclpy (TopicEndpointInfo).
    publishers = ''.join(f'{info}\n\n' for info in node.get_publishers_info_by_topic(topic))
    subscriptions = ''.join(f'{info}\n\n'
                            for info in node.get_subscriptions_info_by_topic(topic))
    assert result.stdout == ('Type: std_msgs/msg/String\n\nPublisher count: 1\n\n'
                             f'{publishers}Subscription count: 1\n\n{subscriptions}')
    assert 'Node name: verbs_test_node\nNode namespace: /esni_test\n' in result.stdout
    assert '  Durability: TRANSIENT_LOCAL\n' in result.stdout
    assert re.search(r'^GID: ([0-9a-f]{2}\.){15}[0-9a-f]{2}$', result.stdout, re.MULTILINE)


def test_info_of_an_unknown_topic():
    result = ros2('topic', 'info', '/esni_test/verbs/unknown')
    assert (result.returncode, result.stdout) == (1, '')
    assert result.stderr == "Unknown topic '/esni_test/verbs/unknown'\n"


def test_type_and_find(latched):
    result = ros2_until(lambda r: r.returncode == 0, 'topic', 'type', '/esni_test/verbs/latched')
    assert (result.returncode, result.stdout) == (0, 'std_msgs/msg/String\n')
    # Once the daemon knows the hidden topic as well, the other looks run at once.
    daemon_graph_until(lambda graph: any(name == '/esni_test/_verbs_hidden'
                                         for name, _ in graph.topics))
    unknown, hidden, shown, found, with_hidden, count, nothing = ros2_all(
        ('topic', 'type', '/esni_test/verbs/unknown'),
        ('topic', 'type', '/esni_test/_verbs_hidden'),
        ('topic', 'type', '--include-hidden-topics', '/esni_test/_verbs_hidden'),
        ('topic', 'find', 'std_msgs/msg/String'),
        ('topic', 'find', '--include-hidden-topics', 'std_msgs/msg/String'),
        ('topic', 'find', '-c', 'std_msgs/msg/String'),
        ('topic', 'find', 'esni_test/msg/Nothing'), timeout=60.0)
    assert (unknown.returncode, unknown.stdout, unknown.stderr) == (1, '', '')
    assert (hidden.returncode, hidden.stdout) == (1, '')
    assert (shown.returncode, shown.stdout) == (0, 'std_msgs/msg/String\n')

    found = found.stdout.splitlines()
    assert '/esni_test/verbs/latched' in found
    assert '/esni_test/_verbs_hidden' not in found
    assert '/rosout' not in found  # rcl_interfaces/msg/Log
    assert '/esni_test/_verbs_hidden' in with_hidden.stdout.splitlines()
    assert count.stdout.strip().isdigit() and int(count.stdout) >= 1
    assert nothing.stdout == ''


# --- bag info -------------------------------------------------------------------------------

def _published(pub) -> int:
    return max(map(int, re.findall(r'publishing #(\d+):', pub.output())), default=0)


def test_bag_info_of_a_recording(chatter, tmp_path):
    # Recorded as users do, with esni record (the recording module) over DDS.
    path = tmp_path / 'rec.mcap'
    with NodeProcess([sys.executable, '-m', 'esni_bringup.cli', 'record', '-o', str(path),
                      '--topics', CHATTER], env={'PYTHONUNBUFFERED': '1'}) as recorder:
        wait_output(recorder, f'recording {CHATTER} (std_msgs/msg/String')
        enough = _published(chatter) + 5
        deadline = time.monotonic() + 30
        while _published(chatter) < enough:
            assert time.monotonic() < deadline, chatter.output()
            time.sleep(0.05)
        assert recorder.stop() == 0, recorder.output()
        count = int(re.search(r'^(\d+) messages on 1 topics', recorder.output(),
                              re.MULTILINE).group(1))
    assert count >= 4
    result = ros2('bag', 'info', str(path))
    assert result.returncode == 0, result.stderr
    # The exact text is checked in test_ros2cli_topic_api; here, the file as recorded.
    assert result.stdout == bag.format_bag_metadata(bag.read_mcap_metadata(str(path))) + '\n'
    assert result.stdout.startswith(f'\nFiles:             {path}\n')
    # esni record writes rosbag2's metadata record, as rosbag2's MCAP plugin does.
    assert f'\nStorage id:        mcap\nROS Distro:        {ros_distro()}\n' in result.stdout
    assert f'\nMessages:          {count}\n' in result.stdout
    assert (f'\nTopic information: Topic: {CHATTER} | Type: std_msgs/msg/String | '
            f'Count: {count} | Serialization Format: cdr\nService:           0\n'
            'Service information: \n') in result.stdout
    names = ros2('bag', 'info', '-t', str(path))
    assert names.stdout == f'{CHATTER}\n'


def test_bag_info_errors(tmp_path):
    missing = ros2('bag', 'info', str(tmp_path / 'nothing.mcap'))
    assert missing.returncode == 2
    assert f"Bag path '{tmp_path / 'nothing.mcap'}' does not exist!" in missing.stderr
    (tmp_path / 'text.mcap').write_text('not a bag\n')
    text = ros2('bag', 'info', str(tmp_path / 'text.mcap'))
    assert text.returncode == 1
    assert 'is not a readable MCAP file' in text.stderr
