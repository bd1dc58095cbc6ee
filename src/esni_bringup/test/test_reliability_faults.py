"""
Faults in the whole graph, on the paper home: nodes killed mid-task, late and missing peers.

One graph for the module, started by the real ``esni_bringup.supervisor.Supervisor`` (each
node its own process, ``python -m``, config/graph.yaml), driven through public topics,
actions and services only. The graph is shared because starting five processes and
exploring the home costs about a minute; the state of the robot and its world is not.
**No test relies on another having run**: each takes the state it needs from a fixture
that establishes it, and costs nothing when the state already holds (as it does in file
order, so the module explores once, and again only after test 7's and 8's new worlds):

- ``commander_alone`` (tests 1, 2): a commander that has never heard a peer, and no peer
  running. Otherwise the peers are stopped cleanly (SIGINT: their endpoints leave the graph
  at once, where a SIGKILLed node's stay for their DDS lease and look available) and the
  commander is restarted, forgetting the map and objects it heard;
- ``explored_home`` (tests 3, 4, 5, 7, 9, 10): all five nodes running (any that is not is
  started), the home fully explored (an Explore goal to the end: at once when it is), a
  section map naming every true section, empty hands, no command running;
- ``apple_held_across_a_commander_restart`` (test 6): the robot holds the apple, and the
  running commander was started after the gripper took it (test 5 leaves this);
- ``sim_restarted_under_the_cup`` (test 7b): the sim was restarted while the robot
  carried the cup for a task, and nothing has been said to the commander since, so its own
  record still says it holds the cup (test 7 leaves this);
- ``unseen_world`` (test 8): a new world of the paper home (``esni/sim/reset``), which the
  explorer knows only from the spawn (the toothbrush, in the bathroom, is out of sight), and
  whose memory the explorer has saved to its ``memory_file``: a restarted explorer then
  restores this world, not the one before the reset.

The tests:

1. the commander starts alone: commands fail naming the peer that never came and the wait;
2. the peers start later: a full exploration (``max_steps`` 2**32-1 ends when the home is
   explored), then a command works;
3. each node is killed with SIGKILL in the middle of a task and restarted: the task's final
   status says which part failed (or it still succeeds when the part was not needed), the
   object the robot held is accounted for in the sim's ground truth (held on the robot's
   cell or on the floor, never lost), the supervisor reports the death, and the next command
   works, also when what the robot holds changed behind the commander's back (a commander
   restart while carrying: the new one puts the object down before its next pickup, test 6;
   a sim restart: the hands are empty again, and the commander believes the gripper's
   report, test 7b);
4. a task canceled mid-move, and a Navigate goal racing the commander's (preemption).

"Mid-move" is an event, never a sleep: the task's status says RUNNING the step, then the
robot's position on /esni/pose changes (``mid_move``). Timeouts are short on purpose
(``timeouts.server`` 2 s); the navigator waits ``step_delay`` after each move so that tasks
last long enough to be hit mid-move. The graph's DDS lease is 4 s (``LEASE``; Fast DDS's
default is 20 s): how long a SIGKILLed node's servers still look available to its peers.
"""

from dataclasses import dataclass
from typing import Optional

from action_msgs.msg import GoalStatus
from esni_bringup import reliability
from esni_bringup.supervisor import STATE_FILES
from esni_explorer.memory_file import saved_world_began
from esni_interfaces.action import ExecuteTask, Navigate
from esni_interfaces.msg import TaskStatus
from esni_interfaces.srv import Reset
from esni_ros.actions import ActionClient
import pytest


SERVER_TIMEOUT = 2.0   # the commander's timeouts.server [s]
# The commander's timeouts.service [s]: no test here waits for it to expire, and under load a
# goal's acceptance once took over 3 s (test 10 then failed on the acceptance, not the race).
SERVICE_TIMEOUT = 10.0
STEP_DELAY = 0.08      # the navigator's pause after each move [s]
# The graph's DDS lease [s] (Fast DDS's default: 20 s): a SIGKILLed node's servers look
# available to its peers until it runs out, and only then does a peer's wait of
# SERVER_TIMEOUT begin ("gone for 2 s"). The deaths are seen the same way, just sooner.
LEASE = 4.0
COMMAND = 90.0         # longest wait for one command's final status [s]
PEERS = ('sim', 'explorer', 'segmentation', 'navigator')
MEMORY_CLEARED = 'the sim was reset: memory cleared'  # the explorer's log line


