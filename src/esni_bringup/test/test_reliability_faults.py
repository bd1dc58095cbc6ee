"""
Faults in the whole graph, on the paper home: nodes killed mid-task, late and missing peers.

One graph for the module, started by the real ``esni_bringup.supervisor.Supervisor`` (each
node its own process, ``python -m``, config/graph.yaml), driven through public topics,
actions and services only. The tests run in file order and each leaves the graph whole:

1. the commander starts alone: commands fail naming the peer that never came and the wait;
2. the peers start later: a full exploration (``max_steps`` 2**32-1 ends when the home is
   explored), then a command works;
3. each node is killed with SIGKILL in the middle of a task and restarted: the task's final
   status says which part failed (or it still succeeds when the part was not needed), the
   object the robot held is accounted for in the sim's ground truth (held on the robot's
   cell or on the floor, never lost), the supervisor reports the death, and the next command
   works, also when what the robot holds changed behind the commander's back (a commander
   restart while carrying: the new one puts the object down before its next pickup; a sim
   restart: the hands are empty again, and the commander believes the gripper's report);
4. a task canceled mid-move, and a Navigate goal racing the commander's (preemption).

Timeouts are short on purpose (``timeouts.server`` 2 s); the navigator waits ``step_delay``
after each move so that tasks last long enough to be hit mid-move.
"""

import time

from action_msgs.msg import GoalStatus
from esni_bringup import reliability
from esni_interfaces.action import ExecuteTask, Navigate
from esni_interfaces.msg import TaskStatus
import pytest
from rclpy.action import ActionClient


SERVER_TIMEOUT = 2.0   # the commander's timeouts.server [s]
STEP_DELAY = 0.08      # the navigator's pause after each move [s]
COMMAND = 90.0         # longest wait for one command's final status [s]
PEERS = ('sim', 'explorer', 'segmentation', 'navigator')


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    graph = reliability.ReliabilityGraph('paper', overrides={
        'commander': {'timeouts.server': SERVER_TIMEOUT, 'timeouts.service': 3.0,
                      'timeouts.navigate': 60.0, 'timeouts.explore': 120.0},
        'navigator': {'step_delay': STEP_DELAY}},
        log_dir=tmp_path_factory.mktemp('logs'))
    print(f'node logs in {graph.log_dir}')
    user = None
    try:
        graph.start('commander')
        user = reliability.User('fault_user')
        user.ping_commander()
        yield graph, user
    finally:
        if user is not None:
            user.close()
        codes = graph.stop()
        print(f'exit codes: {codes}')


def running(user, outcome, step: str, timeout: float = COMMAND) -> None:
    """Wait until the task is RUNNING ``step``."""
    try:
        reliability.wait(lambda: any(s.state == TaskStatus.RUNNING and s.current_step == step
                                     for s in outcome.statuses), timeout,
                         f'{outcome.command!r} at {step}')
    except TimeoutError as error:
        seen = [(s.state, s.current_step, s.message) for s in outcome.statuses]
        raise AssertionError(f'{error}; statuses {seen}') from None


def accounted(truth: dict, name: str) -> str:
    """Return where the object called ``name`` is: 'held' or 'floor'; fail if lost."""
    found = [(i, cell) for i, (n, cell, _) in truth['objects'].items() if n == name]
    assert len(found) == 1, f'{name} lost: {truth["objects"]}'
    object_id, cell = found[0]
    if truth['held'] == object_id:
        assert cell == truth['robot'], 'a held object lies on the robot cell'
        return 'held'
    return 'floor'


def deaths(graph) -> list[str]:
    return graph.supervisor.check()


def test_1_a_peer_that_never_comes_fails_the_step_naming_it(graph):
    graph, user = graph
    final = user.run('come to the kitchen', COMMAND)
    assert final.state == TaskStatus.FAILED, final.message
    assert final.message == ('I could not go to the kitchen (navigate(kitchen)): the navigator '
                             f'is not available (waited {SERVER_TIMEOUT:g} s).')
    final = user.run('where is my computer', COMMAND)
    assert final.state == TaskStatus.FAILED
    assert 'the explorer is not available' in final.message, final.message
    final = user.run('bring me the bed', COMMAND)
    assert final.state == TaskStatus.REFUSED  # refusing needs no peer


