"""
``ros2 param`` as users run it, against the real navigator node: separate processes over DDS.

Every command runs as ``python -m esni_bringup.ros2cli.main param ...``; the navigator runs as
``python -m esni_navigator.navigator_node`` (its parameter services need no simulator).
test/conftest.py gave this process its own ROS domain; the children inherit it. Tests wait
for events (a ready line, a node in the graph via ``--timeout``), never for fixed times.
Commands that do not depend on one another (none reads what another changes) run at once
(``ros2_params``), each still its own process: their Python and DDS start-ups overlap.
"""

import argparse
import contextlib
import subprocess
import sys
import time
from types import SimpleNamespace

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli import param as param_verb
from esni_bringup.ros2cli.api import param
from esni_bringup.ros2cli.api.graph import Graph, NodeInfo
from esni_bringup.ros2cli.strategy import is_daemon_running
from esni_navigator.navigator_node import PARAMETERS
from esni_ros.node_main import READY_MESSAGE
from esni_ros.testing import NodeProcess, wait_for
import pytest
from test_ros2cli_processes import daemon_graph_until, ros2_all
import yaml

ROS2_PARAM = [sys.executable, '-m', 'esni_bringup.ros2cli.main', 'param']
NAVIGATOR = [sys.executable, '-m', 'esni_navigator.navigator_node']
# How long a first command may wait for a just-started node to be discovered [s].
DISCOVERY = '30'
TIMEOUT = 60.0  # one command's run on a loaded machine [s]


def ros2_param(*args):
    """Run ``ros2 param ARGS`` to completion; return the CompletedProcess (text output)."""
    return ros2_params(args)[0]


def ros2_params(*commands):
    """Run ``ros2 param ARGS`` for each ARGS of ``commands`` at once (``ros2_all``)."""
    return ros2_all(*[('param', *args) for args in commands], timeout=TIMEOUT,
                    env={'PYTHONUNBUFFERED': '1'})


def started(command):
    """Start a node process and wait for its ready line; return the NodeProcess."""
    process = NodeProcess(command, env={'PYTHONUNBUFFERED': '1'})
    try:
        _wait_for_ready(process)
    except BaseException:
        process.stop()
        raise
    return process


def _wait_for_ready(process, timeout=TIMEOUT):
    deadline = time.monotonic() + timeout
    while READY_MESSAGE not in process.output():
        assert process.alive(), process.output()
        assert time.monotonic() < deadline, f'not ready:\n{process.output()}'
        time.sleep(0.05)


def ok(result):
    """Assert the command succeeded; return its stdout."""
    assert result.returncode == 0, (result.stdout, result.stderr)
    return result.stdout


@pytest.fixture(scope='module')
def navigator():
    """
    Start a navigator node and wait until the ros2 daemon's graph has it.

    The daemon is started and waited for while the navigator starts (a command that finds
    none would start one as well, wait for it and answer from it); the first command then
    waits up to ``DISCOVERY`` s for the daemon to discover the navigator, so that later
    commands find it within their default 1 s ``--timeout``.
    """
    process = NodeProcess(NAVIGATOR, env={'PYTHONUNBUFFERED': '1'})
    with process:
        subprocess.run([*ROS2_PARAM[:-1], 'daemon', 'start'], check=True, timeout=TIMEOUT,
                       capture_output=True)
        wait_for(is_daemon_running, TIMEOUT, lambda: time.sleep(0.05), 'the ros2 daemon')
        _wait_for_ready(process)
        result = ros2_param('get', '/navigator', 'planner', '--timeout', DISCOVERY)
        assert result.returncode == 0, (result.stdout, result.stderr, process.output())
        yield process


DEFAULTS = {entry.name: entry.default for entry in PARAMETERS}
CHANGED = ('max_replans', 'planner', 'step_delay')  # what the tests that use restore set


@pytest.fixture
def restore(navigator):
    """Set the parameters the test changes back to their defaults after it."""
    yield
    for result in ros2_params(*[('set', '/navigator', name, str(DEFAULTS[name]))
                                for name in CHANGED]):
        ok(result)


def test_get_planner(navigator):
    typed, hidden, rate = ros2_params(('get', '/navigator', 'planner'),
                                      ('get', 'navigator', 'planner', '--hide-type'),
                                      ('get', '/navigator', 'feedback_rate'))
    assert ok(typed) == 'String value is: esni\n'
    assert ok(hidden) == 'esni\n'
    assert ok(rate) == 'Double value is: 10.0\n'


def test_set_a_valid_value_then_get_shows_it(restore):
    result = ros2_param('set', '/navigator', 'max_replans', '7')
    assert ok(result) == 'Set parameter successful\n'
    assert ok(ros2_param('get', '/navigator', 'max_replans')) == 'Integer value is: 7\n'
    assert ok(ros2_param('set', '/navigator', 'planner', 'astar')) == \
        'Set parameter successful\n'
    assert ok(ros2_param('get', '/navigator', 'planner')) == 'String value is: astar\n'


