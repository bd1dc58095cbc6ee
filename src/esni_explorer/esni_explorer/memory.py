"""
The agent's memory: occupancy from observations only, walking values, objects seen.

Pure Python (numpy), no rclpy. An observation is anything with the attributes of
``esni_sim.world.Observation``: ``step``, ``robot``, ``shape``, ``free_cells`` and
``occupied_cells`` ((N, 2) arrays of x, y) and ``objects`` (with ``id``, ``name``, ``cell``,
``movable``, ``category``), and optionally ``world_began`` (when the sim's world began [ns];
0 or absent when the sim does not say) and ``stamp_ns`` (when the observation was made [ns];
0 or absent when not said).

The memory notices change (a home where people move things and close doors):

- an object seen anywhere is remembered there, not gone, last seen now;
- a remembered movable object whose cell the observation shows free but that it does not
  report is marked ``gone`` (negative evidence: its cell and last sighting are kept, never
  deleted silently); furniture is never gone (its cell is occupied), and a cell the robot
  does not see (behind a wall) says nothing;
- map cells take what the last observation of them says, both ways (a free cell seen
  occupied: a closed door; and back when it opens), and ``seen_step`` keeps the step at
  which each cell was last seen (-1: never), which the search strategies build on.
"""

from dataclasses import dataclass, replace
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
    last_seen_step: int = 0  # the step of the last observation that showed it [steps]
    last_seen_ns: int = 0    # that observation's stamp [ns]; 0 when it had none
    gone: bool = False       # seen missing from ``cell`` since: negative evidence

    def same_place(self, other: Optional['RememberedObject']) -> bool:
        """Return whether ``other`` is this object in the same place and state (any sighting)."""
        return other is not None and (self.id, self.name, self.cell, self.movable,
                                      self.category, self.gone) == (
            other.id, other.name, other.cell, other.movable, other.category, other.gone)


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

    ``seen_step`` (int32 [H, W]) is the step at which each cell was last seen, -1 never.
    Objects follow the rules of the module docstring (``gone``, ``last_seen_step``).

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
        self.seen_step = np.full(self.shape, -1, dtype=np.int32)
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

        An object changes when it is new, moves, or becomes gone or not gone; a sighting
        that only refreshes ``last_seen_step`` / ``last_seen_ns`` is no change (the robot
        sees the same objects at nearly every step).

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
        free_cells = np.asarray(observation.free_cells, dtype=np.intp).reshape(-1, 2)
        occupied_cells = np.asarray(observation.occupied_cells, dtype=np.intp).reshape(-1, 2)
        changed |= self._set(free_cells, FREE)
        changed |= self._set(occupied_cells, OCCUPIED)
        changed |= self._set(np.array([robot]), FREE)
        for cells in (free_cells, occupied_cells, np.array([robot])):
            if len(cells):
                self.seen_step[cells[:, 1], cells[:, 0]] = step
        stamp = int(getattr(observation, 'stamp_ns', 0) or 0)
        reported = set()
        for obj in observation.objects:
            remembered = RememberedObject(int(obj.id), str(obj.name),
                                          (int(obj.cell[0]), int(obj.cell[1])),
                                          bool(obj.movable), str(obj.category or ''),
                                          step, stamp, False)
            reported.add(remembered.id)
            if not remembered.same_place(self.objects.get(remembered.id)):
                changed = True
            self.objects[remembered.id] = remembered
        changed |= self._mark_gone(free_cells, reported)
        return changed

    def _mark_gone(self, free_cells: np.ndarray, reported: set[int]) -> bool:
        """
        Mark remembered movable objects gone whose cell is seen free without them.

        Only cells of this observation's free cells count: a cell out of sight (behind a
        wall, beyond the radius) says nothing, and furniture is never on a free cell.
        """
        candidates = [o for o in self.objects.values()
                      if o.movable and not o.gone and o.id not in reported]
        if not candidates or not len(free_cells):
            return False
        width = self.shape[1]
        seen_free = set((free_cells[:, 1] * width + free_cells[:, 0]).tolist())
        changed = False
        for obj in candidates:
            if obj.cell[1] * width + obj.cell[0] in seen_free:
                self.objects[obj.id] = replace(obj, gone=True)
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

    def objects_named(self, names: Any, include_gone: bool = True) -> list[RememberedObject]:
        """
        Return the remembered objects whose name or category is in ``names``.

        :param include_gone: False to leave out the objects marked gone (seen missing).
        """
        wanted = {str(n).strip().lower() for n in names}
        return [o for o in self.objects.values() if (o.name in wanted or o.category in wanted)
                and (include_gone or not o.gone)]
