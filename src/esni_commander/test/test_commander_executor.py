"""The plan executor on a fake grid robot: every basic task, failures, hands, cancel."""

import threading

from esni_commander import execution
from esni_commander.execution import Executor, ExecutorConfig, NavGoal, Outcome
from esni_commander.fake_robot import FakeObject, FakeRobot
from esni_core.agent_view import KnownObject
from esni_core.codes import DropError, NavigateError, TaskState
from esni_core.knowledge import load_knowledge_base
from esni_language.parser import ContextualQuery
from esni_language.plans import make_plan, NAVIGATE, TARGET_ORIGIN, task, TaskPlan
import pytest

# y = 6 at the top. Kitchen K and bedroom B join at the door (5, 4); the bathroom W is
# below the kitchen through (2, 2); the balcony Y is walled off.
PLAN = [
    '###########',
    '#KKKK#BBBB#',
    '#KKKK.BBBB#',
    '#KKKK#BBBB#',
    '##K########',
    '#WWW#YYYYY#',
    '###########',
]
SECTIONS = {'K': 'kitchen', 'B': 'bedroom', 'W': 'bathroom', 'Y': 'balcony', '.': 'kitchen'}
START = (3, 4)


def objects():
    return [FakeObject(1, 'banana', (1, 5), True, 'fruit'),
            FakeObject(2, 'apple', (4, 3), True, 'fruit'),
            FakeObject(3, 'bed', (9, 5), False, 'furniture'),
            FakeObject(4, 'cloth', (7, 3), True, 'clothing'),
            FakeObject(5, 'toothbrush', (2, 1), True, ''),
            FakeObject(6, 'computer', (8, 4), True, ''),
            FakeObject(7, 'glasses', (3, 5), True, '')]


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


def make(kb, known=None, **config):
    robot = FakeRobot(PLAN, SECTIONS, objects(), START, known=known)
    return robot, Executor(robot, kb, ExecutorConfig(**config))


def plan_of(kb, kind, *args, text='command'):
    return make_plan(text, ContextualQuery(kind, tuple(args)), kb)


def section_of(robot, cell):
    return robot.section_at(cell)


def adjacent(a, b):
    return abs(a[0] - b[0]) + abs(a[1] - b[1]) <= 1


def test_plans_end_in_task_states(kb):
    # The states are esni_core.codes.TaskState (esni_ros/test/test_codes.py checks them
    # against TaskStatus): a member, not an int copied from the message.
    robot, executor = make(kb)
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.state is TaskState.SUCCEEDED
    robot.fail['navigate'] = 'no'
    assert executor.execute(plan_of(kb, 'Navigate', 'kitchen')).state is TaskState.FAILED


def test_bring_runs_the_papers_five_steps(kb):
    robot, executor = make(kb)
    seen = []
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'),
                              on_step=lambda i, n, step, steps: seen.append((i, n, step.text)))
    assert result.success, result.message
    assert result.message == 'I brought the banana to the bedroom.'
    assert [text for _, _, text in seen] == [
        'find(banana)', 'navigate(banana)', 'pickup(banana)', 'navigate(bedroom)', 'drop(banana)']
    assert all(n == 5 for _, n, _ in seen)
    banana = robot.world[1]
    assert section_of(robot, banana.cell) == 'bedroom' and robot.held is None
    assert executor.held is None
    assert [call[0] for call in robot.calls] == ['navigate', 'pickup', 'navigate', 'drop']
    assert robot.calls[0][1] == NavGoal('object', 'banana', 1)
    assert robot.calls[1] == ('pickup', 1)
    assert robot.calls[2][1] == NavGoal('section', 'bedroom')
    assert result.robot_steps == robot.steps > 0


def test_find_takes_the_nearest_match_of_a_category(kb):
    robot, executor = make(kb)
    result = executor.execute(plan_of(kb, 'Bring', 'fruit', 'bedroom'))
    assert result.success, result.message
    assert result.message == 'I brought the apple to the bedroom.'  # (4, 3) is nearer
    assert section_of(robot, robot.world[2].cell) == 'bedroom'


