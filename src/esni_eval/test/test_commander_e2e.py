"""
The commander end to end over real DDS, on the paper home.

sim, explorer, segmentation, navigator and commander run as separate processes (one graph
for the whole module, in this order of tests): a find in the unseen home explores until
it sees the computer; the home is explored fully; then the paper's five commands are said
on ``esni/command`` and each must end SUCCEEDED with the world right, checked against
``esni/sim/ground_truth`` (which only this test calls); then the user-location memory, a
burst of queued commands, a cancel mid-task and, last, a navigator that goes away
mid-task. Wall time and robot steps of each command are printed.
"""

import importlib.resources
import pathlib
import sys
import threading
import time

from esni_core.knowledge import load_knowledge_base
from esni_interfaces.action import Explore
from esni_interfaces.msg import SectionMap, TaskStatus
from esni_interfaces.srv import GetGroundTruth
from esni_language.corpus import PAPER_COMMANDS
from esni_ros.actions import ActionClient
from esni_ros.conversions import from_cell_msg, section_map_to_labels
from esni_ros.qos import EVENTS, LATCHED
from esni_ros.task_client import TaskClient, TaskOutcome
from esni_ros.testing import ClientNode, NodeProcess, wait_for
import pytest
from std_msgs.msg import String

READY = 60.0      # start-up of the five processes on a loaded machine [s]
EXPLORE = 90.0    # the full exploration [s]
COMMAND = 60.0    # one command [s]
FINAL = (TaskStatus.SUCCEEDED, TaskStatus.FAILED, TaskStatus.CANCELED, TaskStatus.REFUSED)
KB = load_knowledge_base()
SERVER_TIMEOUT = 2.0  # the commander's timeouts.server [s]


def params_file(package: str, name: str) -> str:
    """Return a package's config/<name>: from the source tree, else the install space."""
    source = pathlib.Path(str(importlib.resources.files(package))).parent / 'config' / name
    if source.exists():
        return str(source)
    from ament_index_python.packages import get_package_share_directory
    return str(pathlib.Path(get_package_share_directory(package)) / 'config' / name)


def node_command(module: str, name: str, package: str, params: str, *overrides: str):
    command = [sys.executable, '-m', module, '--ros-args', '-r', f'__node:={name}',
               '--params-file', params_file(package, params)]
    for override in overrides:
        command += ['-p', override]
    return command


class Observer(ClientNode):
    """The test's node: says commands (``TaskClient``), records replies, asks for the truth."""

    def __init__(self):
        super().__init__('commander_e2e', num_threads=2)
        self.lock = threading.Lock()
        self.replies: list[str] = []
        self.sections = None
        self.tasks = TaskClient(self.node)
        self.node.create_subscription(String, 'esni/reply', self._on_reply, EVENTS)
        self.node.create_subscription(SectionMap, 'esni/sections', self._on_sections, LATCHED)
        self.truth_client = self.node.create_client(GetGroundTruth, 'esni/sim/ground_truth')
        self.explore = ActionClient(self.node, Explore, 'esni/explore')
        self.spin_in_background()

    def _on_reply(self, msg):
        with self.lock:
            self.replies.append(msg.data)

    def _on_sections(self, msg):
        self.sections = msg

    # --- commands -------------------------------------------------------------------------

    def say(self, text: str) -> TaskOutcome:
        """Publish a command; return its outcome, which fills in from its statuses."""
        return self.tasks.send(text)

    def of(self, task_id: int) -> list[TaskStatus]:
        """Return every status heard with ``task_id``, in arrival order."""
        return [s for s in self.tasks.statuses if s.task_id == task_id]

    def wait_final(self, outcome: TaskOutcome, timeout: float = COMMAND) -> TaskStatus:
        """Wait for the final status of ``outcome``; ids count every command from 1."""
        if not self.tasks.wait(outcome, timeout):
            raise TimeoutError(f'the end of {outcome.command!r} (task {outcome.task_id}) not '
                               f'reached within {timeout:.0f} s')
        said = self.tasks.outcomes.index(outcome) + 1
        assert outcome.task_id == said, f'command {said} has task id {outcome.task_id}'
        return outcome.final

    def wait_step(self, outcome: TaskOutcome, text: str, timeout: float = COMMAND) -> None:
        wait_for(lambda: any(s.state == TaskStatus.RUNNING and s.current_step == text
                             for s in list(outcome.statuses)), timeout,
                 lambda: time.sleep(0.02), f'{outcome.command!r} at {text}')

    # --- the truth --------------------------------------------------------------------------

    def truth(self):
        future = self.truth_client.call_async(GetGroundTruth.Request())
        wait_for(future.done, 10.0, lambda: time.sleep(0.02), 'the ground truth')
        response = future.result()
        assert response.success, response.message
        labels = section_map_to_labels(response.sections)
        names = list(response.sections.names)
        objects = {obj.name: from_cell_msg(obj.cell) for obj in response.objects.objects}
        categories = {obj.name: obj.category for obj in response.objects.objects}

        def section(cell):
            label = int(labels[cell[1], cell[0]])
            return names[label] if label >= 0 else None

        return _Truth(from_cell_msg(response.robot), int(response.held_id), objects,
                      categories, section)