def test_2_peers_started_after_the_commander_then_a_command_works(graph):
    graph, user = graph
    graph.start(*PEERS)
    status, result = reliability.explore_fully(user)  # max_steps 2**32-1
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    assert result.complete and 0 < result.steps < 10_000, result
    reliability.wait_for_every_section(user)
    final = user.run('come to the kitchen', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_3_navigator_killed_after_the_pickup(graph):
    graph, user = graph
    outcome = user.say('bring the banana to the bedroom')
    running(user, outcome, 'navigate(bedroom)')
    time.sleep(0.3)  # mid-move
    graph.kill('navigator')
    final = user.wait_final(outcome, COMMAND)
    print(f'{outcome.command!r}: {final.message}')
    assert final.state == TaskStatus.FAILED
    assert 'navigate(bedroom)' in final.message, final.message
    assert f'the navigator stopped answering (gone for {SERVER_TIMEOUT:g} s)' in \
        final.message, final.message
    assert 'I put the banana down' in final.message, final.message
    truth = user.truth()
    assert accounted(truth, 'banana') == 'floor' and truth['held'] == 0
    assert any('navigator was killed by SIGKILL' in m for m in deaths(graph))
    graph.restart('navigator')
    final = user.run('bring the banana to the bedroom', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_4_segmentation_killed_mid_task_is_not_needed_and_comes_back(graph):
    graph, user = graph
    outcome = user.say('go to the balcony')
    running(user, outcome, 'navigate(balcony)')
    graph.kill('segmentation')
    final = user.wait_final(outcome, COMMAND)
    print(f'{outcome.command!r}: {final.message}')
    # The navigator keeps the latched section map it has: the task does not need the node.
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert any('segmentation was killed by SIGKILL' in m for m in deaths(graph))
    before = len(user.sections)
    graph.restart('segmentation')
    reliability.wait(lambda: len(user.sections) > before, 30.0, 'a new section map')
    final = user.run('go to the studio', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_5_commander_killed_while_holding(graph):
    graph, user = graph
    outcome = user.say('bring the apple to the bathroom')
    running(user, outcome, 'navigate(bathroom)')
    time.sleep(0.3)
    graph.kill('commander')
    assert any('commander was killed by SIGKILL' in m for m in deaths(graph))
    # Nobody can report this task any more but the supervisor (above); the robot still
    # holds the apple, on its cell: accounted for, not lost.
    assert outcome.final is None
    truth = user.truth()
    assert accounted(truth, 'apple') == 'held'
    # The orphaned navigate goal is not left running for ever.
    reliability.wait(lambda: not user.active_goals().get('navigate'), 60.0,
                     'the orphaned navigate goal to end')
    graph.restart('commander')
    user.new_commander()
    user.ping_commander()
    final = user.run('come to the kitchen', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_6_after_a_commander_restart_the_held_object_is_put_to_use(graph):
    graph, user = graph
    try:
        final = user.run('bring me the book', COMMAND)
        print(f'after the restart: {final.message}')
        assert final.state == TaskStatus.SUCCEEDED, final.message
        # The new commander learnt from the gripper's report that the robot held the apple.
        assert final.message.startswith('I put down the apple I was still holding'), \
            final.message
        truth = user.truth()
        assert accounted(truth, 'apple') == 'floor' and truth['held'] == 0
    finally:
        user.empty_hands()  # leave the graph as the next tests expect it


def test_7_sim_killed_while_the_robot_carries(graph):
    graph, user = graph
    user.empty_hands()
    outcome = user.say('bring the cup to the bedroom')
    running(user, outcome, 'navigate(bedroom)')
    time.sleep(0.3)
    graph.kill('sim')
    final = user.wait_final(outcome, COMMAND)
    print(f'{outcome.command!r}: {final.message}')
    assert final.state == TaskStatus.FAILED
    assert 'navigate(bedroom)' in final.message and 'SIM_UNAVAILABLE' in final.message, \
        final.message
    assert 'esni/sim/move' in final.message, final.message
    assert 'cup' in final.message.split('SIM_UNAVAILABLE')[1], 'says what became of the cup'
    assert any('sim was killed by SIGKILL' in m for m in deaths(graph))
    graph.restart('sim')  # a new world: the robot at the spawn, the objects at home
    truth = user.truth()
    assert truth['held'] == 0 and truth['step'] == 0
    assert accounted(truth, 'cup') == 'floor'
    # The explorer sees the new world's first observation and starts a new memory; a find
    # explores again.
    final = user.run('where is my computer', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_7b_after_a_sim_restart_the_commander_can_carry_again(graph):
    graph, user = graph
    try:
        # The commander still believed it held the cup (the drop failed while the sim was
        # gone). The new sim's gripper report says the hands are empty; if that report is
        # still on its way, the sim refuses to drop the cup ("not holding anything"). Either
        # way the commander believes the robot.
        final = user.run('bring me the computer', COMMAND)
        print(f'after the sim restart: {final.message}')
        assert final.state == TaskStatus.SUCCEEDED, final.message
        assert 'cup' not in final.message, final.message
    finally:
        user.empty_hands()


def test_8_explorer_killed_mid_exploration(graph):
    graph, user = graph
    outcome = user.say('where is my toothbrush')  # not seen yet in the new world
    reliability.wait(lambda: user.active_goals().get('explore'), COMMAND,
                     'the find to explore')
    time.sleep(0.5)
    known = user.known_mask()  # the killed explorer's last /map, published every 0.2 s
    assert known is not None, 'no /map heard'
    graph.kill('explorer')
    final = user.wait_final(outcome, COMMAND)
    print(f'{outcome.command!r}: {final.message}')
    assert final.state == TaskStatus.FAILED
    assert f'the explorer stopped answering (gone for {SERVER_TIMEOUT:g} s)' in \
        final.message, final.message
    assert any('explorer was killed by SIGKILL' in m for m in deaths(graph))
    maps = user.map_count
    graph.restart('explorer')
    # Its memory_file (in the graph's state directory) gives it back what it had explored.
    reliability.wait(lambda: 'restored the memory of this world' in
                     graph.output('explorer', lines=3000), 30.0, 'the restored memory')
    # With the views since the last save from the sim's latched history, nothing is lost: a
    # hole there can cut a section off on the known map (test 10 failed on one in CI).
    try:
        reliability.wait(lambda: user.map_count > maps and (known <= user.known_mask()).all(),
                         30.0, "a new explorer's map knowing every cell the killed one knew")
    except TimeoutError as error:
        lost = int((known & ~user.known_mask()).sum())
        raise AssertionError(f'{error}: {lost} cells lost') from None
    final = user.run('where is my toothbrush', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_9_a_task_canceled_mid_move_stops_and_puts_down(graph):
    graph, user = graph
    client = ActionClient(user.node, ExecuteTask, 'esni/execute')
    try:
        handle = user.send_goal(client, ExecuteTask.Goal(command='bring the toothbrush to '
                                                         'the balcony'))
        assert handle.accepted
        reliability.wait(lambda: user.truth()['held'] != 0, COMMAND, 'the pickup')
        time.sleep(0.5)  # on its way to the balcony
        cancel = handle.cancel_goal_async()
        reliability.wait(cancel.done, 10.0, 'the cancel response')
        status, result = user.result(handle, COMMAND)
        assert status == GoalStatus.STATUS_CANCELED, result.message
        assert result.error_code == ExecuteTask.Result.CANCELED
        assert 'put the toothbrush down' in result.message, result.message
        print(f'canceled: {result.message}')
        truth = user.truth()
        assert accounted(truth, 'toothbrush') == 'floor'
        time.sleep(0.5)
        assert user.truth()['robot'] == truth['robot'], 'the robot stopped'
    finally:
        client.destroy()


def test_10_a_navigate_goal_racing_the_commanders_preempts_it(graph):
    graph, user = graph
    outcome = user.say('go to the balcony')
    running(user, outcome, 'navigate(balcony)')
    time.sleep(0.3)
    goal = Navigate.Goal(target_type=Navigate.Goal.TARGET_SECTION, target_name='kitchen')
    status, result = user.navigate(goal, COMMAND)
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    final = user.wait_final(outcome, COMMAND)
    print(f'{outcome.command!r}: {final.message}')
    assert final.state == TaskStatus.FAILED
    assert 'navigate(balcony)' in final.message and 'PREEMPTED' in final.message, \
        final.message
    final = user.run('come to the kitchen', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    # A plain goal after the race works too.
    status, result = user.navigate(Navigate.Goal(target_type=Navigate.Goal.TARGET_SECTION,
                                                 target_name='balcony'), COMMAND)
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    assert all(graph.alive(name) for name in reliability.NODE_NAMES), graph.output()
