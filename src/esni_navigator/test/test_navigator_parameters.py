"""Live parameter changes are checked against the node's table, in process."""

from esni_navigator.navigator_node import NavigatorNode
import pytest
import rclpy
from rclpy.parameter import Parameter


@pytest.fixture
def node():
    context = rclpy.Context()
    rclpy.init(context=context)
    navigator = NavigatorNode(context=context)
    try:
        yield navigator
    finally:
        navigator.destroy_node()
        rclpy.shutdown(context=context)


@pytest.mark.parametrize('name, value, words', [
    ('planner', 'dijkstra', ["'dijkstra' is not accepted", 'esni, astar']),
    ('section_goal', 'middle', ["'middle'", 'inside, nearest']),
    ('feedback_rate', 0, ['feedback_rate: 0.0 is out of range']),  # an int: not rclpy's check
    ('step_delay', 'slow', ["step_delay: 'slow' is not a number"]),
])
def test_a_bad_live_value_is_refused_with_a_reason(node, name, value, words):
    before = node.get_parameter(name).value
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful
    for word in words:
        assert word in result.reason, result.reason
    assert node.get_parameter(name).value == before


def test_good_live_values_are_taken(node):
    assert node.set_parameters([Parameter('planner', value='astar')])[0].successful
    assert node.set_parameters([Parameter('step_delay', value=1)])[0].successful
    assert node.get_parameter('planner').value == 'astar'
