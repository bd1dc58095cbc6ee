"""
Exploration strategies: choose the robot's next move from what it has seen.

Pure Python, no rclpy. A strategy sees only the agent's memory (``AgentMemory``) and the
robot's cell, never the true map. Every strategy is deterministic given its seed and the
observations it gets, and does not know the step budget: a run of K steps is the first K
steps of any longer run with the same seed (the experiment relies on this).

How the robot knows which moves are legal: after every step it observes the cells within
its sensing radius; with a radius >= 1 that always includes its four neighbours (a
4-neighbour has no cell strictly between it and the robot, so nothing hides it). A move is
legal unless its target is outside the map or known to be occupied (wall or furniture). A
move into a cell that is still unknown (only with a radius < 1) is tried, and a refusal is
recorded in the memory as an occupied cell by ``explore``.

Strategies:

- ``walking_value`` - the paper's rule, exactly: take the legal move whose target has the
  lowest walking value (visit count), ties broken at random with the seed; done when every
  walkable cell the robot can know of is visited (no reachable known-free cell unvisited and
  no reachable frontier).
- ``nearest_unvisited`` - go to the nearest unvisited cell (BFS over known free cells); ties
  broken so as to strand no cell behind: not a cell whose visit would cut the unvisited
  cells around it in two, then the fewest unvisited neighbours (Warnsdorff's rule: corners,
  wall cells, dead ends first), then a doorway, then farther from the last doorway passed
  (a room is swept from its far end back to its door), then straight on, then at random
  with the seed. Done like ``walking_value``.
- ``frontier`` - Yamauchi (1997): go to the nearest frontier cell (known free with an
  unknown neighbour). Done when no reachable frontier is left: everything reachable has been
  *seen*, not necessarily visited.
"""

import random
from typing import Any, Callable, Optional

from esni_core.grid import bfs_distances, Cell, Direction
from esni_explorer.memory import AgentMemory, OCCUPIED, UNKNOWN
import numpy as np
from scipy import ndimage

_STEPS = tuple((d, d.delta) for d in Direction)
_FOUR = ndimage.generate_binary_structure(2, 1)


def _component(memory: AgentMemory, robot: Cell) -> np.ndarray:
    """Return the known-free cells connected to the robot's cell (4-connected)."""
    labels = memory.cached('labels', lambda: ndimage.label(memory.walkable(),
                                                           structure=_FOUR)[0])
    label = labels[robot[1], robot[0]]
    if label == 0:  # the robot's cell is not known free (cannot happen after an update)
        mask = np.zeros(memory.shape, dtype=bool)
        mask[robot[1], robot[0]] = True
        return mask
    return memory.cached(f'component{label}', lambda: labels == label)


def exploration_done(memory: AgentMemory, robot: Cell, mode: str = 'visited') -> bool:
    """
    Return whether nothing is left to explore from ``robot``.

    ``visited``: every known-free cell reachable over known-free cells is visited and none of
    them has an unknown neighbour. ``seen``: no reachable cell has an unknown neighbour.
    """
    component = _component(memory, robot)
    if (component & memory.frontier()).any():
        return False
    if mode == 'seen':
        return True
    return not (component & ~memory.visited()).any()


_RING = ((0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1), (-1, 0), (-1, 1))


def _open(open_cells: np.ndarray, x: int, y: int) -> bool:
    height, width = open_cells.shape
    return 0 <= x < width and 0 <= y < height and bool(open_cells[y, x])


def _count_open(open_cells: np.ndarray, cell: Cell) -> int:
    """Return how many 4-neighbours of ``cell`` are open (unvisited, not known blocked)."""
    return sum(_open(open_cells, cell[0] + dx, cell[1] + dy) for _, (dx, dy) in _STEPS)


def _splits(open_cells: np.ndarray, cell: Cell) -> bool:
    """
    Return whether visiting ``cell`` splits the open cells around it, locally.

    The 8 cells around ``cell`` are read as a ring; each run of consecutive open ones that
    holds a 4-neighbour of ``cell`` is a group that ``cell`` joins. Two or more groups mean
    ``cell`` is their only local link (a cut): once it is visited they are apart.
    """
    x, y = cell
    ring = [_open(open_cells, x + dx, y + dy) for dx, dy in _RING]
    if all(ring):
        return False
    groups = 0
    for start in range(8):
        if ring[start] and not ring[start - 1]:
            index, side = start, False
            while ring[index % 8] and index < start + 8:
                side |= index % 2 == 0  # even ring positions are the 4-neighbours
                index += 1
            groups += side
    return groups > 1


