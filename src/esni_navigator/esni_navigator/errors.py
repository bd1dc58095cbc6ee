"""Planning errors, with the error codes of esni_interfaces/action/Navigate."""

from typing import Any

from esni_core.codes import NavigateError
from esni_core.grid import Cell, in_bounds

# The error codes of a Navigate result: esni_core.codes.NavigateError, under the name the
# navigator's modules use.
ErrorCode = NavigateError


class PlanningError(ValueError):
    """A goal that cannot be planned: an ``ErrorCode`` and a message naming what failed."""

    def __init__(self, code: ErrorCode, message: str):
        super().__init__(message)
        self.code = ErrorCode(code)
        self.message = message

    def __str__(self) -> str:
        return f'{self.code.name}: {self.message}'


def check_free_cell(walkable: Any, cell: Cell, what: str = 'cell') -> None:
    """
    Raise INVALID_GOAL unless ``cell`` lies on the map and is walkable there.

    :param walkable: bool ``[y, x]`` array of the known free cells.
    :param what: how the message names the cell (``goal cell``).
    :raises PlanningError: INVALID_GOAL, naming the cell and the map size.
    """
    height, width = walkable.shape
    if not in_bounds(cell, walkable.shape):
        raise PlanningError(ErrorCode.INVALID_GOAL, f'{what} {tuple(cell)} is outside the '
                            f'{width}x{height} map')
    if not walkable[cell[1], cell[0]]:
        raise PlanningError(ErrorCode.INVALID_GOAL, f'{what} {tuple(cell)} is not free on the '
                            'known map (wall, furniture or unknown)')
