"""
The commander's task queue with the real parser and a fake robot: ids, statuses, queue.

Then the confirmation dialogue through the queue: a heard command below the hearing
threshold is ASKING, and only a yes queues it.
"""

import threading

from esni_commander.confirmation import ConfirmationPolicy
from esni_commander.execution import Executor, ExecutorConfig
from esni_commander.fake_robot import FakeRobot
from esni_commander.task_queue import Commander, TaskQueue
from esni_core.codes import ExecuteError, TaskState
from esni_core.knowledge import load_knowledge_base
from esni_language.parser import parse
from hypothesis import given, HealthCheck, settings, strategies as st
import pytest
from test_commander_executor import objects, PLAN, SECTIONS, START

WAIT = 10.0  # [s]


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


class Harness:
    """A commander on a fake robot, recording every status and plan in one list."""

    def __init__(self, kb, queue_size=10, confirmation=None):
        self.robot = FakeRobot(PLAN, SECTIONS, objects(), START)
        self.executor = Executor(self.robot, kb, ExecutorConfig(default_user_place='kitchen'))
        self.events = []
        self.lock = threading.Lock()
        self.gate = threading.Event()   # cleared: moves wait for it
        self.gate.set()
        self.moving = threading.Event()  # set once a move waits at the gate
        self.block_if = None             # only moves for which this is true wait
        self.robot.on_move = self._on_move
        self.commander = Commander(self.executor, lambda text: parse(text, kb), kb,
                                   self._status, self._plan, queue_size, confirmation)
        self.commander.start()

    def _on_move(self, steps):
        if not self.gate.is_set() and (self.block_if is None or self.block_if()):
            self.moving.set()
            self.gate.wait(WAIT)

    def _status(self, status):
        with self.lock:
            self.events.append(('status', status))

    def _plan(self, task):
        with self.lock:
            self.events.append(('plan', task.id))

    def statuses(self, task_id=None):
        with self.lock:
            return [event for kind, event in self.events
                    if kind == 'status' and (task_id is None or event.task_id == task_id)]

    def states(self, task_id):
        return [status.state for status in self.statuses(task_id)]


@pytest.fixture
def harness(kb):
    harness = Harness(kb)
    yield harness
    harness.gate.set()
    harness.commander.stop()


def test_the_queue_is_bounded():
    queue = TaskQueue(2)
    assert queue.put('a') and queue.put('b') and queue.full
    assert not queue.put('c') and len(queue) == 2
    assert queue.remove('a') and not queue.remove('a')
    assert queue.pop() == 'b' and queue.pop() is None
    with pytest.raises(ValueError):
        TaskQueue(0)


def test_a_command_goes_through_every_state(harness):
    task = harness.commander.submit('I want a banana. I am at bedroom')
    assert task.id == 1 and task.wait(WAIT)
    states = harness.states(1)
    assert states[:2] == [TaskState.ACCEPTED, TaskState.STARTED]
    assert states[2:-1] == [TaskState.RUNNING] * 5 and states[-1] == TaskState.SUCCEEDED
    running = [s for s in harness.statuses(1) if s.state == TaskState.RUNNING]
    assert [s.current_step for s in running] == ['find(banana)', 'navigate(banana)',
                                                 'pickup(banana)', 'navigate(bedroom)',
                                                 'drop(banana)']
    assert [s.step_index for s in running] == [0, 1, 2, 3, 4]
    assert all(s.step_count == 5 and s.command == task.command for s in running)
    final = task.final
    assert final.message == 'I brought the banana to the bedroom.'
    assert final.robot_steps == harness.robot.steps > 0 and final.current_step == ''
    # The plan goes out before STARTED.
    kinds = [(kind, getattr(event, 'state', None)) for kind, event in harness.events]
    assert kinds.index(('plan', None)) == kinds.index(('status', TaskState.STARTED)) - 1
    # "I am at bedroom" was remembered too.
    assert harness.executor.user_place == 'bedroom'


