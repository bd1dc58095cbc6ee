"""
The ros2cli stand-in as users run it: separate processes over real DDS.

Every command runs as ``python -m esni_bringup.ros2cli.main``, so this works from the sources
(tools/dev-pytest) and installed (colcon test). test/conftest.py gave this process its own
ROS domain; the child processes inherit it.
"""

import os
import re
import signal
import subprocess
import sys
import threading
import time
import xmlrpc.client

from esni_bringup.ros2cli import api, main
from esni_bringup.ros2cli.api.graph import Graph
from esni_bringup.ros2cli.strategy import daemon_proxy, is_daemon_running
from esni_interfaces.action import Explore
from esni_ros.testing import ClientNode, NodeProcess
import numpy
import pytest
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
import yaml

ROS2 = [sys.executable, '-m', 'esni_bringup.ros2cli.main']
ENV = {**os.environ, 'PYTHONUNBUFFERED': '1'}


def ros2(*args, timeout=20.0, env=None):
    """Run the stand-in to completion; return the CompletedProcess (text output)."""
    return subprocess.run([*ROS2, *args], capture_output=True, text=True, timeout=timeout,
                          env={**ENV, **(env or {})})


def ros2_all(*commands, timeout=20.0, env=None):
    """
    Run ``ros2 ARGS`` for each ARGS of ``commands``, all at once; return their results.

    For commands independent of one another (none reads what another changes): each is its
    own process, as when run one after another from a shell, and their Python and DDS
    start-ups overlap. :returns: a CompletedProcess (text output) per command, in order.
    """
    processes = [subprocess.Popen([*ROS2, *args], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True, env={**ENV, **(env or {})})
                 for args in commands]
    try:
        results = []
        deadline = time.monotonic() + timeout
        for process in processes:
            stdout, stderr = process.communicate(timeout=max(deadline - time.monotonic(), 0.1))
            results.append(subprocess.CompletedProcess(process.args, process.returncode,
                                                       stdout, stderr))
        return results
    finally:
        for process in processes:
            if process.poll() is None:
                process.kill()
                process.wait()


def start(*args, env=None):
    """Start the stand-in in the background, output captured (esni_ros NodeProcess)."""
    return NodeProcess([*ROS2, *args], env={'PYTHONUNBUFFERED': '1', **(env or {})})


def wait_output(process, text, timeout=15.0):
    """Wait until ``process`` printed ``text``; return its output."""
    deadline = time.monotonic() + timeout
    while text not in process.output():
        assert process.alive() or text in process.output(), process.output()
        assert time.monotonic() < deadline, f'no {text!r} in:\n{process.output()}'
        time.sleep(0.05)
    return process.output()


def daemon_graph_until(done, timeout=30.0):
    """
    Wait until ``done(graph)`` holds for the ros2 daemon's graph; return that graph.

    ``ros2 daemon start`` first (nothing when one runs), then the daemon is asked over XML-RPC
    every 0.1 s: no process is started per look. Its first answer comes once its discovery
    settled.
    """
    started = ros2('daemon', 'start')
    assert started.returncode == 0, started.stderr
    deadline = time.monotonic() + timeout
    graph = None
    while True:
        try:
            graph = Graph.from_json(daemon_proxy().graph())
        except (OSError, xmlrpc.client.Error):
            pass  # just spawned: not listening yet
        if graph is not None and done(graph):
            return graph
        assert time.monotonic() < deadline, \
            f'daemon running: {is_daemon_running()}, its last graph: {graph}'
        time.sleep(0.1)


def finish(process, timeout=20.0):
    """Wait for ``process`` to exit by itself; return (exit code, output)."""
    try:
        code = process.process.wait(timeout)
    except subprocess.TimeoutExpired:
        pytest.fail(f'{process.command} did not exit:\n{process.output()}')
    return code, process.output()


# --- ros2 topic pub / echo / list -----------------------------------------------------------

def test_pub_once_is_received_by_echo_once():
    with start('topic', 'echo', '--once', '/esni_test/chatter', 'std_msgs/String') as echo:
        pub = ros2('topic', 'pub', '--once', '/esni_test/chatter', 'std_msgs/msg/String',
                   'data: hello from ESNI')
        assert pub.returncode == 0, pub.stderr
        # The echo may not be subscribed yet: pub --once then waits for it, saying so.
        assert re.match(r'(Waiting for at least 1 matching subscription\(s\)\.\.\.\n)*'
                        r'publisher: beginning loop\n', pub.stdout), pub.stdout
        assert "publishing #1: std_msgs.msg.String(data='hello from ESNI')\n\n" in pub.stdout
        code, out = finish(echo)
    assert code == 0
    assert out == 'data: hello from ESNI\n---\n'


