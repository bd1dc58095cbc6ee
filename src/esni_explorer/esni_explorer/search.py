"""
Search strategies: look for given objects in a home the robot has (partly) explored.

Pure Python (numpy), no rclpy. Both strategies fit ``strategies.Strategy``
(``next_move(memory, robot) -> Direction | None``), so ``explore()`` and the Explore action
run them, and both build on the memory's per-cell ``seen_step``: a cell counts as *looked
at* once it has been seen since the search began (the step of the memory's last
observation when the strategy takes its first decision; what the robot sees then counts).
Both stop (``None``) once a wanted object is seen since the search began and not gone.

- ``rescan`` - the blind baseline: go to the nearest known free cell not looked at (BFS on
  known free cells, frontier-like over stale cells: a target is dropped once seen), then
  to the unknown frontier; done when neither is left.
- ``semantic`` - places are the sections of the section map (``sections()`` returns
  ``(labels, names)`` or None) plus *the unknown* (the reachable frontier, when the map is
  partly explored). Each place gets P(object there): the knowledge base's weight of the
  section's kind for the wanted object (``object_floor`` for kinds the weights do not name;
  a category's objects averaged), split over the sections of that kind, times the share of
  its cells not looked at yet; raised (``LAST_SEEN_RAISE``) for the section where a wanted
  object was last seen, lowered (``GONE_FACTOR``) where it was seen missing. The unknown's
  share of the total is the unknown fraction of the map's known-free-or-unknown area; the
  known free cells of no section (corridors, halls) are a place with the knowledge base's
  ``object_in_no_section``. Each section gets a few viewpoints, chosen greedily (once per
  map and section map) to see the most of its cells not yet looked at (line of sight on the
  known map within the sensor radius; walls block, furniture does not, as in the sim; until
  ``COVERAGE`` of it or a viewpoint would add fewer than ``MIN_GAIN`` cells), so a room is
  looked at, not walked. The robot goes where the classic p/c rule says, at the grain of
  viewpoints: the highest P / (path distance + ``VIEW_COST``), where a viewpoint's P is its
  place's P times the share of the place's cells not looked at that it still shows, and the
  unknown's cost is the distance to its nearest frontier plus ``UNKNOWN_LOOK`` radii;
  re-evaluated at each viewpoint reached (or frontier seen). A viewpoint is dropped once it
  shows nothing new; a place is done when its viewpoints are visited or its cells all
  looked at. When every place is done the strategy falls back to ``rescan``. Without a
  section map (None, or one of another grid size) ``semantic`` is ``rescan`` and says so in
  ``notes``. (Choosing whole places by p/c with the tour of their viewpoints as the cost
  was measured too: a little worse on the bench, median 2.7 x the oracle against 2.4.)

Deterministic given the seed and the observations.
"""

from typing import Any, Callable, Iterable, Optional

from esni_core.grid import bfs_distances, Cell, Direction, disc_offsets, line_cells
from esni_core.knowledge import KnowledgeBase
from esni_core.room_names import kind as section_kind, NO_SECTION
from esni_explorer.memory import AgentMemory, OCCUPIED
from esni_explorer.strategies import _component, _GoalSeeking, Strategy
import numpy as np

SEARCH_STRATEGIES = ('semantic', 'rescan')

LAST_SEEN_RAISE = 2.0   # P of the section where a wanted object was last seen, times this
GONE_FACTOR = 0.5       # and where it was seen missing (gone), times this
MIN_GAIN = 3            # a viewpoint must show at least this many cells not looked at
COVERAGE = 0.85         # viewpoints are chosen until they show this share of a section
MAX_VIEWPOINTS = 100    # at most this many per section (a bound, not a tuning)
VIEW_COST = 1.0         # the cost of looking from a viewpoint, besides getting there [steps]
UNKNOWN_LOOK = 2.0      # cost of looking at the unknown from a frontier [sensor radii]

SectionsSource = Callable[[], Optional[tuple[np.ndarray, list[str]]]]
_STEPS = tuple((d, d.delta) for d in Direction)
UNKNOWN_PLACE = ''  # the key of the unknown among the places
NO_SECTION_PLACE = '-'  # the known free cells of no section (corridors, halls)


