"""
Declare a node's parameters once, from a table, and check every change against it.

``declare_parameters(node, table)`` declares each ``Param`` with its descriptor (description
with unit, range, read-only, choices) and registers one guard for all later changes
(``ros2 param set``, ``set_parameters``), the same for every ESNI node:

- **type**: each parameter keeps the type of its default (``dynamic_typing`` is off once
  declared, so rclpy itself refuses another type). An integer for a floating-point parameter
  is *converted*, never refused: ``sensor_radius:=2`` at start and ``ros2 param set
  /navigator step_delay 1`` store 2.0 and 1.0, and the range is then checked on the float
  (rclpy checks no float range on an integer: ``timeouts.server 0`` used to be stored as 0).
  No other conversion: a float for an integer parameter, a string for a number, a number
  for a string or bool are refused.
- **range**: ``bounds`` inclusive, and ``step`` when it is not 0 (values ``low + n * step``).
- **read_only**: refused after start.
- **choices**: a string parameter with ``choices`` takes only those.
- **the node's own rule**: an optional ``check(name, value)`` hook raising ``ValueError``
  (the commander's ``default_user_place`` must be a knowledge-base section).

A change passes every rule or is refused whole (``successful=False``, value and descriptor
unchanged). The guard's reasons name the parameter, the value and what is accepted
(``parameter planner: 'dijkstra' is not accepted; use one of esni, astar``). rclpy applies
the descriptor before the guard runs, so type, range and read-only refusals mostly carry
rclpy's own reasons: ``Parameter timeouts.server out of range Min: 0.1, Max: 600.0, value:
0.0``, ``Trying to set a read-only parameter: home.``, and ``Wrong parameter type, expected
'Type.DOUBLE' got 'Type.STRING'`` (which names neither the parameter nor the value). The
guard checks all of them again, so that it states every rule itself and also refuses what
rclpy's tolerance at range edges lets through. A change that passed reaches the node's
``on_change(values)`` hook after rclpy has stored it, with floats for float parameters.
"""

import array
from dataclasses import dataclass
import math
from typing import Any, Callable, Optional

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import ParameterException
from rclpy.node import Node
from rclpy.parameter import Parameter

Check = Callable[[str, Any], None]
"""A node's own rule for a new value: ``check(name, value)`` raises ``ValueError`` to refuse."""
OnChange = Callable[[dict[str, Any]], None]
"""Called with ``{name: value}`` of the table's parameters a successful change set."""

_TYPE_WORDS = {
    Parameter.Type.BOOL: 'true or false', Parameter.Type.INTEGER: 'an integer',
    Parameter.Type.DOUBLE: 'a number', Parameter.Type.STRING: 'a string',
    Parameter.Type.BYTE_ARRAY: 'a list of bytes', Parameter.Type.BOOL_ARRAY: 'a list of bools',
    Parameter.Type.INTEGER_ARRAY: 'a list of integers',
    Parameter.Type.DOUBLE_ARRAY: 'a list of numbers',
    Parameter.Type.STRING_ARRAY: 'a list of strings',
}
_ARRAYS = {Parameter.Type.BYTE_ARRAY, Parameter.Type.BOOL_ARRAY, Parameter.Type.INTEGER_ARRAY,
           Parameter.Type.DOUBLE_ARRAY, Parameter.Type.STRING_ARRAY}
# Tolerance at range edges and steps: float rounding only. rclpy's own (Node.PARAM_REL_TOL,
# 1e-6, relative) lets 1000001.0 into a range that ends at 1e6; this refuses it.
_REL_TOL = 1e-9


