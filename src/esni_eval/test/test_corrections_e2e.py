"""
The person's room corrections end to end over real DDS, on the paper home.

sim, explorer, segmentation (with a corrections file), navigator and commander run as
separate processes; the home is explored, then the bedroom is renamed "Anna's room" through
``esni/correct_sections`` and the commands that name it must go there, said back by that
name; the navigator takes the name as a goal too; a rename to a kind changes what the
commander will go to. The truth of where the robot and the banana are is the sim's.
"""

import time

from esni_core.codes import CorrectAction
from esni_interfaces.action import Explore, Navigate
from esni_interfaces.msg import TaskStatus
from esni_interfaces.srv import CorrectSections
from esni_ros.actions import ActionClient
from esni_ros.conversions import section_map_to_labels
from esni_ros.services import call_with_timeout, wait_for_answer
from esni_ros.testing import wait_for
import numpy as np
import pytest
from test_commander_e2e import (COMMAND, EXPLORE, Observer, process_output, READY,
                                run_command, start_nodes)

ANNA = "Anna's room"


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    corrections = tmp_path_factory.mktemp('corrections') / 'section_corrections.yaml'
    processes = {}
    observer = None
    try:
        start_nodes(processes, f'corrections_file:={corrections}')
        observer = Observer()
        observer.correct = observer.node.create_client(CorrectSections,
                                                       'esni/correct_sections')
        observer.navigate = ActionClient(observer.node, Navigate, 'esni/navigate')
        node = observer.node

        def ready():
            services = {name for name, _ in node.get_service_names_and_types()}
            topics = services | {name for name, _ in node.get_topic_names_and_types()}
            return {'/esni/sim/ground_truth', '/esni/correct_sections'} <= services and all(
                f'/esni/{action}/_action/send_goal' in topics
                for action in ('explore', 'navigate', 'execute')) and \
                observer.tasks.commander_count() > 0
        try:
            wait_for(ready, READY, lambda: time.sleep(0.1), 'the five nodes')
        except TimeoutError:
            raise AssertionError(process_output(processes)) from None
        yield observer, processes, corrections
    finally:
        if observer is not None:
            observer.close()
        for process in reversed(list(processes.values())):
            process.stop()


def correct(observer, **fields) -> CorrectSections.Response:
    """Call esni/correct_sections (after a list has been answered: no lost first answer)."""
    assert wait_for_answer(observer.correct, lambda: CorrectSections.Request(
        action=CorrectAction.LIST), 20.0) is not None
    response = call_with_timeout(observer.correct, CorrectSections.Request(**fields), 20.0)
    assert response is not None
    return response


def given(observer) -> dict[str, str]:
    msg = observer.sections
    return {} if msg is None else {
        name: text for name, text in zip(msg.names, msg.given_names) if text}


def test_explore_the_home_and_name_the_bedroom(graph):
    observer, processes, corrections = graph
    assert observer.explore.wait_for_server(timeout_sec=READY)
    sent = observer.explore.send_goal_async(Explore.Goal(max_steps=3000, strategy='frontier'))
    wait_for(sent.done, 10.0, lambda: time.sleep(0.05), 'explore goal acceptance')
    result_future = sent.result().get_result_async()
    wait_for(result_future.done, EXPLORE, lambda: time.sleep(0.1), 'the exploration')
    assert result_future.result().result.error_code == Explore.Result.NONE
    wait_for(lambda: observer.sections is not None and 'bedroom' in observer.sections.names,
             30.0, lambda: time.sleep(0.1), 'a bedroom on the section map')
    response = correct(observer, action=CorrectAction.RENAME, rooms=['bedroom'],
                       new_name=ANNA)
    assert response.success, response.message
    wait_for(lambda: given(observer) == {'bedroom': ANNA}, 10.0, lambda: time.sleep(0.05),
             'the given name on esni/sections')
    assert ANNA in corrections.read_text()


def test_go_to_annas_room(graph, capsys):
    observer, _, _ = graph
    final = run_command(observer, f'go to {ANNA}', capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert final.message == f'I am in {ANNA}.'
    truth = observer.truth()
    assert truth.section(truth.robot) == 'bedroom'


def test_bring_a_banana_i_am_in_annas_room(graph, capsys):
    observer, _, _ = graph
    run_command(observer, 'go to the kitchen', capsys)
    final = run_command(observer, f'bring me a banana, I am in {ANNA}', capsys)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert final.message == f'I brought the banana to {ANNA}.'
    truth = observer.truth()
    assert truth.section(truth.objects['banana']) == 'bedroom' and truth.held == 0
    running = [s.current_step for s in observer.of(final.task_id)
               if s.state == TaskStatus.RUNNING]
    assert running[3] == f'navigate({ANNA})'


def test_the_navigator_takes_the_given_name_as_a_goal(graph, capsys):
    observer, _, _ = graph
    run_command(observer, 'go to the studio', capsys)
    assert observer.navigate.wait_for_server(timeout_sec=READY)
    sent = observer.navigate.send_goal_async(Navigate.Goal(
        target_type=Navigate.Goal.TARGET_SECTION, target_name="anna's room"))
    wait_for(sent.done, 10.0, lambda: time.sleep(0.05), 'navigate goal acceptance')
    result_future = sent.result().get_result_async()
    wait_for(result_future.done, COMMAND, lambda: time.sleep(0.1), 'the navigation')
    result = result_future.result().result
    assert result.error_code == Navigate.Result.NONE, result.error_msg
    truth = observer.truth()
    assert truth.section(truth.robot) == 'bedroom'


def test_a_rename_to_a_kind_changes_the_kind_for_the_commander(graph, capsys):
    observer, _, _ = graph
    response = correct(observer, action=CorrectAction.RENAME, rooms=['studio'],
                       new_name='kitchen')
    assert response.success, response.message
    wait_for(lambda: 'kitchen_2' in observer.sections.names, 10.0, lambda: time.sleep(0.05),
             'two kitchens on esni/sections')
    outcome = observer.say('go to the studio')
    final = observer.wait_final(outcome)
    assert final.state == TaskStatus.REFUSED and "I don't know a studio here" in final.message
    sections = observer.sections
    for words, section in (('the largest kitchen', 'kitchen'),
                           ('the second kitchen', 'kitchen_2')):
        final = run_command(observer, f'go to {words}', capsys)
        assert final.state == TaskStatus.SUCCEEDED, final.message
        y, x = np.argwhere(section_map_to_labels(sections) == sections.names.index(section))[0]
        truth = observer.truth()
        assert truth.section(truth.robot) == truth.section((int(x), int(y)))
    # undo: the studio is back
    assert correct(observer, action=CorrectAction.UNDO).success
    wait_for(lambda: 'studio' in observer.sections.names, 10.0, lambda: time.sleep(0.05),
             'the studio back on esni/sections')