@dataclass
class Rig:
    """The module's graph and user, and what the last sim restart under the cup left."""

    graph: reliability.ReliabilityGraph
    user: reliability.User
    # len(user.statuses) right after a sim restart under the cup: while it is still the
    # count, no command has been said since and the commander still believes it holds it.
    cup_left_behind: Optional[int] = None


@pytest.fixture(scope='module')
def rig(tmp_path_factory):
    graph = reliability.ReliabilityGraph('paper', overrides={
        'commander': {'timeouts.server': SERVER_TIMEOUT, 'timeouts.service': SERVICE_TIMEOUT,
                      'timeouts.navigate': 60.0, 'timeouts.explore': 120.0},
        'navigator': {'step_delay': STEP_DELAY}},
        log_dir=tmp_path_factory.mktemp('logs'), lease=LEASE)
    print(f'node logs in {graph.log_dir}')
    user = None
    try:
        graph.start('commander')
        user = reliability.User('fault_user')
        user.ping_commander()
        yield Rig(graph, user)
    finally:
        if user is not None:
            user.close()
        codes = graph.stop()
        print(f'exit codes: {codes}')


# --- establishing states -------------------------------------------------------------------

def ensure_running(rig: Rig) -> None:
    """Start every node that does not run; make sure a new commander hears the user."""
    dead = [name for name in reliability.NODE_NAMES if not rig.graph.alive(name)]
    if dead:
        rig.graph.start(*dead)
    if 'commander' in dead:
        rig.user.new_commander()
        rig.user.ping_commander()


def settle_commands(user) -> None:
    """Wait until every command said so far has ended; forget any that never will."""
    try:
        reliability.wait(lambda: all(o.final is not None for o in user.tasks.outcomes),
                         COMMAND, 'the commands still running to end')
    finally:
        user.new_commander()  # forgets only the outcomes without a final status


def establish_explored_home(rig: Rig) -> None:
    """See ``explored_home``."""
    user = rig.user
    ensure_running(rig)
    settle_commands(user)
    status, result = reliability.explore_fully(user)  # at once when the home is explored
    assert status == GoalStatus.STATUS_SUCCEEDED and result.complete, result
    reliability.wait_for_every_section(user)
    user.empty_hands()


def explorer_resets(graph) -> int:
    """Return how many times the explorers of this module logged a new memory."""
    return graph.output('explorer', lines=3000).count(MEMORY_CLEARED)


def memory_marks(rig: Rig) -> tuple[int, int]:
    """Return what a new memory of the explorer changes: (resets it logged, /map heard)."""
    return explorer_resets(rig.graph), rig.user.map_count


def wait_for_a_new_memory(rig: Rig, marks: tuple[int, int]) -> None:
    """
    Wait until the explorer has cleared its memory since ``marks`` and published it.

    Take ``marks`` while the explorer is idle and before the sim's new world (a reset or a
    restart): the first /map after them is the new memory's, and the commander's and the
    navigator's object memory is then empty too (published with it).
    """
    resets, maps = marks
    reliability.wait(lambda: explorer_resets(rig.graph) > resets, 30.0,
                     "the explorer's new memory")
    reliability.wait(lambda: rig.user.map_count > maps, 30.0, 'the new memory on /map')


@pytest.fixture
def commander_alone(rig):
    """Return the rig with a commander that has never heard a peer, and no peer running."""
    heard = [name for name in PEERS if name in rig.graph.supervisor.nodes]
    for name in heard:
        rig.graph.stop_node(name)
    if heard or not rig.graph.alive('commander'):
        rig.graph.restart('commander')
        rig.user.new_commander()
        rig.user.ping_commander()
    return rig