@dataclass(frozen=True)
class Param:
    """
    One parameter: name (dots group), default, description with unit, optional constraints.

    ``default`` gives the type; a ``Parameter.Type`` instead declares the type without a
    value (``spawn``: an integer array, unset unless given).
    """

    name: str
    default: Any
    description: str
    bounds: Optional[tuple[float, float]] = None  # inclusive [low, high]
    read_only: bool = False
    choices: tuple[str, ...] = ()  # accepted strings, listed in the description
    step: float = 0  # with bounds: accepted values are low + n * step; 0: any

    @property
    def value_type(self) -> Parameter.Type:
        """Return the parameter's type, the one of its default."""
        if isinstance(self.default, Parameter.Type):
            return self.default
        return Parameter.Type.from_parameter_value(self.default)

    def descriptor(self) -> ParameterDescriptor:
        """Return the ParameterDescriptor that ``ros2 param describe`` shows."""
        description = self.description
        descriptor = ParameterDescriptor(read_only=self.read_only, type=self.value_type.value)
        if self.choices:
            descriptor.additional_constraints = f'one of: {", ".join(self.choices)}'
            description += f' ({descriptor.additional_constraints})'
        descriptor.description = description
        if self.bounds is not None:
            low, high = self.bounds
            if self.value_type == Parameter.Type.INTEGER:
                descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high),
                                                         step=int(self.step))]
            elif self.value_type == Parameter.Type.DOUBLE:
                descriptor.floating_point_range = [FloatingPointRange(
                    from_value=float(low), to_value=float(high), step=float(self.step))]
            else:
                raise TypeError(f'parameter {self.name}: bounds need a numeric default')
        return descriptor


def declare_parameters(node: Node, table: list[Param], check: Optional[Check] = None,
                       on_change: Optional[OnChange] = None) -> dict[str, Any]:
    """
    Declare every parameter of ``table`` on ``node``, guard later changes; return the values.

    A floating-point parameter also takes an integer (``sensor_radius:=2``), as users
    expect; its value is returned as a float. Bounds, steps and string choices are checked
    here, so the message is the same whatever the value's type. Then ``guard_parameters``
    registers the one set-parameters guard of the table (see the module docstring).

    :param check: the node's own rule for a change, ``check(name, value)``; not called here
        (the node checks its start values itself, when it has what the rule needs).
    :param on_change: called with ``{name: value}`` after a change was stored.
    :raises ValueError: naming the parameter, the value and what is accepted.
    """
    values = {}
    for param in table:
        values[param.name] = _declare(node, param)
    guard_parameters(node, table, check, on_change)
    return values


def _declare(node: Node, param: Param) -> Any:
    descriptor = param.descriptor()
    is_float = param.value_type == Parameter.Type.DOUBLE
    if is_float:
        # Declared loosely first, so that an integer override is taken, not refused by rclpy;
        # then typed (set_descriptor needs the parameter writable, so read-only comes last).
        loose = param.descriptor()
        loose.dynamic_typing, loose.read_only = True, False
    try:
        value = node.declare_parameter(param.name, param.default,
                                       loose if is_float else descriptor).value
    except ParameterException as error:
        raise ValueError(f'parameter {param.name}: {error}') from None
    value = checked_value(param, value)
    if is_float:
        node.set_descriptor(param.name, descriptor,
                            Parameter(param.name, value=value).get_parameter_value())
    return value


def guard_parameters(node: Node, table: list[Param], check: Optional[Check] = None,
                     on_change: Optional[OnChange] = None) -> None:
    """
    Check every change of a parameter of ``table`` on ``node``; ``declare_parameters`` calls it.

    Registers a pre-set callback (an integer for a floating-point parameter becomes a float;
    rclpy concatenates the lists of all pre-set callbacks, so a node has no other one), an
    on-set callback (type, range and step, read-only, choices, then ``check``) and, when
    ``on_change`` is given, a post-set callback that passes it the new values. Parameters
    not in ``table`` (rclpy's ``use_sim_time``) are left to rclpy and their descriptors.
    """
    guard = _Guard(table, check, on_change)
    node.add_pre_set_parameters_callback(guard.on_pre_set)
    node.add_on_set_parameters_callback(guard.on_set)
    if on_change is not None:
        node.add_post_set_parameters_callback(guard.on_post_set)


