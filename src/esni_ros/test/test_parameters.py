"""Parameters declared from a table carry descriptions and ranges that rclpy enforces."""

from esni_ros.parameters import check_choice, checked_value, declare_parameters, Param
import pytest
from rcl_interfaces.msg import ParameterType
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter

TABLE = [
    Param('sensor_radius', 3.0, 'Sensing radius [cells]', bounds=(0.5, 50.0)),
    Param('seed', 0, 'Random seed', bounds=(0, 1000)),
    Param('voting.method', 'rooms', 'Segmentation method', choices=('voting', 'rooms')),
    Param('home', 'paper', 'Home name or file', read_only=True),
]


@pytest.fixture
def context():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.shutdown(context=ctx)


def make_node(context, overrides=()):
    return Node('param_test', context=context, parameter_overrides=list(overrides))


def test_defaults_and_descriptors(context):
    node = make_node(context)
    try:
        values = declare_parameters(node, TABLE)
        assert values == {'sensor_radius': 3.0, 'seed': 0, 'voting.method': 'rooms',
                          'home': 'paper'}
        descriptor = node.describe_parameter('sensor_radius')
        assert descriptor.description == 'Sensing radius [cells]'
        assert descriptor.floating_point_range[0].from_value == 0.5
        assert node.describe_parameter('seed').integer_range[0].to_value == 1000
        assert 'one of: voting, rooms' in node.describe_parameter('voting.method').description
        assert node.describe_parameter('home').read_only
    finally:
        node.destroy_node()


@pytest.mark.parametrize('name, value, message', [
    ('sensor_radius', -1.0, r'parameter sensor_radius: .*0\.5.*50\.0.*-1\.0'),
    ('sensor_radius', -1, r'parameter sensor_radius: -1.0 is out of range'),
    ('sensor_radius', 'far', r"parameter sensor_radius: 'far' is not a number"),
    ('seed', 5000, r'parameter seed: .*5000'),
    ('seed', 'x', r'parameter seed: '),
])
def test_bad_override_is_refused_naming_parameter_and_value(context, name, value, message):
    node = make_node(context, [Parameter(name, value=value)])
    try:
        with pytest.raises(ValueError, match=message):
            declare_parameters(node, TABLE)
    finally:
        node.destroy_node()


def test_integer_for_a_float_parameter_is_accepted_as_float(context):
    node = make_node(context, [Parameter('sensor_radius', value=2)])
    try:
        value = declare_parameters(node, TABLE)['sensor_radius']
        assert value == 2.0 and isinstance(value, float)
    finally:
        node.destroy_node()


@pytest.mark.parametrize('index, value, expected', [
    (0, 2, 2.0), (0, 0.5, 0.5), (1, 7, 7), (2, 'voting', 'voting'),
    (0, 0, r'parameter sensor_radius: 0.0 is out of range; accepted: 0.5 to 50.0'),
    (0, True, r'parameter sensor_radius: True is not a number'),
    (1, 1001, r'parameter seed: 1001 is out of range'),
    (2, 'kmeans', r"parameter voting.method: 'kmeans' is not accepted"),
])
def test_checked_value_converts_or_names_what_is_wrong(index, value, expected):
    if isinstance(expected, str) and expected.startswith('parameter'):
        with pytest.raises(ValueError, match=expected):
            checked_value(TABLE[index], value)
    else:
        checked = checked_value(TABLE[index], value)
        assert checked == expected and type(checked) is type(expected)


def test_unknown_choice_names_the_value_and_the_choices():
    with pytest.raises(ValueError, match="'kmeans' is not accepted; use one of voting, rooms"):
        check_choice(TABLE[2], 'kmeans')


def test_bounds_need_a_numeric_default():
    with pytest.raises(TypeError, match='bounds need a numeric default'):
        Param('name', 'text', 'A string', bounds=(0, 1)).descriptor()


def test_an_integer_override_becomes_a_float_and_the_type_is_fixed(context):
    node = make_node(context, [Parameter('sensor_radius', value=2)])
    try:
        declare_parameters(node, TABLE)
        assert node.get_parameter('sensor_radius').type_ == Parameter.Type.DOUBLE
        descriptor = node.describe_parameter('sensor_radius')
        assert not descriptor.dynamic_typing and descriptor.type == ParameterType.PARAMETER_DOUBLE
    finally:
        node.destroy_node()


