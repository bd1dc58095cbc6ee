"""
The ros2 daemon and the graph verbs that rely on it, as users run them: separate processes.

test/conftest.py gave this process its own ROS domain (so its own daemon port) and stops the
daemon when the session ends; each test here starts from a stopped daemon.
"""

import argparse
import http.client
import os
import subprocess
import sys
import time
import xmlrpc.client

from esni_bringup.ros2cli import strategy
from esni_bringup.ros2cli.api.graph import Graph
from esni_bringup.ros2cli.direct import DirectNode
from esni_bringup.ros2cli.strategy import daemon_path, daemon_proxy, is_daemon_running
from esni_bringup.ros2cli.strategy import NodeStrategy, shutdown_daemon
from esni_bringup.ros2cli.topic import FollowingSubscription
from esni_ros.testing import ClientNode, NodeProcess
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from test_ros2cli_processes import ros2_all

ROS2 = [sys.executable, '-m', 'esni_bringup.ros2cli.main']
ENV = {**os.environ, 'PYTHONUNBUFFERED': '1'}


def ros2(*args, timeout=30.0, env=None):
    """Run the stand-in to completion; return the CompletedProcess (text output)."""
    return subprocess.run([*ROS2, *args], capture_output=True, text=True, timeout=timeout,
                          env={**ENV, **(env or {})})


def wait_until(predicate, timeout, what):
    """Poll ``predicate`` (each call is a real event: a process, a port) until it holds."""
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f'{what} not within {timeout:g} s'
        time.sleep(0.05)


@pytest.fixture(autouse=True)
def no_daemon_before_and_after():
    shutdown_daemon()
    yield
    shutdown_daemon()


def test_daemon_start_status_stop_as_ros2cli_prints_them():
    assert ros2('daemon', 'status').stdout == 'The daemon is not running\n'
    assert ros2('daemon', 'stop').stdout == 'The daemon is not running\n'
    assert ros2('daemon', 'start').stdout == 'The daemon has been started\n'
    wait_until(is_daemon_running, 20, 'the daemon listening')
    assert ros2('daemon', 'status').stdout == 'The daemon is running\n'
    assert ros2('daemon', 'start').stdout == 'The daemon is already running\n'
    assert ros2('daemon', 'stop').stdout == 'The daemon has been stopped\n'
    assert not is_daemon_running()
    assert ros2('daemon', 'status').stdout == 'The daemon is not running\n'


def test_first_graph_verb_starts_the_daemon_and_answers_from_it():
    publisher = [*ROS2, 'topic', 'pub', '-r', '5', '/esni_test/early', 'std_msgs/msg/String',
                 'data: early']
    with NodeProcess(publisher, env={'PYTHONUNBUFFERED': '1'}) as pub, \
            ClientNode('observer') as observer:
        while not observer.node.count_publishers('/esni_test/early'):
            assert pub.alive(), pub.output()
            observer.spin()
        listed = ros2('topic', 'list')
        assert listed.returncode == 0, listed.stderr
        assert '/esni_test/early' in listed.stdout.splitlines()
        assert is_daemon_running()
        # Started after the daemon: the daemon, asked directly, learns about it too.
        with NodeProcess([*ROS2, 'topic', 'pub', '-r', '5', '/esni_test/late',
                          'std_msgs/msg/String', 'data: late'], env={'PYTHONUNBUFFERED': '1'}):
            def daemon_sees_it() -> bool:
                return Graph.from_json(daemon_proxy().graph()).topic_types(
                    '/esni_test/late') == ['std_msgs/msg/String']

            wait_until(daemon_sees_it, 20, 'the daemon seeing /esni_test/late')
            listed = ros2('topic', 'list', '-t')
            assert '/esni_test/late [std_msgs/msg/String]' in listed.stdout.splitlines()


