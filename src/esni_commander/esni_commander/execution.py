"""
Carry out a task plan, basic task by basic task, on a robot behind a small interface.

Pure Python (numpy), no rclpy. :class:`Robot` is everything the executor needs of the
world: where the robot is, what it remembers (objects, the known map, sections), and five
blocking actions (navigate, explore, pickup, drop). The commander node implements it with
ROS actions and services (:mod:`esni_commander.ros_robot`); tests implement it with a
grid-world fake.

What each basic task does (the paper's four, ``esni_language.plans``):

- ``find(o)``: the remembered object named ``o`` (or of category ``o``: ``fruit`` is any
  apple, banana or orange) nearest to the robot by path distance on the known map; objects
  this commander already delivered somewhere come last for a category, objects memory
  marks ``gone`` (the robot has since seen their cell without them) are never chosen. None
  known: explore with the ``find_strategy`` (``semantic``: the likeliest places first) and
  ``stop_when_seen=[o]`` for at most ``explore_max_steps``, then look again; still none:
  the task fails with "I could not find a computer: I have not seen one." When the only
  matches remembered are gone, the reply says so first: "I last saw the cup in the
  kitchen; it is not there any more, so I looked for it." An explorer that does not know
  the strategy (``UNKNOWN_STRATEGY``) is asked again with its default one.
- ``navigate(target)``: an object (the one ``find`` chose, else found now), a section,
  the user (the section the user last said they were in, else ``default_user_place``) or
  ``o origin`` (the cell ``o`` was picked up from). An object the navigator finds gone on
  the way (``OBJECT_GONE``: someone moved it) is searched for again from what the robot
  knows now, and driven to, at most ``max_searches`` times; then the step fails saying
  where it looked. A goal behind a closed door (``DOOR_CLOSED``) is tried again every
  ``door_retry_period`` for ``door_wait`` (a cancel ends the wait at once); then the step
  fails with the navigator's sentence: "the door between the kitchen and the hall is
  closed".
- ``pickup(o)``: the object ``find`` chose, by id; where it lay becomes ``o``'s origin.
- ``drop(o)``: on the robot's cell, or when that holds another object, on a free
  4-neighbour (same section first).

**Rooms** are decided in one place, ``Executor._room``, before anything moves: every room
the plan goes to (a section step, the user's place) is resolved on the section map
(``esni_core.room_names``: ``bedroom_2`` is the second bedroom, ``bedroom_next_to_bathroom``
the bedroom that touches a bathroom). A room the map does not have, several rooms for one
description, or a room the segmentation is less sure of than ``min_confidence``: the task
is REFUSED, nothing moves, and the reply says which room the robot thinks is meant and
why it will not guess ("I don't know a living room here. The large room next to the
kitchen has a sofa; is that it? ..."). Without a section map yet the name goes to the
navigator as it is (it waits for a map). Every sentence says a room as a person would
(``room_names.person_names``: "the bedroom next to the bathroom"), never by its id.

A failure ends the task with a sentence naming the step and the reason; a cancel (the
``cancel`` event) ends it after the robot's current move. Either way, what the robot
picked up for the task is put down where it stands, and the sentence says where.

What the robot holds is what its gripper reports (``Robot.hands``) whenever that report
disagrees with the executor's own pickups and drops for longer than a report can lag: a
commander that restarted while the robot carried something, a sim that restarted (empty
hands), an answer lost on the way. A task that picks something up first puts down what
the robot still holds from before, and says so.
"""

import abc
from dataclasses import dataclass, field, replace
import enum
import threading
import time
from typing import Any, Callable, Optional, Sequence

from esni_commander import replies
from esni_commander.replies import clause, could_not
from esni_core import room_names
from esni_core.agent_view import KnownObject
from esni_core.codes import DropError, ExploreError, NavigateError, PickupError, TaskState
from esni_core.grid import bfs_distances, Cell, neighbours4
from esni_core.knowledge import KnowledgeBase
from esni_core.reach import approach_distance
from esni_core.room_names import Rooms
from esni_language.plans import (BasicTask, DROP, FIND, NAVIGATE, PICKUP, TARGET_OBJECT,
                                 TARGET_ORIGIN, TARGET_SECTION, TARGET_USER, TaskPlan)
import numpy as np

