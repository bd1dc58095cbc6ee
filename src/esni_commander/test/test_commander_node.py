"""The commander node in-process, without the other nodes: topics, action and services."""

import time

from action_msgs.msg import GoalStatus
from esni_commander.commander_node import CommanderNode
from esni_commander.confirmation import DEFAULT_MIN_PARSE_CONFIDENCE as MIN_PARSE
from esni_core.codes import FINAL_STATES
from esni_interfaces.action import ExecuteTask, Navigate
from esni_interfaces.msg import SectionMap, TaskPlan, TaskStatus
from esni_interfaces.srv import ParseCommand
from esni_ros.actions import ActionClient
from esni_ros.conversions import labels_to_section_map, map_info
from esni_ros.qos import EVENTS, LATCHED
from esni_ros.task_client import TaskClient, TaskOutcome
from esni_ros.testing import ClientNode, wait_for
import numpy as np
import pytest
import rclpy
from rclpy.action import ActionServer
from rclpy.parameter import Parameter
from std_msgs.msg import String

TIMEOUT = 20.0  # [s]


class Client(ClientNode):
    """
    A test node that sends commands (``TaskClient``) and records plans and replies.

    The commander under test spins with it, on its four threads.
    """

    def __init__(self, **node_kwargs):
        super().__init__('commander_test_client', num_threads=4, **node_kwargs)
        self.plans, self.replies = [], []
        self.tasks = TaskClient(self.node)
        self.node.create_subscription(TaskPlan, 'esni/task_plan', self.plans.append, EVENTS)
        self.node.create_subscription(String, 'esni/reply',
                                      lambda m: self.replies.append(m.data), EVENTS)
        self.execute = ActionClient(self.node, ExecuteTask, 'esni/execute')
        self.parse = self.node.create_client(ParseCommand, 'esni/parse_command')

    @property
    def statuses(self) -> list[TaskStatus]:
        """Return every status heard, in arrival order (the action's tasks' too)."""
        return self.tasks.statuses

    def say(self, text) -> TaskOutcome:
        return self.tasks.send(text)

    def wait_final(self, outcome, timeout=TIMEOUT) -> TaskStatus:
        if not self.tasks.wait(outcome, timeout):
            raise TimeoutError(f'a final status of {outcome.command!r} not reached within '
                               f'{timeout:.0f} s')
        return outcome.final


@pytest.fixture(scope='module')
def graph():
    overrides = [Parameter('timeouts.server', value=0.5),
                 Parameter('default_user_place', value='bedroom'),
                 Parameter('queue_size', value=2)]
    client = Client()
    try:
        commander = client.add_node(CommanderNode(context=client.context,
                                                  parameter_overrides=overrides))
        client.spin_in_background()
        wait_for(lambda: client.tasks.commander_count() > 0, TIMEOUT,
                 lambda: time.sleep(0.05), 'the commander subscribing esni/command')
        yield commander, client
    finally:
        client.close()


def test_a_refusal_and_a_statement_over_topics(graph):
    commander, client = graph
    outcomes = [client.say('bring me the bed'), client.say('I am in the studio')]
    refused, statement = [client.wait_final(outcome) for outcome in outcomes]
    assert [outcome.task_id for outcome in outcomes] == [1, 2]
    assert refused.state == TaskStatus.REFUSED and refused.command == 'bring me the bed'
    assert refused.message.startswith("Sorry, I can't do that: the bed can't be moved")
    assert statement.state == TaskStatus.SUCCEEDED
    assert statement.message == 'OK, you are in the studio.'
    wait_for(lambda: len(client.replies) >= 2, TIMEOUT, lambda: time.sleep(0.05), 'replies')
    assert client.replies[:2] == [refused.message, statement.message]
    assert commander.task_executor.user_place == 'studio'