def test_daemon_of_other_discovery_settings_is_not_asked():
    other = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'}
    assert daemon_path({**os.environ, **other}) != daemon_path()
    assert ros2('daemon', 'start', env=other).stdout == 'The daemon has been started\n'
    wait_until(is_daemon_running, 20, 'the daemon listening')
    with pytest.raises(xmlrpc.client.ProtocolError) as refused:
        daemon_proxy().graph()
    assert refused.value.errcode == 404
    # The verb falls back to a direct node, as ros2cli does for a daemon of another RMW.
    listed = ros2('topic', 'list')
    assert listed.returncode == 0, listed.stderr
    assert '/rosout' in listed.stdout.splitlines()


def test_idle_daemon_stops_after_its_timeout():
    daemon = subprocess.Popen(
        [sys.executable, '-m', 'esni_bringup.ros2cli.daemon_server', '--rmw-implementation',
         os.environ.get('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp'), '--ros-domain-id',
         os.environ['ROS_DOMAIN_ID'], '--timeout', '1'],
        stdout=subprocess.PIPE, text=True)
    try:
        assert daemon.wait(30) == 0
    finally:
        daemon.kill()
    assert 'Serving XML-RPC on localhost:' in daemon.stdout.read()


def _latched_publisher(client: ClientNode, text: str):
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    publisher = client.node.create_publisher(String, '/esni_test/latched', latched)
    publisher.publish(String(data=text))
    return publisher


def test_late_echo_gets_the_latched_message_every_time():
    expected = 'data: kept for late joiners\n---\n'
    with ClientNode('latched_publisher') as client:
        _latched_publisher(client, 'kept for late joiners')
        client.spin_in_background()
        # Without a daemon: the direct node may look before discovery found the publisher,
        # and then says so, as ros2cli does; the message arrives all the same. It neither
        # starts nor asks one: the daemon starts meanwhile, for the echoes after it.
        no_daemon, started = ros2_all(('topic', 'echo', '--once', '--no-daemon',
                                       '/esni_test/latched', '--timeout', '30'),
                                      ('daemon', 'start'), timeout=60.0)
        echo = no_daemon
        assert echo.returncode == 0, echo.stderr
        assert echo.stdout in (expected, 'WARNING: topic [/esni_test/latched] does not appear '
                                         'to be published yet\n' + expected)
        assert started.returncode == 0, started.stderr
        # The daemon knows the publisher: every echo gets the type and the QoS from it.
        wait_until(lambda: is_daemon_running() and Graph.from_json(
            daemon_proxy().graph()).publishers('/esni_test/latched'), 30,
            'the daemon seeing the publisher')
        echoes = ros2_all(*[('topic', 'echo', '--once', '/esni_test/latched', '--timeout', '30')
                            for _ in range(3)], timeout=60.0)
        for echo in echoes:
            assert (echo.returncode, echo.stdout) == (0, expected), echo.stderr


def test_subscription_made_before_the_publisher_was_seen_follows_its_qos():
    # The echo's subscriber is made as when no publisher was known yet: volatile. The latched
    # message was published before it existed, so a volatile subscription never receives it
    # (DDS sends history to transient-local readers only); made again with the publisher's
    # transient-local offer, it does.
    received = []
    args = argparse.Namespace(qos_reliability=None, qos_durability=None, qos_depth=None,
                              qos_history=None)
    with ClientNode('latched_publisher') as client, DirectNode(spin_time=0.0) as node:
        _latched_publisher(client, 'published before anyone listened')
        client.spin_in_background()
        subscriber = FollowingSubscription(node, String, '/esni_test/latched',
                                           received.append, args, publishers=[])
        assert subscriber.policies == (ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE)

        def followed() -> bool:
            subscriber.follow()
            return bool(received)

        assert node.spin_until(followed, 30.0), 'the latched message never arrived'
        assert subscriber.policies == (ReliabilityPolicy.RELIABLE,
                                       DurabilityPolicy.TRANSIENT_LOCAL)
    assert [msg.data for msg in received] == ['published before anyone listened']


# --- where NodeStrategy takes the graph from (in-process, the daemon and node faked) --------