def test_ids_increase_also_for_refusals(harness):
    refused = harness.commander.submit('bring me the bed')
    statement = harness.commander.submit('I am in the bathroom')
    go = harness.commander.submit('come to the bedroom')
    assert (refused.id, statement.id, go.id) == (1, 2, 3)
    assert harness.states(1) == [TaskState.REFUSED]
    assert refused.error_code is ExecuteError.NOT_UNDERSTOOD
    assert refused.final.message == ("Sorry, I can't do that: the bed can't be moved; I can "
                                     'only carry small things.')
    assert harness.states(2) == [TaskState.SUCCEEDED]
    assert statement.final.message == 'OK, you are in the bathroom.'
    assert go.wait(WAIT) and go.success


def test_a_room_in_doubt_is_refused_with_its_code_before_any_move(harness):
    task = harness.commander.submit('please go to the living room')
    assert task.wait(WAIT)
    assert harness.states(1) == [TaskState.ACCEPTED, TaskState.STARTED, TaskState.REFUSED]
    assert task.error_code is ExecuteError.UNSURE_ROOM
    assert task.final.message.startswith("I don't know a living room here")
    assert harness.robot.calls == [] and task.final.robot_steps == 0


def test_a_statement_sends_the_next_bring_to_the_user(harness):
    harness.commander.submit('I am in the bedroom')
    task = harness.commander.submit('bring me the glasses')
    assert task.wait(WAIT) and task.success, task.final
    assert task.final.message == 'I brought the glasses to you in the bedroom.'
    assert harness.robot.section_at(harness.robot.world[7].cell) == 'bedroom'


def test_commands_are_queued_in_order_and_none_lost(kb):
    harness = Harness(kb, queue_size=3)
    try:
        harness.gate.clear()
        first = harness.commander.submit('come to the bedroom')
        assert harness.moving.wait(WAIT)
        waiting = [harness.commander.submit(text) for text in
                   ('go to the kitchen', 'go to the bathroom', 'come to the bedroom')]
        full = harness.commander.submit('go to the kitchen')
        assert full.done.is_set() and harness.states(full.id) == [TaskState.REFUSED]
        assert full.error_code == ExecuteError.QUEUE_FULL
        assert 'queue is full' in full.final.message and '3' in full.final.message
        assert [harness.states(t.id) for t in waiting] == [[TaskState.ACCEPTED]] * 3
        assert harness.statuses(waiting[0].id)[0].message.endswith(
            'I will do it after 1 other task.')
        assert harness.statuses(waiting[2].id)[0].message.endswith('after 3 other tasks.')
        harness.gate.set()
        for task in [first, *waiting]:
            assert task.wait(WAIT) and task.success, harness.statuses(task.id)
        finals = [s.task_id for s in harness.statuses() if s.final]
        assert finals == [5, 1, 2, 3, 4]
        started = [s.task_id for s in harness.statuses() if s.state == TaskState.STARTED]
        assert started == [1, 2, 3, 4]
        assert harness.robot.section_at(harness.robot.robot) == 'bedroom'
    finally:
        harness.gate.set()
        harness.commander.stop()


def test_stop_cancels_the_running_task_at_once(harness):
    harness.block_if = lambda: harness.robot.held == 1  # carrying it to the bedroom
    harness.gate.clear()
    bring = harness.commander.submit('bring the banana to the bedroom')
    assert harness.moving.wait(WAIT)
    stop = harness.commander.submit('stop')
    assert stop.done.is_set() and stop.success
    assert stop.final.message == "OK, I am stopping 'bring the banana to the bedroom'."
    harness.gate.set()
    assert bring.wait(WAIT)
    assert bring.final.state == TaskState.CANCELED and bring.error_code is ExecuteError.CANCELED
    assert bring.final.message.startswith('I stopped and put the banana down in the ')
    assert harness.robot.held is None
    banana = harness.robot.world[1].cell
    assert abs(banana[0] - harness.robot.robot[0]) + abs(banana[1] - harness.robot.robot[1]) <= 1


def test_stop_with_nothing_running_says_so(harness):
    stop = harness.commander.submit('cancel')
    assert stop.success
    assert stop.final.message == 'There is nothing to stop: I am not doing anything.'