def test_a_category_prefers_what_was_not_delivered(kb):
    robot, executor = make(kb)
    assert executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom')).success
    # From the bedroom the banana is the nearest fruit, but it was brought there.
    result = executor.execute(plan_of(kb, 'Bring', 'fruit', 'kitchen'))
    assert result.success, result.message
    assert 'apple' in result.message
    assert section_of(robot, robot.world[1].cell) == 'bedroom'


def test_drop_on_a_taken_cell_uses_a_free_neighbour(kb):
    robot, executor = make(kb)
    goal = robot.cells_of('bedroom')[len(robot.cells_of('bedroom')) // 2]
    robot.world[4].cell = goal  # the cloth lies where the robot will stand
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.success, result.message
    banana = robot.world[1].cell
    assert banana != goal and adjacent(banana, goal)
    assert section_of(robot, banana) == 'bedroom'
    assert ('drop', None) not in robot.calls


def test_navigate_to_a_section(kb):
    robot, executor = make(kb)
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.success and result.message == 'I am in the bedroom.'
    assert section_of(robot, robot.robot) == 'bedroom'


def test_navigate_to_an_object(kb):
    robot, executor = make(kb)
    result = executor.execute(plan_of(kb, 'Navigate', 'bed'))
    assert result.success and result.message == 'I am at the bed.'
    assert adjacent(robot.robot, (9, 5))


def test_find_goes_to_the_object(kb):
    robot, executor = make(kb)
    result = executor.execute(plan_of(kb, 'Find', 'computer'))
    assert result.success
    assert result.message == 'I found the computer in the bedroom: I am next to it.'
    assert adjacent(robot.robot, (8, 4))


def test_find_explores_when_nothing_is_remembered(kb):
    robot, executor = make(kb, known=[1, 2, 3])
    result = executor.execute(plan_of(kb, 'Find', 'computer'))
    assert result.success, result.message
    assert robot.calls[0] == ('explore', ('computer',), 'semantic')
    assert result.robot_steps == robot.steps and robot.steps >= robot.explore_cost


def test_find_says_when_it_has_not_seen_one(kb):
    robot, executor = make(kb)
    del robot.world[6]
    result = executor.execute(plan_of(kb, 'Find', 'computer'))
    assert result.state == TaskState.FAILED
    assert result.message == 'I could not find a computer: I have not seen one.'
    assert result.failed_step == 0
    assert ('explore', ('computer',), 'semantic') in robot.calls
    category = executor.execute(plan_of(kb, 'Find', 'drink'))
    assert category.message == 'I could not find any drink: I have not seen one.'


def test_find_says_when_the_budget_ran_out(kb):
    robot, executor = make(kb, known=[1, 2, 3], explore_max_steps=5)
    result = executor.execute(plan_of(kb, 'Find', 'phone'))
    assert result.state == TaskState.FAILED
    assert result.message == ('I could not find a phone: I have not seen one, and I stopped '
                              'exploring after 5 steps.')


def test_find_without_an_explorer(kb):
    robot, executor = make(kb, known=[])
    robot.fail['explore'] = 'the explorer is not available (waited 5 s)'
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.state == TaskState.FAILED
    assert result.message == ('I could not find a banana: I have not seen one, and I could '
                              'not explore: the explorer is not available (waited 5 s).')


def test_swap_as_the_paper(kb):
    robot, executor = make(kb)
    cloth, toothbrush = robot.world[4].cell, robot.world[5].cell
    result = executor.execute(plan_of(kb, 'Swap', 'cloth', 'toothbrush'))
    assert result.success, result.message
    assert result.message == 'I swapped the cloth and the toothbrush.'
    assert robot.world[5].cell == cloth
    assert adjacent(robot.world[4].cell, toothbrush)
    assert section_of(robot, robot.world[4].cell) == 'bathroom'
    assert robot.held is None and executor.held is None
    assert robot.calls[-2][1] == NavGoal('cell', cell=cloth)


def test_the_user_place_is_remembered(kb):
    robot, executor = make(kb, default_user_place='kitchen')
    assert executor.user_place == 'kitchen'
    executor.set_user_place('bedroom')
    result = executor.execute(plan_of(kb, 'Bring', 'glasses', 'user'))
    assert result.success, result.message
    assert result.message == 'I brought the glasses to you in the bedroom.'
    assert section_of(robot, robot.world[7].cell) == 'bedroom'
    come = executor.execute(plan_of(kb, 'Navigate', 'user'))
    assert come.message == 'I came to you in the bedroom.'


def test_an_unreachable_place_fails_and_the_hands_are_emptied(kb):
    robot, executor = make(kb)
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'balcony'))
    assert result.state == TaskState.FAILED
    assert result.failed_step == 3
    assert 'navigate(balcony)' in result.message and 'UNREACHABLE' in result.message
    assert result.message.endswith('I put the banana down in the kitchen.')
    assert robot.held is None and executor.held is None
    assert adjacent(robot.world[1].cell, robot.robot)


