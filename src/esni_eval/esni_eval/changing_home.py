"""
Tasks in a home that changes, in one process: the executor on the simulated world.

Pure Python, no rclpy. This is the whole robot of the ROS graph with the topics taken out,
for measuring many tasks quickly and deterministically:

- ``LiveWorld`` is what the sim node does around ``esni_sim.world.World``: after every
  move (and while the robot waits) the household (``esni_sim.household``) may move an
  object or open or close a door, and the observation is taken again when it did.
- ``InProcessRobot`` is the executor's ``Robot`` (``esni_commander.execution``) on it: the
  explorer's memory (``esni_explorer.memory``, with its negative evidence), its search
  strategies for ``explore``, and for ``navigate`` the navigator's own pieces (target
  resolution, planners, and ``esni_navigator.doors`` to say which door closed), driven cell
  by cell: a refused move marks the cell blocked and replans, an object the memory moves
  gets a new plan, one it marks gone ends ``OBJECT_GONE``. The navigator node does the
  same through topics and services.
- The robot's sections are segmented once from its map after exploration
  (``esni_segmentation``), as the segmentation node would.

``run_home`` draws seeded random tasks (Bring to the user's room, Find, Navigate to a
room), some impossible on purpose (an object the home does not hold; a room whose every
door the bench keeps shut), runs each with the executor and judges it by the world's truth.
"""

from dataclasses import dataclass, field, replace
import math
import random
import threading
from typing import Any, Callable, Optional, Sequence

from esni_commander.execution import (ExecutionResult, Executor, ExecutorConfig, Hands,
                                      NavGoal, Outcome, Robot)
from esni_core.agent_view import KnownObject
from esni_core.codes import NavigateError, TaskState
from esni_core.grid import bfs_distances, Cell, Direction, direction_between, neighbours4
from esni_core.knowledge import KnowledgeBase
from esni_core.room_names import kind, Rooms
from esni_explorer.exploration import explore, stop_when_seen
from esni_explorer.memory import AgentMemory
from esni_language.parser import ContextualQuery
from esni_language.plans import make_plan
from esni_navigator import doors as nav_doors
from esni_navigator.errors import PlanningError
from esni_navigator.planners import plan_on
from esni_navigator.sections import SectionLayout
from esni_navigator.targets import resolve
import numpy as np
from scipy import ndimage

STEPS_PER_SECOND = 2  # how many household steps pass per second the robot waits [1/s]


class LiveWorld:
    """
    The world and its household, as the sim node runs them: changes come after moves.

    :param world: an ``esni_sim.world.World``.
    :param household: its ``esni_sim.household.Household`` (None: a home that stands still).
    """

    def __init__(self, world: Any, household: Any = None):
        self.world = world
        self.household = household
        self.changes: list = []  # every WorldChange so far, in order
        self.ticks = 0  # household steps so far: moves and idle steps

    def observe(self) -> Any:
        """Return what the robot sees now."""
        return self.world.observe()

    def move(self, direction: Direction) -> Any:
        """Move; after a successful move let the household act, and look again if it did."""
        result = self.world.move(direction)
        if result.success and self._household_step():
            result = replace(result, observation=self.world.observe())
        return result

    def idle(self, steps: int) -> bool:
        """Let ``steps`` household steps pass, the robot standing still; return if any acted."""
        acted = False
        for _ in range(max(int(steps), 0)):
            acted |= self._household_step(idle=True)
        return acted

    def _household_step(self, idle: bool = False) -> bool:
        self.ticks += 1
        if self.household is None:
            return False
        changes = self.household.tick() if idle else self.household.after_step()
        self.changes.extend(changes)
        return bool(changes)


@dataclass
class RobotSettings:
    """How the in-process robot plans and searches (the navigator's and explorer's params)."""

    planner: str = 'esni'   # the navigator's defaults (config/navigator.yaml)
    max_replans: int = 10
    search_strategy: str = 'semantic'
    seed: int = 0