def test_without_a_navigator_the_step_fails_naming_it(graph):
    commander, client = graph
    outcome = client.say('come to the bedroom')
    final = client.wait_final(outcome)
    assert outcome.task_id == 3
    assert final.state == TaskStatus.FAILED
    assert final.message == ('I could not go to the bedroom (navigate(bedroom)): the '
                             'navigator is not available (waited 0.5 s).')
    states = [s.state for s in client.statuses if s.task_id == 3]
    assert states == [TaskStatus.ACCEPTED, TaskStatus.STARTED, TaskStatus.RUNNING,
                      TaskStatus.FAILED]
    running = [s for s in client.statuses if s.task_id == 3 and s.state == TaskStatus.RUNNING]
    assert running[0].current_step == 'navigate(bedroom)' and running[0].step_count == 1
    wait_for(lambda: client.plans, TIMEOUT, lambda: time.sleep(0.05), 'a plan')
    assert client.plans[-1].query == 'Navigate' and list(client.plans[-1].args) == ['bedroom']


def test_the_execute_action(graph):
    commander, client = graph
    assert client.execute.wait_for_server(timeout_sec=TIMEOUT)
    feedback = []
    sent = client.execute.send_goal_async(ExecuteTask.Goal(command='go to the kitchen'),
                                          feedback_callback=lambda m: feedback.append(m))
    wait_for(sent.done, TIMEOUT, lambda: time.sleep(0.05), 'goal acceptance')
    handle = sent.result()
    assert handle.accepted
    result_future = handle.get_result_async()
    wait_for(result_future.done, TIMEOUT, lambda: time.sleep(0.05), 'the result')
    response = result_future.result()
    assert response.status == GoalStatus.STATUS_ABORTED
    result = response.result
    assert not result.success and result.error_code == ExecuteTask.Result.STEP_FAILED
    assert 'navigate(kitchen)' in result.message and result.error_msg == result.message
    assert result.plan.query == 'Navigate'
    assert [f.feedback.current_step for f in feedback] == ['navigate(kitchen)']
    # the same command also shows on the status topic, with its own task id
    assert any(s.command == 'go to the kitchen' and s.state == TaskStatus.FAILED
               for s in client.statuses)


def test_the_execute_action_refuses_with_a_code(graph):
    commander, client = graph
    sent = client.execute.send_goal_async(ExecuteTask.Goal(command='bring me the bed'))
    wait_for(sent.done, TIMEOUT, lambda: time.sleep(0.05), 'goal acceptance')
    result_future = sent.result().get_result_async()
    wait_for(result_future.done, TIMEOUT, lambda: time.sleep(0.05), 'the result')
    result = result_future.result().result
    assert not result.success and result.error_code == ExecuteTask.Result.NOT_UNDERSTOOD
    assert "can't be moved" in result.message


def test_parse_command_is_served(graph):
    commander, client = graph
    assert client.parse.wait_for_service(timeout_sec=TIMEOUT)
    future = client.parse.call_async(ParseCommand.Request(text='I want a banana. I am at '
                                                          'bedroom'))
    wait_for(future.done, TIMEOUT, lambda: time.sleep(0.05), 'the parse answer')
    response = future.result()
    assert response.success
    texts = [step.text for step in response.plan.steps]
    assert texts[:3] == ['find(banana)', 'navigate(banana)', 'pickup(banana)']
    # parsing alone executes nothing and remembers nothing
    assert commander.task_executor.user_place == 'studio'


def test_ids_increase_across_topic_and_action(graph):
    commander, client = graph
    client.say('cancel')
    wait_for(lambda: any(s.command == 'cancel' for s in client.statuses), TIMEOUT,
             lambda: time.sleep(0.05), 'the cancel status')
    ids = [s.task_id for s in client.statuses if s.state in FINAL_STATES]
    assert ids == sorted(ids) and len(set(ids)) == len(ids)
    cancel = [s for s in client.statuses if s.command == 'cancel'][0]
    assert cancel.state == TaskStatus.SUCCEEDED
    assert cancel.message == 'There is nothing to stop: I am not doing anything.'