def test_a_refused_pickup_fails_naming_the_step(kb):
    robot, executor = make(kb)
    robot.fail['pickup'] = 'the gripper is broken'
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.state == TaskState.FAILED and result.failed_step == 2
    assert result.message == ('I could not pick up the banana (pickup(banana)): the gripper '
                              'is broken.')
    assert result.reason == 'the gripper is broken'


def test_a_navigator_that_does_not_answer(kb):
    robot, executor = make(kb)
    robot.fail['navigate'] = 'the navigator did not finish within 300 s'
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.state == TaskState.FAILED
    assert result.message == ('I could not go to the bedroom (navigate(bedroom)): the '
                              'navigator did not finish within 300 s.')


def test_a_refused_drop_keeps_the_object_and_says_so(kb):
    robot, executor = make(kb)
    robot.fail['drop'] = 'the floor is lava'
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.state == TaskState.FAILED and result.failed_step == 4
    assert result.message == ('I could not put the banana down (drop(banana)): the floor is '
                              'lava. I am still holding the banana.')
    assert executor.held is not None and executor.held.id == 1


def test_a_failure_after_pickup_that_cannot_drop_says_so(kb):
    robot, executor = make(kb)
    robot.fail['drop'] = 'the floor is lava'
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'balcony'))
    assert result.state == TaskState.FAILED
    assert result.message.endswith('I could not put the banana down (the floor is lava): I am '
                                   'still holding it.')


def test_cancel_mid_move_puts_down_what_was_picked_up(kb):
    robot, executor = make(kb)
    cancel = threading.Event()
    plan = plan_of(kb, 'Bring', 'banana', 'bedroom')

    def on_step(index, count, step, steps):
        if step.text == 'navigate(bedroom)':
            start = robot.steps
            robot.on_move = lambda total: cancel.set() if total >= start + 3 else None

    result = executor.execute(plan, cancel, on_step)
    assert result.state == TaskState.CANCELED
    assert result.message.startswith('I stopped and put the banana down in the ')
    assert robot.held is None and executor.held is None
    assert adjacent(robot.world[1].cell, robot.robot)
    assert result.robot_steps == robot.steps


def test_cancel_before_anything_moves(kb):
    robot, executor = make(kb)
    cancel = threading.Event()
    cancel.set()
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'), cancel)
    assert result.state == TaskState.CANCELED
    assert result.message == 'I stopped in the kitchen.'
    assert robot.calls == []


def test_cancel_does_not_drop_what_the_task_did_not_pick_up(kb):
    robot, executor = make(kb)
    robot.fail['drop'] = 'the floor is lava'
    executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))  # keeps the banana
    del robot.fail['drop']
    cancel = threading.Event()
    robot.on_move = lambda total: cancel.set()
    result = executor.execute(plan_of(kb, 'Navigate', 'kitchen'), cancel)
    assert result.state == TaskState.CANCELED
    assert result.message.startswith('I stopped in the ')
    assert robot.held == 1


