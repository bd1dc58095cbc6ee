"""The executor in a home that changes: gone objects, objects moved mid-task, closed doors."""

import threading
import time

from esni_commander.execution import ExecutorConfig
from esni_core.codes import ExploreError, TaskState
from esni_core.knowledge import load_knowledge_base
import pytest
from test_commander_executor import make, plan_of

BANANA, CLOTH, TOOTHBRUSH = 1, 4, 5
BEDROOM_CELL = (8, 5)
BALCONY_CELL = (7, 1)  # walled off: nothing there can be seen
KITCHEN_DOOR = (5, 4)


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


def navigations(robot, object_id=None):
    return [goal for kind, goal in ((c[0], c[1]) for c in robot.calls)
            if kind == 'navigate' and (object_id is None or goal.object_id == object_id)]


def explorations(robot):
    return [call for call in robot.calls if call[0] == 'explore']


def test_find_says_the_object_is_gone_and_searches_with_the_semantic_strategy(kb):
    robot, executor = make(kb)
    robot.move_object(BANANA, BEDROOM_CELL)  # memory saw the kitchen cell without it
    result = executor.execute(plan_of(kb, 'Find', 'banana'))
    assert result.success, result.message
    assert result.message == ('I last saw the banana in the kitchen; it is not there any '
                              'more, so I looked for it. I found the banana in the bedroom: '
                              'I am next to it.')
    assert explorations(robot) == [('explore', ('banana',), 'semantic')]


def test_a_gone_object_is_never_chosen_when_another_match_is_remembered(kb):
    robot, executor = make(kb)
    robot.move_object(BANANA, BEDROOM_CELL)
    result = executor.execute(plan_of(kb, 'Find', 'fruit'))
    assert result.success, result.message
    assert result.message.startswith('I found the apple')
    assert not explorations(robot)


def test_the_find_strategy_is_a_setting_and_an_explorer_without_it_gets_its_default(kb):
    robot, executor = make(kb, find_strategy='rescan')
    robot.move_object(BANANA, BEDROOM_CELL)
    robot.fail['explore'] = "unknown strategy 'rescan' (UNKNOWN_STRATEGY)"
    robot.fail_codes['explore'] = ExploreError.UNKNOWN_STRATEGY
    robot.fail_once.add('explore')
    result = executor.execute(plan_of(kb, 'Find', 'banana'))
    assert result.success, result.message
    assert explorations(robot) == [('explore', ('banana',), 'rescan'),
                                   ('explore', ('banana',), '')]


@pytest.mark.parametrize('noticed', [True, False])
def test_a_bring_whose_object_is_moved_on_the_way_searches_again_and_brings_it(kb, noticed):
    # noticed: memory marks it gone while the robot drives (the navigator ends OBJECT_GONE
    # at once); else the robot finds the cell empty on arrival.
    robot, executor = make(kb)
    moves = []

    def on_move(step):
        if not moves:
            moves.append(step)
            robot.move_object(BANANA, BEDROOM_CELL, noticed=noticed)

    robot.on_move = on_move
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.success, result.message
    assert result.message == ('I last saw the banana in the kitchen; it is not there any '
                              'more, so I looked for it. I brought the banana to the bedroom.')
    assert len(navigations(robot, BANANA)) == 2 and len(explorations(robot)) == 1
    assert robot.world[BANANA].cell == robot.robot  # dropped in the bedroom, where it is
    assert robot.section_at(robot.robot) == 'bedroom'


def test_an_object_that_keeps_moving_is_given_up_after_max_searches(kb):
    robot, executor = make(kb, max_searches=2)
    places = iter([BEDROOM_CELL, (3, 5), (8, 3), (2, 1)] * 3)

    def on_move(step):
        if robot.calls[-1][0] == 'navigate' and BANANA not in robot.gone:
            robot.move_object(BANANA, next(places))

    robot.on_move = on_move
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.state is TaskState.FAILED and result.failed_step == 1
    # Kitchen, bedroom, kitchen again: each place is said once.
    assert result.message == (
        'I last saw the banana in the kitchen; it is not there any more, so I looked for it. '
        'I could not go to the banana (navigate(banana)): the banana was gone from each place '
        'I went to for it (in the kitchen and in the bedroom), and I stopped after 2 searches.')
    assert len(navigations(robot, BANANA)) == 3


