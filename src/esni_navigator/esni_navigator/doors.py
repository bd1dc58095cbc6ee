"""
Closed doors: openings the robot knew open and now finds shut, and how to say which.

Pure Python (numpy), no rclpy. The navigator keeps ``ever_free``, every cell any ``/map``
has shown free. A door that closes is a wall for the robot (the explorer marks it 100 once
it sees it; a move into it is refused before that, and the navigator marks it blocked), so
a **closed opening** is a cell that was free once and is not walkable now:
``ever_free & ~walkable``.

:func:`explain_unreachable` tells a goal that is unreachable because of closed openings
from one that is unreachable anyway:

1. No closed opening: None.
2. A cheapest path from the start to the nearest goal cell on ``walkable | closed``, where
   a path costs first the closed cells it enters, then its moves (Dijkstra, ties broken by
   Direction order): the fewest doors that must open again. No goal cell reachable even so:
   None (a wall, not a door, is in the way).
3. The doors are the connected (4-neighbour) groups of closed cells that path enters, in
   path order; each door's rooms are the sections of the path's cells just after and just
   before it (``sections.section_of``: a cell without a label takes the nearest labelled
   one's), the goal's side first, as in "the door between the kitchen and the hall".
4. The sentence names the rooms the way people do (``esni_core.room_names.person_names``):
   "the door between the kitchen and the hall is closed", "the doors between the kitchen
   and the hall and between the hall and the bedroom are closed"; a door with one room
   known "the door of the kitchen", none "the door at (12, 3)".
"""

from dataclasses import dataclass
import heapq
from typing import Callable, Iterable, Optional

from esni_core.grid import bfs_distances, Cell, in_bounds, neighbours4
from esni_core.room_names import person_names, Rooms
from esni_navigator.errors import PlanningError
from esni_navigator.sections import section_of
import numpy as np


@dataclass(frozen=True)
class ClosedDoor:
    """A closed door on the way: its cells and the sections on its two sides."""

    cells: tuple[Cell, ...]   # the connected closed cells, sorted by (y, x)
    sections: tuple[str, str]  # goal side, robot side; '' where no section is known


@dataclass(frozen=True)
class Explanation:
    """Why a goal is out of reach: the closed doors, and the sentence for a person."""

    doors: tuple[ClosedDoor, ...]
    sentence: str


def closed_openings(ever_free: np.ndarray, walkable: np.ndarray) -> np.ndarray:
    """Return the cells that were free once and are not walkable now (bool ``[y, x]``)."""
    if ever_free.shape != walkable.shape:
        raise ValueError(f'ever_free is {ever_free.shape[1]}x{ever_free.shape[0]} but the map '
                         f'is {walkable.shape[1]}x{walkable.shape[0]}')
    return ever_free & ~walkable


def explain_unreachable(walkable: np.ndarray, ever_free: np.ndarray, start: Cell,
                        goals: Iterable[Cell], labels: Optional[np.ndarray] = None,
                        names: Optional[list[str]] = None,
                        given_names: Optional[list[str]] = None) -> Optional[Explanation]:
    """
    Return the closed doors that keep ``start`` from every goal cell, or None.

    :param walkable: bool ``[y, x]``: where the robot may go now.
    :param ever_free: bool ``[y, x]``: every cell a map has shown free.
    :param goals: the goal cells (any one will do).
    :param labels: int16 ``[y, x]`` section labels (-1 none), to name the rooms; None: by cell.
    :param names: the section names of the labels.
    :param given_names: the names the person gave them, parallel to ``names`` ('' none).
    :returns: None when nothing was closed or the goal is out of reach even with every
        closed opening open (module docstring).
    """
    closed = closed_openings(ever_free, walkable)
    goal_set = {(int(x), int(y)) for x, y in goals if in_bounds((x, y), walkable.shape)}
    if not closed.any() or not goal_set or not in_bounds(start, walkable.shape):
        return None
    path = _fewest_doors_path(walkable, closed, start, goal_set)
    if path is None or not any(closed[y, x] for x, y in path):
        return None
    doors = _doors_on(path, closed, walkable, labels, names)
    said = {}
    if labels is not None and names:
        said = person_names(Rooms.from_labels(labels, names, given_names=given_names))
    return Explanation(tuple(doors), door_sentence(doors, said))


def explain_closed(walkable: np.ndarray, ever_free: np.ndarray, start: Cell,
                   goal: Optional[Cell], resolve_goal: Callable[[np.ndarray], Cell],
                   labels: Optional[np.ndarray] = None,
                   names: Optional[list[str]] = None,
                   given_names: Optional[list[str]] = None) -> Optional[Explanation]:
    """
    Return the closed doors that keep ``start`` from a goal that planning found unreachable.

    The goal cell may be unknown (None) because the target itself could not be resolved on
    the known map (a section or an object behind the door): it is then resolved again with
    ``resolve_goal`` on the map with every closed opening open. The navigator node and the
    in-process robot of the benches both decide DOOR_CLOSED here.

    :param resolve_goal: ``walkable -> goal cell``; raises ``PlanningError`` when it cannot.
    :returns: None when no closed opening is to blame.
    """
    closed = closed_openings(ever_free, walkable)
    if not closed.any():
        return None
    if goal is None:
        try:
            goal = resolve_goal(walkable | closed)
        except PlanningError:
            return None
    return explain_unreachable(walkable, ever_free, start, [goal], labels, names, given_names)


