"""Hand-made grids and a slow, obviously-correct voting reference for the tests."""

from dataclasses import dataclass
import math

from esni_core.agent_view import KnownObject
from esni_core.grid import line_of_sight
from esni_core.home import Home, NO_SECTION, PlacedObject
from esni_core.knowledge import load_knowledge_base
from esni_segmentation.segmentation import wall_mask
import numpy as np

KB = load_knowledge_base()
MIN_D2 = 0.5  # the documented d² of an object on the cell itself


@dataclass
class Grid:
    """A parsed ASCII grid: occupancy, objects, ground-truth sections."""

    occupancy: np.ndarray
    objects: list
    sections: np.ndarray
    section_names: list


def parse(rows: list[str], objects: dict[str, tuple[str, ...]] = None,
          sections: dict[str, str] = None) -> Grid:
    """
    Parse rows (top row first): '#' wall, '.' free, other letters: object or section marks.

    ``objects`` maps a mark to object names placed on that mark's cells (one per cell, in
    row-major order from the top). ``sections`` maps a mark to the ground-truth section of
    the cell (object marks may be both).
    """
    objects = objects or {}
    sections = sections or {}
    rows = rows[::-1]
    height, width = len(rows), len(rows[0])
    occupancy = np.zeros((height, width), dtype=np.int8)
    names = sorted(set(sections.values()))
    truth = np.full((height, width), NO_SECTION, dtype=np.int16)
    placed = []
    counters = dict.fromkeys(objects, 0)
    for y in reversed(range(height)):
        for x, char in enumerate(rows[y]):
            if char == '#':
                occupancy[y, x] = 100
                continue
            if char in sections:
                truth[y, x] = names.index(sections[char])
            if char in objects:
                name = objects[char][counters[char] % len(objects[char])]
                counters[char] += 1
                movable = KB.objects[name].movable
                placed.append(KnownObject(name, (x, y), movable, len(placed) + 1))
                if not movable:
                    occupancy[y, x] = 100
    return Grid(occupancy, placed, truth, names)


def home_from_grid(grid: Grid, name: str = 'handmade') -> Home:
    """Return a Home with the grid's walls, sections and objects."""
    furniture = np.zeros(grid.occupancy.shape, dtype=bool)
    for obj in grid.objects:
        if not obj.movable:
            furniture[obj.cell[1], obj.cell[0]] = True
    walls = (grid.occupancy == 100) & ~furniture
    free = np.argwhere(~walls)
    return Home(name, walls, grid.sections.copy(), list(grid.section_names),
                [PlacedObject(o.name, o.cell, o.id) for o in grid.objects],
                (int(free[0][1]), int(free[0][0])))


def reference_votes(occupancy, objects, kb, discount, sight_range):
    """Return (bins dict cell -> list, key dict cell -> section index) the slow way."""
    walls = wall_mask(occupancy, objects, kb)
    height, width = occupancy.shape
    sections = kb.section_names
    limit = math.inf if not sight_range else sight_range
    objs = sorted([o for o in objects if o.name in kb.objects],
                  key=lambda o: (o.name, o.cell[0], o.cell[1]))
    bins, keys = {}, {}
    for y in range(height):
        for x in range(width):
            if occupancy[y, x] != 0:
                continue
            cell_bins = [0.0] * len(sections)
            best_key = None
            for obj in objs:
                d2 = (x - obj.cell[0]) ** 2 + (y - obj.cell[1]) ** 2
                sees = math.sqrt(d2) <= limit and line_of_sight(walls, obj.cell, (x, y))
                n = 1.0 if sees else discount
                info = kb.objects[obj.name]
                for section, weight in info.sections.items():
                    cell_bins[sections.index(section)] += weight / (n * max(d2, MIN_D2))
                if info.key and sees:
                    candidate = (d2, sections.index(info.key_section))
                    if best_key is None or candidate < best_key:
                        best_key = candidate
            bins[(x, y)] = cell_bins
            if best_key is not None:
                keys[(x, y)] = best_key[1]
    return bins, keys
