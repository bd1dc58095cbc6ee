"""Pure tests of the ros2cli stand-in's API: lookup, type names, YAML in, YAML out."""

import array
import os
import pkgutil
import signal
import subprocess
import sys

from action_msgs.msg import GoalStatus as GoalStatusMsg
from builtin_interfaces.msg import Time
from esni_bringup.ros2cli import api
from esni_bringup.ros2cli.api.graph import Endpoint, Graph, graph_settled, NodeInfo, QosInfo
from geometry_msgs.msg import PoseStamped, PoseWithCovariance
from nav_msgs.msg import OccupancyGrid, Path
import numpy
import pytest
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header, String
import yaml


# --- ros2 run lookup on a fake prefix -------------------------------------------------------

def _mark(prefix, package):
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / package
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text('')


def _file(path, executable=True):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text('#!/bin/sh\nexit 0\n')
    path.chmod(0o755 if executable else 0o644)
    return str(path)


@pytest.fixture
def prefixes(tmp_path):
    """Two install prefixes: ``first`` has demo_pkg and twice_pkg, ``second`` demo_pkg too."""
    first, second = tmp_path / 'first', tmp_path / 'second'
    _mark(first, 'demo_pkg')
    _file(first / 'lib' / 'demo_pkg' / 'talker')
    _file(first / 'lib' / 'demo_pkg' / 'b_dir' / 'helper')
    _file(first / 'lib' / 'demo_pkg' / 'a_dir' / 'helper2')
    _file(first / 'lib' / 'demo_pkg' / 'notes.txt', executable=False)
    _file(first / 'lib' / 'demo_pkg' / '.hidden' / 'listener')
    _mark(first, 'twice_pkg')
    _file(first / 'lib' / 'twice_pkg' / 'node')
    _file(first / 'lib' / 'twice_pkg' / 'nested' / 'node')
    _mark(second, 'demo_pkg')
    _file(second / 'lib' / 'demo_pkg' / 'listener')
    _mark(second, 'only_second')
    _file(second / 'lib' / 'only_second' / 'tool')
    _mark(second, 'no_lib')
    return [str(first), str(second)]


def test_prefixes_follow_ament_prefix_path_order():
    assert api.ament_prefixes({'AMENT_PREFIX_PATH': f'/a{os.pathsep}{os.pathsep}/b'}) == \
        ['/a', '/b']
    assert api.ament_prefixes({}) == []


def test_package_is_found_in_the_first_prefix_that_has_it(prefixes):
    assert api.get_package_prefix('demo_pkg', prefixes) == prefixes[0]
    assert api.get_package_prefix('only_second', prefixes) == prefixes[1]


def test_package_lookup_reads_ament_prefix_path(prefixes, monkeypatch):
    monkeypatch.setenv('AMENT_PREFIX_PATH', os.pathsep.join(reversed(prefixes)))
    assert api.get_package_prefix('demo_pkg') == prefixes[1]
    assert api.get_executable_path('demo_pkg', 'listener') == \
        os.path.join(prefixes[1], 'lib', 'demo_pkg', 'listener')


@pytest.mark.parametrize('name', ['missing_pkg', 'x', '_leading', 'bad/name', 'spa ce', 'ünï'])
def test_unknown_or_invalid_package_is_not_found(prefixes, name):
    with pytest.raises(api.PackageNotFound) as error:
        api.get_executable_path(name, 'talker', prefixes)
    assert str(error.value) == f"Package '{name}' not found"


def test_executables_walk_sorted_skipping_dot_dirs_and_plain_files(prefixes):
    base = os.path.join(prefixes[0], 'lib', 'demo_pkg')
    assert api.get_executable_paths('demo_pkg', prefixes) == [
        os.path.join(base, 'talker'),
        os.path.join(base, 'a_dir', 'helper2'),
        os.path.join(base, 'b_dir', 'helper'),
    ]


def test_executable_found_by_exact_basename_in_subdirectory(prefixes):
    path = api.get_executable_path('demo_pkg', 'helper', prefixes)
    assert path == os.path.join(prefixes[0], 'lib', 'demo_pkg', 'b_dir', 'helper')
    assert api.get_executable_path('demo_pkg', 'help', prefixes) is None


@pytest.mark.parametrize('executable', ['listener', 'notes.txt', 'nothing'])
def test_no_executable_found(prefixes, executable):
    # listener only lies in a dot-directory of the first prefix (the second is never searched
    # once the package is found); notes.txt is not executable.
    assert api.get_executable_path('demo_pkg', executable, prefixes) is None