def door_approach(walkable: np.ndarray, explanation: Explanation, start: Cell) -> Optional[Cell]:
    """
    Return where to stand to look at the first closed door on the way, or None if there.

    A door is seen closed when the robot passed it; it may have opened since, out of sight.
    The cell is the reachable free 4-neighbour of the door nearest to ``start`` (by path);
    None when ``start`` is already next to the door, or no neighbour can be reached.
    """
    if not explanation.doors:
        return None
    door = explanation.doors[0]
    height, width = walkable.shape
    around = {cell for x, y in door.cells for cell in neighbours4((x, y), (height, width))
              if walkable[cell[1], cell[0]]}
    if start in around or start in door.cells:
        return None
    distances = bfs_distances(walkable, start)
    reachable = [cell for cell in around if distances[cell[1], cell[0]] >= 0]
    if not reachable:
        return None
    return min(reachable, key=lambda cell: (int(distances[cell[1], cell[0]]), cell[1], cell[0]))


def _fewest_doors_path(walkable: np.ndarray, closed: np.ndarray, start: Cell,
                       goals: set[Cell]) -> Optional[list[Cell]]:
    """Return a path entering the fewest closed cells, then the fewest moves, or None."""
    height, width = walkable.shape
    passable = walkable | closed
    big = height * width + 1  # one closed cell costs more than any number of moves
    best = {start: 0}
    came: dict[Cell, Cell] = {}
    queue = [(0, start)]
    while queue:
        cost, cell = heapq.heappop(queue)
        if cost > best.get(cell, cost):
            continue
        if cell in goals:
            path = [cell]
            while path[-1] != start:
                path.append(came[path[-1]])
            return path[::-1]
        for near in neighbours4(cell, (height, width)):
            x, y = near
            if not passable[y, x]:
                continue
            step = cost + 1 + (big if closed[y, x] else 0)
            if step < best.get(near, step + 1):
                best[near] = step
                came[near] = cell
                heapq.heappush(queue, (step, near))
    return None


def _component(closed: np.ndarray, seed: Cell) -> set[Cell]:
    """Return the 4-connected closed cells around ``seed``."""
    found = {seed}
    todo = [seed]
    while todo:
        for near in neighbours4(todo.pop(), closed.shape):
            if near not in found and closed[near[1], near[0]]:
                found.add(near)
                todo.append(near)
    return found


def _doors_on(path: list[Cell], closed: np.ndarray, walkable: np.ndarray,
              labels: Optional[np.ndarray], names: Optional[list[str]]) -> list[ClosedDoor]:
    """Return the doors ``path`` passes, in path order, with the sections on each side."""
    doors: list[ClosedDoor] = []
    seen: set[Cell] = set()
    index = 0
    while index < len(path):
        x, y = path[index]
        if not closed[y, x]:
            index += 1
            continue
        end = index
        while end + 1 < len(path) and closed[path[end + 1][1], path[end + 1][0]]:
            end += 1
        if path[index] not in seen:
            cells = _component(closed, path[index])
            seen |= cells
            before = path[index - 1] if index > 0 else None
            after = path[end + 1] if end + 1 < len(path) else None
            sides = (_section(after, walkable, labels, names),
                     _section(before, walkable, labels, names))
            doors.append(ClosedDoor(tuple(sorted(cells, key=lambda c: (c[1], c[0]))), sides))
        index = end + 1
    return doors


def _section(cell: Optional[Cell], walkable: np.ndarray, labels: Optional[np.ndarray],
             names: Optional[list[str]]) -> str:
    """Return the section of a walkable ``cell`` beside a door, '' if none is known."""
    if cell is None or labels is None or not names or labels.shape != walkable.shape:
        return ''
    # Searched through walkable cells only: never across the closed door into the other room.
    return section_of(labels, names, cell, ~walkable)


def door_phrase(door: ClosedDoor, said: dict[str, str]) -> str:
    """Return ``between the kitchen and the hall`` (or ``of the kitchen``, ``at (x, y)``)."""
    rooms = [said.get(name) or name.replace('_', ' ') for name in dict.fromkeys(door.sections)
             if name]
    if len(rooms) == 2:
        return f'between {rooms[0]} and {rooms[1]}'
    if len(rooms) == 1:
        room = rooms[0] if rooms[0].startswith('the ') else f'the {rooms[0]}'
        return f'of {room}'
    x, y = door.cells[0]
    return f'at ({x}, {y})'


def door_sentence(doors: list[ClosedDoor], said: Optional[dict[str, str]] = None) -> str:
    """
    Return the sentence for closed ``doors``, rooms said as in ``said`` (id -> words).

    ``the door between the kitchen and the hall is closed``; several: ``the doors between
    the kitchen and the hall and between the hall and the bedroom are closed``.
    """
    if not doors:
        raise ValueError('no closed doors to name')
    phrases = list(dict.fromkeys(door_phrase(door, said or {}) for door in doors))
    if len(doors) == 1:
        return f'the door {phrases[0]} is closed'
    joined = phrases[0] if len(phrases) == 1 else \
        f'{", ".join(phrases[:-1])} and {phrases[-1]}'
    return f'the doors {joined} are closed'
