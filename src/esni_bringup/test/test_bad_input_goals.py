"""
Bad Navigate and Explore goals to the running graph: a clear abort, then a good goal works.

The graph runs on the ``flat`` home, explored once.

Already tested in the node packages and not repeated: unknown section ``attic``, unknown
object ``unicorn``, a cell in a wall, an unreachable cell, an unknown planner's error code
(``esni_navigator/test/test_navigator_node.py``); ``max_steps`` 0, an unknown strategy and a
second goal while one runs (``esni_explorer/test/test_explorer_node.py``); ``max_steps``
2**32-1 on the paper home (``test_reliability_faults.py``). Here: what those lack, each
message checked for the value and what is accepted.
"""

from action_msgs.msg import GoalStatus
from esni_bringup import reliability
from esni_interfaces.action import Explore, Navigate
from esni_interfaces.msg import Cell
import pytest


GOAL = 60.0  # longest wait for one goal [s]
SECTION, OBJECT, CELL = (Navigate.Goal.TARGET_SECTION, Navigate.Goal.TARGET_OBJECT,
                         Navigate.Goal.TARGET_CELL)


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    graph = reliability.ReliabilityGraph('flat', log_dir=tmp_path_factory.mktemp('logs'))
    user = None
    try:
        graph.start('sim', 'explorer', 'segmentation', 'navigator')
        user = reliability.User('bad_goal_user')
        status, result = reliability.explore_fully(user, max_steps=2 ** 32 - 1)
        assert status == GoalStatus.STATUS_SUCCEEDED and result.complete, result
        reliability.wait_for_every_section(user)
        yield graph, user
    finally:
        if user is not None:
            user.close()
        graph.stop()


BAD_NAVIGATE = [
    ('unknown-section', Navigate.Goal(target_type=SECTION, target_name='garage'),
     'UNKNOWN_TARGET', ["'garage'", 'known sections: ', 'kitchen']),
    ('empty-section', Navigate.Goal(target_type=SECTION, target_name=''),
     'UNKNOWN_TARGET', ["''", 'kitchen']),
    ('unknown-object-id', Navigate.Goal(target_type=OBJECT, object_id=999),
     'UNKNOWN_TARGET', ['999']),
    ('unknown-object-name', Navigate.Goal(target_type=OBJECT, target_name='piano'),
     'UNKNOWN_TARGET', ["'piano'"]),
    ('cell-outside-right', Navigate.Goal(target_type=CELL, target_cell=Cell(x=20, y=3)),
     'INVALID_GOAL', ['(20, 3)', 'outside', '20x16']),
    ('cell-negative', Navigate.Goal(target_type=CELL, target_cell=Cell(x=-1, y=-5)),
     'INVALID_GOAL', ['(-1, -5)', 'outside']),
    ('cell-huge', Navigate.Goal(target_type=CELL, target_cell=Cell(x=2 ** 31 - 1, y=0)),
     'INVALID_GOAL', [str(2 ** 31 - 1), 'outside']),
    ('cell-in-wall', Navigate.Goal(target_type=CELL, target_cell=Cell(x=0, y=0)),
     'INVALID_GOAL', ['(0, 0)', 'not free']),
    ('unknown-planner', Navigate.Goal(target_type=SECTION, target_name='kitchen',
                                      planner='dijkstra'),
     'UNKNOWN_PLANNER', ["'dijkstra'", 'esni', 'astar']),
    ('unknown-target-type', Navigate.Goal(target_type=7, target_name='kitchen'),
     'INVALID_GOAL', ['7', '1 (SECTION)']),
    ('target-type-0', Navigate.Goal(target_name='kitchen'), 'INVALID_GOAL', ['0']),
]


@pytest.mark.parametrize('name, goal, code, words', BAD_NAVIGATE,
                         ids=[case[0] for case in BAD_NAVIGATE])
def test_a_bad_navigate_goal_aborts_naming_the_value_and_the_next_one_works(
        graph, name, goal, code, words):
    _, user = graph
    status, result = user.navigate(goal, GOAL)
    assert status == GoalStatus.STATUS_ABORTED, (status, result.error_msg)
    assert result.error_code == getattr(Navigate.Result, code), (code, result.error_msg)
    assert not result.success and result.steps == 0
    for word in words:
        assert word in result.error_msg, (word, result.error_msg)
    print(f'{name}: {result.error_msg}')
    target = 'bedroom' if name.endswith(('section', 'wall', 'id')) else 'kitchen'
    status, result = user.navigate(Navigate.Goal(target_type=SECTION, target_name=target),
                                   GOAL)
    assert status == GoalStatus.STATUS_SUCCEEDED and result.success, result.error_msg


def test_a_huge_explore_budget_ends_when_the_home_is_explored(graph):
    _, user = graph
    # The default strategy (nearest_unvisited) visits the cells frontier only saw.
    status, result = user.explore(Explore.Goal(max_steps=2 ** 32 - 1), GOAL)
    assert status == GoalStatus.STATUS_SUCCEEDED and result.complete, result
    assert result.visited_fraction == 1.0 and result.steps < 1000, result


@pytest.mark.parametrize('goal, code, words', [
    (Explore.Goal(max_steps=0, strategy='frontier'), Explore.Result.INVALID_GOAL,
     ['max_steps is 0', '> 0']),
    (Explore.Goal(max_steps=100, strategy='random walk'), Explore.Result.UNKNOWN_STRATEGY,
     ["'random walk'", 'walking_value', 'frontier']),
])
def test_bad_explore_goals_from_another_process(graph, goal, code, words):
    _, user = graph
    status, result = user.explore(goal, GOAL)
    assert status == GoalStatus.STATUS_ABORTED and result.error_code == code
    for word in words:
        assert word in result.error_msg, result.error_msg
    status, result = user.explore(Explore.Goal(max_steps=5), GOAL)
    assert status == GoalStatus.STATUS_SUCCEEDED