def test_package_without_lib_directory_has_no_executables(prefixes):
    assert api.get_executable_paths('no_lib', prefixes) == []


def test_multiple_executables_lists_each_path(prefixes):
    with pytest.raises(api.MultipleExecutables) as error:
        api.get_executable_path('twice_pkg', 'node', prefixes)
    base = os.path.join(prefixes[0], 'lib', 'twice_pkg')
    assert str(error.value) == (f'Multiple executables found:\n- {base}/node\n'
                                f'- {base}/nested/node')


def test_command_keeps_arguments_and_prepends_the_split_prefix():
    argv = ['--ros-args', '-p', 'home:=flat', '--', '-x']
    assert api.build_command('/p/talker', argv) == ['/p/talker', *argv]
    assert api.build_command('/p/talker', ['a b'], "gdb -ex run --args 'x y'") == \
        ['gdb', '-ex', 'run', '--args', 'x y', '/p/talker', 'a b']


@pytest.mark.parametrize('code, line', [
    (0, None),
    (1, '[ros2run]: Process exited with failure 1'),
    (3, '[ros2run]: Process exited with failure 3'),
    (-signal.SIGINT, '[ros2run]: Interrupt'),
    (-signal.SIGSEGV, '[ros2run]: Segmentation fault'),
    (-signal.SIGKILL, '[ros2run]: Killed'),
])
def test_failure_message(code, line):
    assert api.failure_message(code) == line


# --- interface type names -------------------------------------------------------------------

@pytest.mark.parametrize('text, kind, parts', [
    ('std_msgs/String', 'msg', ('std_msgs', 'msg', 'String')),
    ('std_msgs/msg/String', 'msg', ('std_msgs', 'msg', 'String')),
    ('esni_interfaces/Explore', 'action', ('esni_interfaces', 'action', 'Explore')),
    ('esni_interfaces/action/Explore', 'action', ('esni_interfaces', 'action', 'Explore')),
])
def test_parse_interface_type(text, kind, parts):
    assert api.parse_interface_type(text, kind) == parts


@pytest.mark.parametrize('text, kind', [
    ('String', 'msg'), ('std_msgs/', 'msg'), ('/String', 'msg'), ('std_msgs/srv/String', 'msg'),
    ('a/msg/b/c', 'msg'), ('esni_interfaces/msg/Explore', 'action'),
])
def test_parse_interface_type_rejects(text, kind):
    with pytest.raises(ValueError, match='is not a'):
        api.parse_interface_type(text, kind)


def test_import_interface():
    assert api.import_interface('std_msgs/String') is String
    assert api.import_interface('nav_msgs/msg/OccupancyGrid') is OccupancyGrid
    assert api.import_interface('esni_interfaces/action/Explore', 'action').__name__ == 'Explore'
    assert api.type_name(OccupancyGrid) == 'nav_msgs/msg/OccupancyGrid'
    for bad in ['no_such_pkg/String', 'std_msgs/NoSuchType', 'std_msgs/msg/_string']:
        with pytest.raises(ValueError):
            api.import_interface(bad)


# --- YAML -> message ------------------------------------------------------------------------

@pytest.mark.parametrize('text', ['hello', '[1, 2]', '', '42', 'null'])
def test_values_must_be_a_dictionary(text):
    with pytest.raises(ValueError) as error:
        api.load_values(text)
    assert str(error.value) == 'The passed value needs to be a dictionary in YAML format'


def test_invalid_yaml_names_the_dictionary_rule():
    with pytest.raises(ValueError, match='^The passed value needs to be a dictionary'):
        api.load_values('{data: [unclosed')


def test_populate_string():
    msg, setters = api.populate_message(String, api.load_values('data: hello world'))
    assert msg == String(data='hello world') and setters == []
    msg, _ = api.populate_message(String, {'data': 5})  # converted, as rosidl_runtime_py does
    assert msg.data == '5'
    assert api.populate_message(String, {})[0] == String()


def test_populate_occupancy_grid_nested_and_typed_array():
    text = ('{header: {frame_id: map}, info: {resolution: 0.25, width: 3, height: 2, '
            'origin: {position: {x: -1.5, y: 2}}}, data: [0, 100, -1, 0, 0, 100]}')
    msg, setters = api.populate_message(OccupancyGrid, api.load_values(text))
    assert setters == []
    assert msg.header.frame_id == 'map'
    assert (msg.info.width, msg.info.height, msg.info.resolution) == (3, 2, 0.25)
    assert (msg.info.origin.position.x, msg.info.origin.position.y) == (-1.5, 2.0)
    assert msg.info.origin.orientation.w == 1.0  # untouched fields keep their defaults
    assert isinstance(msg.data, array.array) and msg.data.typecode == 'b'
    assert list(msg.data) == [0, 100, -1, 0, 0, 100]


