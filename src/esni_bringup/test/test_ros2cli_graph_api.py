"""
Pure tests of the graph and interface verbs' logic: api.node, .service, .action, .interface.

The graphs are built by hand (``api.graph``), the interface files written to a fake prefix;
every expected output is the exact text ros2cli (Jazzy) prints.
"""

import pathlib

from esni_bringup.ros2cli.api import action as action_api
from esni_bringup.ros2cli.api import interface as interface_api
from esni_bringup.ros2cli.api import node as node_api
from esni_bringup.ros2cli.api import service as service_api
from esni_bringup.ros2cli.api.graph import Graph, NodeInfo
from esni_interfaces.srv import ParseCommand
import pytest

NAVIGATE = 'esni_interfaces/action/Navigate'
NAVIGATOR = NodeInfo(
    name='navigator', namespace='/',
    publishers=[('/esni/navigate/_action/feedback',
                 ['esni_interfaces/action/Navigate_FeedbackMessage']),
                ('/esni/navigate/_action/status', ['action_msgs/msg/GoalStatusArray']),
                ('/esni/plan', ['nav_msgs/msg/Path']),
                ('/rosout', ['rcl_interfaces/msg/Log'])],
    subscribers=[('/map', ['nav_msgs/msg/OccupancyGrid'])],
    service_servers=[('/esni/navigate/_action/send_goal',
                      ['esni_interfaces/action/Navigate_SendGoal']),
                     ('/navigator/get_parameters', ['rcl_interfaces/srv/GetParameters'])],
    service_clients=[('/esni/sim/move', ['esni_interfaces/srv/Move'])],
    action_servers=[('/esni/navigate', [NAVIGATE])])
COMMANDER = NodeInfo(name='commander', namespace='/esni',
                     action_clients=[('/esni/navigate', [NAVIGATE])])
HIDDEN = NodeInfo(name='_ros2cli_daemon_7', namespace='/',
                  action_clients=[('/esni/navigate', [NAVIGATE])])
SERVICES = [
    ('/esni/navigate/_action/send_goal', ['esni_interfaces/action/Navigate_SendGoal']),
    ('/esni/parse_command', ['esni_interfaces/srv/ParseCommand']),
    ('/navigator/get_parameters', ['rcl_interfaces/srv/GetParameters']),
    ('/parser/get_parameters', ['rcl_interfaces/srv/GetParameters']),
]
GRAPH = Graph(nodes=[COMMANDER, HIDDEN, NAVIGATOR], services=SERVICES,
              actions=[('/esni/navigate', [NAVIGATE]), ('/esni/explore', ['x/action/E'])])


# --- ros2 node ------------------------------------------------------------------------------

NAVIGATOR_INFO = """\
/navigator
  Subscribers:
    /map: nav_msgs/msg/OccupancyGrid
  Publishers:
    /esni/plan: nav_msgs/msg/Path
    /rosout: rcl_interfaces/msg/Log
  Service Servers:
    /navigator/get_parameters: rcl_interfaces/srv/GetParameters
  Service Clients:
    /esni/sim/move: esni_interfaces/srv/Move
  Action Servers:
    /esni/navigate: esni_interfaces/action/Navigate
  Action Clients:

"""


def test_node_info_hides_the_topics_and_services_of_actions():
    lines, warnings = node_api.info_output(GRAPH, '/navigator')
    assert '\n'.join(lines) + '\n' == NAVIGATOR_INFO
    assert warnings == []


def test_node_info_include_hidden_shows_them():
    lines, _ = node_api.info_output(GRAPH, '/navigator', include_hidden=True)
    assert lines[4:6] == [
        '    /esni/navigate/_action/feedback: esni_interfaces/action/Navigate_FeedbackMessage',
        '    /esni/navigate/_action/status: action_msgs/msg/GoalStatusArray']
    assert '    /esni/navigate/_action/send_goal: esni_interfaces/action/Navigate_SendGoal' \
        in lines


def test_node_info_of_a_namespaced_node_with_empty_sections():
    lines, _ = node_api.info_output(GRAPH, '/esni/commander')
    assert lines == ['/esni/commander', '  Subscribers:', '', '  Publishers:', '',
                     '  Service Servers:', '', '  Service Clients:', '', '  Action Servers:',
                     '', '  Action Clients:', '    /esni/navigate: ' + NAVIGATE]


@pytest.mark.parametrize('name, include_hidden', [
    ('/nope', False), ('navigator', False), ('/_ros2cli_daemon_7', False)])