def test_a_bad_default_user_place_stops_the_node():
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        with pytest.raises(ValueError, match='default_user_place'):
            CommanderNode(context=context,
                          parameter_overrides=[Parameter('default_user_place', value='attic')])
    finally:
        rclpy.shutdown(context=context)


def send_goal(client, command):
    sent = client.execute.send_goal_async(ExecuteTask.Goal(command=command))
    wait_for(sent.done, TIMEOUT, lambda: time.sleep(0.02), 'goal acceptance')
    return sent.result()


def result_of(handle):
    future = handle.get_result_async()
    wait_for(future.done, TIMEOUT, lambda: time.sleep(0.02), 'the result')
    return future.result()


def test_canceling_goals_running_and_waiting(graph):
    commander, client = graph
    # no navigator: the running goal waits timeouts.server for it, long enough to cancel
    commander.set_parameters([Parameter('timeouts.server', value=3.0)])
    try:
        running = send_goal(client, 'go to the kitchen')
        waiting = send_goal(client, 'go to the bathroom')
        wait_for(lambda: commander.commander.waiting == 1, TIMEOUT, lambda: time.sleep(0.02),
                 'the second goal waiting')
        cancel = waiting.cancel_goal_async()
        wait_for(cancel.done, TIMEOUT, lambda: time.sleep(0.02), 'the cancel answer')
        assert len(cancel.result().goals_canceling) == 1
        response = result_of(waiting)
        assert response.status == GoalStatus.STATUS_CANCELED
        assert response.result.error_code == ExecuteTask.Result.CANCELED
        assert response.result.message == 'Canceled before it started.'
        start = time.monotonic()
        running.cancel_goal_async()
        response = result_of(running)
        assert time.monotonic() - start < 2.0  # not the 3 s server wait
        assert response.status == GoalStatus.STATUS_CANCELED
        assert response.result.error_code == ExecuteTask.Result.CANCELED
        assert response.result.message == 'I stopped where I am.'
    finally:
        commander.set_parameters([Parameter('timeouts.server', value=0.5)])


def test_a_full_queue_refuses_over_the_action(graph):
    commander, client = graph
    commander.set_parameters([Parameter('timeouts.server', value=2.0)])
    try:
        handles = [send_goal(client, text) for text in
                   ('go to the kitchen', 'go to the bathroom', 'go to the studio',
                    'go to the balcony')]
        refused = result_of(handles[3])
        assert refused.status == GoalStatus.STATUS_ABORTED
        assert refused.result.error_code == ExecuteTask.Result.QUEUE_FULL
        assert 'queue is full (2 commands' in refused.result.message
        for handle in handles[:3]:
            handle.cancel_goal_async()
        for handle in handles[:3]:
            assert result_of(handle).status == GoalStatus.STATUS_CANCELED
    finally:
        commander.set_parameters([Parameter('timeouts.server', value=0.5)])


def test_live_parameters_are_checked(graph):
    commander, client = graph
    results = commander.set_parameters([Parameter('default_user_place', value='garage')])
    assert not results[0].successful and 'garage' in results[0].reason
    results = commander.set_parameters([Parameter('planner', value='dijkstra')])
    assert not results[0].successful
    assert commander.set_parameters([Parameter('planner', value='astar')])[0].successful
    assert commander.robot.settings.planner == 'astar'
    # An integer below a float range (issue 14: was stored as the int 0).
    timeout = commander.robot.settings.server_timeout
    results = commander.set_parameters([Parameter('timeouts.server', value=0)])
    assert not results[0].successful and 'timeouts.server' in results[0].reason
    assert commander.robot.settings.server_timeout == timeout
    assert commander.set_parameters([Parameter('hands_wait', value=2)])[0].successful
    assert commander.task_executor.config.hands_wait == 2.0
    assert isinstance(commander.task_executor.config.hands_wait, float)
    commander.set_parameters([Parameter('hands_wait', value=1.0)])