@pytest.mark.parametrize('name, value, words', [
    ('max_replans', '5000', 'Min: 0, Max: 1000, value: 5000'),
    ('feedback_rate', '0.01', 'Min: 0.1, Max: 1000.0, value: 0.01'),
    ('planner', 'dijkstra', "'dijkstra' is not accepted; use one of esni, astar"),
])
def test_set_out_of_range_or_choice_is_refused_with_what_is_accepted(
        navigator, name, value, words):
    result = ros2_param('set', '/navigator', name, value)
    # As ros2cli: the refusal goes to stderr, the exit code is still 0.
    assert result.returncode == 0 and result.stdout == ''
    assert result.stderr.startswith('Setting parameter failed: ') and words in result.stderr
    assert ok(ros2_param('get', '/navigator', name, '--hide-type')) == f'{DEFAULTS[name]}\n'


def test_set_a_value_of_the_wrong_type_is_refused(navigator):
    result = ros2_param('set', '/navigator', 'planner', '5')
    assert result.stderr.startswith('Setting parameter failed: Wrong parameter type')
    assert ok(ros2_param('get', '/navigator', 'planner')) == 'String value is: esni\n'


def test_describe_shows_the_parameter_table(navigator):
    names = ['planner', 'max_replans', 'feedback_rate', 'step_delay']
    out = ok(ros2_param('describe', '/navigator', *names))
    table = {entry.name: entry for entry in PARAMETERS}
    expected = []
    for name in names:
        descriptor = table[name].descriptor()
        descriptor.name = name
        expected += param.describe_lines(api.message_to_ordereddict(descriptor))
    assert out == '\n'.join(expected) + '\n'
    assert ('Parameter name: feedback_rate\n  Type: double\n'
            '  Description: highest rate of action feedback [Hz]\n  Constraints:\n'
            '    Min value: 0.1\n    Max value: 1000.0\n') in out
    assert '    Additional constraints: one of: esni, astar\n' in out


def test_list(navigator):
    names = sorted(entry.name for entry in PARAMETERS)
    out, filtered, typed, every = (ok(result) for result in ros2_params(
        ('list', '/navigator'), ('list', '/navigator', '--filter', 'm'),
        ('list', '/navigator', '--param-type'), ('list',)))
    assert {f'  {name}' for name in names} <= set(out.splitlines())
    assert filtered == '  max_replans\n  move_timeout\n'
    assert '  max_replans (type: integer)\n' in typed
    every = every.splitlines()
    assert every[every.index('/navigator:') + 1] == '  feedback_rate'


def test_dump_is_a_params_file_that_a_new_node_takes(navigator, tmp_path):
    # Its own node name, so that the second node can have it too, after the first stopped.
    first = started([*NAVIGATOR, '--ros-args', '-r', '__node:=dumped'])
    with first:
        # Once the daemon has the node, both sets find it within their --timeout.
        daemon_graph_until(lambda graph: has_node(graph, '/dumped'), float(DISCOVERY))
        for result in ros2_params(('set', '/dumped', 'max_replans', '4', '--timeout', DISCOVERY),
                                  ('set', '/dumped', 'planner', 'astar')):
            assert ok(result)
        text = ok(ros2_param('dump', '/dumped'))
    dumped = yaml.safe_load(text)
    assert list(dumped) == ['/dumped']
    values = dumped['/dumped']['ros__parameters']
    assert values['max_replans'] == 4 and values['planner'] == 'astar'
    assert values['feedback_rate'] == 10.0
    params_file = tmp_path / 'dumped.yaml'
    params_file.write_text(text)
    with started([*NAVIGATOR, '--ros-args', '--params-file', str(params_file), '-r',
                  '__node:=dumped']):
        assert ok(ros2_param('get', '/dumped', 'max_replans', '--timeout', DISCOVERY)) == \
            'Integer value is: 4\n'
        assert ok(ros2_param('get', '/dumped', 'planner')) == 'String value is: astar\n'


def test_load_sets_each_parameter_and_says_which_were_refused(restore, tmp_path):
    params_file = tmp_path / 'load.yaml'
    params_file.write_text('/**:\n  ros__parameters:\n    step_delay: 0.5\n'
                           '/navigator:\n  ros__parameters:\n    max_replans: 3\n'
                           '    feedback_rate: 5000.0\n')
    # Both loads set max_replans to 3; only the second sets step_delay.
    result, wildcard = ros2_params(('load', '/navigator', str(params_file)),
                                   ('load', '/navigator', str(params_file), '--use-wildcard'))
    assert result.returncode == 0
    assert result.stdout == 'Set parameter max_replans successful\n'
    assert result.stderr == ('Set parameter feedback_rate failed: Parameter feedback_rate out '
                             'of range Min: 0.1, Max: 1000.0, value: 5000.0\n')
    result = wildcard
    assert result.stdout == ('Set parameter step_delay successful\n'
                             'Set parameter max_replans successful\n')
    assert ok(ros2_param('get', '/navigator', 'step_delay')) == 'Double value is: 0.5\n'