class InProcessRobot(Robot):
    """
    The executor's robot on a ``LiveWorld``: memory, search and navigation in-process.

    :param live: the world and its household.
    :param knowledge_base: the robot's knowledge base.
    :param memory: what the robot knows (explored before the tasks).
    :param segmentation: ``(labels, names, confidence)`` of the robot's section map.
    """

    def __init__(self, live: LiveWorld, knowledge_base: KnowledgeBase, memory: AgentMemory,
                 segmentation: tuple[np.ndarray, list[str], Optional[list[float]]],
                 settings: Optional[RobotSettings] = None):
        from esni_segmentation.graph import section_graph
        self.live = live
        self.world = live.world
        self.knowledge_base = knowledge_base
        self.memory = memory
        self.settings = settings or RobotSettings()
        self.labels, self.names, self.confidence = segmentation
        self.graph = section_graph(self.labels, self.names)
        self.ever_free = memory.walkable().copy()  # the navigator's memory of open cells
        self._layout: tuple[int, Optional[SectionLayout]] = (-1, None)
        self._search_seed = 0
        self.picked: list[int] = []  # ids picked up, in order (the judge's record)
        # The judge's truth, never the robot's: the true rooms and their section labels.
        self.truth_rooms, self.truth_room_labels = true_rooms(np.asarray(self.world.home.sections))

    # --- what the robot knows ---------------------------------------------------------------

    def _see(self, observation: Any) -> None:
        self.memory.update(observation)
        self._note_free()

    def _note_free(self) -> None:
        """Keep every cell the memory has shown free (what the navigator node keeps)."""
        self.ever_free |= self.memory.walkable()

    def cell(self) -> Optional[Cell]:
        """Return the robot's cell as its memory has it."""
        return self.memory.robot

    def objects(self) -> list[KnownObject]:
        """Return the object memory (gone ones included, marked)."""
        return [KnownObject(o.name, o.cell, o.movable, o.id, o.category, o.last_seen_step,
                            o.gone) for o in self.memory.objects.values()]

    def known_map(self) -> Optional[np.ndarray]:
        """Return a copy of the robot's occupancy."""
        return self.memory.occupancy.copy()

    def section_at(self, cell: Cell) -> Optional[str]:
        """Return the section of ``cell`` on the robot's section map."""
        height, width = self.labels.shape
        if not (0 <= cell[0] < width and 0 <= cell[1] < height):
            return None
        label = int(self.labels[cell[1], cell[0]])
        return self.names[label] if label >= 0 else None

    def filled_section_at(self, cell: Cell) -> Optional[str]:
        """Return the section of ``cell`` as the navigator fills the map (no cell unlabelled)."""
        label = int(self._layout_for(self._walkable()).filled[cell[1], cell[0]])
        return self.names[label] if label >= 0 else None

    def true_room(self, section: str) -> int:
        """Return the true room most of ``section`` lies in (the judge's; -1 for none)."""
        truth = self.truth_rooms[self.labels == self.names.index(section)]
        truth = truth[truth >= 0]
        return int(np.bincount(truth).argmax()) if truth.size else -1

    def rooms(self) -> Optional[Rooms]:
        """Return the rooms of the section map."""
        return Rooms.from_labels(self.labels, self.names, self.confidence)

    def hands(self) -> Hands:
        """Return what the gripper holds."""
        held = self.world.held
        return Hands(True, None if held is None else _known(held))

    def clock(self) -> float:
        """Return the robot's time [s]: moves and waits, counted in household steps."""
        return self.live.ticks / STEPS_PER_SECOND

    def wait(self, seconds: float, cancel: threading.Event) -> bool:
        """Stand still while time passes: the household acts; return whether canceled."""
        self.live.idle(max(1, math.ceil(seconds * STEPS_PER_SECOND)))
        self._see(self.world.observe())
        return cancel.is_set()

    # --- actions ----------------------------------------------------------------------------

    def _walkable(self) -> np.ndarray:
        walkable = self.memory.walkable()
        robot = self.memory.robot
        walkable[robot[1], robot[0]] = True
        return walkable

    def _layout_for(self, walkable: np.ndarray) -> SectionLayout:
        if self._layout[0] != self.memory.map_version:
            self._layout = (self.memory.map_version,
                            SectionLayout(walkable, self.labels, self.names, self.graph))
        return self._layout[1]

    def _plan(self, goal: NavGoal) -> tuple[Any, list[Cell]]:
        """Resolve and plan ``goal`` on the known map; raise PlanningError like the node."""
        walkable = self._walkable()
        layout = self._layout_for(walkable)
        robot = self.memory.robot
        if goal.kind == 'object':
            target_object = self.memory.objects.get(goal.object_id)
            if target_object is not None and target_object.gone:
                raise PlanningError(NavigateError.OBJECT_GONE,
                                    f'the {target_object.name} is not where I last saw it')
        objects = [o for o in self.memory.objects.values() if not o.gone]

        def resolve_on(cells: np.ndarray) -> Any:
            return resolve(goal.kind, cells, layout, objects, robot, name=goal.name,
                           object_id=goal.object_id, cell=goal.cell)

        target = None
        try:
            target = resolve_on(walkable)
            plan = plan_on(self.settings.planner, walkable, layout, robot, target.cell)
        except PlanningError as error:
            if error.code != NavigateError.UNREACHABLE:
                raise
            closed = nav_doors.explain_closed(
                walkable, self.ever_free, robot, None if target is None else target.cell,
                lambda cells: resolve_on(cells).cell, self.labels, self.names)
            if closed is not None:
                raise _DoorClosed(closed) from None
            raise
        return target, plan.path

    def navigate(self, goal: NavGoal, cancel: threading.Event) -> Outcome:
        """
        Drive to ``goal``, replanning on refusals and on what the memory learns.

        Behind a closed door, it first goes to look at the door (it may have opened out of
        sight), as the navigator node does.
        """
        outcome = self._drive(goal, cancel)
        if outcome.code is not NavigateError.DOOR_CLOSED or outcome.item is None:
            return outcome
        looked = self._drive(NavGoal('cell', cell=outcome.item.cell), cancel)
        if not looked.success:
            return replace(looked, steps=outcome.steps + looked.steps)
        again = self._drive(goal, cancel)
        return replace(again, steps=outcome.steps + looked.steps + again.steps, item=None)

    def _drive(self, goal: NavGoal, cancel: threading.Event) -> Outcome:
        """Drive to ``goal``; DOOR_CLOSED carries where to look at the door (as ``item``)."""
        steps = replans = 0
        while True:
            try:
                target, path = self._plan(goal)
            except _DoorClosed as closed:
                robot = self.memory.robot
                approach = nav_doors.door_approach(self._walkable(), closed.explanation, robot)
                look = None if approach is None else KnownObject('door', approach, False)
                return Outcome(False, closed.explanation.sentence, steps, item=look,
                               code=NavigateError.DOOR_CLOSED)
            except PlanningError as error:
                return Outcome(False, error.message, steps, code=NavigateError(error.code))
            watched = self.memory.objects.get(target.object_id) if target.object_id else None
            replan = False
            for index, (here, there) in enumerate(zip(path, path[1:]), start=1):
                if cancel.is_set():
                    return Outcome(False, 'canceled', steps, canceled=True,
                                   code=NavigateError.CANCELED)
                result = self.live.move(direction_between(here, there))
                self._see(result.observation)
                if not result.success:
                    self.memory.mark_blocked(there)
                    replan = True
                    break
                steps += 1
                if watched is not None:
                    now = self.memory.objects.get(watched.id)
                    if now.gone:
                        return Outcome(False, f'the {now.name} is not where I last saw it',
                                       steps, code=NavigateError.OBJECT_GONE)
                    if now.cell != watched.cell:
                        replan = True
                        break
                if any(self.memory.occupancy[y, x] != 0 for x, y in path[index + 1:]):
                    replan = True
                    break
            if not replan:
                return Outcome(True, '', steps)
            replans += 1
            if replans > self.settings.max_replans:
                return Outcome(False, f'moves kept failing; gave up after {replans - 1} '
                               'replans', steps, code=NavigateError.BLOCKED)

    def explore(self, names: Sequence[str], max_steps: int, cancel: threading.Event,
                strategy: str = '') -> Outcome:
        """Search for ``names`` with the explorer's search strategy until one is seen."""
        from esni_explorer.search import make_search
        wanted = list(names)
        seen = stop_when_seen(wanted)  # the explorer node's stop test for the goal

        self._search_seed += 1
        search = make_search(strategy or self.settings.search_strategy,
                             self.settings.seed + self._search_seed, wanted=wanted,
                             knowledge_base=self.knowledge_base,
                             sensor_radius=self.world.sensor_radius,
                             sections=lambda: (self.labels, self.names))
        result = explore(self.live, search, int(max_steps), memory=self.memory,
                         stop=lambda memory: cancel.is_set() or seen(memory),
                         on_step=lambda step, memory, move: self._note_free())
        return Outcome(True, '', result.steps, canceled=cancel.is_set(),
                       seen=seen(self.memory) and not cancel.is_set(), complete=result.complete)

    def pickup(self, object_id: int) -> Outcome:
        """Pick up by id."""
        result = self.world.pickup(int(object_id))
        if result.success:
            self.picked.append(int(object_id))
        self._see(self.world.observe())
        item = None if result.object is None else _known(result.object)
        return Outcome(result.success, result.message, item=item, code=result.code)

    def drop(self, cell: Optional[Cell]) -> Outcome:
        """Put the held object down."""
        result = self.world.drop(cell)
        self._see(self.world.observe())
        item = None if result.object is None else _known(result.object)
        return Outcome(result.success, result.message, item=item, code=result.code)


