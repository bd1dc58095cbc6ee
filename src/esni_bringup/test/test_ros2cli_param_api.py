"""Pure tests of ``ros2 param``'s logic (api.param): values, output lines, dump and load."""

import math
import subprocess
import sys

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli.api import param
from esni_bringup.ros2cli.api.param import ParameterType, Value
from hypothesis import given, strategies as st
import pytest
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rcl_interfaces.msg import ParameterType as ParameterTypeMsg, ParameterValue
from rclpy.parameter import get_parameter_value
import yaml

INT64 = st.integers(min_value=-2 ** 63, max_value=2 ** 63 - 1)
FLOATS = st.floats(allow_nan=False)
SCALARS = st.one_of(st.booleans(), INT64, FLOATS, st.text())
VALUES = st.one_of(SCALARS, st.lists(st.booleans()), st.lists(INT64, min_size=1),
                   st.lists(FLOATS, min_size=1), st.lists(st.text(), min_size=1))


def test_parameter_type_is_rcl_interfaces_enumeration():
    for kind in ParameterType:
        assert getattr(ParameterTypeMsg, f'PARAMETER_{kind.name}') == kind
    assert set(param.VALUE_FIELDS.values()) < set(ParameterValue.get_fields_and_field_types())


@pytest.mark.parametrize('text, expected', [
    ('true', Value(ParameterType.BOOL, True)),
    ('False', Value(ParameterType.BOOL, False)),
    ('5', Value(ParameterType.INTEGER, 5)),
    ('-0x10', Value(ParameterType.INTEGER, -16)),
    ('5.0', Value(ParameterType.DOUBLE, 5.0)),
    ('.inf', Value(ParameterType.DOUBLE, math.inf)),
    ('esni', Value(ParameterType.STRING, 'esni')),
    ('"5"', Value(ParameterType.STRING, '5')),
    ('[1, 2]', Value(ParameterType.INTEGER_ARRAY, [1, 2])),
    ('[true, 2]', Value(ParameterType.INTEGER_ARRAY, [1, 2])),
    ('[1.5, 2.0]', Value(ParameterType.DOUBLE_ARRAY, [1.5, 2.0])),
    ('[a, "b c"]', Value(ParameterType.STRING_ARRAY, ['a', 'b c'])),
    ('[]', Value(ParameterType.BOOL_ARRAY, [])),
    # No parameter type holds these: the text itself.
    ('[1, a]', Value(ParameterType.STRING, '[1, a]')),
    ('[1, 2.5]', Value(ParameterType.STRING, '[1, 2.5]')),
    ('{a: 1}', Value(ParameterType.STRING, '{a: 1}')),
    ('', Value(ParameterType.STRING, '')),
    ('null', Value(ParameterType.STRING, 'null')),
    ('2024-01-01', Value(ParameterType.STRING, '2024-01-01')),
    ('99999999999999999999', Value(ParameterType.STRING, '99999999999999999999')),
    # YAML cannot scan or parse these (rclpy raises for the first).
    ('a: b: c', Value(ParameterType.STRING, 'a: b: c')),
    ('[unclosed', Value(ParameterType.STRING, '[unclosed')),
])
def test_parse_value(text, expected):
    assert param.parse_value(text) == expected


@given(VALUES)
def test_parse_value_agrees_with_rclpy_get_parameter_value(value):
    text = yaml.safe_dump(value)
    ours = param.parse_value(text)
    theirs = get_parameter_value(text)
    assert theirs.type == ours.kind
    assert param.value_of({field: getattr(theirs, field)
                           for field in ParameterValue.get_fields_and_field_types()}) == ours


@given(VALUES)
def test_value_text_round_trip(value):
    typed = param.typed_value(value)
    assert param.parse_value(yaml.safe_dump(value)) == typed
    assert param.value_of(param.value_fields(typed)) == typed


def test_value_fields_set_a_parameter_value_message():
    msg = ParameterValue()
    api.set_message_fields(msg, param.value_fields(Value(ParameterType.DOUBLE_ARRAY, [1.0, 2])))
    assert msg.type == ParameterTypeMsg.PARAMETER_DOUBLE_ARRAY
    assert list(msg.double_array_value) == [1.0, 2.0]
    assert param.value_fields(Value(ParameterType.NOT_SET)) == {'type': 0}


def test_typed_value_refuses_what_no_parameter_holds():
    for value in ([1, 'a'], {'a': 1}, None, 2 ** 63, [2 ** 63]):
        with pytest.raises(ValueError):
            param.typed_value(value)


def test_value_of_unknown_type():
    with pytest.raises(ValueError, match="Unknown parameter type '42'"):
        param.value_of({'type': 42})


