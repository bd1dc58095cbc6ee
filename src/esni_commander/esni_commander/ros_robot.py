"""
The executor's :class:`esni_commander.execution.Robot` over the ESNI nodes' ROS interfaces.

- where the robot is: ``esni/pose`` (latched, from the sim), converted to a cell with the
  geometry of ``map``;
- what it knows: ``map`` and ``esni/objects`` (latched, from the explorer, which follows
  every observation, also while the navigator drives), ``esni/sections`` (latched, from
  the segmentation node: labels, names and their confidence);
- what it holds: ``esni/held`` (latched, the sim's gripper report);
- what it does: the ``esni/navigate`` and ``esni/explore`` actions, the ``esni/sim/pickup``
  and ``esni/sim/drop`` services. Never ``esni/sim/ground_truth``: the commander knows only
  what the robot perceived.

Every call blocks the calling thread (the commander's worker, never an executor thread)
and waits for its answer on the node's executor threads, with a timeout: a server that is
not there, does not accept a goal, or does not answer in time ends the call with a message
saying which and how long it waited; so does a server that leaves the graph while its
goal runs (its process died). Moves are counted from the action results; when a
goal gives none (a timeout), from the pose changes seen meanwhile. Every answer's error
code becomes its ``esni_core.codes`` member (``esni_ros.codes.code_of``) in
``Outcome.code``: the executor decides on it, never on a node's text.
"""

from dataclasses import dataclass
import enum
import threading
import time
from typing import Any, Optional, Sequence

from action_msgs.msg import GoalStatus
from esni_commander.execution import Hands, NavGoal, Outcome, Robot
from esni_core.agent_view import KnownObject
from esni_core.codes import ExploreError, NavigateError
from esni_core.grid import Cell
from esni_core.room_names import Rooms
from esni_interfaces.action import Explore, Navigate
from esni_interfaces.msg import Object as ObjectMsg, ObjectArray, SectionMap
from esni_interfaces.srv import Drop, Pickup
from esni_ros.actions import ActionClient
from esni_ros.codes import code_of
from esni_ros.conversions import (map_origin, object_from_msg, occupancy_to_grid, pose_to_cell,
                                  section_map_to_labels, section_map_to_rooms, to_cell_msg)
from esni_ros.qos import LATCHED
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
import numpy as np
from rclpy.node import Node

_POLL = 0.05  # how often a waiting call looks at the cancel event [s]

_NAV_KINDS = {'section': Navigate.Goal.TARGET_SECTION, 'object': Navigate.Goal.TARGET_OBJECT,
              'cell': Navigate.Goal.TARGET_CELL}


class _Converted:
    """A message's conversion, made once per message (None for a malformed message)."""

    def __init__(self, convert):
        self._convert = convert
        self._msg: Any = None
        self._value: Any = None

    def of(self, msg: Any) -> Any:
        """Return the conversion of ``msg`` (call with the robot's lock)."""
        if msg is not self._msg:
            try:
                self._value = self._convert(msg)
            except ValueError:
                self._value = None  # wrong data length: as if no message had come
            self._msg = msg
        return self._value


@dataclass
class RobotSettings:
    """Timeouts and goal options (the commander's parameters)."""

    server_timeout: float = 5.0     # wait for an action server or service to appear [s]
    service_timeout: float = 5.0    # wait for a service answer or a goal acceptance [s]
    navigate_timeout: float = 300.0  # longest navigate goal [s]
    explore_timeout: float = 600.0  # longest explore goal [s]
    planner: str = ''               # navigate goals' planner; empty: the navigator's default
    explore_strategy: str = ''      # explore goals naming none; empty: the explorer's default


