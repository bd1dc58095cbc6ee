"""Parameters declared from a table carry descriptions and ranges that rclpy enforces."""

from esni_ros.parameters import check_choice, checked_value, declare_parameters, Param
import pytest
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