class _Guard:
    """The set-parameters callbacks of one parameter table."""

    def __init__(self, table: list[Param], check: Optional[Check], on_change: Optional[OnChange]):
        self._table = {param.name: param for param in table}
        self._check = check
        self._on_change = on_change

    def on_pre_set(self, parameters: list[Parameter]) -> list[Parameter]:
        return [self._converted(parameter) for parameter in parameters]

    def _converted(self, parameter: Parameter) -> Parameter:
        param = self._table.get(parameter.name)
        if param is not None and param.value_type == Parameter.Type.DOUBLE and \
                parameter.type_ == Parameter.Type.INTEGER:
            return Parameter(parameter.name, Parameter.Type.DOUBLE, float(parameter.value))
        return parameter

    def on_set(self, parameters: list[Parameter]) -> SetParametersResult:
        for parameter in parameters:
            param = self._table.get(parameter.name)
            if param is None:
                continue
            try:
                if param.read_only:
                    raise ValueError(f'parameter {param.name} is read-only: {parameter.value!r} '
                                     f'is not taken; set it at start ({param.name}:=VALUE)')
                value = checked_value(param, parameter.value)
                if self._check is not None:
                    self._check(param.name, value)
            except ValueError as error:
                return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def on_post_set(self, parameters: list[Parameter]) -> None:
        values = {parameter.name: parameter.value for parameter in parameters
                  if parameter.name in self._table}
        if values:
            self._on_change(values)


def checked_value(param: Param, value: Any) -> Any:
    """
    Return ``value`` as ``param`` takes it: an integer becomes a float for a float parameter.

    Checks the type (the default's), the bounds (inclusive, up to float rounding) and step,
    and the choices.

    :raises ValueError: naming the parameter, the value and what is accepted.
    """
    expected = param.value_type
    if value is None:
        if isinstance(param.default, Parameter.Type):
            return None  # declared by type and given no value
        raise ValueError(f'parameter {param.name}: it has no value; give '
                         f'{_TYPE_WORDS[expected]}')
    if expected == Parameter.Type.DOUBLE and not isinstance(value, bool) and \
            isinstance(value, int):
        value = float(value)
    if not _has_type(value, expected):
        raise ValueError(f'parameter {param.name}: {value!r} is not {_TYPE_WORDS[expected]}')
    check_bounds(param, value)
    check_choice(param, value)
    return value


def _has_type(value: Any, expected: Parameter.Type) -> bool:
    if expected in _ARRAYS and isinstance(value, (list, tuple, array.array)) and not value:
        return True  # an empty list is of every array type
    try:
        return Parameter.Type.from_parameter_value(value) == expected
    except TypeError:
        return False


def check_bounds(param: Param, value: Any) -> None:
    """Raise ValueError if ``param`` has bounds and ``value`` is outside them or off a step."""
    if param.bounds is None:
        return
    low, high = param.bounds
    if not (low <= value <= high or math.isclose(value, low, rel_tol=_REL_TOL)
            or math.isclose(value, high, rel_tol=_REL_TOL)):
        raise ValueError(f'parameter {param.name}: {value!r} is out of range; accepted: '
                         f'{low} to {high}')
    if param.step:
        steps = round((value - low) / param.step)
        if not math.isclose(low + steps * param.step, value, rel_tol=_REL_TOL):
            raise ValueError(f'parameter {param.name}: {value!r} is not on a step; accepted: '
                             f'{low} to {high} in steps of {param.step}')


def check_choice(param: Param, value: Any) -> None:
    """Raise ValueError if ``param`` has choices and ``value`` is not one of them."""
    if param.choices and value not in param.choices:
        raise ValueError(f'parameter {param.name}: {value!r} is not accepted; use one of '
                         f'{", ".join(param.choices)}')