def test_a_new_executor_puts_down_what_the_robot_still_holds_before_a_pickup(kb):
    # A commander restarted while the robot carried the apple: only the gripper knows.
    robot, executor = make(kb, hands_wait=0.1)
    robot.held = 2
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.success, result.message
    assert result.message.startswith('I put down the apple I was still holding in the '
                                     'kitchen. I brought the banana to the bedroom')
    assert robot.calls[0] == ('drop', None)
    assert robot.world[2].cell == START and robot.held is None
    assert section_of(robot, robot.world[1].cell) == 'bedroom'


def test_a_new_executor_keeps_holding_when_nothing_is_to_be_picked_up(kb):
    robot, executor = make(kb, hands_wait=0.1)
    robot.held = 2
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.success, result.message
    assert robot.held == 2 and executor.held is not None and executor.held.id == 2
    assert ('drop', None) not in robot.calls


def test_hands_a_sim_restart_emptied_are_believed(kb):
    robot, executor = make(kb, hands_wait=0.1)
    robot.fail['drop'] = 'the sim is gone'
    executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert executor.held is not None and executor.held.id == 1
    robot.held = None  # a new world: empty hands, the banana at home again
    robot.world[1].cell = (1, 5)
    del robot.fail['drop']
    result = executor.execute(plan_of(kb, 'Bring', 'apple', 'bedroom'))
    assert result.success, result.message
    assert result.message == 'I brought the apple to the bedroom.'


def test_a_leftover_that_cannot_be_put_down_fails_before_anything_moves(kb):
    robot, executor = make(kb, hands_wait=0.1)
    robot.held = 2
    robot.fail['drop'] = 'the floor is lava'
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.state == TaskState.FAILED and result.failed_step == 0
    assert result.message.startswith('I am still holding the apple and could not put it down '
                                     '(the floor is lava), so I cannot pick anything up.')
    assert robot.steps == 0 and robot.held == 2


def test_without_a_gripper_report_a_refused_drop_of_the_leftover_empties_the_belief(kb):
    robot, executor = make(kb, hands_wait=0.1)
    robot.reports_hands = False
    robot.fail['drop'] = 'the floor is lava'
    executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert executor.held is not None and executor.held.id == 1
    del robot.fail['drop']
    robot.held = None  # unseen by the executor: it has no report to go by
    result = executor.execute(plan_of(kb, 'Bring', 'apple', 'bedroom'))
    # The robot refuses to put down what it does not hold (EMPTY_HANDS): the executor
    # takes its word, forgets the banana and carries the apple.
    assert result.success, result.message
    assert result.message == 'I brought the apple to the bedroom.'


def believing_the_banana_held(kb):
    """Return a robot with empty hands and no report; its executor believes it holds the banana."""
    robot, executor = make(kb, hands_wait=0.1)
    robot.reports_hands = False
    robot.fail['drop'] = 'the floor is lava'
    executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert executor.held is not None and executor.held.id == 1
    del robot.fail['drop']
    robot.held = None
    robot.calls.clear()
    return robot, executor


def test_an_empty_hands_code_is_believed_whatever_the_text(kb):
    robot, executor = believing_the_banana_held(kb)
    robot.fail['drop'] = 'Ich halte nichts'  # no English the executor could match
    robot.fail_codes['drop'] = DropError.EMPTY_HANDS
    robot.fail_once.add('drop')
    result = executor.execute(plan_of(kb, 'Bring', 'apple', 'bedroom'))
    assert result.success, result.message
    assert result.message == 'I brought the apple to the bedroom.'
    # One refused drop of the leftover (no other cell tried), one of the apple.
    assert [call for call in robot.calls if call[0] == 'drop'] == [('drop', None)] * 2


def test_the_empty_hands_text_without_its_code_is_not_believed(kb):
    robot, executor = believing_the_banana_held(kb)
    robot.fail['drop'] = 'cannot drop: not holding anything'  # the sim's words, no code
    result = executor.execute(plan_of(kb, 'Bring', 'apple', 'bedroom'))
    assert result.state is TaskState.FAILED and result.failed_step == 0
    assert result.message.startswith('I am still holding the banana and could not put it '
                                     'down')
    assert executor.held is not None and executor.held.id == 1