def test_a_swap_whose_second_object_is_gone_says_where_it_put_the_first(kb):
    robot, executor = make(kb)
    robot.move_object(TOOTHBRUSH, BALCONY_CELL)  # taken where the robot cannot see
    result = executor.execute(plan_of(kb, 'Swap', 'cloth', 'toothbrush'))
    assert result.state is TaskState.FAILED and result.failed_step == 3  # find(toothbrush)
    assert result.message == (
        'I last saw the toothbrush in the bathroom; it is not there any more, so I looked for '
        'it. I could not find the toothbrush: it is not where I last saw it, and I did not see '
        'it while I looked (10 steps). I put the cloth down in the bedroom.')
    assert robot.held is None and robot.section_at(robot.world[CLOTH].cell) == 'bedroom'


def test_a_closed_door_fails_with_the_navigators_sentence_after_the_wait(kb):
    robot, executor = make(kb, door_wait=0.0)
    robot.closed.add(KITCHEN_DOOR)
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom', text='come'))
    assert result.state is TaskState.FAILED
    assert result.message == ('I could not go to the bedroom (navigate(bedroom)): the door '
                              'between the kitchen and the bedroom is closed.')
    robot, executor = make(kb, door_wait=0.2, door_retry_period=0.05)
    robot.closed.add(KITCHEN_DOOR)
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.message.endswith('the door between the kitchen and the bedroom is closed, '
                                   'and it stayed closed for 0.2 s.')
    assert len(navigations(robot)) >= 3  # tried again while it waited


def test_a_door_that_opens_during_the_wait_lets_the_task_succeed(kb):
    robot, executor = make(kb, door_wait=30.0, door_retry_period=0.05)
    robot.closed.add(KITCHEN_DOOR)

    def open_when_tried():
        while not navigations(robot):
            time.sleep(0.01)
        robot.closed.clear()

    opener = threading.Thread(target=open_when_tried)
    opener.start()
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'))
    opener.join()
    assert result.success, result.message
    assert len(navigations(robot)) >= 2


def test_cancel_ends_the_wait_for_a_door_at_once(kb):
    robot, executor = make(kb, door_wait=600.0, door_retry_period=600.0)
    robot.closed.add(KITCHEN_DOOR)
    cancel = threading.Event()

    def cancel_when_tried():
        while not navigations(robot):
            time.sleep(0.01)
        cancel.set()

    canceller = threading.Thread(target=cancel_when_tried)
    canceller.start()
    started = time.monotonic()
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'), cancel)
    canceller.join()
    assert result.state is TaskState.CANCELED
    assert time.monotonic() - started < 600.0 and len(navigations(robot)) == 1


def test_the_defaults_search_semantically_and_wait_for_doors():
    config = ExecutorConfig()
    assert (config.find_strategy, config.max_searches) == ('semantic', 3)
    assert config.door_wait == 30.0 and config.door_retry_period == 5.0


def test_the_robot_says_at_once_that_it_waits_at_a_door_and_that_an_object_is_gone(kb):
    said = []
    robot, executor = make(kb, door_wait=0.1, door_retry_period=0.05)
    robot.closed.add(KITCHEN_DOOR)
    executor.execute(plan_of(kb, 'Navigate', 'bedroom'), on_say=said.append)
    assert said == ['The door between the kitchen and the bedroom is closed. I will wait up to '
                    '0.1 seconds for it to open.']
    said.clear()
    robot, executor = make(kb)
    robot.move_object(BANANA, BEDROOM_CELL)
    executor.execute(plan_of(kb, 'Find', 'banana'), on_say=said.append)
    assert said == ['I last saw the banana in the kitchen; it is not there any more. Let me '
                    'look for it.']


class SteppedRobot:
    """Wraps a robot whose clock moves only when it waits: the world's own time."""

    def __init__(self, robot):
        self.robot, self.now, self.waits = robot, 0.0, []

    def __getattr__(self, name):
        return getattr(self.robot, name)

    def clock(self):
        return self.now

    def wait(self, seconds, cancel):
        self.waits.append(seconds)
        self.now += seconds
        return cancel.is_set()