def test_a_waiting_task_can_be_canceled(harness):
    harness.gate.clear()
    first = harness.commander.submit('come to the bedroom')
    assert harness.moving.wait(WAIT)
    second = harness.commander.submit('go to the kitchen')
    assert harness.commander.cancel(second)
    assert second.done.is_set() and second.final.state == TaskState.CANCELED
    assert harness.states(second.id) == [TaskState.ACCEPTED, TaskState.CANCELED]
    harness.gate.set()
    assert first.wait(WAIT) and first.success
    assert not harness.commander.cancel(second)
    assert TaskState.STARTED not in harness.states(second.id)


def test_a_failure_ends_the_task_and_the_next_one_runs(harness):
    harness.robot.fail['pickup'] = 'the gripper is broken'
    harness.robot.fail_once.add('pickup')
    failed = harness.commander.submit('bring the banana to the bedroom')
    after = harness.commander.submit('bring the banana to the bedroom')
    assert failed.wait(WAIT) and failed.final.state == TaskState.FAILED
    assert 'pickup(banana)' in failed.final.message and 'gripper' in failed.final.message
    assert failed.final.step_index == 2
    assert after.wait(WAIT) and after.success


def test_stop_ends_waiting_tasks(kb):
    harness = Harness(kb)
    harness.gate.clear()
    first = harness.commander.submit('come to the bedroom')
    assert harness.moving.wait(WAIT)
    second = harness.commander.submit('go to the kitchen')
    threading.Timer(0.2, harness.gate.set).start()
    harness.commander.stop()
    assert second.done.is_set() and second.final.state == TaskState.CANCELED
    assert first.wait(WAIT) and first.final.state == TaskState.CANCELED


# --- asking instead of guessing -----------------------------------------------------------

UNSURE = 0.3  # a hearing confidence below the default min_speech_confidence
QUESTION = 'Did you say: bring the banana to the bedroom? Please say yes or no.'


def asked(harness, text='bring the banana to the bedroom'):
    """Submit ``text`` as heard unsure; return its task, checked ASKING and not queued."""
    waiting = harness.commander.waiting
    task = harness.commander.submit(text, confidence=UNSURE)
    assert harness.states(task.id) == [TaskState.ASKING] and not task.done.is_set()
    assert harness.commander.question.task is task and harness.commander.waiting == waiting
    return task


def test_the_question_asks_in_plain_words(harness):
    task = asked(harness)
    status = harness.statuses(task.id)[0]
    assert status.message == QUESTION and not status.final
    assert status.step_count == 5 and status.command == 'bring the banana to the bedroom'
    typed = ConfirmationPolicy(min_parse_confidence=1.0)  # every typed query is asked
    harness.commander.confirmation = typed
    harness.commander.submit('no')
    other = harness.commander.submit('go to the kitchen')
    assert harness.statuses(other.id)[-1].message == ('Do you mean: go to the kitchen? Please '
                                                      'say yes or no.')


@pytest.mark.parametrize('yes', ['yes', 'Yes please.', 'um yeah', "that's right", 'go ahead'])
def test_yes_runs_the_task(harness, yes):
    task = asked(harness)
    answer = harness.commander.submit(yes)
    assert answer.id == task.id + 1 and answer.done.is_set()
    assert answer.success and answer.final.message == 'OK.'
    assert task.wait(WAIT) and task.success, harness.statuses(task.id)
    assert harness.states(task.id)[:3] == [TaskState.ASKING, TaskState.ACCEPTED,
                                           TaskState.STARTED]
    assert task.final.message == 'I brought the banana to the bedroom.'
    assert harness.commander.question is None
    # the answer ended before the asked task went on
    order = [(s.task_id, s.state) for s in harness.statuses()]
    assert order.index((answer.id, TaskState.SUCCEEDED)) < \
        order.index((task.id, TaskState.ACCEPTED))


@pytest.mark.parametrize('no', ['no', 'nope', 'No, thanks.', "that's not it", 'never mind',
                                'stop', "uh no please don't"])
