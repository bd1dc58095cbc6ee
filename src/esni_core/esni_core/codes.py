"""
The enumerations of ESNI's interfaces, as ``IntEnum`` types for pure code.

Pure Python, no rclpy, no messages: the executor, the task queue, the simulated world and
the planners decide on these members, never on bare ints or on another node's text. Each
enum mirrors one enumeration of ``esni_interfaces`` member for member (same names, same
values); ``esni_ros/test/test_codes.py`` fails when one drifts from its message, and
``esni_ros.codes`` is the one place where message fields become members and back.

| enum | message enumeration |
|---|---|
| ``TaskState`` | ``msg/TaskStatus`` ``state`` |
| ``ExecuteError`` | ``action/ExecuteTask`` result ``error_code`` |
| ``ExploreError`` | ``action/Explore`` result ``error_code`` |
| ``NavigateError`` | ``action/Navigate`` result ``error_code`` |
| ``MoveError`` | ``srv/Move`` response ``error_code`` |
| ``PickupError`` | ``srv/Pickup`` response ``error_code`` |
| ``DropError`` | ``srv/Drop`` response ``error_code`` |
| ``CorrectAction`` | ``srv/CorrectSections`` request ``action`` |
| ``CorrectError`` | ``srv/CorrectSections`` response ``error_code`` |

Members of different enums compare equal when their values do (they are ints): compare a
code with members of its own enum only.
"""

import enum


class TaskState(enum.IntEnum):
    """A command's state on ``esni/task_status`` (``TaskStatus.state``)."""

    ACCEPTED = 1   # parsed and queued
    STARTED = 2    # execution began
    RUNNING = 3    # a basic task began
    SUCCEEDED = 4  # every basic task done
    FAILED = 5     # a basic task failed
    CANCELED = 6   # stopped by the user
    REFUSED = 7    # not understood, the queue was full, or the room named is in doubt
    ASKING = 8     # waiting for the user to confirm what was heard

    @property
    def final(self) -> bool:
        """Return whether a task in this state is over."""
        return self in FINAL_STATES


FINAL_STATES = frozenset((TaskState.SUCCEEDED, TaskState.FAILED, TaskState.CANCELED,
                          TaskState.REFUSED))


class ExecuteError(enum.IntEnum):
    """Why an ``esni/execute`` goal failed (``ExecuteTask.Result.error_code``)."""

    NONE = 0
    NOT_UNDERSTOOD = 1  # the parser refused the command
    STEP_FAILED = 2     # a basic task failed
    CANCELED = 3
    QUEUE_FULL = 4
    UNSURE_ROOM = 5     # the room named is not on the map, or not surely: nothing moved
    NOT_CONFIRMED = 6   # asked to confirm, no answer came in time: nothing moved


class ExploreError(enum.IntEnum):
    """Why an ``esni/explore`` goal failed (``Explore.Result.error_code``)."""

    NONE = 0
    UNKNOWN_STRATEGY = 1
    INVALID_GOAL = 2
    SIM_UNAVAILABLE = 3
    CANCELED = 4
    MOVE_FAILED = 5


class NavigateError(enum.IntEnum):
    """Why an ``esni/navigate`` goal failed (``Navigate.Result.error_code``)."""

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
    INTERNAL = 10        # an unexpected error in the navigator (a bug)
    DOOR_CLOSED = 11     # reachable only through a door that is closed now
    OBJECT_GONE = 12     # the object is not where the robot last saw it


class MoveError(enum.IntEnum):
    """Why the sim refused a move (``Move.Response.error_code``)."""

    NONE = 0
    WALL = 1               # the target cell is a wall
    FURNITURE = 2          # the target cell holds furniture
    OUT_OF_MAP = 3         # the target cell is outside the map
    INVALID_DIRECTION = 4  # not UP, DOWN, LEFT, RIGHT or STAY
    INTERNAL = 5           # the sim failed unexpectedly (a bug)


class PickupError(enum.IntEnum):
    """Why the sim refused a pickup (``Pickup.Response.error_code``)."""

    NONE = 0
    NOT_FOUND = 1        # no object with that id or name
    INVALID_REQUEST = 2  # neither an id nor a name
    HANDS_FULL = 3       # already holding another object
    ALREADY_HELD = 4     # already holding this very object
    IMMOVABLE = 5        # furniture
    NOT_ADJACENT = 6     # not on the robot's cell or a 4-neighbour
    INTERNAL = 7         # the sim failed unexpectedly (a bug)


class DropError(enum.IntEnum):
    """Why the sim refused a drop (``Drop.Response.error_code``)."""

    NONE = 0
    EMPTY_HANDS = 1      # nothing is held
    NOT_ADJACENT = 2     # neither the robot's cell nor a 4-neighbour
    OUT_OF_MAP = 3
    WALL = 4
    FURNITURE = 5
    CELL_TAKEN = 6       # another object lies there
    INVALID_REQUEST = 7  # not a cell
    INTERNAL = 8         # the sim failed unexpectedly (a bug)


class CorrectAction(enum.IntEnum):
    """What a room map correction does (``CorrectSections.Request.action``)."""

    LIST = 0     # nothing: list the rooms and the corrections
    RENAME = 1   # a room gets a section kind or a given name
    MERGE = 2    # two rooms become one
    SPLIT = 3    # a room is cut in two along a line
    UNDO = 4     # the last correction is taken back
    CLEAR = 5    # every correction is taken back


class CorrectError(enum.IntEnum):
    """Why a room map correction was refused (``CorrectSections.Response.error_code``)."""

    NONE = 0
    INVALID_REQUEST = 1   # an unknown action, points and names both, a wrong room count
    NO_MAP = 2            # no segmentation yet
    UNKNOWN_ROOM = 3      # a room name not on the section map
    OFF_MAP = 4           # a point outside the map
    NO_ROOM_THERE = 5     # a point in no room
    BAD_NAME = 6          # an empty or too long name, or a section id
    BAD_LINE = 7          # a line that does not cut the room in two
    SAME_ROOM = 8         # a merge of a room with itself
    NOT_TOUCHING = 9      # a merge of rooms that share no border
    NOTHING_TO_UNDO = 10  # an undo without corrections
    NOT_SAVED = 11        # made, but its file could not be written


CODE_ENUMS = (TaskState, ExecuteError, ExploreError, NavigateError, MoveError, PickupError,
              DropError, CorrectAction, CorrectError)
