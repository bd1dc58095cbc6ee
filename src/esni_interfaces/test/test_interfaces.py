"""The generated interfaces: constant groups, field types and defaults, as documented."""

import pytest

from esni_interfaces.action import ExecuteTask, Explore, Navigate
from esni_interfaces.msg import (BasicTask, Cell, Object, ObjectArray, Observation, SectionEdge,
                                 SectionGraph, SectionMap, TaskPlan, TaskStatus, Utterance,
                                 WorldEvent)
from esni_interfaces.srv import Change, Drop, GetGroundTruth, Move, ParseCommand, Pickup, Reset


MESSAGES = [BasicTask, Cell, Object, ObjectArray, Observation, SectionEdge, SectionGraph,
            SectionMap, TaskPlan, TaskStatus, Utterance, WorldEvent]
SERVICES = [Change, Drop, GetGroundTruth, Move, ParseCommand, Pickup, Reset]
ACTIONS = [ExecuteTask, Explore, Navigate]

# Every enumeration: the class holding its constants, their names in order, the field that
# holds one and its type. A class's constants are exactly the union of its groups.
GROUPS = {
    'BasicTask.action': (BasicTask, ('FIND', 'NAVIGATE', 'PICKUP', 'DROP'), 'action', 'uint8'),
    'BasicTask.target_type': (BasicTask, ('TARGET_OBJECT', 'TARGET_SECTION', 'TARGET_USER',
                                          'TARGET_ORIGIN'), 'target_type', 'uint8'),
    'TaskStatus.state': (TaskStatus, ('ACCEPTED', 'STARTED', 'RUNNING', 'SUCCEEDED', 'FAILED',
                                      'CANCELED', 'REFUSED', 'ASKING'), 'state', 'uint8'),
    'SectionMap.data': (SectionMap, ('NO_SECTION',), 'data', 'sequence<int16>'),
    'WorldEvent.kind': (WorldEvent, ('MOVED', 'CLOSED', 'OPENED'), 'kind', 'uint8'),
    'Move.direction': (Move.Request, ('UP', 'DOWN', 'LEFT', 'RIGHT', 'STAY'), 'direction',
                       'uint8'),
    'Move.error_code': (Move.Response, ('NONE', 'WALL', 'FURNITURE', 'OUT_OF_MAP',
                                        'INVALID_DIRECTION', 'INTERNAL'), 'error_code', 'uint8'),
    'Pickup.error_code': (Pickup.Response, ('NONE', 'NOT_FOUND', 'INVALID_REQUEST', 'HANDS_FULL',
                                            'ALREADY_HELD', 'IMMOVABLE', 'NOT_ADJACENT',
                                            'INTERNAL'), 'error_code', 'uint8'),
    'Drop.error_code': (Drop.Response, ('NONE', 'EMPTY_HANDS', 'NOT_ADJACENT', 'OUT_OF_MAP',
                                        'WALL', 'FURNITURE', 'CELL_TAKEN', 'INVALID_REQUEST',
                                        'INTERNAL'), 'error_code', 'uint8'),
    'Navigate.target_type': (Navigate.Goal, ('TARGET_SECTION', 'TARGET_OBJECT', 'TARGET_CELL'),
                             'target_type', 'uint8'),
    'Navigate.error_code': (Navigate.Result, ('NONE', 'UNKNOWN_TARGET', 'UNREACHABLE', 'NO_MAP',
                                              'UNKNOWN_PLANNER', 'BLOCKED', 'SIM_UNAVAILABLE',
                                              'CANCELED', 'PREEMPTED', 'INVALID_GOAL',
                                              'INTERNAL', 'DOOR_CLOSED', 'OBJECT_GONE'),
                             'error_code', 'uint16'),
    'Explore.error_code': (Explore.Result, ('NONE', 'UNKNOWN_STRATEGY', 'INVALID_GOAL',
                                            'SIM_UNAVAILABLE', 'CANCELED', 'MOVE_FAILED'),
                           'error_code', 'uint16'),
    'ExecuteTask.error_code': (ExecuteTask.Result, ('NONE', 'NOT_UNDERSTOOD', 'STEP_FAILED',
                                                    'CANCELED', 'QUEUE_FULL', 'UNSURE_ROOM',
                                                    'NOT_CONFIRMED'),
                               'error_code', 'uint16'),
}