@pytest.mark.parametrize('value, line, hidden', [
    (Value(ParameterType.STRING, 'esni'), 'String value is: esni', 'esni'),
    (Value(ParameterType.BOOL, False), 'Boolean value is: False', 'False'),
    (Value(ParameterType.INTEGER, 10), 'Integer value is: 10', '10'),
    (Value(ParameterType.DOUBLE, 10.0), 'Double value is: 10.0', '10.0'),
    (Value(ParameterType.INTEGER_ARRAY, [1, 2]), "Integer values are: array('q', [1, 2])",
     "array('q', [1, 2])"),
    (Value(ParameterType.DOUBLE_ARRAY, []), "Double values are: array('d')", "array('d')"),
    (Value(ParameterType.STRING_ARRAY, ['a']), "String values are: ['a']", "['a']"),
    (Value(ParameterType.NOT_SET), 'Parameter not set.', 'None'),
])
def test_get_line(value, line, hidden):
    assert param.get_line(value) == line
    assert param.get_line(value, hide_type=True) == hidden


@pytest.mark.parametrize('kind, items, label', [
    (ParameterType.BYTE_ARRAY, [b'\x01', b'a'], 'Byte values are:'),
    (ParameterType.BOOL_ARRAY, [True, False], 'Boolean values are:'),
    (ParameterType.INTEGER_ARRAY, [1, -2], 'Integer values are:'),
    (ParameterType.DOUBLE_ARRAY, [1.0, 2.5], 'Double values are:'),
    (ParameterType.DOUBLE_ARRAY, [], 'Double values are:'),
    (ParameterType.STRING_ARRAY, ['a', 'b'], 'String values are:'),
])
def test_get_line_of_an_array_prints_the_field_as_ros2param(kind, items, label):
    # ros2param's get: print(label, value), value the ParameterValue field as rclpy holds it.
    msg = ParameterValue(type=int(kind), **{param.VALUE_FIELDS[kind]: items})
    field = getattr(msg, param.VALUE_FIELDS[kind])
    value = param.value_of({name: getattr(msg, name)
                            for name in msg.get_fields_and_field_types()})
    assert param.get_line(value) == f'{label} {field}'
    assert param.get_line(value, hide_type=True) == str(field)


def test_describe_lines_of_a_float_range_with_step_read_only_and_constraints():
    descriptor = ParameterDescriptor(
        name='rate', type=ParameterTypeMsg.PARAMETER_DOUBLE, description='rate [Hz]',
        read_only=True, additional_constraints='one of: 1, 2',
        floating_point_range=[FloatingPointRange(from_value=0.5, to_value=2.0, step=0.5)])
    assert param.describe_lines(api.message_to_ordereddict(descriptor)) == [
        'Parameter name: rate', '  Type: double', '  Description: rate [Hz]',
        '  Constraints:', '    Read only: true', '    Min value: 0.5', '    Max value: 2.0',
        '    Step: 0.5', '    Additional constraints: one of: 1, 2']


def test_describe_lines_always_say_constraints():
    descriptor = ParameterDescriptor(name='n', type=ParameterTypeMsg.PARAMETER_INTEGER,
                                     integer_range=[IntegerRange(from_value=0, to_value=9)])
    assert param.describe_lines(api.message_to_ordereddict(descriptor)) == [
        'Parameter name: n', '  Type: integer', '  Constraints:', '    Min value: 0',
        '    Max value: 9']
    bare = api.message_to_ordereddict(ParameterDescriptor(name='s', type=4))
    assert param.describe_lines(bare) == ['Parameter name: s', '  Type: string',
                                          '  Constraints:']


def test_list_lines_and_filter():
    names = param.filter_names(['planner', 'max_replans', 'move_timeout'], None)
    assert param.list_lines(names) == ['  max_replans', '  move_timeout', '  planner']
    assert param.filter_names(names, 'm') == ['max_replans', 'move_timeout']
    assert param.filter_names(names, 'timeout') == []  # matched at the start, as re.match
    assert param.list_lines(['planner'], {'planner': 4}) == ['  planner (type: string)']
    with pytest.raises(ValueError, match='Invalid --filter'):
        param.filter_names(names, '[')


def test_absolute_node_name():
    assert param.absolute_node_name('navigator') == '/navigator'
    assert param.absolute_node_name('/ns/navigator') == '/ns/navigator'
    assert param.absolute_node_name(None) is None