class _DoorClosed(Exception):
    """Only closed doors keep the goal out of reach: ``explanation`` says which."""

    def __init__(self, explanation: Any):
        super().__init__(explanation.sentence)
        self.explanation = explanation


def _known(obj: Any) -> KnownObject:
    return KnownObject(obj.name, obj.cell, obj.movable, obj.id, obj.category)


# --- tasks ------------------------------------------------------------------------------

@dataclass(frozen=True)
class TaskCase:
    """One drawn task: the query, where the user is, and what makes it impossible if so."""

    query: ContextualQuery
    user_room: str = ''       # the user's room (the robot's section id), for Bring
    impossible: str = ''      # '' possible; 'absent' object; 'sealed' room


@dataclass
class TaskOutcome:
    """How a task ended and how the truth judges it."""

    case: TaskCase
    state: TaskState
    message: str
    steps: int
    possible: bool
    success: bool            # judged by the truth
    true_reason: bool = True  # for a failure: the reason given is true
    why: str = ''            # the judge's note on a wrong outcome


@dataclass
class HomeRun:
    """Every task of one home, and what the household did meanwhile."""

    home: str
    outcomes: list[TaskOutcome] = field(default_factory=list)
    changes: int = 0
    doors_changed: int = 0
    # after a task: an object gone from the world, or still in the robot's hands (must be [])
    lost: list[str] = field(default_factory=list)
    hanging: int = 0  # tasks that did not end in a final state (must be 0)