@pytest.fixture
def explored_home(rig):
    """Return the rig with every node up, the home explored and segmented, empty hands."""
    establish_explored_home(rig)
    return rig


@pytest.fixture
def apple_held_across_a_commander_restart(rig):
    """Return the rig with the apple in the robot's hands since before the commander began."""
    graph, user = rig.graph, rig.user
    ensure_running(rig)  # a commander started now also began after the pickup
    settle_commands(user)
    truth = user.truth()
    apple = [i for i, (name, _, _) in truth['objects'].items() if name == 'apple']
    if not (truth['held'] in apple and user.held_id == truth['held'] and
            user.held_since is not None and user.held_since < graph.started('commander')):
        establish_explored_home(rig)
        kill_the_commander_while_carrying(rig)
        restart_the_commander(rig)
    return rig


@pytest.fixture
def sim_restarted_under_the_cup(rig):
    """Return the rig just after a sim restart that took the cup out of the robot's hands."""
    unchanged = rig.cup_left_behind == len(rig.user.statuses) and \
        all(rig.graph.alive(name) for name in reliability.NODE_NAMES)
    if not unchanged:
        establish_explored_home(rig)
        final, _ = kill_the_sim_under_the_cup(rig)
        assert final.state == TaskStatus.FAILED, final.message
    return rig


@pytest.fixture
def unseen_world(rig):
    """Return the rig in a new world of the paper home that the explorer saw only at the spawn."""
    ensure_running(rig)
    settle_commands(rig.user)
    memory_file = rig.graph.supervisor.state_dir / STATE_FILES['explorer'][1]
    saved = saved_world_began(memory_file)
    marks = memory_marks(rig)
    reply = rig.user.call('reset', Reset.Request(home='', seed=-1))  # same home and objects
    assert reply.success, reply.message
    wait_for_a_new_memory(rig, marks)
    # Saved by the explorer's timer (memory_save_period) while it is idle. Until then the
    # file holds the world before the reset, and a killed explorer would come back with that.
    reliability.wait(lambda: saved_world_began(memory_file) > saved, 30.0,
                     "the explorer's memory file of the new world")
    return rig


# --- scenarios and helpers -----------------------------------------------------------------

def running(user, outcome, step: str, timeout: float = COMMAND) -> None:
    """Wait until the task is RUNNING ``step``."""
    try:
        reliability.wait(lambda: any(s.state == TaskStatus.RUNNING and s.current_step == step
                                     for s in outcome.statuses), timeout,
                         f'{outcome.command!r} at {step}')
    except TimeoutError as error:
        seen = [(s.state, s.current_step, s.message) for s in outcome.statuses]
        raise AssertionError(f'{error}; statuses {seen}') from None


def mid_move(user, outcome, step: str) -> None:
    """Wait until the task runs ``step`` and the robot has moved since: it is on its way."""
    running(user, outcome, step)
    if not user.wait_moved(user.moves, COMMAND, unless=lambda: outcome.final is not None):
        raise AssertionError(f'{outcome.command!r} ended before a move in {step}: '
                             f'{outcome.final.message}')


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


def kill_the_commander_while_carrying(rig: Rig):
    """SIGKILL the commander while the robot carries the apple; return the task's outcome."""
    outcome = rig.user.say('bring the apple to the bathroom')
    mid_move(rig.user, outcome, 'navigate(bathroom)')
    rig.graph.kill('commander')
    return outcome


def restart_the_commander(rig: Rig) -> None:
    """Wait for the killed commander's navigate goal to end; start a commander that hears us."""
    # The orphaned navigate goal is not left running for ever.
    reliability.wait(lambda: not rig.user.active_goals().get('navigate'), 60.0,
                     'the orphaned navigate goal to end')
    rig.graph.restart('commander')
    rig.user.new_commander()
    rig.user.ping_commander()