def test_a_drop_step_refused_with_empty_hands_fails_and_forgets_the_object(kb):
    robot, executor = make(kb)
    robot.fail['drop'] = 'nothing to drop, sorry'
    robot.fail_codes['drop'] = DropError.EMPTY_HANDS
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.state is TaskState.FAILED and result.failed_step == 4
    assert result.message == 'I could not put the banana down (drop(banana)): I was not ' \
        'holding it.'
    assert executor.held is None
    assert [call for call in robot.calls if call[0] == 'drop'] == [('drop', None)]


def test_a_lagging_report_does_not_undo_a_fresh_drop(kb):
    robot, executor = make(kb, hands_wait=5.0)
    lagging = robot.hands
    reports = iter([execution.Hands(True, KnownObject('banana', START, movable=True, id=1)),
                    execution.Hands(True)])
    robot.hands = lambda: next(reports, None) or lagging()
    executor.held = None  # the executor has just put the banana down; the report lags
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom'))
    assert result.success and executor.held is None


def test_origin_without_a_pickup_fails(kb):
    robot, executor = make(kb)
    plan = TaskPlan('go back', 'Navigate', ('cloth',),
                    (task(NAVIGATE, 'cloth', TARGET_ORIGIN),))
    result = executor.execute(plan)
    assert result.state == TaskState.FAILED
    assert result.message == ('I could not go back to where the cloth was (navigate(cloth '
                              'origin)): I did not pick it up.')


class LaggingNavigator(FakeRobot):
    """A robot whose navigator has not heard of objects for the first ``lag`` goals."""

    def __init__(self, *args, lag=2, **kwargs):
        super().__init__(*args, **kwargs)
        self.lag = lag

    def navigate(self, goal, cancel):
        if self.lag > 0:
            self.lag -= 1
            self.calls.append(('navigate', goal))
            return Outcome(False, 'no remembered object (UNKNOWN_TARGET)',
                           code=NavigateError.UNKNOWN_TARGET)
        return super().navigate(goal, cancel)


def test_a_navigate_goal_is_sent_once(kb):
    # The navigator waits for a target it has not heard of (its input_wait, tested in
    # esni_eval's test_navigator_node): its UNKNOWN_TARGET is final, not asked again.
    robot = LaggingNavigator(PLAN, SECTIONS, objects(), START, lag=1)
    executor = Executor(robot, kb, ExecutorConfig(memory_wait=2.0))
    result = executor.execute(plan_of(kb, 'Find', 'computer'))
    assert result.state == TaskState.FAILED
    assert 'UNKNOWN_TARGET' in result.message
    assert [call[0] for call in robot.calls] == ['navigate']


def test_a_category_to_carry_skips_furniture(kb):
    world = objects() + [FakeObject(8, 'tv', (2, 3), False, 'electronics')]
    robot = FakeRobot(PLAN, SECTIONS, world, START)
    executor = Executor(robot, kb)
    result = executor.execute(plan_of(kb, 'Bring', 'electronics', 'kitchen'))
    assert result.success, result.message
    assert result.message == 'I brought the computer to the kitchen.'
    # but going to one takes the nearest, furniture or not
    assert executor.execute(plan_of(kb, 'Find', 'electronics')).message.startswith(
        'I found the tv')


def with_living_room_furniture(kb, **config):
    """Return a robot whose bedroom holds a sofa and an armchair, and its executor."""
    world = objects() + [FakeObject(8, 'sofa', (6, 5), False, 'furniture'),
                         FakeObject(9, 'armchair', (6, 3), False, 'furniture')]
    robot = FakeRobot(PLAN, SECTIONS, world, START)
    return robot, Executor(robot, kb, ExecutorConfig(**config))