LIVE = [
    Param('rate', 2.0, 'Rate [Hz]', bounds=(0.5, 10.0), step=0.5),
    Param('count', 4, 'Count', bounds=(0, 10), step=2),
    Param('method', 'rooms', 'Method', choices=('voting', 'rooms')),
    Param('place', 'kitchen', 'A place'),
    Param('home', 'paper', 'Home', read_only=True),
    Param('radius', 3.0, 'Radius [cells]', bounds=(0.5, 50.0), read_only=True),
]


@pytest.fixture
def guarded(context):
    """Return a node with LIVE declared, and the changes its on_change hook saw."""
    node = make_node(context)
    changes = []

    def check(name, value):
        if name == 'place' and value == 'attic':
            raise ValueError(f'parameter place: {value!r} is no room')

    declare_parameters(node, LIVE, check=check, on_change=changes.append)
    try:
        yield node, changes
    finally:
        node.destroy_node()


@pytest.mark.parametrize('name, value, words', [
    ('rate', 0, ['rate out of range', 'Min: 0.5', 'Max: 10.0', 'value: 0.0']),  # an int
    ('rate', 11.0, ['rate out of range', 'value: 11.0']),
    ('rate', 1.25, ['rate', 'step', '1.25']),
    ('rate', 'fast', ['expected', 'DOUBLE', 'STRING']),
    ('rate', True, ['expected', 'DOUBLE', 'BOOL']),
    ('count', 3, ['count', 'step', '3']),
    ('count', 12, ['count out of range', 'value: 12']),
    ('count', 4.0, ['expected', 'INTEGER', 'DOUBLE']),
    ('method', 'kmeans', ["parameter method: 'kmeans' is not accepted; use one of voting, rooms"]),
    ('method', 3, ['expected', 'STRING']),
    ('place', 'attic', ["parameter place: 'attic' is no room"]),
    ('home', 'flat', ['read-only', 'home']),
    ('radius', 2.0, ['read-only', 'radius']),
])
def test_a_bad_change_is_refused_with_a_reason_and_nothing_changes(guarded, name, value, words):
    node, changes = guarded
    before = node.get_parameter(name).get_parameter_value()
    descriptor_type = node.describe_parameter(name).type
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful
    for word in words:
        assert word in result.reason, result.reason
    assert node.get_parameter(name).get_parameter_value() == before
    assert node.describe_parameter(name).type == descriptor_type
    assert changes == []


@pytest.mark.parametrize('name, value, stored', [
    ('rate', 3, 3.0), ('rate', 0.5, 0.5), ('rate', 10.0, 10.0), ('count', 10, 10),
    ('count', 0, 0), ('method', 'voting', 'voting'), ('place', 'attic_room', 'attic_room'),
])
def test_a_good_change_is_stored_and_reaches_on_change(guarded, name, value, stored):
    node, changes = guarded
    assert node.set_parameters([Parameter(name, value=value)])[0].successful
    value = node.get_parameter(name).value
    assert value == stored and type(value) is type(stored)
    assert changes == [{name: stored}] and type(changes[0][name]) is type(stored)


def test_an_atomic_change_is_refused_whole(guarded):
    node, changes = guarded
    result = node.set_parameters_atomically([Parameter('rate', value=4.0),
                                             Parameter('method', value='kmeans')])
    assert not result.successful and 'kmeans' in result.reason
    assert node.get_parameter('rate').value == 2.0 and changes == []


def test_choices_are_in_the_descriptor(guarded):
    node, _ = guarded
    descriptor = node.describe_parameter('method')
    assert descriptor.additional_constraints == 'one of: voting, rooms'
    assert node.describe_parameter('rate').floating_point_range[0].step == 0.5
    assert node.describe_parameter('count').integer_range[0].step == 2


@pytest.mark.parametrize('index, value, message', [
    (0, 1.25, r'parameter rate: 1.25 is not on a step; accepted: 0.5 to 10.0 in steps of 0.5'),
    (1, 5, r'parameter count: 5 is not on a step'),
    (1, 2.0, r'parameter count: 2.0 is not an integer'),
    (2, 3, r'parameter method: 3 is not a string'),
])
def test_checked_value_checks_steps_and_types(index, value, message):
    with pytest.raises(ValueError, match=message):
        checked_value(LIVE[index], value)