def test_header_auto_and_time_now_are_left_to_setters():
    values = {'header': 'auto', 'pose': {'position': {'x': 1.0}, 'orientation': {'w': 0.5}}}
    msg, setters = api.populate_message(PoseStamped, values)
    assert len(setters) == 1 and msg.header.frame_id == ''
    for setter in setters:
        setter(Time(sec=12, nanosec=34))
    assert msg.header.stamp == Time(sec=12, nanosec=34)
    assert (msg.pose.position.x, msg.pose.orientation.w) == (1.0, 0.5)

    msg, setters = api.populate_message(PoseStamped,
                                        {'header': {'stamp': 'now', 'frame_id': 'map'}})
    assert len(setters) == 1 and msg.header.frame_id == 'map'
    setters[0](Time(sec=7))
    assert msg.header.stamp.sec == 7

    msg, setters = api.populate_message(Header, {'stamp': {'sec': 3}})
    assert setters == [] and msg.stamp.sec == 3


def test_auto_and_now_need_the_expansion():
    with pytest.raises(TypeError, match="Value 'auto' is expected to be a dictionary"):
        api.set_message_fields(PoseStamped(), {'header': 'auto'})
    with pytest.raises(ValueError, match='^Failed to populate field: '):
        api.populate_message(Header, {'stamp': 'now'}, expand_time_now=False)


def test_sequence_of_sub_messages():
    values = {'header': {'frame_id': 'map'},
              'poses': [{'header': 'auto', 'pose': {'position': {'x': float(i)}}}
                        for i in range(3)]}
    msg, setters = api.populate_message(Path, values)
    assert [p.pose.position.x for p in msg.poses] == [0.0, 1.0, 2.0]
    assert all(type(p) is PoseStamped for p in msg.poses)
    assert len(setters) == 3
    assert values['poses'][0]['header'] == 'auto'  # the caller's dictionary is not changed


def test_fixed_size_array_becomes_numpy():
    msg, _ = api.populate_message(PoseWithCovariance, {'covariance': list(range(36))})
    assert isinstance(msg.covariance, numpy.ndarray) and msg.covariance[35] == 35.0


@pytest.mark.parametrize('values, reason', [
    ({'foo': 1}, "'String' object has no attribute 'foo'"),
    ({'data': 'x', 'dtaa': 'y'}, "'String' object has no attribute 'dtaa'"),
])
def test_unknown_field(values, reason):
    with pytest.raises(ValueError) as error:
        api.populate_message(String, values)
    assert str(error.value) == f'Failed to populate field: {reason}'


@pytest.mark.parametrize('values, fragment', [
    ({'data': [0, 200]}, 'greater than maximum'),
    ({'data': [0.5]}, 'integer'),
    ({'info': {'width': 'wide'}}, "invalid literal for int() with base 10: 'wide'"),
    ({'info': 5}, "Value '5' is expected to be a dictionary but is a int"),
    ({'info': {'origin': {'position': {'w': 1}}}}, "'Point' object has no attribute 'w'"),
])
def test_bad_values_name_the_reason(values, fragment):
    with pytest.raises(ValueError) as error:
        api.populate_message(OccupancyGrid, values)
    assert str(error.value).startswith('Failed to populate field: ')
    assert fragment in str(error.value)


# --- message -> YAML ------------------------------------------------------------------------

def test_yaml_of_a_string_and_the_echo_separator():
    assert api.message_to_yaml(String(data='hello')) == 'data: hello\n'
    assert api.format_echo(String(data='hello')) == 'data: hello\n---'
    assert api.message_to_yaml(String(data='')) == "data: ''\n"


def test_yaml_nests_fields_in_order():
    msg, _ = api.populate_message(
        PoseStamped, {'header': {'stamp': {'sec': 5, 'nanosec': 6}, 'frame_id': 'map'},
                      'pose': {'position': {'x': 1.5, 'y': -2.0}}})
    assert api.message_to_yaml(msg) == (
        'header:\n'
        '  stamp:\n'
        '    sec: 5\n'
        '    nanosec: 6\n'
        '  frame_id: map\n'
        'pose:\n'
        '  position:\n'
        '    x: 1.5\n'
        '    y: -2.0\n'
        '    z: 0.0\n'
        '  orientation:\n'
        '    x: 0.0\n'
        '    y: 0.0\n'
        '    z: 0.0\n'
        '    w: 1.0\n')


