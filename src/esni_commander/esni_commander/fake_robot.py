"""
A small grid-world :class:`esni_commander.execution.Robot` for tests and dry runs.

Pure Python (numpy), no rclpy, no other node. The world is an ASCII plan (first line is
the top row): ``#`` a wall, a letter a free cell of that section (``sections`` maps letters
to names), ``.`` a free cell of no section. Objects lie on free cells; immovable ones
block movement like furniture. Its section map labels the free cells by their letter, with
a ``confidence`` per section name when a test sets one. The robot remembers the objects
listed as ``known``; an exploration reveals the others (all of them, or the first that
matches what it looks for).
Navigation walks a BFS path cell by cell and stops at once when the cancel event is set.
Refusals carry the error codes of the real nodes (``esni_core.codes``); faults are injected
per call kind (``fail``: the message, ``fail_codes``: its code) and observed through
``calls``.

A home that changes: ``move_object`` moves an object behind the robot's back (from
``on_move`` too, mid-task); memory keeps it where it was seen, marked ``gone`` when the
change was noticed, and an object goal to a cell that turns out empty ends
``OBJECT_GONE``. An exploration sees the moved object again (memory follows it). Cells in
``closed`` are a closed door: a goal that only they keep out of reach ends
``DOOR_CLOSED`` with ``door_sentence`` until the test opens the door (clears ``closed``).
"""

from dataclasses import dataclass, replace
from enum import IntEnum
import threading
from typing import Callable, Optional, Sequence

from esni_commander.execution import Hands, NavGoal, Outcome, Robot
from esni_core.agent_view import KnownObject
from esni_core.codes import DropError, NavigateError, PickupError
from esni_core.grid import bfs_distances, bfs_path, Cell, neighbours4
from esni_core.room_names import NO_SECTION, Rooms
import numpy as np


@dataclass
class FakeObject:
    """An object of the fake world."""

    id: int  # noqa: A003 (the field name of esni_interfaces/Object)
    name: str
    cell: Cell
    movable: bool = True
    category: str = ''

    def known(self, cell: Cell, gone: bool = False) -> KnownObject:
        """Return the object as the robot would remember it, lying at ``cell``."""
        return KnownObject(self.name, cell, self.movable, self.id, self.category, gone=gone)


