"""esni_eval.changing_home: the executor on a world that changes, in one process."""

import threading

from esni_commander.execution import ExecutionResult, NavGoal
from esni_core.codes import NavigateError, TaskState
from esni_core.knowledge import load_knowledge_base
from esni_eval.changing_home import (InProcessRobot, judge, LiveWorld, run_home,
                                     sealable_room, TaskCase)
from esni_explorer.exploration import explore
from esni_explorer.strategies import make_strategy
from esni_language.parser import ContextualQuery
from esni_segmentation.segmentation import segment
from esni_sim.household import ChangeConfig, Household
from esni_sim.world import World
import numpy as np
import pytest

KB = load_knowledge_base()


def segmenter(memory):
    result = segment('joint', memory.occupancy, memory.objects, KB, resolution=0.25)
    return result.labels, list(result.names), result.confidence


@pytest.fixture
def paper():
    """Return (world, robot) on the paper home, explored while it stood still."""
    world = World.load('paper', KB)
    live = LiveWorld(world)
    memory = explore(live, make_strategy('frontier', 0), 20000).memory
    return world, InProcessRobot(live, KB, memory, segmenter(memory))


def test_the_tasks_of_a_changing_home_succeed_or_fail_for_a_true_reason():
    world = World.load('flat', KB)
    run = run_home(world, KB, ChangeConfig(enabled=True, seed=1, move_rate=0.01,
                                           door_rate=0.004, reopen_rate=0.02),
                   24, 1, segmenter, sealed_rate=0.2)
    assert run.changes > 0  # the household did act meanwhile
    possible = [o for o in run.outcomes if o.possible]
    impossible = [o for o in run.outcomes if not o.possible]
    assert possible and impossible
    assert all(o.success for o in possible), [(str(o.case.query), o.why) for o in possible]
    assert all(o.true_reason and o.state == TaskState.FAILED for o in impossible)
    assert any(o.case.impossible == 'sealed' and 'closed' in o.message for o in impossible)
    assert world.held is None and not run.lost


def test_a_closed_door_on_the_way_is_gone_round_and_the_only_door_is_looked_at(paper):
    world, robot = paper
    cancel = threading.Event()
    assert robot.navigate(NavGoal('section', 'bedroom'), cancel).success
    # The studio has two doors: with the kitchen's shut, the way round is by the balcony.
    world.set_door('kitchen|studio', True)
    outcome = robot.navigate(NavGoal('section', 'studio'), cancel)
    assert outcome.success, outcome.message
    assert robot.section_at(world.robot) == 'studio'
    world.set_door('kitchen|studio', False)
    # The bathroom has one door: shut, it is looked at, and the reason says which it is.
    world.set_door('bathroom|bedroom', True)
    robot._see(world.observe())
    start = world.robot
    outcome = robot.navigate(NavGoal('section', 'bathroom'), cancel)
    assert outcome.code is NavigateError.DOOR_CLOSED
    assert outcome.message == 'the door between the bathroom and the bedroom is closed'
    door = world.door('bathroom|bedroom').cells
    assert world.robot != start
    assert any(abs(world.robot[0] - x) + abs(world.robot[1] - y) == 1 for x, y in door)


def test_a_door_that_opened_out_of_sight_is_found_open_when_looked_at(paper):
    world, robot = paper
    cancel = threading.Event()
    assert robot.navigate(NavGoal('section', 'kitchen'), cancel).success
    world.set_door('bathroom|bedroom', True)
    robot.memory.mark_blocked(world.door('bathroom|bedroom').cells[0])  # seen shut before
    world.set_door('bathroom|bedroom', False)  # and opened while the robot was away
    outcome = robot.navigate(NavGoal('section', 'bathroom'), cancel)
    assert outcome.success, outcome.message
    assert robot.section_at(world.robot) == 'bathroom'


def test_time_passes_while_the_robot_waits():
    world = World.load('paper', KB)
    live = LiveWorld(world, Household(world, KB, ChangeConfig(enabled=True, seed=2,
                                                              move_rate=0.5)))
    assert live.idle(40)
    assert world.step_count == 0 and live.ticks == 40
    assert {change.kind for change in live.changes} == {'moved'}


def test_a_success_the_truth_contradicts_is_judged_wrong(paper):
    world, robot = paper
    assert robot.navigate(NavGoal('section', 'kitchen'), threading.Event()).success
    claimed = ExecutionResult(TaskState.SUCCEEDED, 'I am in the bedroom.', 10)
    case = TaskCase(ContextualQuery('Navigate', ('bedroom',)))
    verdict = judge(world, robot, case, claimed, None, world.robot)
    assert verdict.possible and not verdict.success
    assert verdict.why == 'ended in kitchen'


def test_the_sealed_room_is_cut_off_by_its_doors_alone(paper):
    world, robot = paper
    room, doors = sealable_room(world, robot)
    assert (room, doors) == ('bathroom', ['bathroom|bedroom'])


def test_an_impossible_task_that_claims_success_or_a_wrong_reason_is_no_true_reason(paper):
    world, robot = paper
    world.set_door('bathroom|bedroom', True)
    sealed = TaskCase(ContextualQuery('Navigate', ('bathroom',)), impossible='sealed')
    claimed = ExecutionResult(TaskState.SUCCEEDED, 'I am in the bathroom.', 10)
    verdict = judge(world, robot, sealed, claimed, None, world.robot)
    assert not verdict.possible and not verdict.success and not verdict.true_reason
    absent = TaskCase(ContextualQuery('Find', ('guitar',)), impossible='absent')
    crashed = ExecutionResult(TaskState.FAILED, 'Sorry, something went wrong.', 0,
                              reason='internal error')
    assert not judge(world, robot, absent, crashed, None, world.robot).true_reason
    unseen = ExecutionResult(TaskState.FAILED, 'I could not find a guitar.', 90,
                             reason='not seen')
    assert judge(world, robot, absent, unseen, None, world.robot).true_reason


def test_a_delivery_counts_in_the_true_room_only_not_in_another_of_its_kind():
    from esni_eval.changing_home import in_room
    world = World.load('house', KB)
    live = LiveWorld(world)
    memory = explore(live, make_strategy('frontier', 0), 20000).memory
    robot = InProcessRobot(live, KB, memory, segmenter(memory))
    bedrooms = [name for name in robot.names if name.startswith('bedroom')]
    assert len(bedrooms) >= 2
    first, second = bedrooms[:2]
    inside = np.argwhere(robot.labels == robot.names.index(first))
    y, x = (int(v) for v in inside[len(inside) // 2])
    assert in_room(world, robot, (x, y), first)
    assert not in_room(world, robot, (x, y), second)  # a bedroom, but not that one
