"""Declare a node's parameters once, from a table, with descriptions and ranges."""

from dataclasses import dataclass
from typing import Any, Optional

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.node import Node


@dataclass(frozen=True)
class Param:
    """One parameter: name (dots group), default, description with unit, optional bounds."""

    name: str
    default: Any
    description: str
    bounds: Optional[tuple[float, float]] = None  # inclusive [low, high]
    read_only: bool = False
    choices: tuple[str, ...] = ()  # accepted strings, listed in the description

    def descriptor(self) -> ParameterDescriptor:
        """Return the ParameterDescriptor that ``ros2 param describe`` shows."""
        description = self.description
        if self.choices:
            description += f' (one of: {", ".join(self.choices)})'
        descriptor = ParameterDescriptor(description=description, read_only=self.read_only)
        if self.bounds is not None:
            low, high = self.bounds
            if isinstance(self.default, bool) or not isinstance(self.default, (int, float)):
                raise TypeError(f'parameter {self.name}: bounds need a numeric default')
            if isinstance(self.default, int):
                descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high),
                                                         step=0)]
            else:
                descriptor.floating_point_range = [FloatingPointRange(
                    from_value=float(low), to_value=float(high), step=0.0)]
        return descriptor


def declare_parameters(node: Node, table: list[Param]) -> dict[str, Any]:
    """
    Declare every parameter of ``table`` on ``node``; return their current values.

    A floating-point parameter also takes an integer (``sensor_radius:=2``), as users
    expect; its value is returned as a float. Bounds and string choices are checked here,
    so the message is the same whatever the value's type.

    :raises ValueError: naming the parameter, the value and what is accepted.
    """
    values = {}
    for param in table:
        descriptor = param.descriptor()
        descriptor.dynamic_typing = isinstance(param.default, float)
        try:
            value = node.declare_parameter(param.name, param.default, descriptor).value
        except ParameterException as error:
            raise ValueError(f'parameter {param.name}: {error}') from None
        values[param.name] = checked_value(param, value)
    return values


def checked_value(param: Param, value: Any) -> Any:
    """
    Return ``value`` as ``param`` takes it: an integer becomes a float for a float parameter.

    For set-parameter callbacks too: rclpy does not check a float range when the new value
    is an integer (``max_rate:=0``), this does.

    :raises ValueError: naming the parameter, the value and what is accepted.
    """
    if isinstance(param.default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f'parameter {param.name}: {value!r} is not a number')
        value = float(value)
    check_bounds(param, value)
    check_choice(param, value)
    return value


def check_bounds(param: Param, value: Any) -> None:
    """Raise ValueError if ``param`` has bounds and ``value`` lies outside them."""
    if param.bounds is not None and not param.bounds[0] <= value <= param.bounds[1]:
        low, high = param.bounds
        raise ValueError(f'parameter {param.name}: {value!r} is out of range; accepted: '
                         f'{low} to {high}')


def check_choice(param: Param, value: Any) -> None:
    """Raise ValueError if ``param`` has choices and ``value`` is not one of them."""
    if param.choices and value not in param.choices:
        raise ValueError(f'parameter {param.name}: {value!r} is not accepted; use one of '
                         f'{", ".join(param.choices)}')