FREE = 0  # known-map value of a free cell (OccupancyGrid convention)
_POLL = 0.05  # how often the object memory is looked at while waiting for it [s]


@dataclass(frozen=True)
class NavGoal:
    """Where to drive: a section (``name``), an object (``object_id``) or a ``cell``."""

    kind: str  # section, object or cell
    name: str = ''
    object_id: int = 0
    cell: Optional[Cell] = None


@dataclass(frozen=True)
class Outcome:
    """What one robot action did."""

    success: bool
    message: str = ''                      # why not (from the node), empty on success
    steps: int = 0                         # moves made [steps]
    canceled: bool = False                 # ended by the cancel event
    item: Optional[KnownObject] = None     # pickup / drop: the object as it now lies
    seen: bool = False                     # explore: a wanted object is remembered
    complete: bool = False                 # explore: nothing is left to explore
    # why not: the node's error code (esni_core.codes: NavigateError, DropError, ...); None
    # when no answer came (a timeout, a server that is not there)
    code: Optional[enum.IntEnum] = None


@dataclass(frozen=True)
class Hands:
    """What the robot's gripper reports holding."""

    known: bool = False                 # False until the first report
    item: Optional[KnownObject] = None  # None: empty hands


class Robot(abc.ABC):
    """What the executor needs of the robot and its memory; every call may block."""

    @abc.abstractmethod
    def cell(self) -> Optional[Cell]:
        """Return the robot's cell, or None while unknown."""

    @abc.abstractmethod
    def objects(self) -> list[KnownObject]:
        """Return what the robot remembers: its object memory."""

    @abc.abstractmethod
    def known_map(self) -> Optional[np.ndarray]:
        """Return the known occupancy, int8 ``[y, x]`` -1 unknown / 0 free / 100, or None."""

    @abc.abstractmethod
    def section_at(self, cell: Cell) -> Optional[str]:
        """Return the section the robot believes ``cell`` is in, or None."""

    @abc.abstractmethod
    def rooms(self) -> Optional[Rooms]:
        """Return the sections of the section map (ids, sizes, neighbours, confidence)."""

    @abc.abstractmethod
    def hands(self) -> Hands:
        """Return what the gripper reports holding now."""

    @abc.abstractmethod
    def navigate(self, goal: NavGoal, cancel: threading.Event) -> Outcome:
        """Drive to ``goal``; stop after the current move once ``cancel`` is set."""

    @abc.abstractmethod
    def explore(self, names: Sequence[str], max_steps: int, cancel: threading.Event,
                strategy: str = '') -> Outcome:
        """
        Explore until an object of ``names`` is remembered or ``max_steps`` moves.

        :param strategy: the explorer's search strategy (``semantic``, ``frontier``, …);
            empty: the robot's default.
        """

    def clock(self) -> float:
        """Return the robot's time [s]: what the executor's bounded waits count in."""
        return time.monotonic()

    def wait(self, seconds: float, cancel: threading.Event) -> bool:
        """Stand still for ``seconds`` while the home goes on; return True if canceled."""
        return cancel.wait(seconds)

    @abc.abstractmethod
    def pickup(self, object_id: int) -> Outcome:
        """Pick up the object ``object_id`` (on or next to the robot)."""

    @abc.abstractmethod
    def drop(self, cell: Optional[Cell]) -> Outcome:
        """Put the held object down on the robot's cell (None) or on a 4-neighbour."""


@dataclass
class ExecutorConfig:
    """Settings of the executor (the commander node's parameters)."""

    default_user_place: str = 'living_room'  # where the user is until they say [section]
    explore_max_steps: int = 2000             # step budget of one find's exploration [steps]
    memory_wait: float = 2.0                  # wait for a seen object to reach objects() [s]
    hands_wait: float = 1.0                   # longest lag of the gripper's report [s]
    min_confidence: float = 0.75  # least segmentation confidence to go to a room on [1]
    find_strategy: str = 'semantic'  # the explore strategy of a find's search ('': default)
    max_searches: int = 3         # searches again for an object found gone on the way
    door_wait: float = 30.0       # how long a goal behind a closed door is retried [s]
    door_retry_period: float = 5.0  # between those retries [s]