def test_latched_occupancy_grid_echoes_to_a_late_subscriber():
    values = ('{header: {frame_id: map}, info: {resolution: 0.25, width: 3, height: 2, '
              'origin: {position: {x: -0.5, y: 1.0}}}, data: [0, 100, -1, 0, 0, 100]}')
    # Published once, before anyone subscribes: only transient local durability delivers it.
    with start('topic', 'pub', '--once', '-w', '0', '--keep-alive', '30',
               '--qos-reliability', 'reliable', '--qos-durability', 'transient_local',
               '/esni_test/map', 'nav_msgs/OccupancyGrid', values) as pub:
        wait_output(pub, 'publishing #1: nav_msgs.msg.OccupancyGrid(')
        with start('topic', 'echo', '--once', '/esni_test/map') as echo:  # type from graph
            # list asks the daemon, whose discovery may not have found the publisher yet on
            # a busy machine: wait until the daemon's graph has it, then list once.
            daemon_graph_until(lambda graph: any(
                name == '/esni_test/map' for name, _ in graph.topics))
            listed = ros2('topic', 'list', '-t').stdout.splitlines()
            assert '/esni_test/map [nav_msgs/msg/OccupancyGrid]' in listed
            assert listed == sorted(listed)
            assert '/rosout [rcl_interfaces/msg/Log]' in listed
            code, out = finish(echo)
    assert code == 0, out
    # Started with the list, the echo may look before discovery found the publisher.
    warning = 'WARNING: topic [/esni_test/map] does not appear to be published yet\n'
    out = out[len(warning):] if out.startswith(warning) else out
    assert out.endswith('\n---\n')
    grid = yaml.safe_load(out[:-len('---\n')])
    assert list(grid) == ['header', 'info', 'data']
    assert grid['header']['frame_id'] == 'map'
    assert grid['info']['origin']['position'] == {'x': -0.5, 'y': 1.0, 'z': 0.0}
    assert (grid['info']['width'], grid['info']['height']) == (3, 2)
    assert grid['data'] == [0, 100, -1, 0, 0, 100]
    assert 'data:\n- 0\n- 100\n- -1\n' in out


@pytest.mark.parametrize('args, message', [
    (['std_msgs/String', 'just text'],
     'The passed value needs to be a dictionary in YAML format'),
    (['std_msgs/String', '{dat: x}'],
     "Failed to populate field: 'String' object has no attribute 'dat'"),
    (['std_msgs/Strin', '{}'], 'The passed message type is invalid'),
])
def test_pub_input_errors(capsys, args, message):
    # Checked before any node exists: run in this process.
    assert main.main(['topic', 'pub', '--once', '/esni_test/bad', *args]) == 1
    out, err = capsys.readouterr()
    assert (out, err) == ('', message + '\n')


# --- ros2 run -------------------------------------------------------------------------------

@pytest.fixture(scope='module')
def fake_prefix(tmp_path_factory):
    """Make an install prefix with package fake_pkg and a few executables in lib/fake_pkg."""
    prefix = tmp_path_factory.mktemp('prefix')
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
    marker.mkdir(parents=True)
    (marker / 'fake_pkg').write_text('')
    lib = prefix / 'lib' / 'fake_pkg'
    scripts = {
        'echo_args': [f'#!{sys.executable}',
                      'import os, sys',
                      "print('args:', sys.argv[1:])",
                      "print('env:', os.environ.get('ESNI_PREFIX_TEST', '-'))",
                      "sys.exit(int(os.environ.get('ESNI_EXIT', '0')))"],
        'crash': ['#!/bin/sh', 'kill -SEGV $$'],
        'sleeper': ['#!/bin/sh', 'echo ready', 'exec sleep 30'],
        'graceful': [f'#!{sys.executable}',
                     'import signal, sys, time',
                     "signal.signal(signal.SIGINT, lambda *_: (print('child: SIGINT'), "
                     'sys.exit(0)))',
                     "print('ready', flush=True)",
                     'time.sleep(30)'],
        'sub/twice': ['#!/bin/sh'],
        'twice': ['#!/bin/sh'],
    }
    for name, lines in scripts.items():
        path = lib / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text('\n'.join(lines) + '\n')
        path.chmod(0o755)
    return {'AMENT_PREFIX_PATH': f"{prefix}{os.pathsep}{os.environ.get('AMENT_PREFIX_PATH')}"}