class _Truth:
    def __init__(self, robot, held, objects, categories, section):
        self.robot, self.held, self.objects = robot, held, objects
        self.categories, self.section = categories, section


def adjacent(a, b) -> bool:
    return abs(a[0] - b[0]) + abs(a[1] - b[1]) <= 1


def process_output(processes) -> str:
    return '\n'.join(f'--- {name} ---\n{p.output()[-3000:]}' for name, p in processes.items())


def start_nodes(processes: dict, *segmentation: str) -> None:
    """Start the five nodes on the paper home into ``processes`` (name -> NodeProcess)."""
    processes['sim'] = NodeProcess(node_command('esni_sim.sim_node', 'sim', 'esni_sim',
                                                'sim.yaml', 'home:=paper'))
    processes['explorer'] = NodeProcess(node_command(
        'esni_explorer.explorer_node', 'explorer', 'esni_explorer', 'explorer.yaml'))
    processes['segmentation'] = NodeProcess(node_command(
        'esni_segmentation.segmentation_node', 'segmentation', 'esni_segmentation',
        'segmentation.yaml', *segmentation))
    processes['navigator'] = NodeProcess(node_command(
        'esni_navigator.navigator_node', 'navigator', 'esni_navigator', 'navigator.yaml'))
    processes['commander'] = NodeProcess(node_command(
        'esni_commander.commander_node', 'commander', 'esni_commander', 'commander.yaml',
        f'timeouts.server:={SERVER_TIMEOUT}', 'timeouts.navigate:=60.0'))


@pytest.fixture(scope='module')
def graph():
    processes = {}
    observer = None
    try:
        start_nodes(processes)
        observer = Observer()
        node = observer.node
        names = ['/esni/sim/ground_truth', '/esni/sim/move', '/esni/parse_command']
        actions = ['/esni/explore', '/esni/navigate', '/esni/execute']

        def ready():
            services = {name for name, _ in node.get_service_names_and_types()}
            graph_names = services | {name for name, _ in
                                      node.get_topic_names_and_types()}
            return all(name in services for name in names) and all(
                f'{action}/_action/send_goal' in graph_names for action in actions) and \
                observer.tasks.commander_count() > 0
        try:
            wait_for(ready, READY, lambda: time.sleep(0.1), 'the five nodes')
        except TimeoutError:
            raise AssertionError(process_output(processes)) from None
        yield observer, processes
    finally:
        if observer is not None:
            observer.close()
        for process in reversed(list(processes.values())):
            process.stop()