def test_no_cancels_it_and_nothing_moves(harness, no):
    task = asked(harness)
    answer = harness.commander.submit(no)
    assert answer.success and answer.final.message == 'OK.'
    assert task.done.is_set() and harness.states(task.id) == [TaskState.ASKING,
                                                              TaskState.CANCELED]
    assert task.final.message == 'OK, I will not do that.'
    assert task.error_code is ExecuteError.CANCELED
    assert harness.robot.calls == [] and harness.commander.question is None


def test_stop_while_a_question_waits_also_stops_the_running_task(harness):
    harness.block_if = lambda: harness.robot.held == 1  # carrying it to the bedroom
    harness.gate.clear()
    bring = harness.commander.submit('bring the banana to the bedroom')
    assert harness.moving.wait(WAIT)
    task = asked(harness, 'go to the kitchen')
    stop = harness.commander.submit('stop')
    assert stop.final.message == "OK. OK, I am stopping 'bring the banana to the bedroom'."
    assert harness.states(task.id) == [TaskState.ASKING, TaskState.CANCELED]
    harness.gate.set()
    assert bring.wait(WAIT) and bring.final.state == TaskState.CANCELED
    no = asked(harness, 'go to the kitchen')
    harness.commander.submit('no')  # a plain no answers the question and stops nothing
    assert harness.states(no.id)[-1] == TaskState.CANCELED


def test_a_correction_replaces_the_question(harness):
    task = asked(harness)
    correction = harness.commander.submit('no, bring me the apple')
    assert harness.states(task.id) == [TaskState.ASKING, TaskState.CANCELED]
    assert task.final.message == 'OK, I will not do that: I will take what you said next ' \
        'instead.'
    assert correction.wait(WAIT) and correction.success, harness.statuses(correction.id)
    assert correction.plan.args == ('apple', 'user')
    assert harness.robot.calls and all('banana' not in str(call)
                                       for call in harness.robot.calls)


def test_an_unsure_correction_is_asked_in_turn(harness):
    first = asked(harness)
    second = harness.commander.submit('bring the apple to the kitchen', confidence=UNSURE)
    assert first.final.state == TaskState.CANCELED
    assert harness.states(second.id) == [TaskState.ASKING]
    assert harness.commander.question.task is second
    assert harness.commander.submit('yes').success
    assert second.wait(WAIT) and second.success
    assert second.final.message == 'I brought the apple to the kitchen.'


def test_neither_yes_nor_no_asks_again_and_keeps_waiting(harness):
    task = asked(harness)
    for text in ('hmm what', 'yes no', 'sing me a song'):
        again = harness.commander.submit(text)
        assert again.final.state == TaskState.REFUSED
        assert again.final.message == 'Please say yes or no: bring the banana to the bedroom?'
        assert not task.done.is_set() and harness.commander.question.task is task
    assert harness.states(task.id) == [TaskState.ASKING]
    harness.commander.submit('yes')
    assert task.wait(WAIT) and task.success


def test_a_statement_keeps_the_question(harness):
    task = asked(harness, 'bring me the banana')
    statement = harness.commander.submit('I am in the bedroom')
    assert statement.success and statement.final.message == 'OK, you are in the bedroom.'
    assert harness.commander.question.task is task
    harness.commander.submit('yes')
    assert task.wait(WAIT) and task.final.message == 'I brought the banana to you in the ' \
        'bedroom.'


def test_an_unsure_yes_is_asked_again(harness):
    task = asked(harness)
    again = harness.commander.submit('yes', confidence=UNSURE)
    assert again.final.state == TaskState.REFUSED and not task.done.is_set()
    assert harness.commander.submit('yes', confidence=0.9).success
    assert task.wait(WAIT) and task.success


