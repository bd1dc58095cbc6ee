"""Planning errors, with codes that mirror esni_interfaces/action/Navigate's error codes."""

import enum


class ErrorCode(enum.IntEnum):
    """The error codes of a Navigate result (same names and values as the action)."""

    NONE = 0
    UNKNOWN_TARGET = 1   # no such section, object or cell
    UNREACHABLE = 2      # known but no path on the known map
    NO_MAP = 3           # no map or section map yet
    UNKNOWN_PLANNER = 4
    BLOCKED = 5          # moves kept failing after replanning
    SIM_UNAVAILABLE = 6
    CANCELED = 7
    PREEMPTED = 8
    INVALID_GOAL = 9


class PlanningError(ValueError):
    """A goal that cannot be planned: an ``ErrorCode`` and a message naming what failed."""

    def __init__(self, code: ErrorCode, message: str):
        super().__init__(message)
        self.code = ErrorCode(code)
        self.message = message

    def __str__(self) -> str:
        return f'{self.code.name}: {self.message}'