def test_node_info_unknown_node(name, include_hidden):
    with pytest.raises(ValueError, match=f"^Unable to find node '{name}'$"):
        node_api.info_output(GRAPH, name, include_hidden)


def test_node_info_of_a_hidden_node_with_include_hidden():
    lines, _ = node_api.info_output(GRAPH, '/_ros2cli_daemon_7', include_hidden=True)
    assert lines[0] == '/_ros2cli_daemon_7'


def test_node_info_warns_when_several_nodes_share_the_name():
    graph = Graph(nodes=[NAVIGATOR, NAVIGATOR, COMMANDER])
    lines, warnings = node_api.info_output(graph, '/navigator')
    assert warnings == ['There are 2 nodes in the graph with the exact name "/navigator". '
                        'You are seeing information about only one of them.']
    assert '\n'.join(lines) + '\n' == NAVIGATOR_INFO


def test_node_list():
    assert node_api.list_output(GRAPH) == (['/esni/commander', '/navigator'], [])
    assert node_api.list_output(GRAPH, include_hidden=True)[0] == \
        ['/_ros2cli_daemon_7', '/esni/commander', '/navigator']
    assert node_api.list_output(GRAPH, count=True) == (['2'], [])
    assert node_api.list_output(GRAPH, include_hidden=True, count=True) == (['3'], [])
    lines, warnings = node_api.list_output(Graph(nodes=[NAVIGATOR, COMMANDER, NAVIGATOR]))
    assert lines == ['/esni/commander', '/navigator', '/navigator']
    assert warnings == ['WARNING: Be aware that there are nodes in the graph that share an '
                        'exact name, which can have unintended side effects.']


def test_a_node_is_hidden_by_its_base_name_only():
    # ros2node's rule, which ``param`` uses too: a hidden namespace does not hide a node.
    in_hidden_namespace = NodeInfo(name='visible', namespace='/_private')
    graph = Graph(nodes=[in_hidden_namespace, HIDDEN, NAVIGATOR])
    assert node_api.visible_nodes(graph) == [in_hidden_namespace, NAVIGATOR]
    assert node_api.visible_nodes(graph, include_hidden=True) == graph.nodes
    assert node_api.is_hidden_node(NodeInfo(name='', namespace='/'))


# --- ros2 service ---------------------------------------------------------------------------

def test_service_list():
    assert service_api.list_lines(SERVICES) == [
        '/esni/parse_command', '/navigator/get_parameters', '/parser/get_parameters']
    assert service_api.list_lines(SERVICES, show_types=True)[0] == \
        '/esni/parse_command [esni_interfaces/srv/ParseCommand]'
    assert service_api.list_lines(SERVICES, include_hidden=True)[0] == \
        '/esni/navigate/_action/send_goal'
    assert service_api.list_lines(SERVICES, count=True) == ['3']
    assert service_api.list_lines(SERVICES, include_hidden=True, count=True) == ['4']


def test_service_type_and_find():
    assert service_api.service_type(SERVICES, '/esni/parse_command') == \
        'esni_interfaces/srv/ParseCommand'
    assert service_api.service_type(SERVICES, '/nope') is None
    assert service_api.service_type(SERVICES, '/esni/navigate/_action/send_goal') is None
    assert service_api.service_type(SERVICES, '/esni/navigate/_action/send_goal', True) == \
        'esni_interfaces/action/Navigate_SendGoal'
    assert service_api.find_lines(SERVICES, 'rcl_interfaces/srv/GetParameters') == \
        ['/navigator/get_parameters', '/parser/get_parameters']
    assert service_api.find_lines(SERVICES, 'rcl_interfaces/srv/GetParameters', count=True) == \
        ['2']


def test_service_call_request_and_response_text():
    srv_class = service_api.service_class('esni_interfaces/ParseCommand')
    assert srv_class is ParseCommand
    request = service_api.make_request(srv_class, "{text: 'bring me a banana'}")
    assert service_api.request_text(request) == \
        'requester: making request: esni_interfaces.srv.ParseCommand_Request(' \
        "text='bring me a banana')\n"
    response = ParseCommand.Response(success=False, message='No.')
    assert service_api.response_text(response).startswith(
        "response:\nesni_interfaces.srv.ParseCommand_Response(success=False, message='No.', "
        'plan=esni_interfaces.msg.TaskPlan(')


@pytest.mark.parametrize('identifier, message', [
    ('esni_interfaces/srv/Nope', 'The passed service type is invalid'),
    ('esni_interfaces', 'The passed service type is invalid'),
    ('std_msgs/msg/String', 'The passed type is not a service'),
])
def test_service_class_errors(identifier, message):
    with pytest.raises(ValueError, match=f'^{message}$'):
        service_api.service_class(identifier)