class RosRobot(Robot):
    """The robot as the ESNI nodes show it, for the commander's executor."""

    def __init__(self, node: Node, callback_group, settings: Optional[RobotSettings] = None):
        self._node = node
        self.settings = settings or RobotSettings()
        self._lock = threading.Lock()
        self._map_msg: Optional[OccupancyGrid] = None
        self._grid = _Converted(lambda msg: occupancy_to_grid(msg).astype(np.int8))
        self._sections_msg: Optional[SectionMap] = None
        self._labels = _Converted(section_map_to_labels)
        self._rooms = _Converted(section_map_to_rooms)
        self._pose: Optional[PoseStamped] = None
        self._last_cell: Optional[Cell] = None
        self._objects: list[KnownObject] = []
        self._hands = Hands()
        self.pose_moves = 0  # cells moved, summed over pose changes [steps]
        self.closing = False
        group = callback_group
        node.create_subscription(OccupancyGrid, 'map', self._on_map, LATCHED,
                                 callback_group=group)
        node.create_subscription(SectionMap, 'esni/sections', self._on_sections, LATCHED,
                                 callback_group=group)
        node.create_subscription(ObjectArray, 'esni/objects', self._on_objects, LATCHED,
                                 callback_group=group)
        node.create_subscription(PoseStamped, 'esni/pose', self._on_pose, LATCHED,
                                 callback_group=group)
        node.create_subscription(ObjectMsg, 'esni/held', self._on_held, LATCHED,
                                 callback_group=group)
        self._navigate = ActionClient(node, Navigate, 'esni/navigate', callback_group=group)
        self._explore = ActionClient(node, Explore, 'esni/explore', callback_group=group)
        self._pickup = node.create_client(Pickup, 'esni/sim/pickup', callback_group=group)
        self._drop = node.create_client(Drop, 'esni/sim/drop', callback_group=group)

    # --- inputs ---------------------------------------------------------------------------

    def _on_map(self, msg: OccupancyGrid) -> None:
        with self._lock:
            self._map_msg = msg
            self._update_cell()

    def _on_sections(self, msg: SectionMap) -> None:
        with self._lock:
            self._sections_msg = msg

    def _on_objects(self, msg: ObjectArray) -> None:
        objects = [object_from_msg(obj) for obj in msg.objects]
        with self._lock:
            self._objects = objects

    def _on_held(self, msg: ObjectMsg) -> None:
        hands = Hands(True, object_from_msg(msg) if msg.id else None)
        with self._lock:
            self._hands = hands

    def _on_pose(self, msg: PoseStamped) -> None:
        with self._lock:
            self._pose = msg
            self._update_cell()

    def _geometry(self):
        """Return the map geometry (resolution, origin), or None (call with the lock)."""
        for msg in (self._map_msg, self._sections_msg):
            if msg is not None and msg.info.resolution > 0:
                return msg.info.resolution, map_origin(msg.info)
        return None

    def _update_cell(self) -> None:
        geometry = self._geometry()
        if self._pose is None or geometry is None:
            return
        cell = pose_to_cell(self._pose, *geometry)
        if self._last_cell is not None and cell != self._last_cell:
            self.pose_moves += abs(cell[0] - self._last_cell[0]) + \
                abs(cell[1] - self._last_cell[1])
        self._last_cell = cell

    # --- what the robot knows -------------------------------------------------------------

    def cell(self) -> Optional[Cell]:
        """Return the robot's cell from the last pose, or None."""
        with self._lock:
            return self._last_cell

    def objects(self) -> list[KnownObject]:
        """Return the remembered objects of the last esni/objects."""
        with self._lock:
            return list(self._objects)

    def hands(self) -> Hands:
        """Return the last gripper report (unknown before the first)."""
        with self._lock:
            return self._hands

    def known_map(self) -> Optional[np.ndarray]:
        """Return a copy of the last map as int8 [y, x], or None."""
        with self._lock:
            msg = self._map_msg
            grid = None if msg is None else self._grid.of(msg)
            return None if grid is None else grid.copy()

    def rooms(self) -> Optional[Rooms]:
        """Return the sections of the last section map, or None."""
        with self._lock:
            msg = self._sections_msg
            return None if msg is None else self._rooms.of(msg)

    def section_at(self, cell: Cell) -> Optional[str]:
        """Return the section of ``cell`` on the last section map, or None."""
        with self._lock:
            msg = self._sections_msg
            if msg is None:
                return None
            labels = self._labels.of(msg)
            names = list(msg.names)
        if labels is None or not (0 <= cell[0] < labels.shape[1] and
                                  0 <= cell[1] < labels.shape[0]):
            return None
        label = int(labels[cell[1], cell[0]])
        return names[label] if 0 <= label < len(names) else None

    # --- actions --------------------------------------------------------------------------

    def navigate(self, goal: NavGoal, cancel: threading.Event) -> Outcome:
        """Send an esni/navigate goal and wait for its result."""
        request = Navigate.Goal(target_type=_NAV_KINDS[goal.kind], target_name=goal.name,
                                object_id=int(goal.object_id), planner=self.settings.planner)
        if goal.cell is not None:
            request.target_cell = to_cell_msg(goal.cell)
        moves = self.pose_moves
        result, status, failure = self._run_goal(
            self._navigate, request, self.settings.navigate_timeout, cancel, 'the navigator')
        if result is None:
            return Outcome(False, failure, self.pose_moves - moves, canceled=cancel.is_set())
        code, unknown = _code(result)
        canceled = status == GoalStatus.STATUS_CANCELED or code is NavigateError.CANCELED
        success = bool(result.success)
        return Outcome(success, '' if success else _said(result.error_msg, code, unknown),
                       int(result.steps), canceled=canceled, code=code)

    def explore(self, names: Sequence[str], max_steps: int, cancel: threading.Event,
                strategy: str = '') -> Outcome:
        """Send an esni/explore goal with ``strategy`` that stops once one of ``names`` is seen."""
        request = Explore.Goal(max_steps=int(max_steps),
                               strategy=strategy or self.settings.explore_strategy,
                               stop_when_seen=list(names))
        moves = self.pose_moves
        result, status, failure = self._run_goal(
            self._explore, request, self.settings.explore_timeout, cancel, 'the explorer')
        if result is None:
            return Outcome(False, failure, self.pose_moves - moves, canceled=cancel.is_set())
        code, unknown = _code(result)
        canceled = status == GoalStatus.STATUS_CANCELED or code is ExploreError.CANCELED
        success = code is ExploreError.NONE
        return Outcome(success, '' if success else _said(result.error_msg, code, unknown),
                       int(result.steps), canceled=canceled, seen=bool(result.target_seen),
                       complete=bool(result.complete), code=code)

    def pickup(self, object_id: int) -> Outcome:
        """Call esni/sim/pickup by id."""
        response, failure = self._call(self._pickup, Pickup.Request(id=int(object_id)),
                                       'the pickup service (esni/sim/pickup)')
        if response is None:
            return Outcome(False, failure)
        return _service_outcome(response)

    def drop(self, cell: Optional[Cell]) -> Outcome:
        """Call esni/sim/drop on the robot's cell (None) or on ``cell``."""
        request = Drop.Request(use_cell=cell is not None)
        if cell is not None:
            request.cell = to_cell_msg(cell)
        response, failure = self._call(self._drop, request, 'the drop service (esni/sim/drop)')
        if response is None:
            return Outcome(False, failure)
        return _service_outcome(response)

    # --- waiting --------------------------------------------------------------------------

    def _wait(self, future, timeout: float) -> bool:
        """Wait until ``future`` is done (True) or ``timeout`` [s] or shutdown (False)."""
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        deadline = time.monotonic() + timeout
        while not done.wait(_POLL):
            if self.closing or time.monotonic() > deadline:
                return False
        return True

    def _wait_for_server(self, ready, timeout: float,
                         cancel: Optional[threading.Event] = None) -> bool:
        deadline = time.monotonic() + timeout
        while not ready():
            if self.closing or time.monotonic() > deadline:
                return False
            if cancel is not None and cancel.is_set():
                return False
            time.sleep(_POLL)
        return True

    def _call(self, client, request, what: str) -> tuple[Any, str]:
        """Call a service; return (response, '') or (None, why not)."""
        settings = self.settings
        if not self._wait_for_server(client.service_is_ready, settings.server_timeout):
            return None, f'{what} is not available (waited {settings.server_timeout:g} s)'
        future = client.call_async(request)
        if not self._wait(future, settings.service_timeout) or future.result() is None:
            client.remove_pending_request(future)
            return None, f'{what} did not answer within {settings.service_timeout:g} s'
        return future.result(), ''

    def _run_goal(self, client: ActionClient, goal, timeout: float, cancel: threading.Event,
                  what: str) -> tuple[Any, int, str]:
        """
        Send ``goal``, wait for its result; cancel it when ``cancel`` is set.

        :returns: (result, status, '') or (None, status, why there is no result).
        """
        settings = self.settings
        unknown = GoalStatus.STATUS_UNKNOWN
        if not self._wait_for_server(client.server_is_ready, settings.server_timeout, cancel):
            if cancel.is_set():
                return None, GoalStatus.STATUS_CANCELED, 'canceled'
            return None, unknown, f'{what} is not available (waited ' \
                f'{settings.server_timeout:g} s)'
        sent = client.send_goal_async(goal)
        if not self._wait(sent, settings.service_timeout) or sent.result() is None:
            # Should it still be accepted later, cancel it then: the robot must not move
            # for a step that has already failed.
            sent.add_done_callback(_cancel_when_accepted)
            return None, unknown, f'{what} did not accept the goal within ' \
                f'{settings.service_timeout:g} s'
        handle = sent.result()
        if not handle.accepted:
            return None, unknown, f'{what} rejected the goal'
        result_future = handle.get_result_async()
        done = threading.Event()
        result_future.add_done_callback(lambda _: done.set())
        deadline = time.monotonic() + timeout
        cancel_deadline = None
        gone_since = None  # when the server left the graph (its process died)
        while not done.wait(_POLL):
            now = time.monotonic()
            if client.server_is_ready():
                gone_since = None
            elif gone_since is None:
                gone_since = now
            elif now - gone_since > settings.server_timeout:
                return None, unknown, f'{what} stopped answering (gone for ' \
                    f'{settings.server_timeout:g} s)'
            if cancel.is_set() and cancel_deadline is None:
                handle.cancel_goal_async()
                cancel_deadline = now + settings.service_timeout
            if self.closing:
                handle.cancel_goal_async()
                return None, unknown, 'the commander is shutting down'
            if cancel_deadline is not None and now > cancel_deadline:
                return None, GoalStatus.STATUS_CANCELED, f'{what} did not stop within ' \
                    f'{settings.service_timeout:g} s of the cancel'
            if now > deadline:
                handle.cancel_goal_async()
                return None, unknown, f'{what} did not finish within {timeout:g} s'
        response = result_future.result()
        if response is None:
            return None, unknown, f'{what} returned no result'
        return response.result, response.status, ''


