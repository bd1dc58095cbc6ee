"""
Live parameter changes reach the navigator's goals, in process.

The checks themselves (range, type, read-only, choices) are esni_ros.parameters', tested
for every node from its descriptors in esni_bringup/test/test_bad_input_params.py.
"""

from rclpy.parameter import Parameter


def test_good_live_values_reach_the_goals(node):
    assert node.set_parameters([Parameter('planner', value='astar')])[0].successful
    assert node.set_parameters([Parameter('step_delay', value=1)])[0].successful  # as 1.0
    assert node._values['planner'] == 'astar'
    assert node._values['step_delay'] == 1.0 and isinstance(node._values['step_delay'], float)


def test_a_refused_value_does_not_reach_the_goals(node):
    result = node.set_parameters([Parameter('move_timeout', value=0)])[0]
    assert not result.successful and 'move_timeout' in result.reason
    assert node._values['move_timeout'] == 5.0
