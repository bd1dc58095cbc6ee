"""
Object placement sampled from the knowledge base, deterministic for a seed.

``sample_objects`` is how the paper instantiates a home: "we instantiate objects in the
zones by sampling the attribute distributions in the knowledge dictionary". For a home
with ground-truth sections:

1. every section present gets its key objects (toilet, bed, gas cooker), against a wall;
2. every other object kind of the knowledge base (furniture, then movable objects) is
   placed once, in a section drawn by its section weights renormalised over the sections
   present (kinds none of whose sections is present are left out);
3. furniture goes on a cell against a wall, never on the spawn cell, never on or beside a
   doorway (a free cell between two walls) and never where it would cut any free cell
   off from the spawn (checked with ``grid.bfs_distances``); movable objects go on free,
   reachable, not yet used cells.

``count`` limits (or extends) the total: key objects first, then a seeded shuffle of the
other kinds, then extra movable objects drawn at random.

A home **without** ground-truth sections (a floor plan) gets the sections of
``typed_rooms.typed_sections``: its geometric rooms, each named by size and place with the
segmentation's priors (a corridor gets no section, so no objects). The home's ``sections``
stay NO_SECTION: the typing only decides where objects go.
"""

import random
from typing import Optional

from esni_core.grid import bfs_distances, Cell
from esni_core.home import Home, NO_SECTION, PlacedObject
from esni_core.knowledge import KnowledgeBase
import numpy as np

MAX_BFS_TRIES = 40      # connectivity checks per furniture before giving up on it


def sample_objects(home: Home, knowledge_base: KnowledgeBase, seed: int = 0,
                   count: Optional[int] = None) -> list[PlacedObject]:
    """
    Return objects sampled for ``home`` from the knowledge base (see the module doc).

    :param seed: the same seed always gives the same objects for the same home and base.
    :param count: total number of objects; None places every kind whose sections exist.
    :returns: objects with id 0, furniture first.
    """
    rng = random.Random(seed)
    walkable = ~home.walls
    reachable = bfs_distances(walkable, home.spawn) >= 0
    labels, names = _placement_sections(home, knowledge_base, reachable)
    cells: dict[str, list[Cell]] = {}
    for index, name in enumerate(names):
        ys, xs = np.nonzero((labels == index) & reachable)
        section_cells = [(int(x), int(y)) for x, y in zip(xs, ys)
                         if (int(x), int(y)) != home.spawn]
        if section_cells:
            cells.setdefault(name, []).extend(section_cells)
    plan = _plan(knowledge_base, cells, count, rng)
    placer = _Placer(home, walkable, reachable, rng)
    placed = []
    for name, section in plan:
        if not knowledge_base.objects[name].movable:
            cell = placer.place_furniture(cells[section])
            if cell is not None:
                placed.append(PlacedObject(name, cell))
    for name, section in plan:
        if knowledge_base.objects[name].movable:
            cell = placer.place_movable(cells[section])
            if cell is not None:
                placed.append(PlacedObject(name, cell))
    return placed