class FakeRobot(Robot):
    """
    The robot of a tiny grid world, behind the executor's interface.

    :param plan: rows of the map, top row first.
    :param sections: section letter -> name.
    :param objects: the world's objects.
    :param robot: the robot's start cell.
    :param known: ids the robot remembers from the start; None: all of them.
    :param explore_cost: moves an exploration takes [steps].
    """

    def __init__(self, plan: Sequence[str], sections: dict[str, str],
                 objects: Sequence[FakeObject], robot: Cell,
                 known: Optional[Sequence[int]] = None, explore_cost: int = 10):
        rows = list(reversed(plan))
        self.height, self.width = len(rows), len(rows[0])
        self.walls = np.array([[char == '#' for char in row] for row in rows], dtype=bool)
        self.letters = rows
        self.sections = dict(sections)
        self.confidence: dict[str, float] = {}  # section name -> [1]; empty: not said
        self.world = {obj.id: replace(obj) for obj in objects}
        self.robot = robot
        self.known = set(self.world) if known is None else set(known)
        self.held: Optional[int] = None
        self.reports_hands = True            # False: a gripper that never reports
        self.explore_cost = explore_cost
        self.calls: list[tuple] = []         # (kind, argument) of every action call
        self.fail: dict[str, str] = {}       # call kind -> refusal message (one-shot if listed)
        self.fail_once: set[str] = set()     # kinds in ``fail`` that fail only once
        self.fail_codes: dict[str, IntEnum] = {}  # call kind -> the code of its ``fail``
        self.on_move: Optional[Callable[[int], None]] = None  # called after every move
        self.remembered: dict[int, Cell] = {}  # id -> where memory has it, if not its cell
        self.gone: set[int] = set()          # ids memory marks gone from ``remembered``
        self.closed: set[Cell] = set()       # the cells of a closed door
        self.door_sentence = 'the door between the kitchen and the bedroom is closed'
        self.steps = 0                       # moves made in total [steps]
        self._lock = threading.Lock()

    # --- the world ------------------------------------------------------------------------

    def move_object(self, object_id: int, cell: Cell, noticed: bool = True) -> None:
        """
        Move an object behind the robot's back; memory keeps it where it was seen.

        :param noticed: memory has seen the old cell empty (``gone``); False: memory does
            not know yet, and a goal there finds out on arrival.
        """
        with self._lock:
            obj = self.world[object_id]
            self.remembered.setdefault(object_id, obj.cell)
            obj.cell = cell
            if noticed:
                self.gone.add(object_id)

    def _see(self, object_id: int) -> None:
        """Memory sees the object where it truly is (call with the lock held)."""
        self.remembered.pop(object_id, None)
        self.gone.discard(object_id)

    def blocked(self) -> np.ndarray:
        """Return walls, immovable objects and closed door cells as a bool [y, x] array."""
        blocked = self.walls.copy()
        for x, y in self.closed:
            blocked[y, x] = True
        for obj in self.world.values():
            if not obj.movable:
                blocked[obj.cell[1], obj.cell[0]] = True
        return blocked

    def object_named(self, name: str) -> FakeObject:
        """Return the first object of that name."""
        return next(obj for obj in self.world.values() if obj.name == name)

    def cells_of(self, section: str) -> list[Cell]:
        """Return the free cells of a section, in (y, x) order."""
        letters = [letter for letter, name in self.sections.items() if name == section]
        blocked = self.blocked()
        return [(x, y) for y in range(self.height) for x in range(self.width)
                if self.letters[y][x] in letters and not blocked[y, x]]

    def _fails(self, kind: str) -> Optional[Outcome]:
        """Return the injected refusal of ``kind`` (message and code), or None."""
        message = self.fail.get(kind)
        if message is None:
            return None
        if kind in self.fail_once:
            del self.fail[kind]
        return Outcome(False, message, code=self.fail_codes.get(kind))

    # --- Robot ----------------------------------------------------------------------------

    def cell(self) -> Optional[Cell]:
        """Return the robot's cell."""
        return self.robot

    def objects(self) -> list[KnownObject]:
        """Return the remembered objects where they are now."""
        with self._lock:
            return [obj.known(self.robot if obj.id == self.held else
                              self.remembered.get(obj.id, obj.cell), obj.id in self.gone)
                    for obj in self.world.values() if obj.id in self.known]

    def hands(self) -> Hands:
        """Return what the robot truly holds (unknown when ``reports_hands`` is False)."""
        with self._lock:
            if not self.reports_hands:
                return Hands()
            if self.held is None:
                return Hands(known=True)
            obj = self.world[self.held]
            return Hands(True, obj.known(self.robot))

    def rooms(self) -> Rooms:
        """Return the sections of the letters on free cells, with ``confidence``."""
        names = list(dict.fromkeys(self.sections.values()))
        blocked = self.blocked()
        labels = np.full((self.height, self.width), NO_SECTION, dtype=np.int16)
        for y, row in enumerate(self.letters):
            for x, letter in enumerate(row):
                if letter in self.sections and not blocked[y, x]:
                    labels[y, x] = names.index(self.sections[letter])
        confidence = [self.confidence[name] for name in names] if self.confidence else None
        return Rooms.from_labels(labels, names, confidence)

    def known_map(self) -> Optional[np.ndarray]:
        """Return the true map: 0 free, 100 walls and furniture."""
        return np.where(self.blocked(), 100, 0).astype(np.int8)

    def section_at(self, cell: Cell) -> Optional[str]:
        """Return the section letter's name at ``cell``."""
        x, y = cell
        if not (0 <= x < self.width and 0 <= y < self.height):
            return None
        return self.sections.get(self.letters[y][x])

    def navigate(self, goal: NavGoal, cancel: threading.Event) -> Outcome:
        """Walk a BFS path to the goal's cell."""
        self.calls.append(('navigate', goal))
        refused = self._fails('navigate')
        if refused is not None:
            return refused
        walkable = ~self.blocked()
        walkable[self.robot[1], self.robot[0]] = True
        target = self._goal_cell(goal, walkable)
        if target is None:
            return Outcome(False, f'unknown target {goal} (UNKNOWN_TARGET)',
                           code=NavigateError.UNKNOWN_TARGET)
        if goal.kind == 'object' and goal.object_id in self.gone:
            return self._gone(goal.object_id, 0)
        path = bfs_path(walkable, self.robot, target)
        if path is None:
            opened = walkable.copy()
            for x, y in self.closed:
                opened[y, x] = True
            if self.closed and bfs_path(opened, self.robot, target) is not None:
                return Outcome(False, self.door_sentence, code=NavigateError.DOOR_CLOSED)
            return Outcome(False, f'no path from {self.robot} to {target} (UNREACHABLE)',
                           code=NavigateError.UNREACHABLE)
        steps = 0
        for cell in path[1:]:
            if cancel.is_set():
                return Outcome(False, 'canceled (CANCELED)', steps, canceled=True,
                               code=NavigateError.CANCELED)
            self.robot = cell
            steps += 1
            self.steps += 1
            if self.on_move is not None:
                self.on_move(self.steps)
            if goal.kind == 'object' and goal.object_id in self.gone:
                return self._gone(goal.object_id, steps)
        if goal.kind == 'object' and goal.object_id in self.remembered:
            with self._lock:
                self.gone.add(goal.object_id)  # it is not on the cell memory has it on
            return self._gone(goal.object_id, steps)
        return Outcome(True, '', steps)

    def _here(self) -> np.ndarray:
        here = np.zeros((self.height, self.width), dtype=bool)
        here[self.robot[1], self.robot[0]] = True
        return here

    def _gone(self, object_id: int, steps: int) -> Outcome:
        obj = self.world[object_id]
        cell = self.remembered.get(object_id, obj.cell)
        return Outcome(False, f'the {obj.name} is not where I last saw it, at {cell}', steps,
                       code=NavigateError.OBJECT_GONE)

    def _goal_cell(self, goal: NavGoal, walkable: np.ndarray) -> Optional[Cell]:
        if goal.kind == 'cell':
            return goal.cell
        if goal.kind == 'section':
            cells = self.cells_of(goal.name)
            return cells[len(cells) // 2] if cells else None
        obj = self.world.get(goal.object_id)
        if obj is None or obj.id not in self.known:
            return None
        cell = self.robot if obj.id == self.held else self.remembered.get(obj.id, obj.cell)
        if walkable[cell[1], cell[0]]:
            return cell
        distances = bfs_distances(walkable, self.robot)
        near = [n for n in neighbours4(cell, walkable.shape) if distances[n[1], n[0]] >= 0]
        return min(near, key=lambda n: distances[n[1], n[0]]) if near else None

    def explore(self, names: Sequence[str], max_steps: int, cancel: threading.Event,
                strategy: str = '') -> Outcome:
        """Reveal the first hidden or moved object matching ``names``, or every hidden one."""
        self.calls.append(('explore', tuple(names), strategy))
        refused = self._fails('explore')
        if refused is not None:
            return refused
        if cancel.is_set():
            return Outcome(False, 'canceled (CANCELED)', canceled=True)
        steps = min(self.explore_cost, max_steps)
        self.steps += steps
        hidden = [obj for obj in self.world.values() if obj.id not in self.known]
        # A moved object is seen again where the robot can reach it (not behind walls).
        reach = bfs_distances(~self.blocked() | self._here(), self.robot)
        moved = [obj for obj in self.world.values() if obj.id in self.remembered and any(
            reach[y, x] >= 0 for x, y in [obj.cell, *neighbours4(obj.cell, reach.shape)])]
        for obj in hidden + moved:
            if obj.name in names or obj.category in names:
                with self._lock:
                    self.known.add(obj.id)
                    self._see(obj.id)
                return Outcome(True, '', steps, seen=True)
        complete = steps < max_steps or not hidden
        if complete:
            self.known.update(obj.id for obj in hidden)
        return Outcome(True, '', steps, complete=complete)

    def pickup(self, object_id: int) -> Outcome:
        """Pick up an adjacent movable object by id."""
        self.calls.append(('pickup', object_id))
        refused = self._fails('pickup')
        if refused is not None:
            return refused
        obj = self.world.get(object_id)
        if obj is None:
            return Outcome(False, f'no object with id {object_id}', code=PickupError.NOT_FOUND)
        if not obj.movable:
            return Outcome(False, f'the {obj.name} (id {obj.id}) cannot be moved',
                           code=PickupError.IMMOVABLE)
        if self.held is not None:
            code = PickupError.ALREADY_HELD if self.held == obj.id else PickupError.HANDS_FULL
            return Outcome(False, f'already holding id {self.held}', code=code)
        if abs(obj.cell[0] - self.robot[0]) + abs(obj.cell[1] - self.robot[1]) > 1:
            return Outcome(False, f'the {obj.name} (id {obj.id}) at {obj.cell} is not on or '
                           f'next to the robot at {self.robot}', code=PickupError.NOT_ADJACENT)
        with self._lock:
            self.held = obj.id
            obj.cell = self.robot
        return Outcome(True, item=obj.known(self.robot))

    def drop(self, cell: Optional[Cell]) -> Outcome:
        """Put the held object on the robot's cell or a free 4-neighbour."""
        self.calls.append(('drop', cell))
        refused = self._fails('drop')
        if refused is not None:
            return refused
        if self.held is None:
            return Outcome(False, 'cannot drop: not holding anything', code=DropError.EMPTY_HANDS)
        target = self.robot if cell is None else cell
        if abs(target[0] - self.robot[0]) + abs(target[1] - self.robot[1]) > 1:
            return Outcome(False, f'{target} is not next to the robot',
                           code=DropError.NOT_ADJACENT)
        if self.blocked()[target[1], target[0]]:
            code = DropError.WALL if self.walls[target[1], target[0]] else DropError.FURNITURE
            return Outcome(False, f'{target} is a wall or furniture', code=code)
        others = [obj for obj in self.world.values()
                  if obj.id != self.held and obj.cell == target]
        if others:
            return Outcome(False, f'{target} already holds the {others[0].name}',
                           code=DropError.CELL_TAKEN)
        obj = self.world[self.held]
        with self._lock:
            obj.cell = target
            self.held = None
        return Outcome(True, item=obj.known(target))