def test_a_room_in_doubt_is_refused_over_dds(graph):
    # Last in the module: the section map it latches stays for the commander.
    commander, client = graph
    labels = np.array([[0, 0, 1, 1, 1]], dtype=np.int16)
    sections = client.node.create_publisher(SectionMap, 'esni/sections', LATCHED)
    sections.publish(labels_to_section_map(labels, ['kitchen', 'studio'],
                                           map_info(labels.shape, 0.25), 'joint',
                                           confidence=[0.9, 0.3]))
    wait_for(lambda: commander.robot.rooms() is not None, TIMEOUT, lambda: time.sleep(0.05),
             'the section map at the commander')
    response = result_of(send_goal(client, 'go to the studio'))
    assert response.status == GoalStatus.STATUS_ABORTED
    assert response.result.error_code == ExecuteTask.Result.UNSURE_ROOM
    assert response.result.message == (
        'I am not sure which room is the studio; I think it is the largest room next to the '
        'kitchen, but I am only 30 % sure, so I will not go there on a guess.')
    outcome = client.say('go to the living room')
    final = client.wait_final(outcome)
    assert final.state == TaskStatus.REFUSED and final.robot_steps == 0
    assert final.message == ("I don't know a living room here, and nothing I have seen looks "
                             'like one. I know the kitchen and the studio.')
    wait_for(lambda: final.message in client.replies, TIMEOUT, lambda: time.sleep(0.05),
             'the reply')
    # min_confidence is a live parameter in [0, 1].
    assert not commander.set_parameters([Parameter('min_confidence', value=1.5)])[0].successful
    assert commander.set_parameters([Parameter('min_confidence', value=0.2)])[0].successful
    assert commander.task_executor.config.min_confidence == 0.2


# --- asking instead of guessing, over DDS -------------------------------------------------
# A second commander in its own namespace (its topics are relative), so that the module's
# first one hears none of this; with a stand-in navigator that reaches every target.

QUESTION = 'Did you say: go to the bedroom? Please say yes or no.'


@pytest.fixture(scope='module')
def dialogue():
    overrides = [Parameter('timeouts.server', value=2.0), Parameter('confirm.timeout', value=20.0)]
    client = Client(namespace='dialogue')
    try:
        commander = client.add_node(CommanderNode(context=client.context, namespace='dialogue',
                                                  parameter_overrides=overrides))
        goals = []

        def arrive(handle):
            goals.append(handle.request.target_name)
            handle.succeed()
            return Navigate.Result(success=True)

        client.navigator = ActionServer(client.node, Navigate, 'esni/navigate', arrive)
        client.navigate_goals = goals
        client.spin_in_background()
        wait_for(lambda: client.tasks.commander_count() > 0 and client.tasks.heard_count() > 0,
                 TIMEOUT, lambda: time.sleep(0.05), 'the commander subscribing esni/command '
                 'and esni/heard')
        yield commander, client
    finally:
        client.close()


def asked(client, text='go to the bedroom', confidence=0.2):
    """Say ``text`` as heard unsure; wait for its ASKING status and the question's reply."""
    outcome = client.tasks.hear(text, confidence)
    wait_for(lambda: outcome.question, TIMEOUT, lambda: time.sleep(0.02), 'the question')
    wait_for(lambda: outcome.question in client.replies, TIMEOUT, lambda: time.sleep(0.02),
             'the question on esni/reply')
    return outcome


def test_an_unsure_utterance_is_asked_and_a_yes_runs_it(dialogue):
    commander, client = dialogue
    outcome = asked(client)
    assert outcome.question == QUESTION and outcome.final is None
    assert [s.state for s in outcome.statuses] == [TaskStatus.ASKING]
    assert outcome.statuses[0].command == 'go to the bedroom'
    assert client.navigate_goals == []  # nothing moves on a guess
    yes = client.say('yes')
    assert client.wait_final(yes).state == TaskStatus.SUCCEEDED and yes.reply == 'OK.'
    final = client.wait_final(outcome)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert [s.state for s in outcome.statuses][:3] == [TaskStatus.ASKING, TaskStatus.ACCEPTED,
                                                       TaskStatus.STARTED]
    assert client.navigate_goals == ['bedroom']
    assert yes.task_id == outcome.task_id + 1