def test_yaml_round_trips():
    msg, _ = api.populate_message(
        Path, {'header': {'frame_id': 'map'},
               'poses': [{'pose': {'position': {'x': 0.125 * i}}} for i in range(4)]})
    again, _ = api.populate_message(Path, yaml.safe_load(api.message_to_yaml(msg)))
    assert again == msg


def test_sequences_over_128_items_are_cut_with_a_trailing_ellipsis():
    grid = OccupancyGrid()
    grid.data = array.array('b', [i % 101 for i in range(200)])
    text = api.format_echo(grid)
    data = text[text.index('data:\n'):].splitlines()
    assert data[1:4] == ['- 0', '- 1', '- 2']
    assert data[-3:] == ['- 26', "- '...'", '---']  # 128 items: 0..100, then 0..26
    assert len(data) == 1 + 128 + 1 + 1
    loaded = yaml.safe_load(api.message_to_yaml(grid, truncate_length=128))
    assert len(loaded['data']) == 129 and loaded['data'][-1] == '...'
    assert len(yaml.safe_load(api.message_to_yaml(grid))['data']) == 200  # no cut by default
    exactly = OccupancyGrid(data=array.array('b', [1] * 128))
    assert '...' not in api.format_echo(exactly)


def test_long_strings_and_sequences_of_messages_are_cut_too():
    assert api.message_to_yaml(String(data='x' * 130), truncate_length=128) == \
        f"data: {'x' * 128}...\n"
    path = Path(poses=[PoseStamped() for _ in range(5)])
    loaded = yaml.safe_load(api.message_to_yaml(path, truncate_length=2))
    assert len(loaded['poses']) == 3 and loaded['poses'][2] == '...'


def test_float_arrays_print_as_python_floats():
    scan = LaserScan(ranges=[0.5, 2.0])
    cov = PoseWithCovariance()
    cov.covariance[0] = 0.25
    assert yaml.safe_load(api.message_to_yaml(scan))['ranges'] == [0.5, 2.0]
    assert yaml.safe_load(api.message_to_yaml(cov))['covariance'][:2] == [0.25, 0.0]


def test_no_arr_no_str_and_flow_style():
    scan = LaserScan(ranges=[0.5, 2.0])
    scan.header.frame_id = 'laser'
    text = api.message_to_yaml(scan, no_arr=True, no_str=True)
    assert "ranges: '<sequence type: float, length: 2>'" in text
    assert "frame_id: '<string length: <5>>'" in text
    cov = api.message_to_yaml(PoseWithCovariance(), no_arr=True)
    assert "covariance: '<array type: double[36]>'" in cov
    assert 'ranges: [0.5, 2.0]' in api.message_to_yaml(scan, flow_style=True)


# --- graph helpers --------------------------------------------------------------------------

@pytest.mark.parametrize('offers, chosen', [
    ([], (True, False)),
    ([(True, True)], (True, True)),
    ([(True, True), (True, False)], (True, False)),
    ([(False, False), (True, True)], (False, False)),
    ([(True, False)], (True, False)),
])
def test_subscriber_qos_from_publisher_offers(offers, chosen):
    reliable, transient, notes = api.choose_qos_policies(offers)
    assert (reliable, transient) == chosen
    mixed = len(offers) > 1
    assert bool(notes) == mixed
    if mixed:
        assert notes[-1].startswith('Some, but not all, publishers are offering')


def test_topic_list_lines():
    graph = [('/rosout', ['rcl_interfaces/msg/Log']), ('/map', ['nav_msgs/msg/OccupancyGrid']),
             ('/esni/_action/status', ['action_msgs/msg/GoalStatusArray']),
             ('/both', ['a/msg/A', 'b/msg/B'])]
    assert api.topic_list_lines(graph) == ['/both', '/map', '/rosout']
    assert api.topic_list_lines(graph, show_types=True) == [
        '/both [a/msg/A, b/msg/B]', '/map [nav_msgs/msg/OccupancyGrid]',
        '/rosout [rcl_interfaces/msg/Log]']
    assert '/esni/_action/status' in api.topic_list_lines(graph, include_hidden=True)