def test_run_passes_arguments_untouched(fake_prefix):
    result = ros2('run', 'fake_pkg', 'echo_args', '--ros-args', '-p', 'home:=flat', '--help',
                  env=fake_prefix)
    assert result.returncode == 0, result.stderr
    assert result.stdout == "args: ['--ros-args', '-p', 'home:=flat', '--help']\nenv: -\n"


def test_run_prefix_is_prepended(fake_prefix):
    result = ros2('run', '--prefix', 'env ESNI_PREFIX_TEST=yes', 'fake_pkg', 'echo_args', 'x',
                  env=fake_prefix)
    assert result.stdout == "args: ['x']\nenv: yes\n"


def test_run_propagates_the_exit_code(fake_prefix):
    result = ros2('run', 'fake_pkg', 'echo_args', env={**fake_prefix, 'ESNI_EXIT': '3'})
    assert result.returncode == 3
    assert result.stdout.endswith('[ros2run]: Process exited with failure 3\n')


def test_run_names_the_signal_that_killed_the_child(fake_prefix):
    result = ros2('run', 'fake_pkg', 'crash', env=fake_prefix)
    assert result.stdout == '[ros2run]: Segmentation fault\n'
    assert result.returncode == (-signal.SIGSEGV) & 0xFF  # sys.exit(-11), as ros2cli