def true_rooms(sections: np.ndarray) -> tuple[np.ndarray, list[int]]:
    """
    Return the true rooms: a room id per cell (-1 for none) and each room's section label.

    A room is a connected part of one true section (a home's two bedrooms are one section
    of its truth, and two rooms).
    """
    rooms = np.full(sections.shape, -1, dtype=np.int32)
    labels: list[int] = []
    for label in sorted(int(v) for v in np.unique(sections) if v >= 0):
        parts, count = ndimage.label(sections == label)
        for part in range(1, count + 1):
            rooms[parts == part] = len(labels)
            labels.append(label)
    return rooms, labels


def true_room_at(robot: 'InProcessRobot', cell: Cell) -> int:
    """
    Return the true room of ``cell``, -1 for none.

    A cell without one (a doorway, a cell next to furniture) takes its 4-neighbours' room
    when they agree on one.
    """
    rooms = robot.truth_rooms
    x, y = cell
    room = int(rooms[y, x])
    if room >= 0:
        return room
    around = {int(rooms[ny, nx]) for nx, ny in neighbours4(cell, rooms.shape)} - {-1}
    return around.pop() if len(around) == 1 else -1


def true_section_kind(world: Any, robot: 'InProcessRobot', cell: Cell) -> Optional[str]:
    """Return the kind of the true room of ``cell`` (``true_room_at``), or None."""
    room = true_room_at(robot, cell)
    return world.home.section_names[robot.truth_room_labels[room]] if room >= 0 else None


def true_reach(world: Any, start: Cell) -> np.ndarray:
    """Return the cells the robot can truly reach from ``start`` now (doors as they are)."""
    walkable = np.array(world.walkable, dtype=bool)
    walkable[start[1], start[0]] = True
    return bfs_distances(walkable, start) >= 0


def _next_to(reach: np.ndarray, cell: Cell) -> bool:
    return bool(reach[cell[1], cell[0]]) or any(reach[y, x]
                                                for x, y in neighbours4(cell, reach.shape))