def _placement_sections(home: Home, knowledge_base: KnowledgeBase,
                        reachable: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Return (section index per cell, section names): ground truth if any, else typed rooms."""
    if ((home.sections != NO_SECTION) & reachable).any():
        return home.sections, list(home.section_names)
    # Imported here: scipy takes most of a second to import, and only homes without
    # sections need it; every other loader and command goes without.
    from esni_core.typed_rooms import typed_sections
    return (typed_sections(reachable, knowledge_base, home.resolution),
            list(knowledge_base.section_names))


def _plan(knowledge_base: KnowledgeBase, cells: dict, count, rng) -> list[tuple[str, str]]:
    """Return (object kind, section) pairs to place, key objects first."""
    present = [name for name in knowledge_base.section_names if name in cells]
    keys = [(obj.name, obj.key_section) for obj in knowledge_base.objects.values()
            if obj.key and obj.key_section in cells]
    keys.sort(key=lambda pair: present.index(pair[1]))
    others = [obj for obj in knowledge_base.objects.values() if not obj.key]
    others.sort(key=lambda obj: obj.movable)  # furniture first, then file order

    def draw(obj):
        options = [(s, w) for s, w in obj.sections.items() if s in cells]
        if not options:
            return None
        return rng.choices([s for s, _ in options], weights=[w for _, w in options])[0]

    if count is None:
        plan = list(keys)
        for obj in others:
            section = draw(obj)
            if section is not None:
                plan.append((obj.name, section))
        return plan
    if count < 0:
        raise ValueError(f'count {count} must be >= 0')
    plan = keys[:count]
    shuffled = list(others)
    rng.shuffle(shuffled)
    for obj in shuffled:
        if len(plan) >= count:
            break
        section = draw(obj)
        if section is not None:
            plan.append((obj.name, section))
    movable = [obj for obj in others if obj.movable and draw(obj) is not None]
    while len(plan) < count and movable:
        obj = rng.choice(movable)
        plan.append((obj.name, draw(obj)))
    return plan


class _Placer:
    """Keeps the cells taken so far and the free space reachable from spawn."""

    def __init__(self, home: Home, walkable: np.ndarray, reachable: np.ndarray,
                 rng: random.Random):
        self.home = home
        self.walls = home.walls
        self.walkable = walkable & reachable
        self.reachable_count = int(self.walkable.sum())
        self.rng = rng
        self.taken: set[Cell] = set()
        self.no_furniture = self._doorway_zone()

    def _doorway_zone(self) -> np.ndarray:
        """
        Return cells on or beside a doorway.

        A doorway cell is a free cell in a gap of one or two cells between walls, across
        either axis (a door in a wall, a narrow corridor).
        """
        height, width = self.walls.shape
        padded = np.ones((height + 4, width + 4), dtype=bool)
        padded[2:-2, 2:-2] = self.walls

        def wall(dx, dy):
            return padded[2 + dy:2 + dy + height, 2 + dx:2 + dx + width]

        doorway = np.zeros(self.walls.shape, dtype=bool)
        for (ax, ay) in ((1, 0), (0, 1)):
            before, after = wall(-ax, -ay), wall(ax, ay)
            doorway |= (before & after) | (before & wall(2 * ax, 2 * ay)) \
                | (wall(-2 * ax, -2 * ay) & after)
        doorway &= ~self.walls
        zone = doorway.copy()
        zone[1:, :] |= doorway[:-1, :]
        zone[:-1, :] |= doorway[1:, :]
        zone[:, 1:] |= doorway[:, :-1]
        zone[:, :-1] |= doorway[:, 1:]
        return zone

    def _against_wall(self, cell: Cell) -> bool:
        x, y = cell
        height, width = self.walls.shape
        return any(not (0 <= nx < width and 0 <= ny < height) or self.walls[ny, nx]
                   for nx, ny in ((x, y + 1), (x, y - 1), (x - 1, y), (x + 1, y)))

    def _locally_safe(self, cell: Cell) -> bool:
        """Return True if the free 4-neighbours stay joined around the cell's 8-ring."""
        x, y = cell
        height, width = self.walls.shape
        ring = [(0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1), (-1, 0), (-1, 1)]
        free = [0 <= x + dx < width and 0 <= y + dy < height
                and bool(self.walkable[y + dy, x + dx]) for dx, dy in ring]
        sides = [i for i in (0, 2, 4, 6) if free[i]]
        if len(sides) <= 1:
            return True
        if all(free):
            return True
        start = free.index(False)
        runs = []
        run = []
        for k in range(1, 9):
            i = (start + k) % 8
            if free[i]:
                run.append(i)
            elif run:
                runs.append(run)
                run = []
        if run:
            runs.append(run)
        return any(all(side in r for side in sides) for r in runs)

    def _keeps_connected(self, cell: Cell) -> bool:
        if self._locally_safe(cell):
            return True
        x, y = cell
        self.walkable[y, x] = False
        count = int((bfs_distances(self.walkable, self.home.spawn) >= 0).sum())
        self.walkable[y, x] = True
        return count == self.reachable_count - 1

    def place_furniture(self, section_cells: list[Cell]) -> Optional[Cell]:
        """Return a cell for a furniture in a section (taken), or None if none is safe."""
        spawn = self.home.spawn
        free = [c for c in section_cells if c not in self.taken and c != spawn
                and self.walkable[c[1], c[0]]]
        usable = [c for c in free if not self.no_furniture[c[1], c[0]]]
        against = [c for c in usable if self._against_wall(c)]
        # Last resort (tiny or narrow rooms): a doorway-zone cell, still only if nothing is
        # cut off.
        tiers = (against, [c for c in usable if not self._against_wall(c)],
                 [c for c in free if self.no_furniture[c[1], c[0]]])
        for candidates in tiers:
            candidates = list(candidates)
            self.rng.shuffle(candidates)
            tries = 0
            for cell in candidates:
                if self._locally_safe(cell):
                    return self._take(cell, furniture=True)
                if tries < MAX_BFS_TRIES:
                    tries += 1
                    if self._keeps_connected(cell):
                        return self._take(cell, furniture=True)
        return None

    def place_movable(self, section_cells: list[Cell]) -> Optional[Cell]:
        """Return a free reachable cell of a section for a movable object, or None."""
        usable = [c for c in section_cells if c not in self.taken
                  and self.walkable[c[1], c[0]]]
        if not usable:
            return None
        return self._take(self.rng.choice(usable), furniture=False)

    def _take(self, cell: Cell, furniture: bool) -> Cell:
        self.taken.add(cell)
        if furniture:
            self.walkable[cell[1], cell[0]] = False
            self.reachable_count -= 1
        return cell