def test_without_an_answer_the_question_times_out(kb):
    harness = Harness(kb, confirmation=ConfirmationPolicy(timeout=0.3))
    try:
        task = asked(harness)
        assert task.wait(WAIT)
        assert harness.states(task.id) == [TaskState.ASKING, TaskState.REFUSED]
        assert task.final.message == 'I did not hear an answer to my question, so I did ' \
            'nothing.'
        assert task.error_code is ExecuteError.NOT_CONFIRMED
        assert harness.commander.question is None and harness.robot.calls == []
        late = harness.commander.submit('yes')  # nothing is asked any more
        assert late.final.state == TaskState.REFUSED
        assert late.final.message.startswith('I have not asked you anything')
        assert harness.states(task.id)[-1] == TaskState.REFUSED
    finally:
        harness.commander.stop()


def test_asking_again_gives_the_whole_timeout_again(kb):
    harness = Harness(kb, confirmation=ConfirmationPolicy(timeout=3.0))
    try:
        task = asked(harness)
        assert not task.wait(2.0)
        harness.commander.submit('what')
        assert not task.wait(2.0)  # 4 s after the question, 2 s after asking again
        assert task.wait(WAIT) and task.final.state == TaskState.REFUSED
    finally:
        harness.commander.stop()


def test_stop_ends_a_waiting_question(kb):
    harness = Harness(kb, confirmation=ConfirmationPolicy(timeout=0.3))
    task = asked(harness)
    harness.commander.stop()
    assert task.done.is_set()
    assert harness.states(task.id) == [TaskState.ASKING, TaskState.CANCELED]
    assert task.error_code is ExecuteError.CANCELED
    assert harness.states(task.id) == [TaskState.ASKING, TaskState.CANCELED]  # no timeout
    assert not [t for t in threading.enumerate() if t.name.startswith('commander-question')]


def test_an_asked_task_can_be_canceled(harness):
    task = asked(harness)
    assert harness.commander.cancel(task)
    assert harness.states(task.id) == [TaskState.ASKING, TaskState.CANCELED]
    assert harness.commander.question is None
    assert harness.commander.submit('yes').final.state == TaskState.REFUSED


def test_a_yes_when_the_queue_is_full_is_refused_with_its_reason(kb):
    harness = Harness(kb, queue_size=1)
    try:
        harness.gate.clear()
        first = harness.commander.submit('come to the bedroom')
        assert harness.moving.wait(WAIT)
        harness.commander.submit('go to the kitchen')
        task = asked(harness)
        assert harness.commander.submit('yes').success
        assert task.final.state == TaskState.REFUSED
        assert task.error_code is ExecuteError.QUEUE_FULL
    finally:
        harness.gate.set()
        harness.commander.stop()
    assert first.done.is_set()


def test_typed_commands_are_not_asked_by_default(harness):
    for text in ('I want a banana. I am at bedroom', 'come to the bedroom',
                 'bring me the glasses', 'go to the kitchen', 'where is my computer'):
        task = harness.commander.submit(text)
        assert TaskState.ASKING not in harness.states(task.id), text
        assert task.wait(WAIT)


def test_disabled_confirmation_acts_at_once(kb):
    harness = Harness(kb, confirmation=ConfirmationPolicy(enabled=False))
    try:
        task = harness.commander.submit('bring the banana to the bedroom', confidence=0.0)
        assert task.wait(WAIT) and task.success
        assert TaskState.ASKING not in harness.states(task.id)
    finally:
        harness.commander.stop()


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.one_of(st.text(max_size=40),
                 st.lists(st.sampled_from(['yes', 'no', 'um', 'please', 'not', 'right', 'ok',
                                           'stop', 'the', 'kitchen', 'maybe', "don't", 'sure',
                                           'wrong', 'correct', 'i', 'am', 'in', 'bring']),
                          min_size=1, max_size=5).map(' '.join)))
def test_only_a_yes_runs_the_asked_task(kb, text):
    from esni_commander.confirmation import classify_answer, YES
    harness = Harness(kb)
    try:
        task = harness.commander.submit('bring the banana to the bedroom', confidence=UNSURE)
        answer = harness.commander.submit(text)
        assert answer.done.is_set() or answer.plan is not None
        accepted = TaskState.ACCEPTED in harness.states(task.id)
        assert accepted == (classify_answer(text, parse).kind == YES), \
            (text, harness.states(task.id))
    finally:
        harness.commander.stop()