def test_the_door_wait_counts_in_the_robots_clock(kb):
    from esni_commander.execution import Executor
    robot, executor = make(kb)
    robot.closed.add(KITCHEN_DOOR)
    stepped = SteppedRobot(robot)
    config = ExecutorConfig(default_user_place='bedroom', door_wait=30.0, door_retry_period=5.0)
    started = time.monotonic()
    result = Executor(stepped, kb, config).execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.state is TaskState.FAILED
    assert stepped.waits == [5.0] * 6  # 30 s of the robot's time, in retry periods
    assert time.monotonic() - started < 30.0  # none of it spent asleep


def test_the_door_wait_begins_when_the_door_is_found_closed(kb):
    from esni_commander.execution import Executor
    robot, _ = make(kb)
    robot.closed.add(KITCHEN_DOOR)
    stepped = SteppedRobot(robot)
    navigate = robot.navigate

    def slow_navigate(goal, cancel):
        stepped.now += 100.0  # the way to the door took longer than the whole wait
        return navigate(goal, cancel)

    stepped.navigate = slow_navigate
    config = ExecutorConfig(default_user_place='bedroom', door_wait=30.0, door_retry_period=5.0)
    result = Executor(stepped, kb, config).execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.message.endswith('and it stayed closed for 30 s.'), result.message
    assert stepped.waits  # it did wait at the door, however long the way there


def test_where_every_cell_is_taken_the_robot_steps_aside_to_put_the_object_down(kb):
    from esni_commander.execution import NavGoal
    from esni_commander.fake_robot import FakeObject
    robot, executor = make(kb)
    goal = robot._goal_cell(NavGoal('section', 'kitchen'), ~robot.blocked())
    height, width = robot.height, robot.width
    around = ((0, 1), (0, -1), (-1, 0), (1, 0))
    clutter = [goal] + [(goal[0] + dx, goal[1] + dy) for dx, dy in around]
    free = [cell for cell in clutter if 0 <= cell[0] < width and 0 <= cell[1] < height
            and not robot.blocked()[cell[1], cell[0]]
            and all(obj.cell != cell for obj in robot.world.values())]
    for number, cell in enumerate(free, start=20):
        robot.world[number] = FakeObject(number, 'newspaper', cell)
        robot.known.add(number)
    result = executor.execute(plan_of(kb, 'Bring', 'cloth', 'kitchen'))
    assert result.success, result.message
    cloth = robot.world[CLOTH]
    assert robot.section_at(cloth.cell) == 'kitchen' and cloth.cell not in free


def test_find_names_where_the_object_was_found_not_where_it_was_remembered(kb):
    robot, executor = make(kb)
    navigate = robot.navigate

    def followed(goal, cancel):
        outcome = navigate(goal, cancel)
        if goal.kind == 'object':  # the navigator followed it, seen carried to the bedroom
            with robot._lock:
                robot.world[BANANA].cell = BEDROOM_CELL
                robot.robot = (BEDROOM_CELL[0], BEDROOM_CELL[1] - 1)
                robot._see(BANANA)
        return outcome

    robot.navigate = followed
    result = executor.execute(plan_of(kb, 'Find', 'banana'))
    assert result.message == 'I found the banana in the bedroom: I am next to it.'


def test_an_object_taken_as_the_robot_arrives_is_searched_for_and_brought(kb):
    robot, executor = make(kb, memory_wait=0.1)
    pickup = robot.pickup

    def taken_first(object_id):
        # After the navigator's last look, before the gripper: memory does not know yet.
        if not [call for call in robot.calls if call[0] == 'pickup']:
            robot.move_object(BANANA, BEDROOM_CELL, noticed=False)
        return pickup(object_id)

    robot.pickup = taken_first
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'kitchen'))
    assert result.success, result.message
    pickups = [call for call in robot.calls if call[0] == 'pickup']
    assert len(pickups) == 2  # refused where it was, done where it was found again
    assert len(navigations(robot, BANANA)) >= 2  # it went to the banana again
    assert robot.section_at(robot.world[BANANA].cell) == 'kitchen' and robot.held is None
