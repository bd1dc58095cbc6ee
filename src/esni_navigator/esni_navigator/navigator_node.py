"""
The navigator node: the ``esni/navigate`` action (esni_interfaces/action/Navigate).

``ros2 run esni_navigator navigator_node --ros-args --params-file config/navigator.yaml``

Subscribes (all latched) ``map`` (nav_msgs/OccupancyGrid), ``esni/sections``
(SectionMap), ``esni/section_graph`` (SectionGraph), ``esni/objects`` (ObjectArray) and
``esni/pose`` (PoseStamped: where the robot is). Moves the robot with the
``esni/sim/move`` service, one cell per call, and keeps its own copy of the robot cell
from each response. Publishes ``esni/plan`` (nav_msgs/Path, frame ``map``, cell centres;
latched; an empty path once a goal ends).

One goal runs at a time. A new goal **preempts** the running one: the old goal ends
aborted with ``PREEMPTED`` after its move in flight, then the new one plans from where the
robot is. **Cancel** is checked before every move (and during ``step_delay``): the goal
ends canceled with ``CANCELED``. A **refused move** (the sim says a wall or furniture is
in the way: the known map was wrong, or a door closed) marks that cell blocked in the
navigator's working map and replans from the robot's cell. So does a new ``map`` that
blocks a cell of the rest of the path (a door the explorer saw close), and, for an object
target, a new ``esni/objects`` that puts the object on another cell (people move things).
At most ``max_replans`` replans (then ``BLOCKED``). Blocked marks last until a new map of
another size arrives, or a map shows the cell free after one showed it not free (a door
that opened again).

**A home that changes.** The navigator keeps every cell any map showed free; one that was
free and is blocked now is a closed opening (``esni_navigator.doors``). A goal that is
UNREACHABLE on the known map but reachable with the closed openings open ends
``DOOR_CLOSED`` with a sentence a person understands: "the door between the kitchen and
the hall is closed". An object goal whose object the memory marks ``gone`` (seen missing
from its cell), at the start or on the way, ends ``OBJECT_GONE``: "the cup is not where I
last saw it, in the kitchen" (by name: the nearest one that is not gone is taken, and
OBJECT_GONE only when every one is).

Errors come back in the result: ``NO_MAP`` (no map, or no section map for the esni
planner or a section target), ``UNKNOWN_TARGET``, ``UNREACHABLE``, ``DOOR_CLOSED``,
``OBJECT_GONE``, ``INVALID_GOAL``, ``UNKNOWN_PLANNER``, ``SIM_UNAVAILABLE``, each with a
message naming the target, the cell or the service. A goal **waits for its inputs** up to
``input_wait`` first: a map, a pose on it, and (the memory of each node lags on its own)
the section map and the target, so ``NO_MAP`` and ``UNKNOWN_TARGET`` are final answers.
"""

from dataclasses import dataclass
import threading
import time
from typing import Any, Callable, Optional

from esni_core.codes import MoveError
from esni_core.grid import bfs_distances, Cell, direction_between, in_bounds
from esni_core.room_names import person_names, Rooms
from esni_interfaces.action import Navigate
from esni_interfaces.msg import ObjectArray, SectionGraph, SectionMap
from esni_interfaces.srv import Move
from esni_navigator.conversions import path_to_msg
from esni_navigator.doors import door_approach, explain_closed
from esni_navigator.errors import ErrorCode, PlanningError
from esni_navigator.planners import DEFAULT_PLANNER, plan_on, PLANNERS
from esni_navigator.sections import SectionLayout, sections_along
from esni_navigator.targets import gone_sentence, is_gone, resolve, SECTION_GOALS, Target
from esni_ros.conversions import (from_cell_msg, graph_from_msg, map_origin, object_from_msg,
                                  occupancy_to_grid, pose_to_cell, section_map_to_labels,
                                  to_cell_msg)
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import LATCHED
from esni_ros.services import call_with_timeout, wait_for_sim
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
import numpy as np
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.time import Time