@pytest.mark.parametrize('values, message', [
    ('{txt: x}', "Failed to populate field: 'ParseCommand_Request' object has no attribute "
                 "'txt'"),
    ('just text', 'Failed to populate field: '),
    ('{a: [}', 'Failed to populate field: '),
])
def test_service_call_value_errors(values, message):
    with pytest.raises(ValueError) as error:
        service_api.make_request(ParseCommand, values)
    assert str(error.value).startswith(message)


# --- ros2 action ----------------------------------------------------------------------------

def test_action_info():
    assert action_api.info_lines(GRAPH, '/esni/navigate', '/esni/navigate') == [
        'Action: /esni/navigate', 'Action clients: 2', '    /esni/commander',
        '    /_ros2cli_daemon_7', 'Action servers: 1', '    /navigator']
    assert action_api.info_lines(GRAPH, 'esni/navigate', '/esni/navigate', show_types=True) == [
        'Action: esni/navigate', 'Action clients: 2', f'    /esni/commander [{NAVIGATE}]',
        f'    /_ros2cli_daemon_7 [{NAVIGATE}]', 'Action servers: 1',
        f'    /navigator [{NAVIGATE}]']
    assert action_api.info_lines(GRAPH, '/esni/navigate', '/esni/navigate', count=True) == [
        'Action: /esni/navigate', 'Action clients: 2', 'Action servers: 1']
    assert action_api.info_lines(GRAPH, '/x', '/x') == [
        'Action: /x', 'Action clients: 0', 'Action servers: 0']


def test_action_list():
    assert action_api.list_lines(GRAPH.actions) == ['/esni/explore', '/esni/navigate']
    assert action_api.list_lines(GRAPH.actions, show_types=True) == [
        '/esni/explore [x/action/E]', f'/esni/navigate [{NAVIGATE}]']
    assert action_api.list_lines(GRAPH.actions, count=True) == ['2']


# --- ros2 interface -------------------------------------------------------------------------

FILES = {
    'demo_msgs/msg/Cell.msg': '# A grid cell.\n\nint32 x  # column [cells]\nint32 y\n',
    'demo_msgs/msg/Path.msg': ('# A path of cells.\n'
                               '#\n'
                               '\n'
                               'uint8 KIND_A=1  # the first kind\n'
                               'Cell[] cells    # in order\n'
                               'string name\n'),
    'demo_msgs/srv/Plan.srv': '# Plan a path.\nCell start\n---\nPath path  # the plan\n',
    'demo_msgs/action/Go.action': 'Cell goal\n---\nbool ok\n---\nuint32 steps  # so far\n',
}


@pytest.fixture
def prefix(tmp_path, monkeypatch):
    """Make a prefix with the interface package demo_msgs (and std_srvs of the wheels after)."""
    index = tmp_path / 'share' / 'ament_index' / 'resource_index'
    names = []
    for relative, text in FILES.items():
        path = tmp_path / 'share' / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        kind_and_name = relative.split('/', 1)[1]
        names += [kind_and_name.rsplit('.', 1)[0] + '.idl', kind_and_name]
    for resource, content in (('packages', ''), ('rosidl_interfaces', '\n'.join(names))):
        (index / resource).mkdir(parents=True, exist_ok=True)
        (index / resource / 'demo_msgs').write_text(content)
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(tmp_path))
    return tmp_path


def _show(identifier, *args, **kwargs):
    return '\n'.join(interface_api.show_lines(identifier, *args, **kwargs)) + '\n'


def test_show_prints_the_file_and_nested_types_a_tab_deeper_without_comments(prefix):
    assert _show('demo_msgs/msg/Path') == (
        '# A path of cells.\n'
        '#\n'
        '\n'
        'uint8 KIND_A=1  # the first kind\n'
        'Cell[] cells    # in order\n'
        # ros2interface cuts a trailing comment one character before the parser's text of
        # it, which rosidl_adapter (Jazzy) gives without the space after '#'.
        '\tint32 x  #\n'
        '\tint32 y\n'
        'string name\n')