def test_find_explores_an_unseen_home(graph, capsys):
    observer, _ = graph
    final = run_command(observer, 'where is the computer?', capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert final.message.startswith('I found the computer')
    running = [s.current_step for s in observer.of(final.task_id)
               if s.state == TaskStatus.RUNNING]
    assert running == ['navigate(computer)']
    truth = observer.truth()
    assert adjacent(truth.robot, truth.objects['computer'])
    assert final.robot_steps > 0 and truth.held == 0


def test_explore_the_home_first(graph):
    observer, processes = graph
    assert observer.explore.wait_for_server(timeout_sec=READY)
    start = time.monotonic()
    sent = observer.explore.send_goal_async(Explore.Goal(max_steps=3000, strategy='frontier'))
    wait_for(sent.done, 10.0, lambda: time.sleep(0.05), 'explore goal acceptance')
    result_future = sent.result().get_result_async()
    wait_for(result_future.done, EXPLORE, lambda: time.sleep(0.1), 'the exploration')
    result = result_future.result().result
    assert result.error_code == Explore.Result.NONE, result.error_msg
    print(f'exploration: {result.steps} steps, {time.monotonic() - start:.1f} s, '
          f'{result.objects_found} objects, seen {result.seen_fraction:.2f}')

    def all_sections():
        msg = observer.sections
        kinds = {name.rsplit('_', 1)[0] if name.rsplit('_', 1)[-1].isdigit() else name
                 for name in (msg.names if msg is not None else [])}
        return set(KB.sections) <= kinds
    wait_for(all_sections, 30.0, lambda: time.sleep(0.1), 'six sections')


def run_command(observer, text, capsys):
    outcome = observer.say(text)
    start = time.monotonic()
    final = observer.wait_final(outcome)
    wall = time.monotonic() - start
    with capsys.disabled():
        print(f'\n[e2e] {text!r}: {TaskStatus_name(final.state)} in {wall:.1f} s, '
              f'{final.robot_steps} steps: {final.message}')
    states = [s.state for s in observer.of(outcome.task_id)]
    assert states[:2] == [TaskStatus.ACCEPTED, TaskStatus.STARTED], states
    return final


def TaskStatus_name(state):  # noqa: N802 (reads like the message constant)
    return {v: k for k, v in vars(TaskStatus).items() if k.isupper() and isinstance(v, int)
            }.get(state, str(state))


def test_paper_1_bring_a_banana_to_the_bedroom(graph, capsys):
    observer, _ = graph
    final = run_command(observer, PAPER_COMMANDS[0], capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert final.message == 'I brought the banana to the bedroom.'
    truth = observer.truth()
    assert truth.section(truth.objects['banana']) == 'bedroom' and truth.held == 0
    running = [s.current_step for s in observer.of(final.task_id)
               if s.state == TaskStatus.RUNNING]
    assert running == ['find(banana)', 'navigate(banana)', 'pickup(banana)',
                       'navigate(bedroom)', 'drop(banana)']
    assert final.robot_steps > 0


def test_paper_2_come_to_the_bedroom(graph, capsys):
    observer, _ = graph
    final = run_command(observer, PAPER_COMMANDS[1], capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    truth = observer.truth()
    assert truth.section(truth.robot) == 'bedroom'


def test_paper_3_where_is_my_computer(graph, capsys):
    observer, _ = graph
    final = run_command(observer, PAPER_COMMANDS[2], capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert final.message.startswith('I found the computer')
    truth = observer.truth()
    assert adjacent(truth.robot, truth.objects['computer'])


def test_paper_4_swap_cloth_and_toothbrush(graph, capsys):
    observer, _ = graph
    before = observer.truth()
    final = run_command(observer, PAPER_COMMANDS[3], capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert final.message == 'I swapped the cloth and the toothbrush.'
    truth = observer.truth()
    assert truth.objects['toothbrush'] == before.objects['cloth']
    assert adjacent(truth.objects['cloth'], before.objects['toothbrush'])
    assert truth.section(truth.objects['cloth']) == before.section(before.objects['toothbrush'])
    assert truth.held == 0


def test_paper_5_fruit_for_the_guests_on_the_balcony(graph, capsys):
    observer, _ = graph
    final = run_command(observer, PAPER_COMMANDS[4], capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    truth = observer.truth()
    fruit = [name for name, category in truth.categories.items() if category == 'fruit']
    assert any(truth.section(truth.objects[name]) == 'balcony' for name in fruit)
    assert truth.held == 0
    # the banana brought to the bedroom stays there: another fruit was taken
    assert truth.section(truth.objects['banana']) == 'bedroom'


def test_the_user_location_is_remembered(graph, capsys):
    observer, _ = graph
    statement = run_command_final(observer, 'I am in the kitchen')
    assert statement.state == TaskStatus.SUCCEEDED
    assert statement.message == 'OK, you are in the kitchen.'
    final = run_command(observer, 'bring me the glasses', capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert final.message == 'I brought the glasses to you in the kitchen.'
    truth = observer.truth()
    assert truth.section(truth.objects['glasses']) == 'kitchen'


def run_command_final(observer, text):
    return observer.wait_final(observer.say(text))


def test_commands_said_at_once_are_queued_in_order(graph):
    observer, _ = graph
    texts = ['go to the living room', 'bring me the bed', 'go to the studio',
             'come to my bedroom']
    outcomes = [observer.say(text) for text in texts]
    finals = [observer.wait_final(outcome, 2 * COMMAND) for outcome in outcomes]
    assert [f.state for f in finals] == [TaskStatus.SUCCEEDED, TaskStatus.REFUSED,
                                         TaskStatus.SUCCEEDED, TaskStatus.SUCCEEDED]
    assert [f.command for f in finals] == texts
    ids = [outcome.task_id for outcome in outcomes]
    order = [(s.task_id, s.state) for s in observer.tasks.statuses if s.task_id in ids]
    accepted = [task for task, state in order if state == TaskStatus.ACCEPTED]
    started = [task for task, state in order if state == TaskStatus.STARTED]
    ended = [task for task, state in order if state in FINAL and task != ids[1]]
    assert accepted == started == ended == [ids[0], ids[2], ids[3]]
    # every queued command was accepted before the first one ended
    first_end = order.index((ids[0], TaskStatus.SUCCEEDED))
    assert order.index((ids[3], TaskStatus.ACCEPTED)) < first_end
    # one task at a time: each starts after the previous one ended
    assert order.index((ids[2], TaskStatus.STARTED)) > first_end
    truth = observer.truth()
    assert truth.section(truth.robot) == 'bedroom'


def test_stop_mid_task_puts_the_object_down(graph):
    observer, _ = graph
    task = observer.say('bring the book to the bathroom')
    observer.wait_step(task, 'navigate(bathroom)')
    time.sleep(0.1)  # a few moves with the book
    stop = observer.wait_final(observer.say('stop'))
    assert stop.state == TaskStatus.SUCCEEDED
    assert stop.message == "OK, I am stopping 'bring the book to the bathroom'."
    final = observer.wait_final(task)
    assert final.state == TaskStatus.CANCELED, final.message
    assert final.message.startswith('I stopped and put the book down ')
    truth = observer.truth()
    assert truth.held == 0
    assert adjacent(truth.objects['book'], truth.robot)
    with observer.lock:
        assert final.message in observer.replies


def test_a_navigator_that_goes_away_fails_the_step(graph):
    observer, processes = graph
    task = observer.say('bring the cup to the bathroom')
    observer.wait_step(task, 'navigate(bathroom)')
    # the step starts before the navigator accepts its goal; stop it only once the robot
    # moves on that step, so the navigator goes away mid-goal, not before accepting it
    start = observer.truth().robot
    wait_for(lambda: observer.truth().robot != start, COMMAND, lambda: time.sleep(0.05),
             'the robot to move towards the bathroom')
    processes['navigator'].stop()
    final = observer.wait_final(task, timeout=30.0)
    assert final.state == TaskStatus.FAILED, final.message
    assert final.message.startswith('I could not go to the bathroom (navigate(bathroom)): '
                                    'the navigator stopped answering')
    assert 'I put the cup down' in final.message
    truth = observer.truth()
    assert truth.held == 0 and adjacent(truth.objects['cup'], truth.robot)
    # and without a navigator, the next command fails at once, naming it
    final = run_command_final(observer, 'come to my bedroom')
    assert final.state == TaskStatus.FAILED
    assert final.message == ('I could not go to the bedroom (navigate(bedroom)): the '
                             f'navigator is not available (waited {SERVER_TIMEOUT:g} s).')
