"""
``ros2 node|service|action|interface`` as users run them, against ESNI's real nodes.

The parser node (esni_language) and the navigator node (esni_navigator) run as their own
processes; every command runs as ``python -m esni_bringup.ros2cli.main`` (helpers of
test_ros2cli_processes). A verb that reads the graph may ask a daemon started a moment ago,
whose discovery is still filling in: the tests ask again (0.2 s apart) until the output is
the one expected, within a deadline, instead of sleeping a fixed time.
"""

import pathlib
import re
import subprocess
import sys
import time

from esni_bringup.ros2cli.api import interface as interface_api
from esni_ros.testing import NodeProcess
import pytest
from test_ros2cli_processes import ENV, ROS2, ros2, ros2_all, start, wait_output

READY = 'spinning: ready for requests'
RETRY_PAUSE = 0.2  # between runs of the same command [s]
NAVIGATOR_INFO = """\
/navigator
  Subscribers:
    /esni/objects: esni_interfaces/msg/ObjectArray
    /esni/pose: geometry_msgs/msg/PoseStamped
    /esni/section_graph: esni_interfaces/msg/SectionGraph
    /esni/sections: esni_interfaces/msg/SectionMap
    /map: nav_msgs/msg/OccupancyGrid
  Publishers:
    /esni/plan: nav_msgs/msg/Path
    /parameter_events: rcl_interfaces/msg/ParameterEvent
    /rosout: rcl_interfaces/msg/Log
  Service Servers:
    /navigator/describe_parameters: rcl_interfaces/srv/DescribeParameters
    /navigator/get_parameter_types: rcl_interfaces/srv/GetParameterTypes
    /navigator/get_parameters: rcl_interfaces/srv/GetParameters
    /navigator/get_type_description: type_description_interfaces/srv/GetTypeDescription
    /navigator/list_parameters: rcl_interfaces/srv/ListParameters
    /navigator/set_parameters: rcl_interfaces/srv/SetParameters
    /navigator/set_parameters_atomically: rcl_interfaces/srv/SetParametersAtomically
  Service Clients:
    /esni/sim/move: esni_interfaces/srv/Move
  Action Servers:
    /esni/navigate: esni_interfaces/action/Navigate
  Action Clients:

"""


@pytest.fixture(scope='module')
def nodes():
    """Run the real parser and navigator nodes until the module's tests are done."""
    parser = NodeProcess([sys.executable, '-m', 'esni_language.parser_node'])
    navigator = NodeProcess([sys.executable, '-m', 'esni_navigator.navigator_node'])
    with parser, navigator:
        wait_output(parser, READY, timeout=30)
        wait_output(navigator, READY, timeout=30)
        yield parser, navigator


def ros2_until(args, done, timeout=20.0):
    """
    Run ``ros2 ARGS`` until ``done(result)`` holds; return the last result.

    With a pause of ``RETRY_PAUSE`` s between runs: back to back, the runs would load the
    machine (two cores) that the nodes under test run on.
    """
    deadline = time.monotonic() + timeout
    while True:
        result = ros2(*args)
        if done(result) or time.monotonic() > deadline:
            return result
        time.sleep(RETRY_PAUSE)


def ros2_until_all(*checks, timeout=20.0):
    """
    Run ``ros2 ARGS`` for each ``(ARGS, done)`` of ``checks`` at once (``ros2_all``).

    Those whose ``done(result)`` does not hold yet run again, ``RETRY_PAUSE`` s apart, until
    all hold or ``timeout`` s passed; return the last result of each, in order.
    """
    deadline = time.monotonic() + timeout
    results = [None] * len(checks)
    waiting = list(range(len(checks)))
    while True:
        for index, result in zip(waiting, ros2_all(*[checks[i][0] for i in waiting])):
            results[index] = result
        waiting = [i for i in waiting if not checks[i][1](results[i])]
        if not waiting or time.monotonic() > deadline:
            return results
        time.sleep(RETRY_PAUSE)


def assert_count_matches(list_args, count_args, timeout=20.0):
    """
    Check that ``ros2 COUNT_ARGS`` prints the number of lines ``ros2 LIST_ARGS`` prints.

    Nodes of other processes may come and go in this domain between the two calls: they
    are asked again until both saw the same graph.
    """
    deadline = time.monotonic() + timeout
    while True:
        lines = ros2(*list_args).stdout.splitlines()
        count = ros2(*count_args).stdout
        if count == f'{len(lines)}\n' or time.monotonic() > deadline:
            break
        time.sleep(RETRY_PAUSE)
    assert count == f'{len(lines)}\n'


# --- ros2 service ---------------------------------------------------------------------------

