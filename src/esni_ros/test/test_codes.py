"""esni_core.codes' enums match the interfaces' constants exactly; esni_ros.codes maps them."""

import enum

from esni_core.codes import (CODE_ENUMS, DropError, FINAL_STATES, MoveError, NavigateError,
                             PickupError, TaskState)
from esni_interfaces.action import Navigate
from esni_interfaces.msg import TaskStatus
from esni_interfaces.srv import Drop, Move, Pickup
from esni_ros.codes import code_name, code_of, MESSAGE_CODES, to_code
import pytest

ENTRIES = list(MESSAGE_CODES.items())


def ids(entry) -> str:
    msg_type, (kind, field) = entry
    return f'{kind.__name__}-{msg_type.__name__}'


def constants(msg_type) -> dict[str, int]:
    """Return the name -> value table a generated message class is built with."""
    return dict(type(msg_type).__prepare__(msg_type.__name__, ()))


@pytest.mark.parametrize('entry', ENTRIES, ids=ids)
def test_every_member_is_the_message_constant_of_its_name(entry):
    msg_type, (kind, _) = entry
    values = constants(msg_type)
    for member in kind:
        assert member.name in values, f'{kind.__name__}.{member.name} is not in {msg_type}'
        assert values[member.name] == member.value, \
            f'{kind.__name__}.{member.name} = {member.value}, the message says ' \
            f'{values[member.name]}'


@pytest.mark.parametrize('entry', ENTRIES, ids=ids)
def test_every_message_constant_has_a_member(entry):
    msg_type, (kind, _) = entry
    missing = set(constants(msg_type)) - {member.name for member in kind}
    assert not missing, f'{msg_type} constants without a {kind.__name__} member: {missing}'


@pytest.mark.parametrize('entry', ENTRIES, ids=ids)
def test_the_field_holds_the_codes_and_defaults_to_the_lowest(entry):
    msg_type, (kind, field) = entry
    msg = msg_type()
    assert field in msg_type.get_fields_and_field_types()
    setattr(msg, field, max(kind))  # the field's type holds the largest member
    assert code_of(msg) is max(kind)
    if 0 in set(kind):
        assert code_of(msg_type()).value == 0


def test_every_enum_is_mapped_once():
    kinds = [kind for kind, _ in MESSAGE_CODES.values()]
    assert sorted(kinds, key=lambda k: k.__name__) == \
        sorted(CODE_ENUMS, key=lambda k: k.__name__)
    assert len(set(kinds)) == len(kinds)
    assert all(issubclass(kind, enum.IntEnum) for kind in kinds)


def test_code_of_reads_each_message():
    assert code_of(TaskStatus(state=TaskStatus.SUCCEEDED)) is TaskState.SUCCEEDED
    assert code_of(Navigate.Result(error_code=Navigate.Result.INTERNAL)) is \
        NavigateError.INTERNAL
    assert code_of(Move.Response(error_code=Move.Response.WALL)) is MoveError.WALL
    assert code_of(Pickup.Response(error_code=Pickup.Response.IMMOVABLE)) is \
        PickupError.IMMOVABLE
    assert code_of(Drop.Response(error_code=Drop.Response.EMPTY_HANDS)) is DropError.EMPTY_HANDS


def test_a_member_goes_into_a_field_as_is():
    status = TaskStatus(state=TaskState.REFUSED)
    assert status.state == TaskStatus.REFUSED and code_of(status) is TaskState.REFUSED


def test_unknown_values_are_named():
    with pytest.raises(ValueError, match=r'42 is not a NavigateError \(NONE=0, '):
        code_of(Navigate.Result(error_code=42))
    with pytest.raises(ValueError, match='9 is not a TaskState'):
        to_code(TaskState, 9)
    with pytest.raises(TypeError, match='Cell has no state or error code'):
        from esni_interfaces.msg import Cell
        code_of(Cell())
    assert code_name(TaskState, 4) == 'SUCCEEDED'
    assert code_name(TaskState, 0) == 'TaskState(0)'


def test_final_states():
    assert {state for state in TaskState if state.final} == FINAL_STATES
    assert FINAL_STATES == {TaskState.SUCCEEDED, TaskState.FAILED, TaskState.CANCELED,
                            TaskState.REFUSED}