class _FakeProxy:
    """A daemon proxy that refuses ``refusals`` connections, then answers or fails."""

    def __init__(self, refusals: int, answer: Graph = None, error: Exception = None):
        self.refusals, self.answer, self.error, self.calls = refusals, answer, error, 0

    def graph(self) -> str:
        self.calls += 1
        if self.calls <= self.refusals:
            raise ConnectionRefusedError(111, 'Connection refused')
        if self.error is not None:
            raise self.error
        return self.answer.to_json()


class _FakeDirectNode:
    """Stands for DirectNode; its settled graph names itself."""

    made = 0

    def __init__(self, spin_time: float = 0.0):
        _FakeDirectNode.made += 1

    def settle(self, minimum: float) -> Graph:
        return Graph(topics=[('/from_direct_node', ['std_msgs/msg/String'])])

    def close(self) -> None:
        pass


@pytest.fixture
def fresh_machine(monkeypatch):
    """No daemon runs; spawning one is recorded; DirectNode is the fake."""
    spawned = []
    monkeypatch.setattr(strategy, 'is_daemon_running', lambda: False)
    monkeypatch.setattr(strategy, 'spawn_daemon', lambda: spawned.append(True))
    monkeypatch.setattr(strategy, 'DirectNode', _FakeDirectNode)
    _FakeDirectNode.made = 0
    return spawned


def _graph_args():
    return argparse.Namespace(no_daemon=False, spin_time=3.5)


def test_first_verb_waits_for_the_daemon_it_started_and_answers_from_it(
        fresh_machine, monkeypatch):
    proxy = _FakeProxy(refusals=3, answer=Graph(topics=[('/from_daemon', ['x/msg/Y'])]))
    monkeypatch.setattr(strategy, 'daemon_proxy', lambda: proxy)
    with NodeStrategy(_graph_args()) as graph_source:
        graph = graph_source.graph()
    assert fresh_machine == [True]
    assert graph.topic_types('/from_daemon') == ['x/msg/Y']
    assert proxy.calls == 4 and _FakeDirectNode.made == 0


def test_a_daemon_that_never_listens_leaves_the_answer_to_a_direct_node(fresh_machine,
                                                                        monkeypatch):
    monkeypatch.setattr(strategy, 'DAEMON_START_WAIT', 0.2)
    monkeypatch.setattr(strategy, 'daemon_proxy', lambda: _FakeProxy(refusals=10 ** 6))
    with NodeStrategy(_graph_args()) as graph_source:
        graph = graph_source.graph()
    assert graph.topic_types('/from_direct_node') == ['std_msgs/msg/String']
    assert _FakeDirectNode.made == 1


@pytest.mark.parametrize('error', [
    xmlrpc.client.ProtocolError('localhost', 404, 'Not Found', {}),  # other settings
    http.client.InvalidURL('bad path'),
])
def test_a_daemon_that_is_not_ours_leaves_the_answer_to_a_direct_node(fresh_machine,
                                                                      monkeypatch, error):
    monkeypatch.setattr(strategy, 'daemon_proxy', lambda: _FakeProxy(0, error=error))
    with NodeStrategy(_graph_args()) as graph_source:
        graph = graph_source.graph()
    assert graph.topic_types('/from_direct_node') == ['std_msgs/msg/String']


def test_no_daemon_neither_starts_nor_asks_one(fresh_machine, monkeypatch):
    monkeypatch.setattr(strategy, 'daemon_proxy', lambda: pytest.fail('asked a daemon'))
    with NodeStrategy(argparse.Namespace(no_daemon=True, spin_time=3.5)) as graph_source:
        graph = graph_source.graph()
    assert fresh_machine == []
    assert graph.topic_types('/from_direct_node') == ['std_msgs/msg/String']


def test_static_peers_with_spaces_make_a_valid_daemon_path():
    path = strategy.daemon_path({'ROS_STATIC_PEERS': '10.0.0.2; 10.0.0.3',
                                 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'subnet'})
    assert path.endswith('/SUBNET/10.0.0.2%2C%2010.0.0.3')  # no space: a valid URL path