PARAMETERS = [
    Param('planner', DEFAULT_PLANNER, "planner of goals that name none: esni (the paper's "
          'section planner) or astar (A* on /map, needs no section map)', choices=PLANNERS),
    Param('section_goal', 'inside', 'goal cell of a section target: inside = the cell '
          'farthest from its border, nearest = its cell nearest to the robot',
          choices=SECTION_GOALS),
    Param('move_timeout', 5.0, 'longest wait for the esni/sim/move service to appear or '
          'answer [s]', bounds=(0.1, 300.0)),
    Param('max_replans', 10, 'replans (after refused moves, maps that block the rest of the '
          'path, objects memory moved) before a goal ends BLOCKED',
          bounds=(0, 1000)),
    Param('feedback_rate', 10.0, 'highest rate of action feedback [Hz]', bounds=(0.1, 1000.0)),
    Param('input_wait', 2.0, 'how long a goal waits for its inputs: a map and a robot pose on '
          'it (a sim reset sends them one after the other), the section map and its target '
          '(an object or section just seen may reach the navigator after the goal), before it '
          'ends NO_MAP, SIM_UNAVAILABLE, UNREACHABLE or UNKNOWN_TARGET [s]',
          bounds=(0.0, 60.0)),
    Param('step_delay', 0.0, 'pause after each move, to watch the robot [s]; cancel and '
          'preemption still act at once', bounds=(0.0, 10.0)),
]

TARGET_KINDS = {Navigate.Goal.TARGET_SECTION: 'section', Navigate.Goal.TARGET_OBJECT: 'object',
                Navigate.Goal.TARGET_CELL: 'cell'}

# Sleep slice of step_delay, so that cancel and preemption are noticed at once.
_SLICE = 0.01
# Move refusals that say the target cell cannot be entered: it is marked blocked.
_BLOCKING = (MoveError.WALL, MoveError.FURNITURE, MoveError.OUT_OF_MAP)
# Errors that may only mean "not heard yet": a goal waits up to input_wait for news.
_WAIT_CODES = (ErrorCode.NO_MAP, ErrorCode.UNKNOWN_TARGET)


class _Stop(Exception):
    """The running goal must end now (canceled or preempted)."""

    def __init__(self, code: ErrorCode, message: str):
        super().__init__(message)
        self.code = code
        self.message = message


@dataclass
class _Snapshot:
    """The inputs of one plan, copied under the state lock."""

    walkable: np.ndarray
    layout: Optional[SectionLayout]
    objects: list
    info: Any
    ever_free: np.ndarray  # every cell a map showed free (closed doors: esni_navigator.doors)