def test_service_call_parse_command_prints_the_plan(nodes):
    result = ros2('service', 'call', '/esni/parse_command', 'esni_interfaces/srv/ParseCommand',
                  "{text: 'bring me a banana'}")
    assert (result.returncode, result.stderr) == (0, ''), result.stdout
    # The client may not have discovered the server yet: ros2service then says it waits.
    assert re.fullmatch(
        r'(waiting for service to become available\.\.\.\n)?'
        r'requester: making request: esni_interfaces\.srv\.ParseCommand_Request\('
        r"text='bring me a banana'\)\n\n"
        r'response:\nesni_interfaces\.srv\.ParseCommand_Response\(success=True, .*\)\n\n',
        result.stdout), result.stdout
    response = result.stdout.split('response:\n')[1]
    assert "command='bring me a banana', query='Bring', args=['banana', 'user']" in response
    tasks = re.findall(r"text='(\w+\(\w+\))'", response)
    assert tasks == ['find(banana)', 'navigate(banana)', 'pickup(banana)', 'navigate(user)',
                     'drop(banana)']


def test_service_call_at_a_rate_until_ctrl_c(nodes):
    with start('service', 'call', '-r', '20', '/esni/parse_command',
               'esni_interfaces/srv/ParseCommand', '{text: go to the kitchen}') as call:
        deadline = time.monotonic() + 20
        while call.output().count('response:\n') < 3:
            assert call.alive() and time.monotonic() < deadline, call.output()
            time.sleep(0.05)
        assert call.output().count('requester: making request: ') >= 3
        assert call.stop() == 2  # SIGINT, as ros2cli


@pytest.mark.parametrize('args, message', [
    (['/esni/parse_command', 'esni_interfaces/srv/Nope'], 'The passed service type is invalid'),
    (['/esni/parse_command', 'std_msgs/msg/String'], 'The passed type is not a service'),
    (['/esni/parse_command', 'esni_interfaces/ParseCommand', '{txt: x}'],
     "Failed to populate field: 'ParseCommand_Request' object has no attribute 'txt'"),
    (['-r', '0', '/esni/parse_command', 'esni_interfaces/ParseCommand'],
     'rate must be greater than zero'),
])
def test_service_call_errors(args, message):
    result = ros2('service', 'call', *args)
    assert (result.returncode, result.stdout, result.stderr) == (1, '', message + '\n')


def test_service_list_type_and_find(nodes):
    everyone = ('/esni/parse_command [', '/navigator/set_parameters_atomically [',
                '/parser/set_parameters_atomically [')
    parameters = {'/navigator/get_parameters', '/parser/get_parameters'}
    listed, hidden, typed, nope, found = ros2_until_all(
        (['service', 'list', '-t'], lambda r: all(name in r.stdout for name in everyone)),
        (['service', 'list', '--include-hidden-services'],
         lambda r: '/esni/navigate/_action/send_goal\n' in r.stdout),
        (['service', 'type', '/esni/parse_command'], lambda r: r.returncode == 0),
        (['service', 'type', '/esni/nope'], lambda r: True),
        (['service', 'find', 'rcl_interfaces/srv/GetParameters'],
         lambda r: parameters <= set(r.stdout.splitlines())))
    lines = listed.stdout.splitlines()
    assert '/esni/parse_command [esni_interfaces/srv/ParseCommand]' in lines
    assert lines == sorted(lines)
    assert not [line for line in lines if '/_action/' in line]  # hidden
    assert '/esni/navigate/_action/send_goal' in hidden.stdout.splitlines()
    assert_count_matches(['service', 'list'], ['service', 'list', '-c'])
    assert (typed.returncode, typed.stdout) == (0, 'esni_interfaces/srv/ParseCommand\n')
    assert (nope.returncode, nope.stdout, nope.stderr) == (1, '', '')
    assert parameters <= set(found.stdout.splitlines())


# --- ros2 node ------------------------------------------------------------------------------

def test_node_info_of_the_real_navigator(nodes):
    result, hidden = ros2_until_all(
        (['node', 'info', '/navigator'], lambda r: r.stdout == NAVIGATOR_INFO),
        (['node', 'info', '/navigator', '--include-hidden'],
         lambda r: '/_action/send_goal' in r.stdout))
    assert (result.stdout, result.stderr, result.returncode) == (NAVIGATOR_INFO, '', 0)
    hidden = hidden.stdout
    assert '    /esni/navigate/_action/status: action_msgs/msg/GoalStatusArray\n' in hidden
    assert '    /esni/navigate/_action/send_goal: esni_interfaces/action/Navigate_SendGoal\n' \
        in hidden


def test_node_info_of_an_unknown_node(nodes):
    result = ros2('node', 'info', '/esni/nobody')
    assert (result.returncode, result.stdout, result.stderr) == \
        (1, '', "Unable to find node '/esni/nobody'\n")


def test_node_list(nodes):
    result, everything = ros2_until_all(
        (['node', 'list'], lambda r: {'/navigator', '/parser'} <= set(r.stdout.splitlines())),
        (['node', 'list', '-a'], lambda r: '/_ros2cli' in r.stdout))
    names = result.stdout.splitlines()
    assert {'/navigator', '/parser'} <= set(names) and names == sorted(names)
    assert not [name for name in names if name.rsplit('/', 1)[1].startswith('_')]
    everything = everything.stdout.splitlines()
    assert [name for name in everything if name.startswith('/_ros2cli')]
    assert_count_matches(['node', 'list', '-a'], ['node', 'list', '-a', '-c'])