def test_before_anything_is_segmented_a_room_is_not_refused_but_tried(kb):
    # A new world: the section map names no room yet. Nothing says the kitchen is not
    # there, so the task is not refused up front; the robot fetches the banana and the
    # navigate step meets the map as it is then.
    robot = FakeRobot(PLAN, {}, objects(), START)
    result = Executor(robot, kb).execute(plan_of(kb, 'Bring', 'banana', 'kitchen'))
    assert result.reason != 'unknown room', result.message
    assert 'any room yet' not in result.message
    assert robot.steps > 0


def test_a_room_the_map_lacks_is_refused_with_the_likeliest_room_and_nothing_moves(kb):
    robot, executor = with_living_room_furniture(kb)
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'living_room'))
    assert result.state is TaskState.REFUSED and result.reason == 'unknown room'
    assert result.message == (
        "I don't know a living room here. The large room next to the kitchen has a sofa; is "
        'that it? If so, say "the bedroom".')
    assert robot.calls == [] and robot.steps == 0 and result.robot_steps == 0
    # The user's place counts as a room the plan goes to.
    executor.set_user_place('living_room')
    come = executor.execute(plan_of(kb, 'Navigate', 'user'))
    assert come.state is TaskState.REFUSED and robot.calls == []


def test_no_room_looks_like_it_lists_the_rooms_as_people_say_them(kb):
    robot, executor = make(kb)
    robot.world = {key: obj for key, obj in robot.world.items() if obj.name == 'toothbrush'}
    result = executor.execute(plan_of(kb, 'Navigate', 'studio'))
    assert result.state is TaskState.REFUSED
    assert result.message == ("I don't know a studio here, and nothing I have seen looks like "
                              'one. I know the kitchen, the bedroom, the bathroom and the '
                              'balcony.')


def test_a_room_the_segmentation_is_unsure_of_is_refused_below_min_confidence(kb):
    robot, executor = with_living_room_furniture(kb)
    robot.confidence = {'kitchen': 0.9, 'bedroom': 0.3, 'bathroom': 0.9, 'balcony': 1.0}
    result = executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom'))
    assert result.state is TaskState.REFUSED and result.reason == 'unsure room'
    assert result.message == (
        'I am not sure which room is the bedroom; I think it is the large room next to the '
        'kitchen, but I am only 30 % sure, so I will not go there on a guess.')
    assert robot.calls == []
    # A sure room is gone to; and a caregiver may lower the bar.
    assert executor.execute(plan_of(kb, 'Navigate', 'kitchen')).success
    executor.config.min_confidence = 0.25
    assert executor.execute(plan_of(kb, 'Bring', 'banana', 'bedroom')).success


# Two bedrooms: B touches only the bathroom W, C only the kitchen K (through the door '.').
TWO_BEDROOMS = [
    '###########',
    '#KKKK.CCCC#',
    '#KKKK#CCCC#',
    '##W########',
    '#BBBBWWWWW#',
    '###########',
]


def test_rooms_said_by_neighbour_are_gone_to_and_said_so(kb):
    sections = {'K': 'kitchen', 'B': 'bedroom', 'C': 'bedroom_2', 'W': 'bathroom',
                '.': 'kitchen'}
    robot = FakeRobot(TWO_BEDROOMS, sections, [], (2, 2))
    executor = Executor(robot, kb)
    result = executor.execute(plan_of(kb, 'Navigate', 'bedroom_next_to_kitchen'))
    assert result.success, result.message
    assert robot.calls[-1][1] == NavGoal('section', 'bedroom_2')
    assert result.message == 'I am in the bedroom next to the kitchen.'
    second = executor.execute(plan_of(kb, 'Navigate', 'bedroom_2'))  # "the second bedroom"
    assert second.message == 'I am in the bedroom next to the kitchen.'
    assert executor.execute(plan_of(kb, 'Navigate', 'bedroom')).message == \
        'I am in the bedroom next to the bathroom.'
    third = executor.execute(plan_of(kb, 'Navigate', 'bedroom_3'))
    assert third.state is TaskState.REFUSED
    assert third.message.startswith("I don't know a third bedroom here, and nothing I have "
                                    'seen looks like one. I know the kitchen, the bedroom '
                                    'next to the bathroom, ')