class NavigatorNode(Node):
    """Plan on the known map and drive the simulated robot to a section, object or cell."""

    def __init__(self, **kwargs: Any):
        super().__init__('navigator', **kwargs)
        # All live: goals read them from _values at each use.
        self._values = declare_parameters(self, PARAMETERS, on_change=self._on_parameters)
        # Subscriptions write the state on their own group while goals read it: one lock.
        self._state_lock = threading.Lock()
        self._map: Optional[np.ndarray] = None
        self._info = None
        self._labels: Optional[np.ndarray] = None
        self._names: list[str] = []
        self._given_names: list[str] = []  # parallel to _names, or empty
        self._graph = None
        self._objects: list = []
        self._pose: Optional[PoseStamped] = None
        self._blocked: set[Cell] = set()
        self._ever_free: Optional[np.ndarray] = None  # every cell a map has shown free
        self._version = 0           # bumped by every input change; keys the layout cache
        self._layout_cache: tuple[int, Optional[SectionLayout]] = (-1, None)
        # The goal that owns the robot. A new goal replaces it (preemption); the motion lock
        # makes the new goal wait until the old one has made its last move.
        self._goal_lock = threading.Lock()
        self._current: Optional[ServerGoalHandle] = None
        self._motion_lock = threading.Lock()
        self._robot: Optional[Cell] = None  # set from move responses while a goal runs
        self._moved: Optional[tuple[Cell, Time]] = None  # last move response: cell, when
        self.replans = 0  # total replans (diagnostics, tests)

        inputs = MutuallyExclusiveCallbackGroup()
        self.create_subscription(OccupancyGrid, 'map', self._on_map, LATCHED,
                                 callback_group=inputs)
        self.create_subscription(SectionMap, 'esni/sections', self._on_sections, LATCHED,
                                 callback_group=inputs)
        self.create_subscription(SectionGraph, 'esni/section_graph', self._on_graph, LATCHED,
                                 callback_group=inputs)
        self.create_subscription(ObjectArray, 'esni/objects', self._on_objects, LATCHED,
                                 callback_group=inputs)
        self.create_subscription(PoseStamped, 'esni/pose', self._on_pose, LATCHED,
                                 callback_group=inputs)
        self._plan_pub = self.create_publisher(Path, 'esni/plan', LATCHED)
        # The goal thread waits for move responses: they must be handled on another thread.
        motion = ReentrantCallbackGroup()
        self._move_client = self.create_client(Move, 'esni/sim/move', callback_group=motion)
        self._action = ActionServer(self, Navigate, 'esni/navigate',
                                    execute_callback=self._execute,
                                    goal_callback=self._on_goal,
                                    handle_accepted_callback=self._on_accepted,
                                    cancel_callback=self._on_cancel,
                                    callback_group=motion)
        self.get_logger().info(f'ready: planner {self._values["planner"]}, section goal '
                               f'{self._values["section_goal"]}')

    # --- parameters -----------------------------------------------------------------------

    def _on_parameters(self, values: dict[str, Any]) -> None:
        """Take changed values (esni_ros.parameters has checked them)."""
        self._values.update(values)

    # --- inputs ---------------------------------------------------------------------------

    def _on_map(self, msg: OccupancyGrid) -> None:
        try:
            grid = occupancy_to_grid(msg)
        except ValueError as error:
            self.get_logger().warning(f'ignored a map: {error}')
            return
        with self._state_lock:
            if self._map is None or self._map.shape != grid.shape:
                self._blocked.clear()
                self._ever_free = np.zeros(grid.shape, dtype=bool)
                before = grid
            else:
                before = self._map
            # A blocked cell the map shows free after showing it not free: a door that was
            # closed has opened again, and the robot may try it.
            reopened = sorted(c for c in self._blocked
                              if grid[c[1], c[0]] == 0 and before[c[1], c[0]] != 0)
            self._blocked.difference_update(reopened)
            # A cell the map knew and does not know now: the explorer's memory was cleared (a
            # new world, a restart without its file), so it is no closed door.
            self._ever_free &= grid != -1
            self._ever_free |= grid == 0
            self._map, self._info = grid, msg.info
            self._version += 1
        if reopened:
            self.get_logger().info(f'the map shows {", ".join(map(str, reopened))} free again '
                                   '(a door opened?): no longer blocked')

    def _on_sections(self, msg: SectionMap) -> None:
        try:
            labels = section_map_to_labels(msg)
        except ValueError as error:
            self.get_logger().warning(f'ignored a section map: {error}')
            return
        with self._state_lock:
            self._labels, self._names = labels, list(msg.names)
            self._given_names = list(msg.given_names)
            self._version += 1

    def _on_graph(self, msg: SectionGraph) -> None:
        graph = graph_from_msg(msg)
        with self._state_lock:
            self._graph = graph
            self._version += 1

    def _on_objects(self, msg: ObjectArray) -> None:
        objects = [object_from_msg(obj) for obj in msg.objects]
        with self._state_lock:
            self._objects = objects

    def _on_pose(self, msg: PoseStamped) -> None:
        with self._state_lock:
            self._pose = msg

    # --- state ----------------------------------------------------------------------------

    def _robot_on_map(self) -> bool:
        """Return whether the start cell is known and on the map (call with the lock held)."""
        cell = self._start_cell()
        info = self._info
        return cell is not None and info is not None and \
            in_bounds(cell, (int(info.height), int(info.width)))

    def _start_cell(self) -> Optional[Cell]:
        """
        Return where the robot is when a goal starts (call with the state lock held).

        The cell of the last move response, unless a pose published after that response
        has arrived since (the robot was moved or the world reset by someone else): a pose
        still in flight from our own last move must not win over the response.
        """
        pose_cell = None
        if self._pose is not None and self._info is not None:
            pose_cell = pose_to_cell(self._pose, self._info.resolution, map_origin(self._info))
        if self._moved is None:
            return pose_cell
        cell, answered = self._moved
        if pose_cell is not None and Time.from_msg(self._pose.header.stamp) > answered:
            return pose_cell
        return cell

    def _snapshot(self, robot: Cell, needs_sections: bool) -> _Snapshot:
        """
        Copy what a plan needs; the robot's own cell counts as free.

        :raises PlanningError: NO_MAP naming what is missing.
        """
        with self._state_lock:
            if self._map is None:
                raise PlanningError(ErrorCode.NO_MAP, 'no map on /map yet')
            walkable = self._map == 0
            for x, y in self._blocked:
                walkable[y, x] = False
            if in_bounds(robot, walkable.shape):
                walkable[robot[1], robot[0]] = True
            layout = None
            have_sections = self._labels is not None and self._graph is not None
            if have_sections and self._labels.shape != walkable.shape:
                have_sections = False
                mismatch = (f'the section map is {self._labels.shape[1]}x'
                            f'{self._labels.shape[0]} but the map is {walkable.shape[1]}x'
                            f'{walkable.shape[0]}')
            else:
                mismatch = ''
            if have_sections:
                key = (self._version, robot)
                if self._layout_cache[0] == key:
                    layout = self._layout_cache[1]
                else:
                    layout = SectionLayout(walkable, self._labels, self._names, self._graph,
                                           self._given_names)
                    self._layout_cache = (key, layout)
            if needs_sections and layout is None:
                missing = mismatch or ('no section map on /esni/sections yet' if self._labels
                                       is None else 'no section graph on /esni/section_graph '
                                       'yet')
                raise PlanningError(ErrorCode.NO_MAP, f'{missing} (the astar planner needs '
                                    'only /map, and a cell or object target)')
            return _Snapshot(walkable, layout, list(self._objects), self._info,
                             self._ever_free.copy())

    # --- action ---------------------------------------------------------------------------

    def _on_goal(self, goal: Navigate.Goal) -> GoalResponse:
        # Every goal is accepted: a bad one ends aborted with an error code and a message,
        # which a rejection could not carry.
        return GoalResponse.ACCEPT

    def _on_accepted(self, goal_handle: ServerGoalHandle) -> None:
        with self._goal_lock:
            previous = self._current
            self._current = goal_handle
        if previous is not None and previous.is_active:
            self.get_logger().info('a new goal preempts the running one')
        goal_handle.execute()

    def _on_cancel(self, goal_handle: ServerGoalHandle) -> CancelResponse:
        return CancelResponse.ACCEPT

    def _check(self, goal_handle: ServerGoalHandle) -> None:
        """Raise _Stop if the goal was canceled or preempted."""
        if goal_handle.is_cancel_requested:
            raise _Stop(ErrorCode.CANCELED, 'canceled')
        with self._goal_lock:
            if self._current is not goal_handle:
                raise _Stop(ErrorCode.PREEMPTED, 'preempted by a new goal')

    def _execute(self, goal_handle: ServerGoalHandle) -> Navigate.Result:
        with self._motion_lock:
            return self._navigate(goal_handle)

    def _navigate(self, goal_handle: ServerGoalHandle) -> Navigate.Result:
        goal = goal_handle.request
        run = _Run(goal_handle)
        try:
            self._check(goal_handle)
            planner = goal.planner or self._values['planner']
            if planner not in PLANNERS:
                raise PlanningError(ErrorCode.UNKNOWN_PLANNER, f'unknown planner {planner!r}: '
                                    f'use one of {", ".join(PLANNERS)} (or empty for the '
                                    f'default, {self._values["planner"]})')
            kind = TARGET_KINDS.get(goal.target_type)
            if kind is None:
                raise PlanningError(ErrorCode.INVALID_GOAL, f'unknown target_type '
                                    f'{goal.target_type}: use 1 (SECTION), 2 (OBJECT) or 3 '
                                    '(CELL)')
            deadline = time.monotonic() + self._values['input_wait']
            have_map = self._wait_for_inputs(goal_handle, deadline)
            with self._state_lock:
                self._robot = self._start_cell()
            if not have_map:
                raise PlanningError(ErrorCode.NO_MAP, 'no map on /map yet')
            if self._robot is None:
                raise PlanningError(ErrorCode.SIM_UNAVAILABLE, 'no robot pose on /esni/pose '
                                    'yet')
            self._plan_when_known(run, planner, kind, goal, deadline)
            # An answered STAY (no step) first: answers to real moves then reach us.
            timeout = self._values['move_timeout']
            if wait_for_sim(self._move_client, timeout,
                            attempt_timeout=min(timeout, 1.0)) is None:
                raise PlanningError(ErrorCode.SIM_UNAVAILABLE, 'service /esni/sim/move is not '
                                    f'answering (waited {timeout:g} s)')
            run.visit(self._robot, run.layout)
            self._feedback(run, force=True)
            while True:
                while run.index < len(run.path) - 1:
                    self._check(goal_handle)
                    self._watch(run, planner, kind, goal)
                    if run.index < len(run.path) - 1:
                        self._step(run, planner, kind, goal)
                if kind == 'object' and run.door is None:
                    # What the last move showed: the object may be gone or elsewhere.
                    self._watch(run, planner, kind, goal)
                    if run.index < len(run.path) - 1:
                        continue
                if run.door is None or run.door_seen:
                    break
                # At the closed door: it is in sight now. Plan the goal again: through the
                # door if it opened meanwhile, else DOOR_CLOSED.
                run.door_seen = True
                self.get_logger().info(f'at the closed door ({run.door}): looking again')
                self._plan(run, planner, kind, goal)
            return self._finish(run, ErrorCode.NONE, '')
        except _Stop as stop:
            return self._finish(run, stop.code, stop.message)
        except PlanningError as error:
            return self._finish(run, error.code, error.message)
        except Exception as error:  # noqa: B902 (a goal must end with a result, whatever)
            self.get_logger().error(f'navigation failed: {type(error).__name__}: {error}')
            return self._finish(run, ErrorCode.INTERNAL,
                                f'internal error: {type(error).__name__}: {error}')

    def _wait_for_inputs(self, goal_handle: ServerGoalHandle, deadline: float) -> bool:
        """
        Wait until ``deadline`` for a map and a pose on it; return whether a map is there.

        A goal sent right after start-up must not fail while the latched inputs are still on
        their way, nor one sent right after a sim reset to another home while the new pose
        or map is (the robot cell off the map it has).
        """
        self._wait_until(goal_handle, deadline,
                         lambda: self._map is not None and self._robot_on_map())
        with self._state_lock:
            return self._map is not None

    def _wait_until(self, goal_handle: ServerGoalHandle, deadline: float,
                    ready: Callable[[], bool]) -> bool:
        """
        Poll ``ready()`` (under the state lock) until it holds or ``deadline`` passes.

        :returns: whether it held; cancel and preemption are checked between polls.
        :raises _Stop: when the goal is canceled or preempted meanwhile.
        """
        while True:
            with self._state_lock:
                if ready():
                    return True
            if time.monotonic() >= deadline:
                return False
            self._check(goal_handle)
            time.sleep(_SLICE)

    def _plan_when_known(self, run: '_Run', planner: str, kind: str, goal: Navigate.Goal,
                         deadline: float) -> None:
        """
        Plan the goal; on NO_MAP or UNKNOWN_TARGET try again on new inputs until ``deadline``.

        Memory reaches each node on its own: a goal for an object or section that its sender
        has just seen may arrive before the esni/objects or esni/sections message that names
        it, and one sent right after start-up before the first section map. This is the one
        wait for it (the commander sends a goal once).
        """
        while True:
            with self._state_lock:
                heard = (self._version, self._objects)
            try:
                self._plan(run, planner, kind, goal)
                return
            except PlanningError as error:
                if error.code not in _WAIT_CODES or time.monotonic() >= deadline:
                    raise
            self._wait_until(run.goal_handle, deadline, lambda: self._version != heard[0]
                             or self._objects is not heard[1])

    def _plan(self, run: '_Run', planner: str, kind: str, goal: Navigate.Goal) -> None:
        """Resolve the target and plan from the robot's cell; publish the plan."""
        robot = self._robot
        needs_sections = planner == 'esni' or kind == 'section'
        with self._state_lock:
            heard = (self._version, self._objects)
        snapshot = self._snapshot(robot, needs_sections)
        if not in_bounds(robot, snapshot.walkable.shape):
            raise PlanningError(ErrorCode.UNREACHABLE, f'the robot cell {robot} is outside the '
                                f'{snapshot.walkable.shape[1]}x{snapshot.walkable.shape[0]} '
                                'map')
        target = None
        try:
            target = self._resolve(snapshot, snapshot.walkable, robot, kind, goal)
            result = plan_on(planner, snapshot.walkable, snapshot.layout, robot, target.cell)
        except PlanningError as error:
            if error.code != ErrorCode.UNREACHABLE:
                raise
            approach = self._closed_door_target(run, snapshot, robot, kind, goal, target)
            if approach is None and target is not None:
                raise PlanningError(error.code, f'{target.description}: {error.message}')
            if approach is None:
                raise
            target = approach
            result = plan_on('astar', snapshot.walkable, snapshot.layout, robot, target.cell)
        run.target, run.plan, run.layout = target, result, snapshot.layout
        run.heard = heard  # what this plan knew: _watch looks at what came after
        run.path, run.index = result.path, 0
        run.planned_total = run.steps + result.length
        self._plan_pub.publish(path_to_msg(result.path, snapshot.info,
                                           self.get_clock().now().to_msg()))
        self.get_logger().info(
            f'{planner} plan to {target.description}, goal cell {target.cell}: '
            f'{result.length} moves'
            + (f' through {" -> ".join(result.section_path)}' if result.section_path else '')
            + (f' ({"; ".join(result.notes)})' if result.notes else ''))

    def _resolve(self, snapshot: _Snapshot, walkable: np.ndarray, robot: Cell, kind: str,
                 goal: Navigate.Goal) -> Target:
        """Resolve the goal's target on ``walkable`` (the known map, or it with doors open)."""
        return resolve(kind, walkable, snapshot.layout, snapshot.objects, robot,
                       name=goal.target_name, object_id=int(goal.object_id),
                       cell=from_cell_msg(goal.target_cell),
                       distances=bfs_distances(walkable, robot),
                       section_goal=self._values['section_goal'],
                       place=self._place(snapshot.layout))

    def _place(self, layout: Optional[SectionLayout]) -> Callable[[Cell], str]:
        """Return place(cell): ``in the kitchen``, the room as people call it ('' if none)."""
        said: dict[str, str] = {}

        def place(cell: Cell) -> str:
            if layout is None:
                return ''
            section = layout.section_of(cell)
            if not section:
                return ''
            if not said:
                said.update(person_names(Rooms.from_labels(layout.labels, layout.names,
                                                           given_names=layout.given_names)))
            return f'in {said.get(section, section.replace("_", " "))}'
        return place

    def _closed_door_target(self, run: '_Run', snapshot: _Snapshot, robot: Cell, kind: str,
                            goal: Navigate.Goal, target: Optional[Target]) -> Optional[Target]:
        """
        Return where to look at a closed door on the way, or raise DOOR_CLOSED.

        The target is resolved again on the map with every closed opening open when it
        could not be resolved on the known map (a section or an object behind the door).
        A door that the robot is not next to may have opened out of sight since it was seen
        shut: once per goal the robot goes to it first (the returned target), and the goal
        is planned again from there.

        :returns: None when no closed door is to blame (the caller raises UNREACHABLE).
        """
        layout = snapshot.layout
        found = explain_closed(snapshot.walkable, snapshot.ever_free, robot,
                               None if target is None else target.cell,
                               lambda walkable: self._resolve(snapshot, walkable, robot, kind,
                                                              goal).cell,
                               layout.labels if layout else None,
                               layout.names if layout else None,
                               layout.given_names if layout else None)
        if found is None:
            return None
        approach = None if run.door_seen else door_approach(snapshot.walkable, found, robot)
        if approach is not None:
            run.door = found.sentence
            self.get_logger().info(f'{found.sentence}: going to look at it from {approach}')
            return Target(approach, 'cell', description=f'the closed door at {approach}')
        cells = [cell for door in found.doors for cell in door.cells]
        what = target.description if target is not None else \
            f'{kind} {goal.target_name or goal.object_id}'
        self.get_logger().info(f'{what} is out of reach only because of closed openings at '
                               f'{", ".join(map(str, cells))}: {found.sentence}')
        raise PlanningError(ErrorCode.DOOR_CLOSED, found.sentence)

    def _watch(self, run: '_Run', planner: str, kind: str, goal: Navigate.Goal) -> None:
        """
        Before a move, look at what changed since the plan; replan or end if it matters.

        A map that blocks a cell of the rest of the path (a door closed) and an object
        target that memory moved are replanned; an object target that memory marks gone
        ends OBJECT_GONE (by name: the nearest one not gone is taken instead).
        """
        with self._state_lock:
            heard = (self._version, self._objects)
            if heard[0] == run.heard[0] and heard[1] is run.heard[1]:
                return
            run.heard = heard
            rest = run.path[run.index + 1:]
            shut = next((cell for cell in rest if cell in self._blocked or
                         not in_bounds(cell, self._map.shape) or
                         self._map[cell[1], cell[0]] != 0), None)
            target = run.target
            obj = None
            if kind == 'object' and target is not None:
                obj = next((o for o in self._objects if int(o.id) == target.object_id), None)
        if obj is not None and is_gone(obj):
            sentence = gone_sentence(obj.name, obj.cell, self._place(run.layout))
            self.get_logger().info(f'{target.description} is gone from there: {sentence}')
            if goal.object_id:
                raise PlanningError(ErrorCode.OBJECT_GONE, sentence)
            self._replan(run, planner, kind, goal, f'{target.description} is gone')
        elif obj is not None and tuple(obj.cell) != target.object_cell:
            self._replan(run, planner, kind, goal, f'{target.description} has moved to '
                         f'{tuple(obj.cell)}')
        elif shut is not None:
            self._replan(run, planner, kind, goal, f'the map now shows {shut} on the path '
                         'blocked (a door closed?)')

    def _step(self, run: '_Run', planner: str, kind: str, goal: Navigate.Goal) -> None:
        """Make one move along the plan; on a refusal mark the cell blocked and replan."""
        here, there = run.path[run.index], run.path[run.index + 1]
        request = Move.Request(direction=int(direction_between(here, there)))
        response = self._call_move(request)
        cell = from_cell_msg(response.cell)
        with self._state_lock:
            self._moved = (cell, self.get_clock().now())
        if response.success:
            run.steps += 1
            self._robot = cell
            run.visit(cell, run.layout)
            if cell == there:
                run.index += 1
            else:  # the sim put the robot elsewhere: plan again from there
                self._replan(run, planner, kind, goal, f'the robot is at {cell}, not {there}')
            self._feedback(run)
            self._pause(run.goal_handle)
            return
        self._robot = cell
        if cell == here and response.error_code in _BLOCKING:
            # Only a refusal from where we thought we were tells that ``there`` is blocked
            # (not an INTERNAL one: the sim failed, the cell may be free).
            with self._state_lock:
                self._blocked.add(there)
                self._version += 1
        self._replan(run, planner, kind, goal, f'move {here} -> {there} refused: '
                     f'{response.message}')

    def _replan(self, run: '_Run', planner: str, kind: str, goal: Navigate.Goal,
                why: str) -> None:
        run.replans += 1
        self.replans += 1
        if run.replans > self._values['max_replans']:
            raise PlanningError(ErrorCode.BLOCKED, f'{why}; gave up after '
                                f'{self._values["max_replans"]} replans to '
                                f'{run.target.description}')
        self.get_logger().info(f'{why}: replanning ({run.replans} of at most '
                               f'{self._values["max_replans"]})')
        self._plan(run, planner, kind, goal)

    def _call_move(self, request: Move.Request) -> Move.Response:
        """Call esni/sim/move and wait for the answer on another executor thread."""
        timeout = self._values['move_timeout']
        response = call_with_timeout(self._move_client, request, timeout)
        if response is None:
            raise PlanningError(ErrorCode.SIM_UNAVAILABLE, f'esni/sim/move did not answer '
                                f'within {timeout:g} s')
        return response

    def _pause(self, goal_handle: ServerGoalHandle) -> None:
        deadline = time.monotonic() + self._values['step_delay']
        while time.monotonic() < deadline:
            self._check(goal_handle)
            time.sleep(min(_SLICE, max(deadline - time.monotonic(), 0.0)))

    def _feedback(self, run: '_Run', force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - run.last_feedback < 1.0 / self._values['feedback_rate']:
            return
        run.last_feedback = now
        feedback = Navigate.Feedback()
        feedback.cell = to_cell_msg(self._robot)
        feedback.section = run.layout.section_of(self._robot) if run.layout else ''
        feedback.remaining_steps = max(len(run.path) - 1 - run.index, 0)
        feedback.section_path = list(run.plan.section_path) if run.plan else []
        run.goal_handle.publish_feedback(feedback)

    def _finish(self, run: '_Run', code: ErrorCode, message: str) -> Navigate.Result:
        goal_handle = run.goal_handle
        result = Navigate.Result()
        result.success = code == ErrorCode.NONE
        result.error_code = int(code)
        result.error_msg = message
        result.steps = run.steps
        result.section_path = run.sections
        result.path_length = float(run.planned_total)
        if self._robot is not None:
            result.final_cell = to_cell_msg(self._robot)
        if run.plan is not None and self._info is not None:
            self._plan_pub.publish(path_to_msg([], self._info, self.get_clock().now().to_msg()))
        with self._goal_lock:
            if self._current is goal_handle:
                self._current = None
        if not goal_handle.is_active:
            return result
        if code == ErrorCode.NONE:
            goal_handle.succeed()
            self.get_logger().info(f'reached {run.target.description}: the robot is at '
                                   f'{self._robot} after {run.steps} moves')
        elif code == ErrorCode.CANCELED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
            self.get_logger().info(f'canceled after {run.steps} moves at {self._robot}')
        else:
            goal_handle.abort()
            self.get_logger().warning(f'goal aborted ({code.name}): {message}')
        return result


class _Run:
    """The progress of one goal."""

    def __init__(self, goal_handle: ServerGoalHandle):
        self.goal_handle = goal_handle
        self.target = None
        self.plan = None
        self.layout: Optional[SectionLayout] = None
        self.path: list[Cell] = []
        self.index = 0
        self.steps = 0
        self.replans = 0
        self.planned_total = 0
        self.sections: list[str] = []
        self.last_feedback = 0.0
        self.heard: tuple = (-1, None)  # (input version, objects) the plan was made on
        self.door: Optional[str] = None  # the closed door it goes to look at, if any
        self.door_seen = False           # it stood at that door and planned again

    def visit(self, cell: Cell, layout: Optional[SectionLayout]) -> None:
        """Record the section of a cell the robot stood on."""
        if layout is None:
            return
        for name in sections_along([cell], layout):
            if not self.sections or self.sections[-1] != name:
                self.sections.append(name)


def main(args: Optional[list[str]] = None) -> int:
    """Run the navigator node until Ctrl-C."""
    return run_node(lambda: NavigatorNode(), args)


if __name__ == '__main__':
    import sys
    sys.exit(main())