def test_show_comment_options(prefix):
    assert _show('demo_msgs/srv/Plan', show_comments=False) == (
        'Cell start\n\tint32 x  #\n\tint32 y\n---\nPath path  #\n'
        '\t#\n'  # a bare '#' is no comment to rosidl_adapter (ros2cli#769)
        '\tuint8 KIND_A=1  # the first kind\n'  # constants keep their comment
        '\tCell[] cells    #\n\t\tint32 x  #\n\t\tint32 y\n\tstring name\n')
    assert _show('demo_msgs/action/Go', True, True) == (
        'Cell goal\n\t# A grid cell.\n\n\tint32 x  # column [cells]\n\tint32 y\n---\n'
        'bool ok\n---\nuint32 steps  # so far\n')


def test_show_errors(prefix):
    with pytest.raises(ValueError, match="^Invalid name 'demo_msgs/Path'. Expected three "
                                         "parts separated by '/'$"):
        _show('demo_msgs/Path')
    with pytest.raises(LookupError, match="^\"package 'nope_msgs' not found, searching: "):
        _show('nope_msgs/msg/Path')
    missing = prefix / 'share' / 'demo_msgs' / 'msg' / 'Nope.msg'
    with pytest.raises(LookupError, match=f"^Could not find the interface '{missing}'$"):
        _show('demo_msgs/msg/Nope')


def test_show_falls_back_to_the_python_class_without_a_file(prefix, monkeypatch):
    monkeypatch.setenv('AMENT_PREFIX_PATH', f'{prefix}:/nonexistent')
    notes = []

    def read(identifier):
        return interface_api.interface_text(identifier, notes.append)

    # esni_interfaces is not in the fake prefix: its files are not found, its classes are.
    with pytest.raises(LookupError):
        interface_api.get_interface_path('esni_interfaces/srv/ParseCommand')
    text = _show('esni_interfaces/srv/ParseCommand', read=read)
    assert text.startswith('string text\n---\nbool success\nstring message\n'
                           'esni_interfaces/TaskPlan plan\n\tstd_msgs/Header header\n')
    assert '\tesni_interfaces/BasicTask[] steps\n\t\tuint8 action\n' in text
    assert notes[0] == ("No interface file of 'esni_interfaces/srv/ParseCommand' is installed: "
                        'its definition below is made from the Python class (no comments, '
                        'constants or default values)')


@pytest.mark.parametrize('python_type, msg_type', [
    ('int32', 'int32'), ('sequence<esni_interfaces/Cell>', 'esni_interfaces/Cell[]'),
    ('sequence<int32, 5>', 'int32[<=5]'), ('uint8[3]', 'uint8[3]'), ('string<=8', 'string<=8'),
    ('boolean', 'bool'), ('sequence<double>', 'float64[]'), ('octet[4]', 'byte[4]'),
])
def test_msg_field_type(python_type, msg_type):
    assert interface_api.msg_field_type(python_type) == msg_type


def test_list_package_and_packages(prefix):
    interfaces = interface_api.get_interfaces()
    assert interfaces == {'demo_msgs': ['action/Go', 'msg/Cell', 'msg/Path', 'srv/Plan']}
    assert interface_api.list_lines(interfaces) == [
        'Messages:', '    demo_msgs/msg/Cell', '    demo_msgs/msg/Path',
        'Services:', '    demo_msgs/srv/Plan', 'Actions:', '    demo_msgs/action/Go']
    assert interface_api.list_lines(interfaces, only_srvs=True, only_actions=True) == [
        'Services:', '    demo_msgs/srv/Plan', 'Actions:', '    demo_msgs/action/Go']
    assert interface_api.package_lines(interfaces, only_msgs=True) == [
        'demo_msgs/msg/Cell', 'demo_msgs/msg/Path']
    assert interface_api.packages_lines(interfaces) == ['demo_msgs']
    assert interface_api.packages_lines({'a': ['msg/X'], 'b': ['srv/Y']}, only_srvs=True) == \
        ['b']
    with pytest.raises(LookupError, match="^Unknown package 'nope'$"):
        interface_api.get_interfaces(['nope'])


def test_show_of_an_installed_action_is_its_file():
    text = _show(NAVIGATE)
    path = pathlib.Path(interface_api.get_interface_path(NAVIGATE))
    assert path.name == 'Navigate.action' and path.parent.name == 'action'
    source = path.read_text()
    # The file as it is, each field of type Cell followed by Cell's fields one tab deeper.
    assert text == source.replace('Cell target_cell\n', 'Cell target_cell\n'
                                  '\tint32 x  #\n\tint32 y  #\n') \
        .replace('Cell final_cell\n', 'Cell final_cell\n\tint32 x  #\n\tint32 y  #\n') \
        .replace('robot cell now\n', 'robot cell now\n\tint32 x  #\n\tint32 y  #\n')
