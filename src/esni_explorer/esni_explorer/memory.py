"""
The agent's memory: occupancy from observations only, walking values, objects seen.

Pure Python (numpy), no rclpy. An observation is anything with the attributes of
``esni_sim.world.Observation``: ``step``, ``robot``, ``shape``, ``free_cells`` and
``occupied_cells`` ((N, 2) arrays of x, y) and ``objects`` (with ``id``, ``name``, ``cell``,
``movable``, ``category``), and optionally ``world_began`` (when the sim's world began [ns];
0 or absent when the sim does not say).
"""

from dataclasses import dataclass
import itertools
from typing import Any, Callable, Optional

from esni_core.grid import Cell, in_bounds
import numpy as np

UNKNOWN = -1
FREE = 0
OCCUPIED = 100

# Map versions are unique across every memory of the process, so that a new memory (another
# world) never repeats the version of the one it replaces: whoever compares versions to skip
# work (publishing, saving, a strategy's plan) sees the change.
_map_versions = itertools.count(1)


@dataclass(frozen=True)
class RememberedObject:
    """An object as the robot last saw it."""

    id: int  # noqa: A003 (the field name of esni_interfaces/Object)
    name: str
    cell: Cell
    movable: bool
    category: str = ''


class AgentMemory:
    """
    What the robot knows: occupancy (-1/0/100), walking values and remembered objects.

    ``visits`` holds the paper's walking values: how often the robot stood on each cell. The
    cell of the first observation counts as visited once; after that a cell is counted each
    time an observation of a new ``step`` shows the robot on a cell other than the previous
    one (a refused move is no step). An observation of another world (its ``world_began``
    differs from the memory's) means the world was reset, and so does one whose ``step`` is
    lower than the last one from a sim that does not say: the memory is cleared first
    (``resets`` counts these). An older step of the memory's own world is ignored.

    :param shape: ``(height, width)`` of the grid [cells], known to the agent from the
        observation's map metadata (never from the true map).
    """

    def __init__(self, shape: tuple[int, int]):
        height, width = int(shape[0]), int(shape[1])
        if height <= 0 or width <= 0:
            raise ValueError(f'memory shape {shape!r} must be (height, width) with both > 0')
        self.shape = (height, width)
        self.resets = 0
        self.clear()

    def clear(self) -> None:
        """Forget everything (a new world)."""
        self.occupancy = np.full(self.shape, UNKNOWN, dtype=np.int8)
        self.visits = np.zeros(self.shape, dtype=np.int32)
        self.objects: dict[int, RememberedObject] = {}
        self.robot: Optional[Cell] = None
        self.last_step: Optional[int] = None
        self.world_began = 0  # when the world of this memory began [ns]; 0: unknown
        self.observations = 0
        self.map_version = next(_map_versions)  # a new value on every map change
        self._cache: dict[str, tuple[int, Any]] = {}

    # --- updates --------------------------------------------------------------------------

    def update(self, observation: Any) -> bool:
        """
        Merge one observation; return True if the map or the objects changed.

        :raises ValueError: if the observation's grid shape is not this memory's.
        """
        shape = tuple(int(v) for v in observation.shape)
        if shape != self.shape:
            raise ValueError(f'observation of a {shape[1]}x{shape[0]} grid given to a memory '
                             f'of {self.shape[1]}x{self.shape[0]}')
        step = int(observation.step)
        robot = (int(observation.robot[0]), int(observation.robot[1]))
        began = int(getattr(observation, 'world_began', 0) or 0)
        same_world = bool(began) and began == self.world_began
        if same_world and self.last_step is not None and step < self.last_step:
            return False  # an older view of this world (a late delivery): nothing new
        changed = False
        if self.last_step is not None and (
                (began and self.world_began and not same_world) or
                (step < self.last_step and not same_world)):
            self.clear()
            self.resets += 1
            changed = True
        if began:
            self.world_began = began
        if self.last_step is None or (step != self.last_step and robot != self.robot):
            self.visits[robot[1], robot[0]] += 1
        self.last_step = step
        self.robot = robot
        self.observations += 1
        changed |= self._set(observation.free_cells, FREE)
        changed |= self._set(observation.occupied_cells, OCCUPIED)
        changed |= self._set(np.array([robot]), FREE)
        for obj in observation.objects:
            remembered = RememberedObject(int(obj.id), str(obj.name),
                                          (int(obj.cell[0]), int(obj.cell[1])),
                                          bool(obj.movable), str(obj.category or ''))
            if self.objects.get(remembered.id) != remembered:
                self.objects[remembered.id] = remembered
                changed = True
        return changed

    def _set(self, cells: Any, value: int) -> bool:
        cells = np.asarray(cells, dtype=np.intp).reshape(-1, 2)
        if not len(cells):
            return False
        xs, ys = cells[:, 0], cells[:, 1]
        if (self.occupancy[ys, xs] == value).all():
            return False
        self.occupancy[ys, xs] = value
        self.map_version = next(_map_versions)
        return True

    def mark_blocked(self, cell: Cell) -> bool:
        """
        Record that ``cell`` cannot be entered (a refused move); return True if new.

        Cells outside the map are ignored: the agent knows the map's bounds.
        """
        if not in_bounds(cell, self.shape) or self.occupancy[cell[1], cell[0]] == OCCUPIED:
            return False
        self.occupancy[cell[1], cell[0]] = OCCUPIED
        self.map_version = next(_map_versions)
        return True

    # --- queries --------------------------------------------------------------------------

    def walkable(self) -> np.ndarray:
        """Return the bool mask of cells known to be free."""
        return self.occupancy == FREE

    def known(self) -> np.ndarray:
        """Return the bool mask of cells seen at least once (free or occupied)."""
        return self.occupancy != UNKNOWN

    def visited(self) -> np.ndarray:
        """Return the bool mask of cells the robot has stood on."""
        return self.visits > 0

    def visited_fraction(self, true_walkable: Optional[np.ndarray] = None) -> float:
        """
        Return the fraction of walkable cells visited [0-1].

        :param true_walkable: the cells that count (an evaluator's truth, e.g. the cells
            reachable from the spawn); None for the agent's view: the known free cells.
        """
        base = self.walkable() if true_walkable is None else np.asarray(true_walkable, bool)
        total = int(base.sum())
        return float((self.visited() & base).sum()) / total if total else 0.0

    def seen_fraction(self, true_walkable: Optional[np.ndarray] = None) -> float:
        """
        Return the fraction of cells seen [0-1].

        :param true_walkable: None for the agent's view: known cells / cells of the map
            (what the Explore action reports); a mask to get the fraction of those cells
            that are known free (an evaluator's measure, like ``visited_fraction``).
        """
        if true_walkable is None:
            return float(self.known().sum()) / self.occupancy.size
        base = np.asarray(true_walkable, bool)
        total = int(base.sum())
        return float((self.walkable() & base).sum()) / total if total else 0.0

    def cached(self, key: str, compute: Callable[[], Any]) -> Any:
        """Return ``compute()``, computed once per map version (for values of the map only)."""
        entry = self._cache.get(key)
        if entry is None or entry[0] != self.map_version:
            entry = (self.map_version, compute())
            self._cache[key] = entry
        return entry[1]

    def frontier(self) -> np.ndarray:
        """Return the read-only mask of frontier cells: known free, an unknown 4-neighbour."""
        return self.cached('frontier', self._frontier)

    def _frontier(self) -> np.ndarray:
        unknown = self.occupancy == UNKNOWN
        near = np.zeros(self.shape, dtype=bool)
        near[:-1, :] |= unknown[1:, :]
        near[1:, :] |= unknown[:-1, :]
        near[:, :-1] |= unknown[:, 1:]
        near[:, 1:] |= unknown[:, :-1]
        mask = self.walkable() & near
        mask.setflags(write=False)
        return mask

    def frontier_cells(self) -> list[Cell]:
        """Return the frontier cells (Yamauchi 1997) as ``(x, y)``, in row-major order."""
        ys, xs = np.nonzero(self.frontier())
        return [(int(x), int(y)) for x, y in zip(xs, ys)]

    def objects_named(self, names: Any) -> list[RememberedObject]:
        """Return the remembered objects whose name or category is in ``names``."""
        wanted = {str(n).strip().lower() for n in names}
        return [o for o in self.objects.values() if o.name in wanted or o.category in wanted]
