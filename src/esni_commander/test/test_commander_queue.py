"""The commander's task queue with the real parser and a fake robot: ids, statuses, queue."""

import threading

from esni_commander.execution import Executor, ExecutorConfig
from esni_commander.fake_robot import FakeRobot
from esni_commander.task_queue import Commander, TaskQueue
from esni_core.codes import ExecuteError, TaskState
from esni_core.knowledge import load_knowledge_base
from esni_language.parser import parse
import pytest
from test_commander_executor import objects, PLAN, SECTIONS, START

WAIT = 10.0  # [s]


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


class Harness:
    """A commander on a fake robot, recording every status and plan in one list."""

    def __init__(self, kb, queue_size=10):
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
                                   self._status, self._plan, queue_size)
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