def still_possible(world: Any, robot: InProcessRobot, case: TaskCase, start: Cell) -> bool:
    """Return whether the task's goal can be reached in the true world as it is now."""
    if case.impossible:
        return False
    reach = true_reach(world, start)
    query = case.query
    if query.kind == 'Navigate':
        room = np.isin(robot.labels, [robot.names.index(query.args[0])])
        return bool((room & reach).any())
    held = world.held.id if world.held is not None else None
    objects = [o for o in world.objects.values()
               if _matches(robot, o, query.args[0]) and (o.movable or query.kind == 'Find')]
    if not any(o.id == held or _next_to(reach, o.cell) for o in objects):
        return False
    if query.kind == 'Bring':
        room = np.isin(robot.labels, [robot.names.index(case.user_room)])
        return bool((room & reach).any())
    return True


def judge(world: Any, robot: InProcessRobot, case: TaskCase, result: ExecutionResult,
          carried: Optional[int], start: Cell) -> TaskOutcome:
    """
    Judge one ended task by the world's truth (the robot's words are not the truth).

    Possible means: the goal can be reached in the true world as it is at the end (a door
    the household closed meanwhile may have made it impossible). A failure's reason is true
    when the object is truly absent (not seen), or a door is truly closed and the goal
    truly cannot be reached (a closed door).
    """
    query = case.query
    possible = still_possible(world, robot, case, start)
    ok, true_reason, why = False, True, ''
    if result.state == TaskState.SUCCEEDED:
        robot_cell = world.robot
        if query.kind == 'Navigate':
            ok = in_room(world, robot, robot_cell, query.args[0])
            why = '' if ok else f'ended in {true_section_kind(world, robot, robot_cell)}'
        elif query.kind == 'Find':
            ok = any(_matches(robot, o, query.args[0]) and
                     abs(o.cell[0] - robot_cell[0]) + abs(o.cell[1] - robot_cell[1]) <= 1
                     for o in world.objects.values())
            why = '' if ok else 'no such object next to the robot'
        else:
            obj = world.objects.get(carried) if carried else None
            ok = (obj is not None and world.held is None and _matches(robot, obj, query.args[0])
                  and in_room(world, robot, obj.cell, case.user_room))
            lies = true_section_kind(world, robot, obj.cell) if obj is not None else None
            why = '' if ok else (f'the {obj.name} lies in {lies}' if obj is not None
                                 else 'nothing delivered')
        if not possible and ok:
            possible = True  # it was done: whatever the end state, it was possible
        elif not possible:
            true_reason, why = False, f'impossible, but it said it succeeded: {why}'
    elif possible:
        why = f'{result.state.name}: {result.message}'
    else:
        reason = result.reason
        exists = any(_matches(robot, o, query.args[0]) for o in world.objects.values())
        if case.impossible == 'absent':
            true_reason = reason.startswith('not seen') and not exists
        elif reason.startswith('not seen'):
            true_reason = True  # it is there, out of reach: truly not seen
        else:
            true_reason = bool(world.closed_doors) and 'closed' in result.message
        why = '' if true_reason else f'impossible, but said: {result.message}'
    return TaskOutcome(case, result.state, result.message, result.robot_steps, possible, ok,
                       true_reason, why)


def in_room(world: Any, robot: InProcessRobot, cell: Cell, section: str) -> bool:
    """
    Return whether ``cell`` is truly in the room the robot's ``section`` names.

    The truth decides where it names a room: one of the section's kind. Where it names none
    (a corridor, storage, space HouseExpo leaves untyped), it cannot contradict the robot's
    map, and the robot's section map (as its navigator fills it) decides.
    """
    room = true_room_at(robot, cell)
    if room < 0:
        return robot.filled_section_at(cell) == section
    label = robot.truth_room_labels[room]
    return room == robot.true_room(section) and \
        world.home.section_names[label] == kind(section)


def _matches(robot: InProcessRobot, obj: Any, target: str) -> bool:
    return robot.knowledge_base.matches(obj.name, obj.category, target)


def draw_case(rng: random.Random, world: Any, robot: InProcessRobot, kb: KnowledgeBase,
              sealed_room: Optional[str], absent_rate: float, sealed_rate: float) -> TaskCase:
    """Draw one task: mostly possible ones, some impossible on purpose."""
    movable = sorted({o.name for o in world.objects.values() if o.movable})
    rooms = [name for name in robot.names if name != sealed_room]
    roll = rng.random()
    if roll < absent_rate:
        absent = sorted(set(kb.movable_objects()) - {o.name for o in world.objects.values()})
        if absent:
            return TaskCase(ContextualQuery('Find', (rng.choice(absent),)), impossible='absent')
    if sealed_room is not None and roll < absent_rate + sealed_rate:
        return TaskCase(ContextualQuery('Navigate', (sealed_room,)), impossible='sealed')
    kind = rng.choice(('Bring', 'Bring', 'Find', 'Navigate'))
    if kind == 'Navigate':
        return TaskCase(ContextualQuery('Navigate', (rng.choice(rooms),)))
    name = rng.choice(movable)
    if kind == 'Find':
        return TaskCase(ContextualQuery('Find', (name,)))
    return TaskCase(ContextualQuery('Bring', (name, 'user')), user_room=rng.choice(rooms))