def test_two_nodes_of_one_name_are_warned_about(nodes):
    with NodeProcess([sys.executable, '-m', 'esni_language.parser_node']) as twin:
        wait_output(twin, READY, timeout=30)
        warning = ('There are 2 nodes in the graph with the exact name "/parser". '
                   'You are seeing information about only one of them.\n')
        result = ros2_until(['node', 'info', '/parser'], lambda r: r.stderr == warning)
        assert result.stderr == warning
        assert result.stdout.startswith('/parser\n  Subscribers:\n')
        listed = ros2_until(['node', 'list'], lambda r: 'WARNING' in r.stderr)
        assert listed.stderr == ('WARNING: Be aware that there are nodes in the graph that '
                                 'share an exact name, which can have unintended side '
                                 'effects.\n')
        assert listed.stdout.splitlines().count('/parser') == 2


# --- ros2 action ----------------------------------------------------------------------------

def _action_info(text, name, types=''):
    """Check ``ros2 action info`` output: the navigator serves; return the clients' lines."""
    match = re.fullmatch(rf'Action: {name}\nAction clients: (\d+)\n((?:    /.*\n)*)'
                         rf'Action servers: 1\n    /navigator{re.escape(types)}\n', text)
    assert match, text
    clients = match.group(2).splitlines()
    # Nothing of this test is a client; a node another process left in this domain may be.
    assert int(match.group(1)) == len(clients)
    return clients


def test_action_list_and_info(nodes):
    server = re.compile(r'Action servers: 1\n    /navigator\b')
    navigate = '/esni/navigate [esni_interfaces/action/Navigate]'
    result, typed, counted, listed = ros2_until_all(
        (['action', 'info', '/esni/navigate'], lambda r: server.search(r.stdout)),
        (['action', 'info', 'esni/navigate', '-t'], lambda r: server.search(r.stdout)),
        (['action', 'info', '/esni/navigate', '-c'],
         lambda r: r.stdout.endswith('Action servers: 1\n')),
        (['action', 'list', '-t'], lambda r: navigate in r.stdout))
    assert result.returncode == 0
    _action_info(result.stdout, '/esni/navigate')
    clients = _action_info(typed.stdout, 'esni/navigate', ' [esni_interfaces/action/Navigate]')
    assert all(line.endswith(' [esni_interfaces/action/Navigate]') for line in clients)
    assert re.fullmatch(r'Action: /esni/navigate\nAction clients: \d+\nAction servers: 1\n',
                        counted.stdout), counted.stdout
    assert navigate in listed.stdout.splitlines()
    assert_count_matches(['action', 'list'], ['action', 'list', '-c'])


# --- ros2 interface -------------------------------------------------------------------------

def test_interface_show_navigate_prints_the_file():
    result = ros2('interface', 'show', 'esni_interfaces/action/Navigate')
    assert (result.returncode, result.stderr) == (0, '')
    path = pathlib.Path(interface_api.get_interface_path('esni_interfaces/action/Navigate'))
    source = path.read_text().splitlines()
    lines = result.stdout.splitlines()
    assert [line for line in lines if not line.startswith('\t')] == source
    assert source[0] == '# Drive the robot to a section, a remembered object or a cell.'
    # Each Cell field is followed by Cell's own fields, a tab in, comments cut.
    index = lines.index('Cell target_cell')
    assert lines[index + 1:index + 3] == ['\tint32 x  #', '\tint32 y  #']


def test_interface_list_package_and_errors():
    lines = ros2('interface', 'list').stdout.splitlines()
    assert lines[0] == 'Messages:'
    assert lines.index('Services:') < lines.index('Actions:')
    assert '    esni_interfaces/action/Navigate' in lines[lines.index('Actions:'):]
    assert '    std_msgs/msg/String' in lines[:lines.index('Services:')]
    services = ros2('interface', 'list', '-s').stdout.splitlines()
    assert services[0] == 'Services:' and services[1:] == sorted(services[1:])
    assert '    esni_interfaces/srv/ParseCommand' in services
    package = ros2('interface', 'package', 'esni_interfaces', '-a').stdout.splitlines()
    assert package == ['esni_interfaces/action/ExecuteTask', 'esni_interfaces/action/Explore',
                       'esni_interfaces/action/Navigate']
    assert 'esni_interfaces' in ros2('interface', 'packages').stdout.splitlines()
    result = ros2('interface', 'show', 'esni_interfaces/Navigate')
    assert (result.returncode, result.stderr) == (
        1, "Invalid name 'esni_interfaces/Navigate'. Expected three parts separated by '/'\n")
    result = ros2('interface', 'package', 'nope_msgs')
    assert (result.returncode, result.stderr) == (1, "Unknown package 'nope_msgs'\n")


def test_interface_show_reads_the_type_from_stdin():
    result = subprocess.run([*ROS2, 'interface', 'show', '--no-comments', '-'],
                            input='esni_interfaces/msg/Cell\n', capture_output=True, text=True,
                            timeout=20, env=ENV)
    assert (result.returncode, result.stdout) == (0, 'int32 x  #\nint32 y  #\n')