def kill_the_sim_under_the_cup(rig: Rig):
    """
    SIGKILL the sim while the robot carries the cup, then start it again.

    Waits for the task's end, and after the restart for the explorer's new memory of the new
    world. :returns: the task's final status and the deaths the supervisor reported.
    """
    graph, user = rig.graph, rig.user
    outcome = user.say('bring the cup to the bedroom')
    mid_move(user, outcome, 'navigate(bedroom)')
    graph.kill('sim')
    final = user.wait_final(outcome, COMMAND)
    died = deaths(graph)
    marks = memory_marks(rig)
    graph.restart('sim')  # a new world: the robot at the spawn, the objects at home
    wait_for_a_new_memory(rig, marks)
    rig.cup_left_behind = len(user.statuses)
    return final, died


# --- the tests -----------------------------------------------------------------------------

def test_1_a_peer_that_never_comes_fails_the_step_naming_it(commander_alone):
    user = commander_alone.user
    final = user.run('come to the kitchen', COMMAND)
    assert final.state == TaskStatus.FAILED, final.message
    assert final.message == ('I could not go to the kitchen (navigate(kitchen)): the navigator '
                             f'is not available (waited {SERVER_TIMEOUT:g} s).')
    final = user.run('where is my computer', COMMAND)
    assert final.state == TaskStatus.FAILED
    assert 'the explorer is not available' in final.message, final.message
    final = user.run('bring me the bed', COMMAND)
    assert final.state == TaskStatus.REFUSED  # refusing needs no peer