def _is_passage(occupancy: np.ndarray, cell: Cell) -> bool:
    """Return whether ``cell`` lies in a one-cell passage: blocked on two opposite sides."""
    height, width = occupancy.shape
    x, y = cell

    def blocked(bx: int, by: int) -> bool:
        return not (0 <= bx < width and 0 <= by < height) or occupancy[by, bx] == OCCUPIED

    return ((blocked(x - 1, y) and blocked(x + 1, y))
            or (blocked(x, y - 1) and blocked(x, y + 1)))


def _is_doorway(memory: AgentMemory, cell: Cell) -> bool:
    """Return whether ``cell`` lies between two walls (occupied cells with no furniture)."""
    height, width = memory.shape
    x, y = cell
    furniture = memory.cached('furniture', lambda: {
        o.cell for o in memory.objects.values() if not o.movable})

    def wall(bx: int, by: int) -> bool:
        return (not (0 <= bx < width and 0 <= by < height)
                or (memory.occupancy[by, bx] == OCCUPIED and (bx, by) not in furniture))

    return (wall(x - 1, y) and wall(x + 1, y)) or (wall(x, y - 1) and wall(x, y + 1))


def _free_or_next_to_free(memory: AgentMemory) -> np.ndarray:
    """Return known free cells and unknown cells with a known free 4-neighbour."""
    free = memory.walkable()
    near_free = np.zeros(memory.shape, dtype=bool)
    near_free[:-1, :] |= free[1:, :]
    near_free[1:, :] |= free[:-1, :]
    near_free[:, :-1] |= free[:, 1:]
    near_free[:, 1:] |= free[:, :-1]
    return free | ((memory.occupancy == UNKNOWN) & near_free)


class Strategy:
    """Base class: ``next_move(memory, robot)`` returns a Direction, or None when done."""

    name = ''
    completion = 'visited'  # what "done" means: every reachable cell visited, or seen

    def __init__(self, seed: int = 0):
        self.seed = int(seed)
        self.rng = random.Random(self.seed)

    def next_move(self, memory: AgentMemory, robot: Cell) -> Optional[Direction]:
        """Return the next move, or None when the exploration is complete."""
        raise NotImplementedError

    def is_complete(self, memory: AgentMemory, robot: Cell) -> bool:
        """Return whether the exploration is complete in this strategy's sense."""
        return exploration_done(memory, robot, self.completion)

    @staticmethod
    def legal_moves(memory: AgentMemory, robot: Cell) -> list[tuple[Direction, Cell]]:
        """
        Return ``(direction, target)`` for every move not into a known-blocked cell.

        In Direction order (UP, DOWN, LEFT, RIGHT); cells outside the map are never legal.
        """
        height, width = memory.shape
        moves = []
        for direction, (dx, dy) in _STEPS:
            x, y = robot[0] + dx, robot[1] + dy
            if 0 <= x < width and 0 <= y < height and memory.occupancy[y, x] != OCCUPIED:
                moves.append((direction, (x, y)))
        return moves


class WalkingValue(Strategy):
    """The paper's algorithm: the legal move to the lowest walking value, ties at random."""

    name = 'walking_value'

    def next_move(self, memory: AgentMemory, robot: Cell) -> Optional[Direction]:
        """Return the legal move whose target has the lowest walking value, or None."""
        if self.is_complete(memory, robot):
            return None
        moves = self.legal_moves(memory, robot)
        if not moves:
            return None
        values = [int(memory.visits[cell[1], cell[0]]) for _, cell in moves]
        lowest = min(values)
        tied = [direction for (direction, _), value in zip(moves, values) if value == lowest]
        return tied[0] if len(tied) == 1 else self.rng.choice(tied)