def _code(msg: Any) -> tuple[Optional[enum.IntEnum], str]:
    """Return (the code of ``msg``, '') or (None, why not) for a value its enum lacks."""
    try:
        return code_of(msg), ''
    except ValueError as error:  # a node built from other interfaces: say so, do not crash
        return None, str(error)


# Codes whose error_msg is a sentence for a person ("the door between the kitchen and the
# hall is closed"): said as it is, without the code's name.
_SENTENCES = (NavigateError.DOOR_CLOSED, NavigateError.OBJECT_GONE)


def _said(error_msg: str, code: Optional[enum.IntEnum], unknown: str) -> str:
    """Return a failed goal's message, naming its code (``no path ... (UNREACHABLE)``)."""
    if code in _SENTENCES and error_msg:
        return error_msg
    return f'{error_msg} ({code.name if code is not None else unknown})'


def _service_outcome(response: Any) -> Outcome:
    """Return the Outcome of a Pickup or Drop response, with its error code."""
    code, unknown = _code(response)
    message = response.message if not unknown else f'{response.message} ({unknown})'
    return Outcome(bool(response.success), message, code=code,
                   item=object_from_msg(response.object) if response.success else None)


def _cancel_when_accepted(future) -> None:
    handle = future.result()
    if handle is not None and handle.accepted:
        handle.cancel_goal_async()