def test_goal_status_names():
    assert api.goal_status_name(GoalStatusMsg.STATUS_SUCCEEDED) == 'SUCCEEDED'
    assert api.goal_status_name(GoalStatusMsg.STATUS_ABORTED) == 'ABORTED'
    assert api.goal_status_name(GoalStatusMsg.STATUS_CANCELED) == 'CANCELED'
    assert api.goal_status_name(GoalStatusMsg.STATUS_UNKNOWN) == 'UNKNOWN'
    assert api.goal_status_name(42) == 'UNKNOWN'


def test_goal_status_is_action_msgs_goal_status():
    # The generated class is built with its constants: every STATUS_* must be a member.
    constants = dict(type(GoalStatusMsg).__prepare__(GoalStatusMsg.__name__, ()))
    statuses = {name[len('STATUS_'):]: value for name, value in constants.items()
                if name.startswith('STATUS_')}
    assert statuses == {member.name: member.value for member in api.GoalStatus}
    for name, value in statuses.items():
        assert getattr(GoalStatusMsg, f'STATUS_{name}') == api.GoalStatus[name] == value


API_MODULES = ['esni_bringup.ros2cli.api'] + [
    f'esni_bringup.ros2cli.api.{module.name}' for module in pkgutil.iter_modules(api.__path__)]


def test_every_api_submodule_is_checked():
    assert {name.rsplit('.', 1)[1] for name in API_MODULES[1:]} >= {
        'graph', 'node', 'service', 'action', 'topic', 'interface', 'bag', 'param'}


@pytest.mark.parametrize('module', API_MODULES)
def test_api_module_does_not_import_rclpy(module):
    # Each in a fresh interpreter, on its own: what one imports cannot hide another's import.
    code = (f'import sys; import {module}; '
            "sys.exit(1 if 'rclpy' in sys.modules else 0)")
    assert subprocess.run([sys.executable, '-c', code], timeout=30).returncode == 0


# --- the graph as data ----------------------------------------------------------------------

def _graph():
    latched = QosInfo(durability='TRANSIENT_LOCAL', history='KEEP_LAST', depth=1,
                      lifespan_ns=None, deadline_ns=5_000_000_000)
    return Graph(
        nodes=[NodeInfo('navigator', '/', publishers=[('/esni/plan', ['nav_msgs/msg/Path'])],
                        action_servers=[('/esni/navigate', ['esni_interfaces/action/Navigate'])]),
               NodeInfo('sim', '/robots/one')],
        topics=[('/esni/plan', ['nav_msgs/msg/Path'])],
        services=[('/navigator/list_parameters', ['rcl_interfaces/srv/ListParameters'])],
        actions=[('/esni/navigate', ['esni_interfaces/action/Navigate'])],
        endpoints={'/esni/plan': [
            Endpoint('navigator', '/', 'nav_msgs/msg/Path', 'PUBLISHER', (1, 15, 255),
                     'RIHS01_ab', latched),
            Endpoint('viewer', '/', 'nav_msgs/msg/Path', 'SUBSCRIPTION')]})


def test_graph_round_trips_through_json():
    graph = _graph()
    text = graph.to_json()
    assert isinstance(text, str)
    assert Graph.from_json(text) == graph


def test_graph_lookups():
    graph = _graph()
    assert graph.node('/navigator').action_servers == [
        ('/esni/navigate', ['esni_interfaces/action/Navigate'])]
    assert graph.node('/robots/one/sim').name == 'sim'
    assert graph.node('/sim') is None
    assert graph.topic_types('/esni/plan') == ['nav_msgs/msg/Path']
    assert graph.topic_types('/nothing') is None
    assert [e.node_name for e in graph.publishers('/esni/plan')] == ['navigator']
    assert [e.node_name for e in graph.subscriptions('/esni/plan')] == ['viewer']
    assert graph.publishers('/nothing') == []


@pytest.mark.parametrize('changes, now, settled', [
    ([], 0.5, False),          # too early: nothing is known yet
    ([], 1.0, True),           # nothing changed since the start, minimum reached
    ([0.8], 1.2, False),       # a node just appeared: wait for the quiet period
    ([0.8], 1.3, True),
    ([0.8, 1.6, 2.4], 2.8, False),
    ([0.8, 1.6, 2.4, 4.9], 5.0, True),  # the cap: a graph that never stops changing
])
def test_graph_settles_after_a_quiet_period_with_a_cap(changes, now, settled):
    assert graph_settled(changes, now, started=0.0, minimum=1.0, quiet=0.5,
                         cap=5.0) is settled