class _GoalSeeking(Strategy):
    """
    Shared machinery: BFS over known free cells to the nearest targets, then tie-breaks.

    Among equally near targets the keys of ``tie_keys`` decide in turn (each evaluated only
    among the candidates still tied); what ties after the last key is broken at random with
    the seed.
    """

    def __init__(self, seed: int = 0):
        super().__init__(seed)
        self.goal: Optional[Cell] = None
        self.last_direction: Optional[Direction] = None
        # The path to the goal, kept while the map is unchanged: the goal then stays among
        # the nearest targets at every step, so a new search would choose it again.
        self._plan: tuple[int, list[Cell]] = (-1, [])

    def targets(self, memory: AgentMemory) -> np.ndarray:
        """Return the bool mask of cells this strategy wants to reach."""
        raise NotImplementedError

    def open_cells(self, memory: AgentMemory) -> np.ndarray:
        """Return the cells the tie-breaks count as still to do (the targets by default)."""
        return self.targets(memory)

    def tie_keys(self, memory: AgentMemory, robot: Cell,
                 open_cells: np.ndarray) -> list[Callable[[Cell, Optional[Direction]], Any]]:
        """Return the tie-break keys ``key(cell, direction)``, in order; lower is better."""
        return [lambda cell, direction: _count_open(open_cells, cell),
                lambda cell, direction: direction is None or direction != self.last_direction]

    def is_complete(self, memory: AgentMemory, robot: Cell) -> bool:
        """Return whether no target is reachable."""
        return self._search(memory, robot)[0] is None

    def _choose(self, memory: AgentMemory, robot: Cell,
                candidates: list[tuple[Cell, Optional[Direction]]]
                ) -> tuple[Cell, Optional[Direction]]:
        if len(candidates) > 1:
            for key in self.tie_keys(memory, robot, self.open_cells(memory)):
                values = [key(cell, direction) for cell, direction in candidates]
                best = min(values)
                candidates = [c for c, value in zip(candidates, values) if value == best]
                if len(candidates) == 1:
                    break
        return candidates[0] if len(candidates) == 1 else self.rng.choice(candidates)

    def _search(self, memory: AgentMemory, robot: Cell):
        """
        BFS from ``robot``; return ``(distance, [target cells at that distance], parents)``.

        Known free cells are expanded; a target that is not known free (an unknown cell) is
        reached but not expanded. Returns ``(None, [], parents)`` if no target is reachable.
        """
        height, width = memory.shape
        free_flat = memory.walkable().ravel().tolist()
        target_flat = self.targets(memory).ravel().tolist()
        start = robot[1] * width + robot[0]
        parents = {start: -1}
        level = [start]
        distance = 0
        while level:
            distance += 1
            found = []
            next_level = []
            for index in level:
                x, y = index % width, index // width
                for _, (dx, dy) in _STEPS:
                    nx, ny = x + dx, y + dy
                    if not (0 <= nx < width and 0 <= ny < height):
                        continue
                    n = ny * width + nx
                    if n in parents:
                        continue
                    if target_flat[n]:
                        parents[n] = index
                        found.append((nx, ny))
                        if free_flat[n]:
                            next_level.append(n)
                    elif free_flat[n]:
                        parents[n] = index
                        next_level.append(n)
            if found:
                return distance, found, parents
            level = next_level
        return None, [], parents

    def next_move(self, memory: AgentMemory, robot: Cell) -> Optional[Direction]:
        """Return the first move towards the chosen nearest target, or None when done."""
        self.observe_robot(memory, robot)
        width = memory.shape[1]
        targets = self.targets(memory)
        # Fast path: an adjacent target (the common case) needs no search.
        adjacent = [(cell, direction) for direction, cell in self.legal_moves(memory, robot)
                    if targets[cell[1], cell[0]]]
        if adjacent:
            _, direction = self._choose(memory, robot, adjacent)
            self.goal = None
            self.last_direction = direction
            return direction
        version, path = self._plan
        if (version == memory.map_version and path and self.goal is not None
                and targets[self.goal[1], self.goal[0]]
                and abs(path[0][0] - robot[0]) + abs(path[0][1] - robot[1]) == 1):
            direction = self._direction(robot, path.pop(0))
            self.last_direction = direction
            return direction
        distance, found, parents = self._search(memory, robot)
        if distance is None:
            self.goal = None
            return None
        if self.goal is None or self.goal not in found:
            self.goal, _ = self._choose(memory, robot, [(cell, None) for cell in found])
        index = self.goal[1] * width + self.goal[0]
        start = robot[1] * width + robot[0]
        path = []
        while index != start:
            path.append((index % width, index // width))
            index = parents[index]
        path.reverse()
        direction = self._direction(robot, path.pop(0))
        self._plan = (memory.map_version, path)
        self.last_direction = direction
        return direction

    def observe_robot(self, memory: AgentMemory, robot: Cell) -> None:
        """Note the robot's cell before a decision (for state kept across steps)."""

    @staticmethod
    def _direction(a: Cell, b: Cell) -> Direction:
        for direction, (dx, dy) in _STEPS:
            if (a[0] + dx, a[1] + dy) == b:
                return direction
        raise ValueError(f'cells {a} and {b} are not 4-neighbours')


class NearestUnvisited(_GoalSeeking):
    """Go to the nearest unvisited cell, stranding as few cells behind as possible."""

    name = 'nearest_unvisited'

    def __init__(self, seed: int = 0):
        super().__init__(seed)
        self.entry: Optional[Cell] = None  # the last doorway the robot stood in

    def targets(self, memory: AgentMemory) -> np.ndarray:
        """Return unvisited cells that are known free, or unknown next to known free."""
        return memory.cached('free_or_next_to_free', lambda: _free_or_next_to_free(memory)) \
            & (memory.visits == 0)

    def open_cells(self, memory: AgentMemory) -> np.ndarray:
        """Return the unvisited cells not known to be blocked (unknown ones included)."""
        return (memory.occupancy != OCCUPIED) & (memory.visits == 0)

    def observe_robot(self, memory: AgentMemory, robot: Cell) -> None:
        """Remember the robot's cell as the entry when it stands in a doorway (or starts)."""
        if self.entry is None or _is_doorway(memory, robot):
            self.entry = robot

    def tie_keys(self, memory: AgentMemory, robot: Cell,
                 open_cells: np.ndarray) -> list[Callable[[Cell, Optional[Direction]], Any]]:
        """
        Return the tie-breaks, in order (lower is better).

        1. not a local cut: visiting the cell would not split the unvisited cells around it
           (the part cut off would be left behind);
        2. fewer unvisited neighbours (Warnsdorff's rule: corners, wall cells, dead ends);
        3. a one-cell passage (a doorway met on the way is gone through now, so the room
           behind is covered now rather than on a long trip back);
        4. farther from the entry (the last doorway passed, over known free cells): a room
           is covered from its far end back towards its door, so the robot leaves it where
           it came in, close to what is still to do;
        5. straight on.
        """
        entry = self.entry

        def entry_distance(cell: Cell, direction: Optional[Direction]) -> int:
            # Cached per map version: most decisions in a room share one.
            distances = memory.cached(f'distances_from{entry}',
                                      lambda: bfs_distances(memory.walkable(), entry))
            value = int(distances[cell[1], cell[0]])
            return -value if value >= 0 else 0

        return [lambda cell, direction: _splits(open_cells, cell),
                lambda cell, direction: _count_open(open_cells, cell),
                lambda cell, direction: not _is_passage(memory.occupancy, cell),
                entry_distance,
                lambda cell, direction: direction is None or direction != self.last_direction]


class Frontier(_GoalSeeking):
    """Yamauchi's frontier-based exploration: the nearest frontier cell, until none is left."""

    name = 'frontier'
    completion = 'seen'

    def targets(self, memory: AgentMemory) -> np.ndarray:
        """Return the frontier cells: known free with an unknown neighbour."""
        return memory.frontier()

    def is_complete(self, memory: AgentMemory, robot: Cell) -> bool:
        """Return whether no frontier cell is reachable (the robot's own cell counts)."""
        return exploration_done(memory, robot, 'seen')

    def next_move(self, memory: AgentMemory, robot: Cell) -> Optional[Direction]:
        """Return the first move towards the nearest frontier, or None when done."""
        if memory.frontier()[robot[1], robot[0]]:
            # Only with a radius < 1: the unknown neighbours of the robot's cell are tried.
            for direction, cell in self.legal_moves(memory, robot):
                if memory.occupancy[cell[1], cell[0]] == UNKNOWN:
                    self.last_direction = direction
                    return direction
        return super().next_move(memory, robot)


_CLASSES = {cls.name: cls for cls in (WalkingValue, NearestUnvisited, Frontier)}
STRATEGIES = tuple(_CLASSES)
DEFAULT_STRATEGY = 'nearest_unvisited'


def make_strategy(name: str, seed: int = 0, **context: Any) -> Strategy:
    """
    Return a new strategy by name, seeded.

    An exploration strategy, or a search (``semantic``, ``rescan``: ``esni_explorer.search``,
    which takes ``context``).

    :param context: for a search, ``wanted`` (names or categories), ``knowledge_base``,
        ``sensor_radius`` [cells] and ``sections`` (a callable returning the current section
        map or None); see ``search.make_search``. Ignored by the exploration strategies.
    :raises ValueError: naming the strategy and the known ones, or what a search lacks.
    """
    key = (name or '').strip()
    from esni_explorer.search import make_search, SEARCH_STRATEGIES  # it imports this module
    if key in SEARCH_STRATEGIES:
        return make_search(key, seed, **context)
    if key not in _CLASSES:
        raise ValueError(f'unknown strategy {name!r}: use one of '
                         f'{", ".join(STRATEGIES + SEARCH_STRATEGIES)}')
    return _CLASSES[key](seed)