@dataclass(frozen=True)
class ExecutionResult:
    """How a plan ended: SUCCEEDED, FAILED, CANCELED or REFUSED, with the user's sentence."""

    state: TaskState  # SUCCEEDED, FAILED, CANCELED or REFUSED (a room in doubt: no move)
    message: str
    robot_steps: int
    failed_step: Optional[int] = None  # index of the basic task that failed
    reason: str = ''                   # the failure's cause, without the sentence around it

    @property
    def success(self) -> bool:
        """Return whether every basic task was done."""
        return self.state == TaskState.SUCCEEDED


# on_step(index, count, basic task, robot steps so far): a basic task begins.
StepListener = Callable[[int, int, BasicTask, int], None]


class StepFailed(Exception):
    """A basic task could not be done: ``sentence`` for the user, ``reason`` for programs."""

    def __init__(self, sentence: str, reason: str):
        super().__init__(sentence)
        self.sentence = sentence
        self.reason = reason


class _Canceled(Exception):
    """The cancel event was set."""


def _poll(run: '_Run', timeout: float, probe: Callable[[], Any]) -> Any:
    """
    Return ``probe()`` once it is truthy, or its last value after ``timeout`` [s].

    Memory reaches the executor a moment after the robot sees: this waits for it, every
    ``_POLL`` s, and a cancel ends the wait at once (``_Canceled``).
    """
    waited = 0.0
    while True:
        value = probe()
        if value or waited >= timeout:
            return value
        if run.cancel.wait(_POLL):
            raise _Canceled()
        waited += _POLL


@dataclass
class _Run:
    """The state of one plan's execution."""

    plan: TaskPlan
    cancel: threading.Event
    say: Callable[[str], None] = lambda sentence: None  # tell the user now, mid-task
    bindings: dict[str, KnownObject] = field(default_factory=dict)  # plan target -> object
    origins: dict[str, Cell] = field(default_factory=dict)          # where it was picked up
    picked: set[int] = field(default_factory=set)  # ids picked up for this task, still held
    drop_refused: bool = False  # every cell was refused: do not try again at the end
    notes: list[str] = field(default_factory=list)  # sentences that begin the reply
    steps: int = 0
    user_section: str = ''
    rooms: dict[str, str] = field(default_factory=dict)  # room reference -> its section id
    # (id, cell) of objects found gone there during this task (memory may lag behind)
    gone_at: set[tuple[int, Cell]] = field(default_factory=set)
    gone_noted: set[str] = field(default_factory=set)  # targets whose gone note was made


