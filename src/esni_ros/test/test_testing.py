"""The test helpers isolate ROS domains and always clean up node processes."""

import os
import subprocess
import sys
import threading
import time

from esni_ros.executors import SingleQueueExecutor
from esni_ros.qos import EVENTS
from esni_ros.testing import (assert_start_refused, claim_domain_id, ClientNode, NodeProcess,
                              wait_for)
import pytest
import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from std_msgs.msg import String

CLAIM = ('from esni_ros.testing import claim_domain_id; import time; '
         'print(claim_domain_id(), flush=True); time.sleep(3)')


def test_claim_sets_domain_and_localhost_and_is_stable():
    first = claim_domain_id()
    assert os.environ['ROS_DOMAIN_ID'] == str(first)
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert claim_domain_id() == first


def test_concurrent_processes_get_different_domains():
    mine = claim_domain_id()
    others = [subprocess.Popen([sys.executable, '-c', CLAIM], stdout=subprocess.PIPE, text=True)
              for _ in range(2)]
    ids = {int(process.stdout.readline()) for process in others}
    for process in others:
        process.wait()
    assert len(ids) == 2 and mine not in ids


def test_wait_for_times_out_with_the_condition_named():
    with pytest.raises(TimeoutError, match='the moon not reached within 0 s'):
        wait_for(lambda: False, 0.2, lambda: time.sleep(0.05), 'the moon')


def test_node_process_stops_on_sigint_and_keeps_output():
    script = ('import signal, sys, time\n'
              'print("ready", flush=True)\n'
              'try:\n    time.sleep(30)\nexcept KeyboardInterrupt:\n'
              '    print("bye", flush=True); sys.exit(3)\n')
    with NodeProcess([sys.executable, '-c', script]) as process:
        wait_for(lambda: 'ready' in process.output(), 10, lambda: time.sleep(0.05), 'start')
        assert process.stop() == 3
        assert not process.alive()
        assert 'bye' in process.output()


def test_node_process_kill_ends_a_process_that_ignores_sigint():
    script = 'import signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\ntime.sleep(30)\n'
    with NodeProcess([sys.executable, '-c', script]) as process:
        time.sleep(0.3)
        assert process.stop(timeout=0.5) == -9


REFUSING = ('import sys; print("[FATAL] [sim]: cannot start: parameter home: no such file '
            '\'nowhere.yaml\'", file=sys.stderr); sys.exit(CODE)')


def test_assert_start_refused_returns_the_fatal_line():
    line = assert_start_refused([sys.executable, '-c', REFUSING.replace('CODE', '1')],
                                ['home', 'nowhere.yaml'], 30)
    assert line.startswith('[FATAL] [sim]: cannot start')


@pytest.mark.parametrize('code, words, reason', [
    ('0', ['home'], 'exit code 0'),
    ('1', ['spawn'], "does not name ['spawn']"),
])
def test_assert_start_refused_fails_with_the_reason_and_the_output(code, words, reason):
    with pytest.raises(AssertionError, match='nowhere.yaml') as failure:
        assert_start_refused([sys.executable, '-c', REFUSING.replace('CODE', code)], words, 30)
    assert reason in str(failure.value)


def test_two_client_nodes_talk_over_dds_and_close_their_contexts():
    heard = []
    with ClientNode('testing_listener') as listener, ClientNode('testing_talker') as talker:
        assert listener.context is not talker.context
        listener.node.create_subscription(String, 'testing_chatter', heard.append, EVENTS)
        listener.spin_in_background()
        publisher = talker.node.create_publisher(String, 'testing_chatter', EVENTS)
        wait_for(lambda: publisher.get_subscription_count() > 0, 30.0, talker.spin,
                 'the listener')
        publisher.publish(String(data='hello'))
        wait_for(lambda: heard, 30.0, talker.spin, 'the message')
    assert [msg.data for msg in heard] == ['hello']
    assert not listener.context.ok() and not talker.context.ok()


def test_a_client_node_with_threads_runs_a_callback_while_another_blocks():
    # The node's keyword arguments reach rclpy.create_node (here its namespace).
    with ClientNode('testing_threads', num_threads=2, namespace='/threads') as client:
        assert isinstance(client.executor, SingleQueueExecutor)
        assert client.node.get_fully_qualified_name() == '/threads/testing_threads'
        released = threading.Event()
        waited = []

        def block():
            blocker.cancel()
            waited.append(released.wait(10.0))

        group = ReentrantCallbackGroup()
        blocker = client.node.create_timer(0.01, block, callback_group=group)
        client.node.create_timer(0.1, released.set, callback_group=group)
        client.spin_in_background()
        wait_for(lambda: waited, 20.0, lambda: time.sleep(0.05), 'the blocking callback')
    assert waited == [True]  # released by the other timer, on the other thread


def test_a_node_under_test_spins_with_the_client_node_and_goes_at_close():
    heard = []
    with ClientNode('testing_host') as client:
        hosted = client.add_node(rclpy.create_node('testing_hosted', context=client.context))
        hosted.create_subscription(String, 'testing_hosted_chatter', heard.append, EVENTS)
        publisher = client.node.create_publisher(String, 'testing_hosted_chatter', EVENTS)
        wait_for(lambda: publisher.get_subscription_count() > 0, 30.0, client.spin,
                 'the hosted node')
        publisher.publish(String(data='hello'))
        wait_for(lambda: heard, 30.0, client.spin, 'the message')
    assert [msg.data for msg in heard] == ['hello']
    with pytest.raises(Exception, match='destruction was requested'):
        hosted.get_name()
    assert not client.context.ok()