def test_result_lines():
    assert param.result_line('set', True, '') == 'Set parameter successful'
    assert param.result_line('set', False, 'out of range') == \
        'Setting parameter failed: out of range'
    assert param.result_line('load', True, '', 'planner') == 'Set parameter planner successful'
    assert param.result_line('load', False, 'no', 'planner') == 'Set parameter planner failed: no'
    assert param.result_line('delete', True, '', 'x') == 'Deleted parameter successfully'
    assert param.result_line('delete', False, 'static', 'x', prefixed=True) == \
        'x: Deleting parameter failed: static'
    assert param.service_error('/navigator', 'boom', 'get_parameters') == \
        "Exception while calling get_parameters service of node '/navigator': boom"
    assert param.services_timed_out('/navigator') == \
        'Wait for service timed out waiting for parameter services for node /navigator'


def test_dump_yaml_nests_dotted_names_and_sorts():
    text = param.dump_yaml('/ns/navigator', {'planner': 'esni', 'timeouts.server': 5.0,
                                             'timeouts.move': 1.0, 'spawn': None,
                                             'ids': [1, 2]})
    assert text == ('/ns/navigator:\n  ros__parameters:\n    ids:\n    - 1\n    - 2\n'
                    '    planner: esni\n    spawn: null\n    timeouts:\n      move: 1.0\n'
                    '      server: 5.0\n')
    with pytest.raises(ValueError, match="'a.b'"):
        param.dump_document('/n', {'a': 1, 'a.b': 2})


NAMES = st.lists(st.from_regex(r'[a-z][a-z0-9_]{0,8}', fullmatch=True), min_size=1,
                 max_size=3).map('.'.join)


@given(st.dictionaries(NAMES, VALUES, max_size=6))
def test_dump_then_load_gives_the_values_back(values):
    names = sorted(values)
    # A name cannot be both a value and a group: drop such pairs.
    values = {name: values[name] for name in names
              if not any(other.startswith(name + '.') for other in names)}
    document = yaml.safe_load(param.dump_yaml('/navigator', values))
    loaded = param.load_parameters(document, '/navigator')
    assert loaded == {name: param.typed_value(value) for name, value in values.items()}


def test_load_takes_the_node_and_with_wildcard_the_wildcard_block_first():
    document = yaml.safe_load(
        '/**:\n  ros__parameters: {max_replans: 1, step_delay: 0.5}\n'
        'navigator:\n  ros__parameters: {max_replans: 3, timeouts: {server: 2}}\n'
        '/other:\n  ros__parameters: {planner: astar}\n')
    assert param.load_parameters(document, '/navigator') == {
        'max_replans': Value(ParameterType.INTEGER, 3),
        'timeouts.server': Value(ParameterType.INTEGER, 2)}
    assert list(param.load_parameters(document, '/navigator', use_wildcard=True).items()) == [
        ('max_replans', Value(ParameterType.INTEGER, 3)),
        ('step_delay', Value(ParameterType.DOUBLE, 0.5)),
        ('timeouts.server', Value(ParameterType.INTEGER, 2))]


def test_load_keeps_yaml_types():
    document = {'/n': {'ros__parameters': {'name': '5', 'flag': 'true', 'ids': []}}}
    assert param.load_parameters(document, '/n') == {
        'name': Value(ParameterType.STRING, '5'), 'flag': Value(ParameterType.STRING, 'true'),
        'ids': Value(ParameterType.BOOL_ARRAY, [])}


@pytest.mark.parametrize('document, words', [
    ({'/other': {'ros__parameters': {}}}, 'does not contain parameters for /navigator, only '
                                          'for nodes: /other'),
    ({'/**': {'ros__parameters': {}}}, 'only for nodes: /**'),
    ([1, 2], 'not a valid ROS parameter file'),
    ({'/navigator': {'planner': 'esni'}}, 'not a valid ROS parameter file for node /navigator'),
    ({'/navigator': {'ros__parameters': {'ids': [1, 'a']}}}, 'Parameter ids: '),
])
def test_load_refuses(document, words):
    with pytest.raises(ValueError) as error:
        param.load_parameters(document, '/navigator')
    assert words in str(error.value)


def test_read_parameter_file_names_the_file(tmp_path):
    with pytest.raises(ValueError, match="Cannot read parameter file '.*missing.yaml'"):
        param.read_parameter_file(str(tmp_path / 'missing.yaml'), '/n')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('/n:\n  ros__parameters: [unclosed\n')
    with pytest.raises(ValueError, match='bad.yaml'):
        param.read_parameter_file(str(bad), '/n')
    good = tmp_path / 'good.yaml'
    good.write_text('/n:\n  ros__parameters:\n    planner: astar\n')
    assert param.read_parameter_file(str(good), '/n') == {
        'planner': Value(ParameterType.STRING, 'astar')}


def test_param_api_does_not_import_rclpy():
    code = ('import sys; import esni_bringup.ros2cli.api.param; '
            "sys.exit(1 if 'rclpy' in sys.modules else 0)")
    assert subprocess.run([sys.executable, '-c', code], timeout=30).returncode == 0