@pytest.mark.parametrize('exe, code, line', [
    ('graceful', 0, 'child: SIGINT\n'),
    ('sleeper', (-signal.SIGINT) & 0xFF, '[ros2run]: Interrupt\n'),
])
def test_run_leaves_ctrl_c_to_the_child(fake_prefix, exe, code, line):
    with start('run', 'fake_pkg', exe, env=fake_prefix) as run:
        wait_output(run, 'ready')
        os.killpg(run.process.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
        assert finish(run, 10)[0] == code
        assert run.output().endswith(line)
        assert 'Traceback' not in run.output()


@pytest.mark.parametrize('args, message', [
    (['no_such_pkg', 'x'], "Package 'no_such_pkg' not found"),
    (['fake_pkg', 'nothing'], 'No executable found'),
    (['fake_pkg', 'twice'], 'Multiple executables found:\n- {lib}/twice\n- {lib}/sub/twice'),
])
def test_run_errors(fake_prefix, monkeypatch, capsys, args, message):
    # Found before anything is started: run in this process.
    monkeypatch.setenv('AMENT_PREFIX_PATH', fake_prefix['AMENT_PREFIX_PATH'])
    lib = os.path.join(fake_prefix['AMENT_PREFIX_PATH'].split(os.pathsep)[0], 'lib', 'fake_pkg')
    assert main.main(['run', *args]) == 1
    assert capsys.readouterr() == ('', message.format(lib=lib) + '\n')


# --- ros2 action send_goal ------------------------------------------------------------------

class FakeExplorer(ClientNode):
    """A tiny esni_interfaces/action/Explore server: ``max_steps`` steps of 0.2 s each."""

    def __init__(self, name):
        super().__init__('fake_explorer', num_threads=2)  # execute blocks a thread
        self.feedback_topic = f'{name}/_action/feedback'
        self.canceled = threading.Event()
        self.server = ActionServer(
            self.node, Explore, name, execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _: CancelResponse.ACCEPT,
            callback_group=ReentrantCallbackGroup())
        self.spin_in_background()

    def _on_goal(self, goal):
        return GoalResponse.ACCEPT if goal.max_steps > 0 else GoalResponse.REJECT

    def _execute(self, goal_handle):
        goal = goal_handle.request
        result = Explore.Result()
        self._wait_for_feedback_subscriber()
        for step in range(1, goal.max_steps + 1):
            if goal_handle.is_cancel_requested:
                self.canceled.set()
                goal_handle.canceled()
                result.error_code = Explore.Result.CANCELED
                result.error_msg = 'canceled'
                return result
            goal_handle.publish_feedback(Explore.Feedback(
                step=step, visited_fraction=step / goal.max_steps, objects_found=step))
            time.sleep(0.2)
        result.steps = goal.max_steps
        result.visited_fraction = 1.0
        result.complete = True
        if goal.strategy == 'fail':
            result.error_code = Explore.Result.UNKNOWN_STRATEGY
            result.error_msg = 'unknown strategy fail'
            goal_handle.abort()
        else:
            goal_handle.succeed()
        return result

    def _wait_for_feedback_subscriber(self, timeout=10.0):
        # Feedback published before the client's subscription matched is lost; the client
        # subscribes before it sends the goal, so this is at most a discovery delay.
        deadline = time.monotonic() + timeout
        while self.node.count_subscribers(self.feedback_topic) == 0 and \
                time.monotonic() < deadline:
            time.sleep(0.02)

    def close(self):
        self.executor.shutdown()
        self.server.destroy()
        super().close()


@pytest.fixture(scope='module')
def explorer():
    server = FakeExplorer('/esni_test/explore')
    yield server
    server.close()


def _yaml(msg):
    # The exact YAML format is checked in test_ros2cli_api; the field list is the interface's.
    return api.message_to_yaml(msg)


def test_send_goal_with_feedback(explorer):
    result = ros2('action', 'send_goal', '-f', '/esni_test/explore',
                  'esni_interfaces/action/Explore', '{max_steps: 3, strategy: walking_value}')
    assert result.returncode == 0, result.stderr
    out = result.stdout
    goal = Explore.Goal(max_steps=3, strategy='walking_value')
    assert out.startswith('Waiting for an action server to become available...\n'
                          f'Sending goal:\n     {_yaml(goal)}\nGoal accepted with ID: ')
    assert re.search(r'^Goal accepted with ID: [0-9a-f]{32}\n\n', out, re.MULTILINE)
    # visited_fraction is a float32 on the wire.
    feedback = [Explore.Feedback(step=step, visited_fraction=float(numpy.float32(step / 3)),
                                 objects_found=step) for step in (1, 2, 3)]
    assert out.count('Feedback:\n') == 3
    assert ''.join(f'Feedback:\n    {_yaml(f)}\n' for f in feedback) in out
    assert _yaml(feedback[0]).startswith('step: 1\nvisited_fraction: 0.3333333')
    expected = Explore.Result(steps=3, visited_fraction=1.0, complete=True)
    assert out.endswith(f'Result:\n    {_yaml(expected)}\n'
                        'Goal finished with status: SUCCEEDED\n')
    assert 'error_code: 0\n' in _yaml(expected)


def test_send_goal_reports_aborted_and_rejected(explorer):
    with start('action', 'send_goal', '/esni_test/explore', 'esni_interfaces/Explore',
               '{max_steps: 1, strategy: fail}') as aborted, \
            start('action', 'send_goal', '/esni_test/explore', 'esni_interfaces/Explore',
                  '{max_steps: 0}') as rejected:
        aborted_code, aborted_out = finish(aborted)
        rejected_code, rejected_out = finish(rejected)
    assert aborted_code == 0 and rejected_code == 0
    assert 'Feedback:' not in aborted_out  # no -f
    assert 'error_msg: unknown strategy fail\n' in aborted_out
    assert aborted_out.endswith('Goal finished with status: ABORTED\n')
    assert rejected_out.endswith('\nGoal was rejected.\n')
    assert 'Result:' not in rejected_out


def test_ctrl_c_cancels_the_goal(explorer):
    with start('action', 'send_goal', '-f', '/esni_test/explore', 'esni_interfaces/Explore',
               '{max_steps: 50}') as client:
        wait_output(client, 'Feedback:')
        os.killpg(client.process.pid, signal.SIGINT)
        code, out = finish(client, 15)
    assert code == signal.SIGINT  # ros2cli's exit code after Ctrl-C
    assert out.endswith('Canceling goal...\nGoal canceled.\n')
    assert explorer.canceled.wait(5)


@pytest.mark.parametrize('args, message', [
    (['esni_interfaces/action/Nope', '{}'], 'The passed action type is invalid'),
    (['esni_interfaces/Explore', '{max_step: 3}'], 'Failed to populate message fields: '
     'AttributeError("\'Explore_Goal\' object has no attribute \'max_step\'")'),
])
def test_send_goal_input_errors(capsys, args, message):
    assert main.main(['action', 'send_goal', '/esni_test/explore', *args]) == 1
    out, err = capsys.readouterr()
    assert (out, err) == ('', message + '\n')
