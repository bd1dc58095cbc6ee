"""The generated Python interfaces import, construct and carry their constants."""

import pytest

from esni_interfaces.action import ExecuteTask, Explore, Navigate
from esni_interfaces.msg import (BasicTask, Cell, Object, ObjectArray, Observation, SectionEdge,
                                 SectionGraph, SectionMap, TaskPlan, TaskStatus)
from esni_interfaces.srv import Drop, GetGroundTruth, Move, ParseCommand, Pickup, Reset


MESSAGES = [BasicTask, Cell, Object, ObjectArray, Observation, SectionEdge, SectionGraph,
            SectionMap, TaskPlan, TaskStatus]
SERVICES = [Drop, GetGroundTruth, Move, ParseCommand, Pickup, Reset]
ACTIONS = [ExecuteTask, Explore, Navigate]


@pytest.mark.parametrize('msg_type', MESSAGES, ids=lambda t: t.__name__)
def test_message_constructs_with_defaults(msg_type):
    assert msg_type() == msg_type()


@pytest.mark.parametrize('srv_type', SERVICES, ids=lambda t: t.__name__)
def test_service_has_request_and_response(srv_type):
    srv_type.Request()
    srv_type.Response()


@pytest.mark.parametrize('action_type', ACTIONS, ids=lambda t: t.__name__)
def test_action_has_goal_result_feedback(action_type):
    action_type.Goal()
    action_type.Result()
    action_type.Feedback()


def test_move_directions_are_distinct():
    directions = {Move.Request.UP, Move.Request.DOWN, Move.Request.LEFT, Move.Request.RIGHT}
    assert directions == {0, 1, 2, 3}


def test_basic_task_actions_and_targets():
    assert [BasicTask.FIND, BasicTask.NAVIGATE, BasicTask.PICKUP, BasicTask.DROP] == [1, 2, 3, 4]
    targets = {BasicTask.TARGET_OBJECT, BasicTask.TARGET_SECTION, BasicTask.TARGET_USER,
               BasicTask.TARGET_ORIGIN}
    assert len(targets) == 4


def test_task_status_states_are_distinct():
    states = [TaskStatus.ACCEPTED, TaskStatus.STARTED, TaskStatus.RUNNING, TaskStatus.SUCCEEDED,
              TaskStatus.FAILED, TaskStatus.CANCELED, TaskStatus.REFUSED]
    assert len(set(states)) == len(states)


@pytest.mark.parametrize('action_type', ACTIONS, ids=lambda t: t.__name__)
def test_action_results_carry_error_code_and_message(action_type):
    result = action_type.Result()
    assert action_type.Result.NONE == 0
    assert result.error_code == action_type.Result.NONE
    assert result.error_msg == ''


def test_navigate_target_types():
    goal = Navigate.Goal
    assert {goal.TARGET_SECTION, goal.TARGET_OBJECT, goal.TARGET_CELL} == {1, 2, 3}


def test_section_map_no_section_is_negative():
    assert SectionMap.NO_SECTION == -1
    section_map = SectionMap(names=['kitchen'], data=[SectionMap.NO_SECTION, 0])
    assert list(section_map.data) == [-1, 0]


def test_nested_fields_round_trip():
    edge = SectionEdge(section_a='kitchen', section_b='studio',
                       boundary_a=[Cell(x=1, y=2)], boundary_b=[Cell(x=2, y=2)])
    graph = SectionGraph(sections=['kitchen', 'studio'], edges=[edge])
    assert graph.edges[0].boundary_b[0].x == 2
    observation = Observation(objects=[Object(name='banana', id=3, cell=Cell(x=4, y=5))])
    assert observation.objects[0].cell.y == 5
    assert ObjectArray(objects=observation.objects).objects[0].name == 'banana'
    plan = TaskPlan(query='Bring', args=['banana', 'bedroom'],
                    steps=[BasicTask(action=BasicTask.FIND, target='banana')])
    assert plan.steps[0].action == BasicTask.FIND