def test_2_peers_started_after_the_commander_then_a_command_works(commander_alone):
    graph, user = commander_alone.graph, commander_alone.user
    graph.start(*PEERS)
    status, result = reliability.explore_fully(user)  # max_steps 2**32-1
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    assert result.complete and 0 < result.steps < 10_000, result
    reliability.wait_for_every_section(user)
    final = user.run('come to the kitchen', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_3_navigator_killed_after_the_pickup(explored_home):
    graph, user = explored_home.graph, explored_home.user
    outcome = user.say('bring the banana to the bedroom')
    mid_move(user, outcome, 'navigate(bedroom)')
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


def test_4_segmentation_killed_mid_task_is_not_needed_and_comes_back(explored_home):
    graph, user = explored_home.graph, explored_home.user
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


def test_5_commander_killed_while_holding(explored_home):
    graph, user = explored_home.graph, explored_home.user
    outcome = kill_the_commander_while_carrying(explored_home)
    assert any('commander was killed by SIGKILL' in m for m in deaths(graph))
    # Nobody can report this task any more but the supervisor (above); the robot still
    # holds the apple, on its cell: accounted for, not lost.
    assert outcome.final is None
    truth = user.truth()
    assert accounted(truth, 'apple') == 'held'
    restart_the_commander(explored_home)  # once the orphaned navigate goal has ended
    final = user.run('come to the kitchen', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_6_after_a_commander_restart_the_held_object_is_put_to_use(
        apple_held_across_a_commander_restart):
    user = apple_held_across_a_commander_restart.user
    final = user.run('bring me the book', COMMAND)
    print(f'after the restart: {final.message}')
    assert final.state == TaskStatus.SUCCEEDED, final.message
    # The new commander learnt from the gripper's report that the robot held the apple.
    assert final.message.startswith('I put down the apple I was still holding'), \
        final.message
    truth = user.truth()
    assert accounted(truth, 'apple') == 'floor' and truth['held'] == 0


def test_7_sim_killed_while_the_robot_carries(explored_home):
    user = explored_home.user
    final, died = kill_the_sim_under_the_cup(explored_home)
    print(f"'bring the cup to the bedroom': {final.message}")
    assert final.state == TaskStatus.FAILED
    assert 'navigate(bedroom)' in final.message and 'SIM_UNAVAILABLE' in final.message, \
        final.message
    assert 'esni/sim/move' in final.message, final.message
    assert 'cup' in final.message.split('SIM_UNAVAILABLE')[1], 'says what became of the cup'
    assert any('sim was killed by SIGKILL' in m for m in died)
    truth = user.truth()
    assert truth['held'] == 0 and truth['step'] == 0
    assert accounted(truth, 'cup') == 'floor'
    # The explorer saw the new world's first observation and started a new memory (waited
    # for above); test 7b's find explores it.


def test_7b_after_a_sim_restart_the_commander_can_carry_again(sim_restarted_under_the_cup):
    user = sim_restarted_under_the_cup.user
    # The commander still believes it holds the cup (the drop failed while the sim was
    # gone). The new sim's gripper report says the hands are empty; if that report is
    # still on its way, the sim refuses to drop the cup ("not holding anything"). Either
    # way the commander believes the robot. The computer is not known in the new world: the
    # find explores.
    final = user.run('bring me the computer', COMMAND)
    print(f'after the sim restart: {final.message}')
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert 'cup' not in final.message, final.message


def test_8_explorer_killed_mid_exploration(unseen_world):
    graph, user = unseen_world.graph, unseen_world.user
    outcome = user.say('where is my toothbrush')  # out of sight: the find explores
    running(user, outcome, 'navigate(toothbrush)')  # Find[o] finds inside its navigate
    maps, moves = user.map_count, user.moves
    # Mid-exploration: an Explore goal runs, the robot has moved, and the explorer has
    # published a /map since (every 0.2 s while exploring).
    reliability.wait(lambda: outcome.final is not None or (
        user.active_goals().get('explore') and user.moves > moves and user.map_count > maps),
        COMMAND, 'the find to explore')
    assert outcome.final is None, f'ended before exploring: {outcome.final.message}'
    known = user.known_mask()  # the explorer's latest /map
    graph.kill('explorer')
    final = user.wait_final(outcome, COMMAND)
    print(f'{outcome.command!r}: {final.message}')
    assert final.state == TaskStatus.FAILED
    assert f'the explorer stopped answering (gone for {SERVER_TIMEOUT:g} s)' in \
        final.message, final.message
    assert any('explorer was killed by SIGKILL' in m for m in deaths(graph))
    maps = user.map_count
    restored = graph.output('explorer', lines=3000).count('restored the memory of this world')
    graph.restart('explorer')
    # Its memory_file (in the graph's state directory) gives it back what it had explored.
    reliability.wait(lambda: graph.output('explorer', lines=3000).count(
        'restored the memory of this world') > restored, 30.0, 'the restored memory')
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


def test_9_a_task_canceled_mid_move_stops_and_puts_down(explored_home):
    user = explored_home.user
    client = ActionClient(user.node, ExecuteTask, 'esni/execute')
    steps = []  # the goal's feedback: the basic task it runs
    try:
        handle = user.send_goal(client, ExecuteTask.Goal(command='bring the toothbrush to '
                                                         'the balcony'),
                                feedback=lambda msg: steps.append(msg.feedback.current_step))
        assert handle.accepted
        # On its way to the balcony: the toothbrush picked up, a move made since.
        reliability.wait(lambda: 'navigate(balcony)' in steps, COMMAND, 'navigate(balcony)')
        ended = handle.get_result_async()
        assert user.wait_moved(user.moves, COMMAND, unless=ended.done), \
            f'ended before a move to the balcony: {ended.result().result.message}'
        cancel = handle.cancel_goal_async()
        reliability.wait(cancel.done, 10.0, 'the cancel response')
        reliability.wait(ended.done, COMMAND, 'the goal result')
        status, result = ended.result().status, ended.result().result
        assert status == GoalStatus.STATUS_CANCELED, result.message
        assert result.error_code == ExecuteTask.Result.CANCELED
        assert 'put the toothbrush down' in result.message, result.message
        print(f'canceled: {result.message}')
        truth = user.truth()
        assert accounted(truth, 'toothbrush') == 'floor'
        # Only a goal moves the robot: once the navigator has none, it has stopped for good,
        # and it has not moved since it put the toothbrush down.
        reliability.wait(lambda: not user.active_goals().get('navigate'), 10.0,
                         "the navigator's goal to end")
        assert user.truth()['step'] == truth['step'], 'the robot stopped'
    finally:
        client.destroy()


def test_10_a_navigate_goal_racing_the_commanders_preempts_it(explored_home):
    graph, user = explored_home.graph, explored_home.user
    outcome = user.say('go to the balcony')
    mid_move(user, outcome, 'navigate(balcony)')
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