def wanted_kinds(wanted: Iterable[str], knowledge_base: KnowledgeBase) -> list[str]:
    """Return the object kinds that ``wanted`` names (objects, or a category's objects)."""
    kinds: list[str] = []
    for word in wanted:
        name = str(word).strip().lower()
        if name in knowledge_base.objects:
            kinds.append(name)
        else:
            kinds.extend(knowledge_base.objects_in_category(name))
    return list(dict.fromkeys(kinds))


def kind_weight(kinds: list[str], section: str, knowledge_base: KnowledgeBase) -> float:
    """
    Return the prior weight of finding one of ``kinds`` in a section of kind ``section``.

    The mean over the kinds of their knowledge-base weight for the section kind, or the
    knowledge base's ``object_floor`` where their weights do not name it; with no kind known
    (a name the knowledge base lacks) the floor: every section alike.
    """
    floor = knowledge_base.room_priors.object_floor
    if not kinds:
        return floor
    return float(np.mean([knowledge_base.objects[k].sections.get(section, floor)
                          for k in kinds]))


def sight_table(memory: AgentMemory, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """
    Return ``(offsets (K, 2), visible (H, W, K) bool)``: offset k is in sight from [y, x].

    On the known map: occupied cells that are not remembered furniture block (walls; as in
    the sim, furniture does not block sight); unknown cells do not. Cached per map version.
    """
    def compute() -> tuple[np.ndarray, np.ndarray]:
        furniture = np.zeros(memory.shape, dtype=bool)
        for obj in memory.objects.values():
            if not obj.movable:
                furniture[obj.cell[1], obj.cell[0]] = True
        walls = (memory.occupancy == OCCUPIED) & ~furniture
        offsets = disc_offsets(radius)
        height, width = memory.shape
        pad = int(np.floor(radius)) + 1
        padded_walls = np.pad(walls, pad, constant_values=False)
        inside = np.pad(np.ones(memory.shape, dtype=bool), pad, constant_values=False)
        visible = np.empty((height, width, len(offsets)), dtype=bool)
        for k, (dx, dy) in enumerate(offsets):
            seen = inside[pad + dy:pad + dy + height, pad + dx:pad + dx + width].copy()
            for mx, my in line_cells((0, 0), (dx, dy))[1:-1]:
                seen &= ~padded_walls[pad + my:pad + my + height, pad + mx:pad + mx + width]
            visible[:, :, k] = seen
        return np.array(offsets, dtype=np.intp).reshape(-1, 2), visible
    return memory.cached(f'sight{radius:g}', compute)


def sight_gain(offsets: np.ndarray, visible: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Return, for every cell, how many ``targets`` cells are in sight from it (int32)."""
    height, width = targets.shape
    pad = int(np.abs(offsets).max(initial=0)) + 1
    padded = np.pad(targets, pad, constant_values=False)
    gain = np.zeros(targets.shape, dtype=np.int32)
    for k, (dx, dy) in enumerate(offsets.tolist()):
        gain += visible[:, :, k] & padded[pad + dy:pad + dy + height, pad + dx:pad + dx + width]
    return gain


def seen_from(offsets: np.ndarray, visible: np.ndarray, cell: Cell) -> np.ndarray:
    """Return the (N, 2) x, y cells in sight from ``cell`` (inside the map)."""
    x, y = cell
    return offsets[visible[y, x]] + np.array([x, y], dtype=np.intp)


class _Search:
    """What both search strategies share: the wanted names, the start step, found."""

    def _setup(self, wanted: Iterable[str], knowledge_base: KnowledgeBase,
               sensor_radius: float) -> None:
        self.wanted = [str(n).strip().lower() for n in wanted if str(n).strip()]
        if not self.wanted:
            raise ValueError('a search needs the names of the objects it looks for '
                             '(stop_when_seen), got none')
        if not sensor_radius > 0:
            raise ValueError(f'sensor_radius must be > 0 [cells], got {sensor_radius!r}')
        self.knowledge_base = knowledge_base
        self.sensor_radius = float(sensor_radius)
        self.start: Optional[int] = None  # the step at which the search began
        self.notes: list[str] = []        # what a person should know of this search

    def begin(self, memory: AgentMemory) -> None:
        """Note the step at which the search begins (its first decision), once."""
        if self.start is None:
            self.start = memory.last_step if memory.last_step is not None else 0

    def looked(self, memory: AgentMemory) -> np.ndarray:
        """Return the bool mask of cells seen since the search began."""
        return memory.seen_step >= (self.start or 0)

    def found(self, memory: AgentMemory) -> bool:
        """
        Return whether a wanted object was seen since the search began (and not gone).

        Usable as ``explore()``'s stop test: called before the first decision, it begins
        the search at the memory's last step.
        """
        self.begin(memory)
        start = self.start
        return any(o.last_seen_step >= start
                   for o in memory.objects_named(self.wanted, include_gone=False))


class Rescan(_Search, _GoalSeeking):
    """The blind search: the nearest cell not looked at since it began, then the frontier."""

    name = 'rescan'
    completion = 'seen'

    def __init__(self, seed: int = 0, wanted: Iterable[str] = (),
                 knowledge_base: Optional[KnowledgeBase] = None, sensor_radius: float = 3.0,
                 sections: Optional[SectionsSource] = None):
        _GoalSeeking.__init__(self, seed)
        self._setup(wanted, knowledge_base, sensor_radius)
        self._robot: Optional[Cell] = None

    def observe_robot(self, memory: AgentMemory, robot: Cell) -> None:
        """Remember the robot's cell: the targets are the cells of its component."""
        self._robot = robot

    def targets(self, memory: AgentMemory) -> np.ndarray:
        """Return the reachable known free cells not looked at, else the frontier."""
        component = _component(memory, self._robot) if self._robot is not None else \
            memory.walkable()
        stale = component & ~self.looked(memory)
        if stale.any():
            return stale
        return memory.frontier() & component

    def is_complete(self, memory: AgentMemory, robot: Cell) -> bool:
        """Return whether nothing is left to look at: searched everywhere (found or not)."""
        self._robot = robot
        self.begin(memory)
        return not self.targets(memory).any()

    def next_move(self, memory: AgentMemory, robot: Cell) -> Optional[Direction]:
        """Return the next move of the search, or None once found or nothing is left."""
        self.begin(memory)
        if self.found(memory):
            return None
        return super().next_move(memory, robot)


class Semantic(_Search, Strategy):
    """Search the likeliest places first, from few viewpoints each (see the module docs)."""

    name = 'semantic'
    completion = 'seen'

    def __init__(self, seed: int = 0, wanted: Iterable[str] = (),
                 knowledge_base: Optional[KnowledgeBase] = None, sensor_radius: float = 3.0,
                 sections: Optional[SectionsSource] = None):
        Strategy.__init__(self, seed)
        if knowledge_base is None:
            raise ValueError('the semantic search needs the knowledge base')
        self._setup(wanted, knowledge_base, sensor_radius)
        self.sections = sections or (lambda: None)
        self.kinds = wanted_kinds(self.wanted, knowledge_base)
        self.rescan = Rescan(seed, self.wanted, knowledge_base, sensor_radius)
        self.done: set[str] = set()          # places done (section names, or the unknown)
        self.place: Optional[str] = None     # the place being looked at
        self.viewpoints: list[Cell] = []     # its viewpoints still to visit
        self.goal: Optional[Cell] = None     # the viewpoint or frontier cell going to
        self.visited: list[str] = []         # the places in the order they were taken
        self._route: tuple[Any, Optional[np.ndarray]] = (None, None)
        self._degraded = False
        self._exhausted: Any = None  # (map version, sections) when no place was left
        self._plans: tuple[Any, dict[str, list[Cell]]] = (None, {})

    # --- places ---------------------------------------------------------------------------

    def _section_map(self, memory: AgentMemory) -> Optional[tuple[np.ndarray, list[str]]]:
        value = self.sections()
        if value is None:
            self._degrade('no section map')
            return None
        labels, names = value
        labels = np.asarray(labels)
        if labels.shape != memory.shape:
            self._degrade(f'a section map of {labels.shape[1]}x{labels.shape[0]} cells for a '
                          f'map of {memory.shape[1]}x{memory.shape[0]}')
            return None
        return labels, list(names)

    def _degrade(self, why: str) -> None:
        if not self._degraded:
            self._degraded = True
            self.notes.append(f'semantic search without sections ({why}): searching like '
                              'rescan until a section map comes')

    def probabilities(self, memory: AgentMemory, robot: Optional[Cell] = None
                      ) -> dict[str, float]:
        """
        Return P(a wanted object there) of every place not done, by place name.

        The unknown is ``UNKNOWN_PLACE`` (''), present when a frontier is reachable from
        ``robot`` (any frontier when ``robot`` is None). Not normalised over the home: the
        values only rank places.
        """
        self.begin(memory)
        result: dict[str, float] = {}
        section_map = self._section_map(memory)
        looked = self.looked(memory)
        walkable = memory.walkable()
        total_prior = 0.0
        if section_map is not None:
            labels, names = section_map
            counts: dict[str, int] = {}
            for name in names:
                counts[section_kind(name)] = counts.get(section_kind(name), 0) + 1
            last_seen: dict[int, list[bool]] = {}
            for obj in memory.objects_named(self.wanted):
                label = int(labels[obj.cell[1], obj.cell[0]])
                if label != NO_SECTION:
                    last_seen.setdefault(label, []).append(obj.gone)
            for index, name in enumerate(names):
                kind = section_kind(name)
                prior = kind_weight(self.kinds, kind, self.knowledge_base) / counts[kind]
                total_prior += prior
                if name in self.done:
                    continue
                cells = (labels == index) & walkable
                size = int(cells.sum())
                if not size:
                    continue
                p = prior * float((cells & ~looked).sum()) / size
                for gone in last_seen.get(index, []):
                    p *= GONE_FACTOR if gone else LAST_SEEN_RAISE
                if p > 0:
                    result[name] = p
            if NO_SECTION_PLACE not in self.done:
                cells = (labels == NO_SECTION) & walkable
                size = int(cells.sum())
                if size:
                    prior = self.knowledge_base.room_priors.object_in_no_section
                    total_prior += prior
                    result[NO_SECTION_PLACE] = prior * float((cells & ~looked).sum()) / size
        component = _component(memory, robot) if robot is not None else walkable
        if (memory.frontier() & component).any():
            unknown = float((~memory.known()).sum())
            fraction = unknown / (unknown + float(walkable.sum()))
            base = total_prior if total_prior > 0 else 1.0
            result[UNKNOWN_PLACE] = base * fraction / max(1.0 - fraction, 1e-9)
        return result

    def _viewpoints(self, memory: AgentMemory, targets: np.ndarray,
                    distances: np.ndarray) -> list[Cell]:
        """Return greedy viewpoints (reachable cells) that see most of ``targets``."""
        offsets, visible = sight_table(memory, self.sensor_radius)
        ys, xs = np.nonzero(targets)
        if not len(xs):
            return []
        # Only cells within the radius of a target can see it: work in that box.
        margin = int(np.floor(self.sensor_radius)) + 1
        height, width = memory.shape
        y0, y1 = max(int(ys.min()) - margin, 0), min(int(ys.max()) + margin + 1, height)
        x0, x1 = max(int(xs.min()) - margin, 0), min(int(xs.max()) + margin + 1, width)
        remaining = targets[y0:y1, x0:x1].copy()
        box_visible = visible[y0:y1, x0:x1]
        box_distances = distances[y0:y1, x0:x1]
        unreachable = box_distances < 0
        total = int(remaining.sum())
        points: list[Cell] = []
        while remaining.any() and len(points) < MAX_VIEWPOINTS:
            gain = sight_gain(offsets, box_visible, remaining)
            gain[unreachable] = 0
            best = int(gain.max())
            if best < MIN_GAIN and (points or best == 0):
                break
            ys, xs = np.nonzero(gain == best)
            near = box_distances[ys, xs]
            closest = np.nonzero(near == near.min())[0].tolist()
            pick = closest[0] if len(closest) == 1 else self.rng.choice(closest)
            cell = (int(xs[pick]), int(ys[pick]))
            points.append((cell[0] + x0, cell[1] + y0))
            seen = seen_from(offsets, box_visible, cell)
            inside = (seen[:, 0] >= 0) & (seen[:, 1] >= 0) & \
                (seen[:, 0] < x1 - x0) & (seen[:, 1] < y1 - y0)
            seen = seen[inside]
            remaining[seen[:, 1], seen[:, 0]] = False
            if 1.0 - remaining.sum() / total >= COVERAGE:
                break
        return points

    @staticmethod
    def _place_cells(section_map: tuple[np.ndarray, list[str]], name: str,
                     memory: AgentMemory) -> np.ndarray:
        """Return the known free cells of a section, or of no section for NO_SECTION_PLACE."""
        labels, names = section_map
        label = NO_SECTION if name == NO_SECTION_PLACE else names.index(name)
        return (labels == label) & memory.walkable()

    def _plan(self, memory: AgentMemory, section_map: Optional[tuple[np.ndarray, list[str]]],
              distances: np.ndarray) -> dict[str, list[Cell]]:
        """Return the viewpoints of every section place, chosen once per map and sections."""
        key = (memory.map_version, id(section_map[0]) if section_map is not None else None)
        if self._plans[0] != key:
            plans: dict[str, list[Cell]] = {}
            if section_map is not None:
                looked = self.looked(memory)
                for name in [*section_map[1], NO_SECTION_PLACE]:
                    if name not in self.done:
                        targets = self._place_cells(section_map, name, memory) & ~looked
                        plans[name] = self._viewpoints(memory, targets, distances)
            self._plans = (key, plans)
        return self._plans[1]

    def _choose_viewpoint(self, memory: AgentMemory, robot: Cell) -> bool:
        """
        Take the viewpoint (or frontier) of the highest P / (distance + 1); False if none.

        The p/c rule at the grain of viewpoints: a viewpoint's P is its place's P times the
        share of the place's cells not looked at that it shows.
        """
        probabilities = self.probabilities(memory, robot)
        if not probabilities:
            return False
        walkable = memory.walkable()
        distances = bfs_distances(walkable, robot)
        section_map = self._section_map(memory)
        plans = self._plan(memory, section_map, distances)
        looked = self.looked(memory)
        offsets, visible = sight_table(memory, self.sensor_radius)
        best: Optional[tuple[float, str, Cell]] = None
        for name in sorted(probabilities):
            if name == UNKNOWN_PLACE:
                ys, xs = np.nonzero(memory.frontier() & (distances >= 0))
                near = distances[ys, xs]
                index = int(np.argmin(near))
                cost = float(near[index]) + UNKNOWN_LOOK * self.sensor_radius + 1.0
                choice = (probabilities[name] / cost, name, (int(xs[index]), int(ys[index])))
                best = choice if best is None or choice[0] > best[0] else best
                continue
            targets = self._place_cells(section_map, name, memory) & ~looked
            left = int(targets.sum())
            kept = []
            for point in plans.get(name, []):
                distance = int(distances[point[1], point[0]])
                if distance < 0:
                    continue
                seen = seen_from(offsets, visible, point)
                gain = int(targets[seen[:, 1], seen[:, 0]].sum())
                if gain == 0 or gain < min(MIN_GAIN, left):
                    continue
                kept.append(point)
                choice = (probabilities[name] * gain / left / (distance + VIEW_COST), name,
                          point)
                best = choice if best is None or choice[0] > best[0] else best
            plans[name] = kept
            if not kept:
                self.done.add(name)
        if best is None:
            return False
        _, self.place, self.goal = best
        self.viewpoints = [] if self.place == UNKNOWN_PLACE else [self.goal]
        if not self.visited or self.visited[-1] != self.place:
            self.visited.append(self.place)
        return True

    # --- moving ---------------------------------------------------------------------------

    def _place_done(self, memory: AgentMemory, robot: Cell) -> bool:
        """Drop viewpoints reached or with nothing left to see; return whether it is done."""
        if self.place == UNKNOWN_PLACE:
            return self.goal is None or not memory.frontier()[self.goal[1], self.goal[0]]
        section_map = self._section_map(memory)
        if section_map is None or (self.place not in section_map[1]
                                   and self.place != NO_SECTION_PLACE):
            return True
        targets = self._place_cells(section_map, self.place, memory) & ~self.looked(memory)
        if not targets.any():
            return True
        offsets, visible = sight_table(memory, self.sensor_radius)
        kept = []
        for point in self.viewpoints:
            if point == robot or not memory.walkable()[point[1], point[0]]:
                continue
            seen = seen_from(offsets, visible, point)
            if targets[seen[:, 1], seen[:, 0]].any():
                kept.append(point)
        self.viewpoints = kept
        return not kept

    @staticmethod
    def _nearest(memory: AgentMemory, robot: Cell, points: list[Cell]) -> Cell:
        """Return the point nearest ``robot`` over known free cells (unreachable last)."""
        if len(points) == 1:
            return points[0]
        distances = bfs_distances(memory.walkable(), robot)

        def key(point: Cell) -> tuple[int, Cell]:
            value = int(distances[point[1], point[0]])
            return (value if value >= 0 else 2**31, point)
        return min(points, key=key)

    def _step_to(self, memory: AgentMemory, robot: Cell, goal: Cell) -> Optional[Direction]:
        """Return the first move of a shortest path to ``goal`` over known free cells."""
        key = (memory.map_version, goal)
        if self._route[0] != key:
            walkable = memory.walkable().copy()
            walkable[goal[1], goal[0]] = True
            self._route = (key, bfs_distances(walkable, goal))
        distances = self._route[1]
        here = int(distances[robot[1], robot[0]])
        if here <= 0:
            return None
        height, width = memory.shape
        for direction, (dx, dy) in _STEPS:
            x, y = robot[0] + dx, robot[1] + dy
            if 0 <= x < width and 0 <= y < height and distances[y, x] == here - 1:
                return direction
        return None

    def next_move(self, memory: AgentMemory, robot: Cell) -> Optional[Direction]:
        """Return the next move of the search, or None once found or nothing is left."""
        self.begin(memory)
        self.rescan.start = self.start
        if self.found(memory):
            return None
        for _ in range(64):  # a place chosen, then done at once (a bounded number of times)
            if self.place is not None and self._place_done(memory, robot):
                self.place, self.goal = None, None
            if self.place is None:
                key = (memory.map_version, id(self.sections()))
                if self._exhausted == key or not self._choose_viewpoint(memory, robot):
                    self._exhausted = key  # until the map or the sections change
                    return self.rescan.next_move(memory, robot)
            if self.place != UNKNOWN_PLACE:
                if not self.viewpoints:
                    continue
                self.goal = self._nearest(memory, robot, self.viewpoints)
            direction = self._step_to(memory, robot, self.goal)
            if direction is not None:
                return direction
            if self.place != UNKNOWN_PLACE:
                self.viewpoints = [p for p in self.viewpoints if p != self.goal]
            else:
                self.place = None
        return self.rescan.next_move(memory, robot)

    def is_complete(self, memory: AgentMemory, robot: Cell) -> bool:
        """Return whether nothing is left to look at: searched everywhere (found or not)."""
        return self.rescan.is_complete(memory, robot)


_CLASSES = {'semantic': Semantic, 'rescan': Rescan}


def make_search(name: str, seed: int = 0, wanted: Iterable[str] = (),
                knowledge_base: Optional[KnowledgeBase] = None, sensor_radius: float = 3.0,
                sections: Optional[SectionsSource] = None) -> Strategy:
    """
    Return a new search strategy by name (``semantic`` or ``rescan``), seeded.

    :param wanted: the names or categories looked for (the Explore goal's stop_when_seen).
    :param knowledge_base: where objects are likely (semantic needs it).
    :param sensor_radius: the robot's sensing radius [cells], > 0.
    :param sections: returns the current section map ``(labels [y, x] int, names)`` or
        None (semantic then searches like rescan and says so in ``notes``).
    :raises ValueError: for an unknown name, no wanted names or a bad radius, naming it.
    """
    if name not in _CLASSES:
        raise ValueError(f'unknown search strategy {name!r}: use one of '
                         f'{", ".join(SEARCH_STRATEGIES)}')
    return _CLASSES[name](seed, wanted, knowledge_base, sensor_radius, sections)