# Responses and results that say whether they succeeded, and why not.
REFUSABLE = [Change.Response, Move.Response, Pickup.Response, Drop.Response, Reset.Response,
             GetGroundTruth.Response, ParseCommand.Response, Navigate.Result,
             ExecuteTask.Result]


def constants(msg_type) -> dict:
    """Return the name -> value table a generated message class is built with."""
    return dict(type(msg_type).__prepare__(msg_type.__name__, ()))


def everything():
    for msg_type in MESSAGES:
        yield msg_type
    for srv_type in SERVICES:
        yield srv_type.Request
        yield srv_type.Response
    for action_type in ACTIONS:
        yield action_type.Goal
        yield action_type.Result
        yield action_type.Feedback


@pytest.mark.parametrize('group', GROUPS, ids=str)
def test_constant_groups_are_distinct_and_fit_their_field(group):
    msg_type, names, field, field_type = GROUPS[group]
    values = [getattr(msg_type, name) for name in names]
    assert len(set(values)) == len(values), dict(zip(names, values))
    assert msg_type.get_fields_and_field_types()[field] == field_type
    if field_type.startswith('sequence'):
        return
    msg = msg_type()
    for value in values:  # the field's type holds every constant of its group
        setattr(msg, field, value)
        assert getattr(msg, field) == value


@pytest.mark.parametrize('msg_type', sorted({g[0] for g in GROUPS.values()},
                                            key=lambda t: t.__module__ + t.__name__),
                         ids=lambda t: t.__name__)
def test_every_constant_belongs_to_a_group(msg_type):
    grouped = [name for kind, names, _, _ in GROUPS.values() if kind is msg_type
               for name in names]
    assert sorted(grouped) == sorted(constants(msg_type))


def test_classes_without_groups_have_no_constants():
    grouped = {g[0] for g in GROUPS.values()}
    for msg_type in everything():
        if msg_type not in grouped:
            assert constants(msg_type) == {}, msg_type


@pytest.mark.parametrize('group', [g for g in GROUPS if g.endswith('error_code')], ids=str)
def test_error_codes_start_at_none_and_default_to_it(group):
    msg_type, names, field, _ = GROUPS[group]
    assert names[0] == 'NONE' and msg_type.NONE == 0
    assert getattr(msg_type(), field) == msg_type.NONE
    assert [getattr(msg_type, name) for name in names] == list(range(len(names)))


@pytest.mark.parametrize('msg_type', REFUSABLE, ids=lambda t: t.__qualname__)
def test_answers_default_to_unsuccessful_with_an_empty_reason(msg_type):
    fields = msg_type.get_fields_and_field_types()
    assert fields['success'] == 'boolean'
    reason = 'error_msg' if 'error_msg' in fields else 'message'
    assert fields[reason] == 'string'
    msg = msg_type()
    assert msg.success is False and getattr(msg, reason) == ''


def test_ground_truth_says_whether_it_answered():
    fields = GetGroundTruth.Response.get_fields_and_field_types()
    assert list(fields)[:2] == ['success', 'message']
    assert fields['held_id'] == 'uint32' and fields['step'] == 'uint32'
    assert fields['map'] == 'nav_msgs/OccupancyGrid'


def test_refusable_services_carry_an_error_code_beside_success():
    for srv_type in (Move, Pickup, Drop):
        fields = srv_type.Response.get_fields_and_field_types()
        assert fields['error_code'] == 'uint8' and fields['success'] == 'boolean'


def test_stamped_messages_carry_a_header():
    for msg_type in (ObjectArray, Observation, SectionMap, SectionGraph, TaskPlan, TaskStatus):
        assert msg_type.get_fields_and_field_types()['header'] == 'std_msgs/Header', msg_type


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
              TaskStatus.FAILED, TaskStatus.CANCELED, TaskStatus.REFUSED, TaskStatus.ASKING]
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