def sealable_room(world: Any, robot: InProcessRobot) -> tuple[Optional[str], list[str]]:
    """
    Return a room of the robot's map that its doors alone connect, and those doors.

    Closing them must cut the room off from the robot's cell in the true world; the room is
    the robot's section that holds most of the cells cut off. None when no room qualifies.
    """
    start = world.robot
    best: Optional[tuple[int, str, list[str]]] = None
    for door in sorted(world.doors, key=lambda d: d.name):
        group = [d.name for d in world.doors if set(d.sections) == set(door.sections)]
        for name in group:
            world.set_door(name, True)
        cut = world.walkable & ~true_reach(world, start)
        for name in group:
            world.set_door(name, False)
        labels = robot.labels[cut & (robot.labels >= 0)]
        if not labels.size:
            continue
        label = int(np.bincount(labels).argmax())
        room = robot.names[label]
        inside = robot.labels == label
        if (inside & cut).sum() < 0.9 * inside.sum():
            continue  # the cut-off part is not that room
        if best is None or len(group) < len(best[2]):
            best = (label, room, group)
    return (None, []) if best is None else (best[1], best[2])


def run_home(world: Any, kb: KnowledgeBase, changes: Any, tasks: int, seed: int,
             segment: Callable[[AgentMemory], tuple], *, absent_rate: float = 0.05,
             sealed_rate: float = 0.05, door_wait: float = 20.0,
             progress: Optional[Callable[[int, int], None]] = None) -> HomeRun:
    """
    Explore ``world`` while it stands still, then run ``tasks`` drawn tasks while it changes.

    :param changes: the household's ``esni_sim.household.ChangeConfig``; the doors of the
        sealed room are taken out of its ``doors`` (the bench alone opens and closes them).
    :param segment: ``memory -> (labels, names, confidence)``, the robot's section map.
    :param door_wait: the executor's bounded wait on a closed door [s].
    """
    from esni_explorer.strategies import make_strategy
    from esni_sim.household import Household
    live = LiveWorld(world)
    explored = explore(live, make_strategy('frontier', seed), 20000)
    robot = InProcessRobot(live, kb, explored.memory, segment(explored.memory),
                           RobotSettings(seed=seed))
    sealed_room, sealed_doors = sealable_room(world, robot)
    others = [door.name for door in world.doors if door.name not in sealed_doors]
    # No other door: none changes at random (an empty list would mean every door).
    live.household = Household(world, kb, replace(changes, doors=others) if others
                               else replace(changes, doors=(), door_rate=0.0))
    rng = random.Random(seed)
    config = ExecutorConfig(default_user_place=robot.names[0], memory_wait=0.0, hands_wait=0.0,
                            door_wait=door_wait)
    executor = Executor(robot, kb, config)
    run = HomeRun(str(world.home.name))
    count = len(world.objects)
    for index in range(tasks):
        case = draw_case(rng, world, robot, kb, sealed_room, absent_rate, sealed_rate)
        sealed = case.impossible == 'sealed'
        for door in sealed_doors:
            world.set_door(door, sealed)
        robot._see(world.observe())
        if case.user_room:
            executor.set_user_place(case.user_room)
        start = world.robot
        picked = len(robot.picked)
        result = executor.execute(make_plan(str(case.query), case.query, kb))
        carried = robot.picked[-1] if len(robot.picked) > picked else None
        run.outcomes.append(judge(world, robot, case, result, carried, start))
        run.hanging += not result.state.final
        if world.held is not None:
            run.lost.append(f'{case.query}: still holding the {world.held.name}')
        if len(world.objects) != count:
            run.lost.append(f'{case.query}: {count - len(world.objects)} objects gone')
        for door in sealed_doors:
            world.set_door(door, False)
        if progress is not None:
            progress(index + 1, tasks)
    run.changes = len(live.changes)
    run.doors_changed = sum(change.kind != 'moved' for change in live.changes)
    return run