def test_load_of_a_dump_sets_everything_but_the_read_only(navigator, tmp_path):
    params_file = tmp_path / 'navigator.yaml'
    params_file.write_text(ok(ros2_param('dump', '/navigator')))
    result = ros2_param('load', '/navigator', str(params_file))
    assert result.returncode == 0
    assert 'Set parameter planner successful\n' in result.stdout
    assert result.stderr == ('Set parameter start_type_description_service failed: Trying to '
                             'set a read-only parameter: start_type_description_service.\n')


def test_delete_of_a_declared_parameter_is_refused(navigator):
    result, both = ros2_params(('delete', '/navigator', 'max_replans'),
                               ('delete', '/navigator', 'max_replans', 'step_delay'))
    assert result.returncode == 0
    assert result.stderr == 'Deleting parameter failed: Static parameter cannot be undeclared\n'
    result = both
    assert result.stderr.splitlines() == [
        'max_replans: Deleting parameter failed: Static parameter cannot be undeclared',
        'step_delay: Deleting parameter failed: Static parameter cannot be undeclared']


@pytest.mark.parametrize('args, error', [
    (('get', '/nobody', 'planner'), 'Node not found\n'),
    (('describe', '/nobody', 'planner'), 'Node not found\n'),
    (('list', '/nobody'), 'Node not found\n'),
    (('get', '/navigator', 'nope'), 'Parameter not set\n'),
    (('load', '/navigator', '/nonexistent/params.yaml'),
     "Cannot read parameter file '/nonexistent/params.yaml': [Errno 2] No such file or "
     "directory: '/nonexistent/params.yaml'\n"),
])
def test_errors(navigator, args, error):
    result = ros2_param(*args)
    assert (result.returncode, result.stdout, result.stderr) == (1, '', error)


def test_describe_of_an_unknown_parameter_prints_nothing(navigator):
    # As ros2cli: rclpy answers no descriptor at all when one name is not declared.
    assert ok(ros2_param('describe', '/navigator', 'nope', 'planner')) == ''


MUTE_NODE = ('import rclpy; rclpy.init(); '
             "node = rclpy.create_node('mute', start_parameter_services=False); "
             f"node.get_logger().info('{READY_MESSAGE}'); rclpy.spin(node)")


def has_node(graph, name):
    """Return whether the daemon's ``graph`` has a node of this full name."""
    return any(node.full_name == name for node in graph.nodes)


def test_a_node_without_parameter_services_times_out():
    with started([sys.executable, '-c', MUTE_NODE]):
        # Once the daemon has the node, each command waits its 5 s for the services at once.
        daemon_graph_until(lambda graph: has_node(graph, '/mute'), float(DISCOVERY))
        result, dumped = ros2_params(('get', '/mute', 'x', '--timeout', DISCOVERY),
                                     ('dump', '/mute'))
        assert (result.returncode, result.stderr) == (1, 'Wait for service timed out\n')
        result = dumped
        assert (result.returncode, result.stderr) == (
            1, 'Wait for service timed out waiting for parameter services for node /mute\n')


def _lists_parameters(name):
    return NodeInfo(name=name, namespace='/', service_servers=[
        (f'/{name}/list_parameters', ['rcl_interfaces/srv/ListParameters'])])


@pytest.mark.parametrize('param_type', [False, True])
def test_list_of_every_node_goes_on_after_a_failed_call(monkeypatch, capsys, param_type):
    # In-process, with the graph and the service answers faked: /broken's call fails.
    graph = Graph(nodes=[_lists_parameters('broken'), _lists_parameters('fine')])
    strategy = SimpleNamespace(graph=lambda: graph, direct_node=lambda: None)
    monkeypatch.setattr(param_verb, 'NodeStrategy',
                        lambda args: contextlib.nullcontext(strategy))
    client = SimpleNamespace(list_parameters=lambda prefixes: 'list',
                             describe_parameters=lambda names: 'describe')
    monkeypatch.setattr(param_verb, '_client', lambda node, node_name: client)

    def answer(node, future, node_name, service=''):
        if node_name == '/broken' and future == ('describe' if param_type else 'list'):
            raise RuntimeError(param.service_error(node_name, 'it broke', service))
        if future == 'list':
            return SimpleNamespace(result=SimpleNamespace(names=['x']))
        return SimpleNamespace(descriptors=[SimpleNamespace(name='x', type=2)])

    monkeypatch.setattr(param_verb, '_answer', answer)
    args = argparse.Namespace(node_name=None, include_hidden_nodes=False, param_prefixes=[],
                              param_type=param_type, filter=None)
    assert param_verb.list_main(args) == 1
    out, err = capsys.readouterr()
    assert out == ('/fine:\n  x (type: integer)\n' if param_type else '/fine:\n  x\n')
    assert err == "Exception while calling service of node '/broken': it broke\n"