def test_a_sure_utterance_is_not_asked(dialogue):
    commander, client = dialogue
    outcome = client.tasks.hear('go to the kitchen', 0.9)
    final = client.wait_final(outcome)
    assert final.state == TaskStatus.SUCCEEDED
    assert TaskStatus.ASKING not in [s.state for s in outcome.statuses]


def test_a_no_cancels_the_asked_command(dialogue):
    commander, client = dialogue
    goals = len(client.navigate_goals)
    outcome = asked(client)
    no = client.say('no')
    assert client.wait_final(no).state == TaskStatus.SUCCEEDED
    final = client.wait_final(outcome)
    assert final.state == TaskStatus.CANCELED and final.message == 'OK, I will not do that.'
    wait_for(lambda: final.message in client.replies, TIMEOUT, lambda: time.sleep(0.02),
             'the reply')
    assert len(client.navigate_goals) == goals


def test_an_asked_goal_waits_for_the_answer(dialogue):
    commander, client = dialogue
    commander.set_parameters([Parameter('confirm.min_parse_confidence', value=1.0)])
    try:
        handle = send_goal(client, 'go to the studio')  # typed, but every parse is unsure now
        assert handle.accepted
        wait_for(lambda: any(s.command == 'go to the studio' and s.state == TaskStatus.ASKING
                             for s in client.statuses), TIMEOUT, lambda: time.sleep(0.02),
                 'the question of the goal')
        result = handle.get_result_async()
        assert not result.done()
        client.say('yes')
        wait_for(result.done, TIMEOUT, lambda: time.sleep(0.02), 'the result')
        assert result.result().status == GoalStatus.STATUS_SUCCEEDED
        assert result.result().result.success and result.result().result.plan.query == \
            'Navigate'
    finally:
        commander.set_parameters([Parameter('confirm.min_parse_confidence', value=MIN_PARSE)])


def test_an_unanswered_question_is_refused_after_the_timeout(dialogue):
    commander, client = dialogue
    assert not commander.set_parameters([Parameter('confirm.timeout', value=0.0)])[0].successful
    assert not commander.set_parameters(
        [Parameter('confirm.min_speech_confidence', value=1.5)])[0].successful
    assert commander.set_parameters([Parameter('confirm.timeout', value=0.5)])[0].successful
    try:
        goals = len(client.navigate_goals)
        outcome = asked(client)
        final = client.wait_final(outcome)
        assert final.state == TaskStatus.REFUSED
        assert final.message == 'I did not hear an answer to my question, so I did nothing.'
        assert len(client.navigate_goals) == goals
        sent = send_goal(client, 'go to the kitchen')
        commander.set_parameters([Parameter('confirm.min_parse_confidence', value=1.0)])
        result_of(sent)  # sent before: not asked
        unanswered = send_goal(client, 'go to the bathroom')
        response = result_of(unanswered)
        assert response.status == GoalStatus.STATUS_ABORTED
        assert response.result.error_code == ExecuteTask.Result.NOT_CONFIRMED
    finally:
        commander.set_parameters([Parameter('confirm.timeout', value=20.0),
                                  Parameter('confirm.min_parse_confidence', value=MIN_PARSE)])


def test_confirmation_can_be_turned_off(dialogue):
    commander, client = dialogue
    commander.set_parameters([Parameter('confirm.enabled', value=False)])
    try:
        outcome = client.tasks.hear('go to the balcony', 0.1)
        assert client.wait_final(outcome).state == TaskStatus.SUCCEEDED
        assert TaskStatus.ASKING not in [s.state for s in outcome.statuses]
    finally:
        commander.set_parameters([Parameter('confirm.enabled', value=True)])
