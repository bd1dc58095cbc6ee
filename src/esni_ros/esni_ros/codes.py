"""
The one mapping between the interfaces' state and error-code fields and esni_core.codes.

Nodes read a message's code with :func:`code_of` (``code_of(result)`` is a
``NavigateError`` for a ``Navigate.Result``) and name one with :func:`code_name`; they write
a member straight into the field (an ``IntEnum`` is an int). ``MESSAGE_CODES`` says which
field of which message each enum mirrors; ``test/test_codes.py`` checks, from it, that
every member equals the message constant of the same name and that every constant has a
member.
"""

import enum
from typing import Any, TypeVar

from esni_core.codes import (CorrectAction, CorrectError, DropError, ExecuteError,
                             ExploreError, MoveError, NavigateError, PickupError, TaskState)
from esni_interfaces.action import ExecuteTask, Explore, Navigate
from esni_interfaces.msg import TaskStatus
from esni_interfaces.srv import CorrectSections, Drop, Move, Pickup

Code = TypeVar('Code', bound=enum.IntEnum)

# message class -> (the enum of its constants, the field that holds one of them)
MESSAGE_CODES: dict[type, tuple[type[enum.IntEnum], str]] = {
    TaskStatus: (TaskState, 'state'),
    ExecuteTask.Result: (ExecuteError, 'error_code'),
    Explore.Result: (ExploreError, 'error_code'),
    Navigate.Result: (NavigateError, 'error_code'),
    Move.Response: (MoveError, 'error_code'),
    Pickup.Response: (PickupError, 'error_code'),
    Drop.Response: (DropError, 'error_code'),
    CorrectSections.Request: (CorrectAction, 'action'),
    CorrectSections.Response: (CorrectError, 'error_code'),
}


def to_code(kind: type[Code], value: int) -> Code:
    """
    Return the member of ``kind`` whose value is ``value``.

    :raises ValueError: naming the enum and the value (a peer built from other interfaces).
    """
    try:
        return kind(int(value))
    except ValueError:
        known = ', '.join(f'{member.name}={member.value}' for member in kind)
        raise ValueError(f'{value} is not a {kind.__name__} ({known})') from None


def code_of(msg: Any) -> enum.IntEnum:
    """
    Return the state or error code of ``msg`` as its enum member.

    :param msg: a message of ``MESSAGE_CODES`` (a ``TaskStatus``, an action result, a
        ``Move``, ``Pickup`` or ``Drop`` response).
    :raises ValueError: for a value the enum does not have, naming it.
    :raises TypeError: for a message type without a code.
    """
    entry = MESSAGE_CODES.get(type(msg))
    if entry is None:
        raise TypeError(f'{type(msg).__name__} has no state or error code')
    kind, field = entry
    return to_code(kind, getattr(msg, field))


def code_name(kind: type[enum.IntEnum], value: int) -> str:
    """Return the member name of ``value`` (``SUCCEEDED``), or ``kind(value)`` if none."""
    try:
        return kind(int(value)).name
    except ValueError:
        return f'{kind.__name__}({value})'