class Executor:
    """
    Execute task plans one at a time on ``robot``; remembers the user's place.

    ``execute`` runs on one worker thread; ``set_user_place`` and the cancel event may be
    used from any thread.
    """

    def __init__(self, robot: Robot, knowledge_base: KnowledgeBase,
                 config: Optional[ExecutorConfig] = None):
        self.robot = robot
        self.knowledge_base = knowledge_base
        self.config = config or ExecutorConfig()
        self._lock = threading.Lock()
        self._user_place: Optional[str] = None
        self.held: Optional[KnownObject] = None  # what the robot holds (its own pickups)
        self.delivered: set[int] = set()          # ids this executor put down on purpose

    # --- the user's place ---------------------------------------------------------------

    @property
    def user_place(self) -> str:
        """Return the section the user is in: the last one they said, else the default."""
        with self._lock:
            return self._user_place or self.config.default_user_place

    def set_user_place(self, section: str) -> None:
        """Remember that the user is in ``section``."""
        with self._lock:
            self._user_place = section

    # --- execution ----------------------------------------------------------------------

    def execute(self, plan: TaskPlan, cancel: Optional[threading.Event] = None,
                on_step: Optional[StepListener] = None,
                on_say: Optional[Callable[[str], None]] = None) -> ExecutionResult:
        """
        Run every basic task of ``plan`` in order; never raises for robot failures.

        :param cancel: set from another thread to stop the plan after the current move.
        :param on_step: called as each basic task begins.
        :param on_say: called with a sentence the user should hear before the task ends
            (the robot waits at a closed door; an object is not where it was last seen).
        :returns: SUCCEEDED, FAILED (naming the step and why), CANCELED, or REFUSED before
            any move (a room in doubt), with the reply.
        """
        run = _Run(plan, cancel or threading.Event(), on_say or (lambda sentence: None))
        try:
            self._check_rooms(run)
        except StepFailed as doubt:
            return ExecutionResult(TaskState.REFUSED, doubt.sentence, 0, reason=doubt.reason)
        handlers = {FIND: self._find, NAVIGATE: self._navigate, PICKUP: self._pickup,
                    DROP: self._drop}
        count = len(plan.steps)
        self._sync_hands()
        if self.held is not None and any(step.action == PICKUP for step in plan.steps):
            try:
                self._put_down_leftover(run)
            except StepFailed as failure:
                return self._failed(run, 0, failure)
        for index, step in enumerate(plan.steps):
            if run.cancel.is_set():
                return self._canceled(run)
            if on_step is not None:
                on_step(index, count, step, run.steps)
            handler = handlers.get(step.action)
            try:
                if handler is None:
                    raise StepFailed(replies.cannot_do(step.text, 'unknown basic task '
                                                       f'{step.action}'),
                                     f'unknown action {step.action}')
                handler(run, step)
            except _Canceled:
                return self._canceled(run)
            except StepFailed as failure:
                if run.cancel.is_set():  # e.g. a goal aborted because it was canceled
                    return self._canceled(run)
                return self._failed(run, index, failure)
        user_room = self._said(run.user_section) if run.user_section else ''
        message = replies.succeeded(run.plan, run.bindings, user_room, self._where,
                                    lambda ref: self._said(run.rooms.get(ref, ref)))
        return ExecutionResult(TaskState.SUCCEEDED, replies.with_notes(run.notes, message),
                               run.steps)

    # --- what the robot holds -----------------------------------------------------------

    def _sync_hands(self) -> None:
        """Believe the gripper's report once it has disagreed for ``hands_wait``."""
        waited = 0.0
        while True:
            hands = self.robot.hands()
            if not hands.known:
                return  # no report yet: own pickups and drops are all there is
            believed = self.held.id if self.held is not None else None
            sensed = hands.item.id if hands.item is not None else None
            if believed == sensed:
                return
            if waited >= self.config.hands_wait:
                self.held = hands.item
                return
            time.sleep(_POLL)
            waited += _POLL

    def _put_down_leftover(self, run: _Run) -> None:
        """Put down what the robot holds from before this task (a fault ended that one)."""
        name = self.held.name
        lies, reason = self._put_down(run)
        if lies is None and self.held is None:
            return  # the robot said its hands are empty (EMPTY_HANDS): a report was missed
        if lies is None:
            raise StepFailed(replies.leftover_kept(name, reason), reason)
        run.notes.append(replies.leftover_put_down(name, self._where(lies.cell)))

    # --- basic tasks --------------------------------------------------------------------

    def _find(self, run: _Run, step: BasicTask) -> None:
        run.bindings[step.target] = self._locate(run, step.target)

    def _locate(self, run: _Run, target: str) -> KnownObject:
        """Return the nearest remembered match of ``target``, exploring if none is known."""
        # An object the plan picks up must be movable ("electronics": not the tv).
        movable = any(step.action == PICKUP and step.target == target
                      for step in run.plan.steps)
        found = self._nearest(target, movable, run.gone_at)
        if found is not None:
            return found
        gone = self._gone_matches(target, movable, run.gone_at)
        if gone and target not in run.gone_noted:
            last = max(gone, key=lambda obj: (obj.last_seen_step, -obj.id))
            run.gone_noted.add(target)
            run.notes.append(replies.gone_so_looked(last.name, self._where(last.cell)))
            run.say(replies.gone_let_me_look(last.name, self._where(last.cell)))
        outcome = self._search(run, target)
        found = self._wait_for(target, movable, run,
                               self.config.memory_wait if outcome.seen else 0.0)
        if found is not None:
            return found
        kb = self.knowledge_base
        if gone:
            raise StepFailed(replies.not_found_again(gone[0].name, outcome.steps),
                             'gone and not seen again')
        if not outcome.success:
            why = clause(outcome.message)
            raise StepFailed(replies.not_found(target, kb, explore_error=why), why)
        if not outcome.complete and outcome.steps >= self.config.explore_max_steps:
            raise StepFailed(replies.not_found(target, kb, stopped_after=outcome.steps),
                             'not seen within the exploration budget')
        raise StepFailed(replies.not_found(target, kb), 'not seen')

    def _search(self, run: _Run, target: str) -> Outcome:
        """Explore for ``target`` with the find strategy (the default one if unknown)."""
        strategy = self.config.find_strategy
        budget = int(self.config.explore_max_steps)
        outcome = self.robot.explore([target], budget, run.cancel, strategy)
        if outcome.code is ExploreError.UNKNOWN_STRATEGY and strategy:
            run.steps += outcome.steps
            outcome = self.robot.explore([target], budget, run.cancel)  # an older explorer
        run.steps += outcome.steps
        if outcome.canceled or run.cancel.is_set():
            raise _Canceled()
        return outcome

    def _wait_for(self, target: str, movable: bool, run: _Run,
                  timeout: float) -> Optional[KnownObject]:
        """Look for ``target`` in memory until found or ``timeout`` [s] (memory may lag)."""
        return _poll(run, timeout, lambda: self._nearest(target, movable, run.gone_at))

    def _matches(self, obj: KnownObject, target: str) -> bool:
        return self.knowledge_base.matches(obj.name, obj.category, target)

    def _candidates(self, target: str, movable: bool) -> list[KnownObject]:
        """Return the remembered matches of ``target`` (movable ones only if asked), unheld."""
        held = self.held.id if self.held is not None else None
        return [obj for obj in self.robot.objects()
                if obj.id != held and self._matches(obj, target) and (obj.movable or not movable)]

    def _gone_matches(self, target: str, movable: bool,
                      gone_at: set[tuple[int, Cell]]) -> list[KnownObject]:
        """Return the matches of ``target`` that are gone from where memory has them."""
        return [obj for obj in self._candidates(target, movable)
                if obj.gone or (obj.id, tuple(obj.cell)) in gone_at]

    def _nearest(self, target: str, movable: bool = False,
                 gone_at: frozenset = frozenset()) -> Optional[KnownObject]:
        """Return the remembered match of ``target`` nearest by path, or None; never gone."""
        candidates = [obj for obj in self._candidates(target, movable)
                      if not obj.gone and (obj.id, tuple(obj.cell)) not in gone_at]
        if not candidates:
            return None
        robot = self.robot.cell()
        reach = self._reach(robot)
        category = target in self.knowledge_base.categories

        def rank(obj: KnownObject) -> tuple:
            # Where the navigator will stand (esni_core.reach), so nearest means nearest there.
            path = None if reach is None else approach_distance(*reach, obj.cell, obj.movable)
            straight = 0.0 if robot is None else float(np.hypot(obj.cell[0] - robot[0],
                                                                obj.cell[1] - robot[1]))
            return (category and obj.id in self.delivered, path is None,
                    path if path is not None else straight, straight, obj.id)

        return min(candidates, key=rank)

    def _reach(self, robot: Optional[Cell]) -> Optional[tuple[np.ndarray, np.ndarray]]:
        """Return ``(walkable, BFS distances from the robot)`` on the known map, or None."""
        known = self.robot.known_map()
        if robot is None or known is None:
            return None
        walkable = known == FREE
        if not (0 <= robot[0] < walkable.shape[1] and 0 <= robot[1] < walkable.shape[0]):
            return None
        walkable[robot[1], robot[0]] = True
        return walkable, bfs_distances(walkable, robot)

    def _navigate(self, run: _Run, step: BasicTask) -> None:
        if step.target_type == TARGET_OBJECT:
            self._navigate_to_object(run, step)
            return
        if step.target_type == TARGET_SECTION:
            section = self._room(run, step.target)
            goal, where = NavGoal('section', section), self._said(section)
        elif step.target_type == TARGET_USER:
            run.user_section = self._room(run, self.user_place)
            goal = NavGoal('section', run.user_section)
            where = replies.you_in(self._said(run.user_section))
        elif step.target_type == TARGET_ORIGIN:
            origin = run.origins.get(step.target)
            where = replies.where_was(step.target)
            if origin is None:
                raise StepFailed(could_not(f'go back to {where}', step.text,
                                           'I did not pick it up'), 'no origin')
            goal = NavGoal('cell', cell=origin)
        else:
            raise StepFailed(replies.cannot_do(step.text,
                                               f'unknown target type {step.target_type}'),
                             f'unknown target type {step.target_type}')
        outcome = self._drive(run, goal)
        if not outcome.success:
            why = clause(outcome.message)
            raise StepFailed(could_not(f'go to {where}', step.text, why), why)

    def _navigate_to_object(self, run: _Run, step: BasicTask) -> None:
        """Drive to the object; search again when it is gone from there (module docstring)."""
        looked: list[str] = []  # where it was found gone, as said
        while True:
            obj = run.bindings.get(step.target)
            if obj is None or (obj.id, tuple(obj.cell)) in run.gone_at:
                obj = self._locate(run, step.target)
            run.bindings[step.target] = obj
            outcome = self._drive(run, NavGoal('object', obj.name, obj.id))
            if outcome.success:
                # The navigator follows an object memory saw moved: where it lies now is
                # where the robot found it, and what the reply names.
                run.bindings[step.target] = self._remembered(obj)
                return
            if outcome.code is not NavigateError.OBJECT_GONE:
                why = clause(outcome.message)
                raise StepFailed(could_not(f'go to {replies.the(obj.name)}', step.text, why),
                                 why)
            # Someone moved it: memory has seen its cell empty. Search from what is known now.
            run.gone_at.add((obj.id, tuple(obj.cell)))
            looked.append(self._where(obj.cell))
            del run.bindings[step.target]
            if len(looked) > self.config.max_searches:
                why = replies.kept_moving(obj.name, looked)
                raise StepFailed(could_not(f'go to {replies.the(obj.name)}', step.text, why),
                                 'gone again after every search')

    def _drive(self, run: _Run, goal: NavGoal) -> Outcome:
        """Navigate; behind a closed door try again for ``door_wait`` (cancel: at once)."""
        deadline = None  # the wait begins when the robot first finds the door closed
        waited = False
        while True:
            # Sent once: the navigator waits for a target it has not heard of yet.
            outcome = self.robot.navigate(goal, run.cancel)
            run.steps += outcome.steps
            if outcome.canceled or run.cancel.is_set():
                raise _Canceled()
            if deadline is None and outcome.code is NavigateError.DOOR_CLOSED:
                deadline = self.robot.clock() + self.config.door_wait
            left = 0.0 if deadline is None else deadline - self.robot.clock()
            if outcome.code is not NavigateError.DOOR_CLOSED or left <= 0:
                if waited and outcome.code is NavigateError.DOOR_CLOSED:
                    return replace(outcome, message=replies.door_waited(
                        clause(outcome.message), self.config.door_wait))
                return outcome
            if not waited:
                run.say(replies.waiting_at_door(clause(outcome.message), self.config.door_wait))
            waited = True
            if self.robot.wait(min(self.config.door_retry_period, left), run.cancel):
                raise _Canceled()

    def _pickup(self, run: _Run, step: BasicTask) -> None:
        obj = run.bindings.get(step.target) or self._nearest(step.target, movable=True)
        if obj is None:
            raise StepFailed(could_not(f'pick up {replies.the(step.target)}', step.text,
                                       'I do not know where one is'), 'unknown object')
        doing = f'pick up {replies.the(obj.name)}'
        if self.held is not None:
            raise StepFailed(could_not(doing, step.text, 'I am already holding '
                                       f'{replies.the(self.held.name)}'), 'hands full')
        for attempt in range(self.config.max_searches + 1):
            # Where it lies now (memory follows every observation) is where it came from.
            now = self._remembered(obj)
            outcome = self.robot.pickup(obj.id)
            if outcome.success or outcome.code is not PickupError.NOT_ADJACENT or \
                    attempt == self.config.max_searches:
                break
            # Not next to the robot after all: someone took it as the robot arrived. Once
            # memory has seen that (it lags a little), go to it again or search for it.
            self._wait_for_news(obj, run)
            now = self._remembered(obj)
            if now.gone or now.cell == obj.cell:
                run.gone_at.add((obj.id, tuple(obj.cell)))
                run.bindings.pop(step.target, None)
            else:
                run.bindings[step.target] = now
            self._navigate_to_object(run, step)
            obj = run.bindings[step.target]
        if not outcome.success:
            why = clause(outcome.message)
            raise StepFailed(could_not(doing, step.text, why), why)
        self.held = outcome.item or now
        run.picked.add(self.held.id)
        run.origins[step.target] = now.cell
        run.origins.setdefault(obj.name, now.cell)
        run.bindings[step.target] = now

    def _remembered(self, obj: KnownObject) -> KnownObject:
        """Return ``obj`` as memory holds it now (itself when memory lost it)."""
        return next((known for known in self.robot.objects() if known.id == obj.id), obj)

    def _wait_for_news(self, obj: KnownObject, run: _Run) -> None:
        """Wait up to ``memory_wait`` for memory to see ``obj`` moved or gone."""
        def news() -> bool:
            now = self._remembered(obj)
            return now.gone or now.cell != obj.cell
        _poll(run, self.config.memory_wait, news)

    def _drop(self, run: _Run, step: BasicTask) -> None:
        if self.held is None:
            raise StepFailed(could_not(f'put {replies.the(step.target)} down', step.text,
                                       'I am not holding anything'), 'empty hands')
        held = self.held
        dropped, reason = self._put_down(run)
        if dropped is None:
            run.drop_refused = True
            raise StepFailed(could_not(f'put {replies.the(held.name)} down', step.text,
                                       reason), reason)
        self.delivered.add(held.id)

    def _put_down(self, run: _Run) -> tuple[Optional[KnownObject], str]:
        """
        Drop the held object on the robot's cell or a free neighbour.

        A drop refused with ``DropError.EMPTY_HANDS`` ends the attempts: the robot holds
        nothing, so the executor forgets what it believed held (``held`` becomes None).

        :returns: the object as it now lies (None if every cell was refused) and the last
            refusal.
        """
        held = self.held
        reason = 'no free cell next to me'
        crowded = True  # no cell tried, or each one refused as taken by another object
        for attempt in range(2):
            if attempt and not (crowded and self._step_aside(run, held)):
                break  # refused for another reason, or nowhere free to step to
            for cell in self._drop_cells(held):
                outcome = self.robot.drop(cell)
                if outcome.code is DropError.EMPTY_HANDS:
                    self.held = None  # a missed report, a restarted sim: the robot knows
                    run.picked.discard(held.id)
                    return None, 'I was not holding it'
                if outcome.success:
                    robot = self.robot.cell()
                    lies = outcome.item or replace(held, cell=cell or robot or held.cell)
                    self.held = None
                    run.picked.discard(held.id)
                    return lies, ''
                reason = clause(outcome.message)
                crowded &= outcome.code is DropError.CELL_TAKEN
        return None, reason

    def _step_aside(self, run: _Run, held: KnownObject) -> bool:
        """
        Go to the nearest free cell that holds nothing, in this room if it can; True if there.

        Where the robot stands, every cell may be taken (people leave things about): the
        object is then put down a few steps away rather than kept.
        """
        robot = self.robot.cell()
        reach = self._reach(robot)
        if reach is None:
            return False
        distances = reach[1]
        taken = {obj.cell for obj in self.robot.objects() if obj.id != held.id}
        spots = sorted((int(distances[y, x]), int(y), int(x))
                       for y, x in zip(*np.nonzero(distances > 0)))
        spots = [(x, y) for _, y, x in spots if (x, y) not in taken]
        if not spots:
            return False
        here = self.robot.section_at(robot)
        spot = next((cell for cell in spots if self.robot.section_at(cell) == here), spots[0])
        outcome = self.robot.navigate(NavGoal('cell', cell=spot), run.cancel)
        run.steps += outcome.steps
        return outcome.success

    def _drop_cells(self, held: KnownObject) -> list[Optional[Cell]]:
        """Return where to try to drop: None (the robot's cell), then free neighbours."""
        robot = self.robot.cell()
        if robot is None:
            return [None]
        taken = {obj.cell for obj in self.robot.objects() if obj.id != held.id}
        known = self.robot.known_map()
        cells: list[Optional[Cell]] = [] if robot in taken else [None]
        if known is not None:
            here = self.robot.section_at(robot)
            free = [cell for cell in neighbours4(robot, known.shape)
                    if known[cell[1], cell[0]] == FREE and cell not in taken]
            cells += sorted(free, key=lambda cell: self.robot.section_at(cell) != here)
        if robot in taken:
            cells.append(None)  # memory may be out of date: let the robot try
        return cells

    # --- rooms --------------------------------------------------------------------------

    def _check_rooms(self, run: _Run) -> None:
        """Resolve every room the plan goes to before anything moves (module docstring)."""
        for step in run.plan.steps:
            if step.action == NAVIGATE and step.target_type == TARGET_SECTION:
                self._room(run, step.target)
            elif step.action == NAVIGATE and step.target_type == TARGET_USER:
                self._room(run, self.user_place)

    def _room(self, run: _Run, reference: str) -> str:
        """
        Return the section id a room reference means; the one decision on rooms.

        Resolved once per task, so the room checked before the first move is the room
        driven to.

        :raises StepFailed: for a room the map does not have, several rooms it could be,
            or one the segmentation is less sure of than ``min_confidence``.
        """
        if reference in run.rooms:
            return run.rooms[reference]
        rooms = self.robot.rooms()
        if rooms is None or not rooms.names:
            # Nothing segmented yet (a new world): no evidence either way. The step checks
            # again when it runs, after a find may have explored; the navigator waits for a
            # section map.
            return reference
        ids = room_names.resolve(reference, rooms)
        names = room_names.person_names(rooms)
        if len(ids) > 1:
            raise StepFailed(replies.which_room(room_names.phrase(reference),
                                                [names[name] for name in ids]),
                             'ambiguous room')
        if not ids:
            guess = room_names.likeliest_room(room_names.reference_kind(reference), rooms,
                                              self._contents(), self.knowledge_base)
            said = None if guess is None else (
                room_names.describe(guess.name, rooms),
                replies.indefinite(guess.telling, self.knowledge_base), names[guess.name])
            raise StepFailed(replies.unknown_room(room_names.phrase(reference), said,
                                                  [names[name] for name in rooms.names]),
                             'unknown room')
        confidence = rooms.confidence.get(ids[0])
        if confidence is not None and confidence < self.config.min_confidence:
            raise StepFailed(replies.unsure_room(room_names.said(reference),
                                                 room_names.describe(ids[0], rooms),
                                                 confidence), 'unsure room')
        run.rooms[reference] = ids[0]
        return ids[0]

    def _contents(self) -> dict[str, list[str]]:
        """Return the names of the remembered objects in each section."""
        contents: dict[str, list[str]] = {}
        for obj in self.robot.objects():
            section = self._section_near(obj.cell)
            if section:
                contents.setdefault(section, []).append(obj.name)
        return contents

    def _section_near(self, cell: Cell) -> Optional[str]:
        """Return the section of ``cell``, else of a 4-neighbour, else None."""
        # Furniture cells have no section, nor has a cell seen a moment ago and not yet
        # segmented: their neighbours may.
        x, y = cell
        for near in ((x, y), (x, y + 1), (x, y - 1), (x - 1, y), (x + 1, y)):
            section = self.robot.section_at(near)
            if section:
                return section
        return None

    def _said(self, section: str) -> str:
        """Return what a person calls a section id (or a reference): never the id."""
        rooms = self.robot.rooms()
        if rooms is not None and section in rooms.names:
            return room_names.person_names(rooms)[section]
        return room_names.said(section)

    # --- endings ------------------------------------------------------------------------

    def _where(self, cell: Optional[Cell]) -> str:
        """Return how to say where ``cell`` is: its section, else the cell (``replies.place``)."""
        if cell is None:
            return replies.place(None, None)
        section = self._section_near(cell)
        return replies.place(self._said(section) if section else None, cell)

    def _hands(self, run: _Run) -> tuple[str, Optional[KnownObject], str]:
        """Put down what was picked up for this task: (its name, how it lies, why not)."""
        if self.held is None or self.held.id not in run.picked:
            return '', None, ''
        name = self.held.name
        if run.drop_refused:
            return name, None, 'every cell was refused'
        lies, reason = self._put_down(run)
        if lies is None and self.held is None:
            return '', None, ''  # its hands were empty (EMPTY_HANDS): nothing to put down
        return name, lies, reason

    def _failed(self, run: _Run, index: int, failure: StepFailed) -> ExecutionResult:
        name, lies, reason = self._hands(run)
        put_where = None if lies is None else self._where(lies.cell)
        message = replies.failed(failure.sentence, name, put_where, run.drop_refused, reason)
        return ExecutionResult(TaskState.FAILED, replies.with_notes(run.notes, message),
                               run.steps, index, failure.reason)

    def _canceled(self, run: _Run) -> ExecutionResult:
        name, lies, reason = self._hands(run)
        put_where = None if lies is None else self._where(lies.cell)
        stopped_where = self._where(self.robot.cell()) if not name else ''
        message = replies.canceled(stopped_where, name, put_where, reason)
        return ExecutionResult(TaskState.CANCELED, replies.with_notes(run.notes, message),
                               run.steps, reason='canceled')
