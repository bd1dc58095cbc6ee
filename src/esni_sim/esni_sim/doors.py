"""
Doors: the doorways of a home, found in its walls, that people may close and open.

Pure Python (numpy, scipy), no rclpy. A *door* is a narrow opening in a wall through which
two different ground-truth sections meet (or a section and unlabelled space, called
``corridor``). Found per row and per column of the wall grid (cells outside the map count as
wall):

1. an *opening*: a run of free cells, at most ``MAX_WIDTH`` cells long, with a wall at both
   ends; with the same run in the rows beside it (same cells free, walls at both ends) it
   makes a tunnel through a wall at most ``MAX_DEPTH`` cells thick;
2. the row on each side of the tunnel is free over the opening's whole width, and the
   space widens there (the tunnel ended because a flank is free): so a narrow room or a
   corridor, whose rows are all alike, is no door;
3. closing it cuts the passage: in a window ``CUT_MARGIN`` cells around the tunnel, the
   cells on its two sides are not connected once its cells are walls. An opening beside a
   pillar or a wall stub, which people walk around, is no door;
4. the two sides belong to different sections: each side is named by the majority label of
   the free cells straight beyond the opening (up to ``width + VOTE_EXTRA`` cells deep, up to
   the next wall), so that a few cells of one room's label bleeding into the other (real
   floor plans) do not decide it. Open-plan boundaries (no wall at the ends, or wider than
   ``MAX_WIDTH``) are no doors.

The width bound: the built-in homes (0.25 m per cell) have doorways of 1-2 cells, the real
HouseExpo homes (0.2 m per cell) of 3-6 cells (0.6-1.2 m, a double door at most). Open-plan
boundaries in the real homes are 8 or more cells wide. So ``MAX_WIDTH`` is 6 cells.
"""

from collections import Counter
from dataclasses import dataclass
from typing import Optional

from esni_core.grid import Cell
from esni_core.home import Home, NO_SECTION
import numpy as np
from scipy import ndimage

MAX_WIDTH = 6     # widest doorway [cells]: 1.2 m on the real homes (0.2 m per cell)
MAX_DEPTH = 3     # thickest wall a doorway passes [cells]
CUT_MARGIN = 2    # the window of the cut test reaches this far around the tunnel [cells]
VOTE_EXTRA = 3    # a side's label is voted this many cells deeper than the opening is wide
CORRIDOR = 'corridor'  # the name of unlabelled free space (halls, corridors, storage)


@dataclass(frozen=True)
class Door:
    """
    A doorway of a home, between two sections.

    ``name`` is ``<section>|<section>`` in sorted order (``bedroom|kitchen``); when two
    sections share several doors, the second and later get `` 2``, `` 3``, … (ordered by
    their first cell). ``cells`` are the opening's cells (closed, they are walls);
    ``sides`` the free cells just beyond it on each side, in the order of ``sections``.
    """

    name: str
    cells: tuple[Cell, ...]
    sections: tuple[str, str]
    sides: tuple[tuple[Cell, ...], tuple[Cell, ...]] = ((), ())

    def said(self) -> str:
        """Return the door for people: ``the door between the bedroom and the kitchen``."""
        first, second = (room_said(s) for s in self.sections)
        return f'the door between {first} and {second}'


def room_said(section: str) -> str:
    """Return a true section for people: ``living_room`` -> ``the living room``."""
    return 'the ' + section.replace('_', ' ')


def section_name(home: Home, label: int) -> str:
    """Return the true section name of a label, ``corridor`` for unlabelled space."""
    return CORRIDOR if label == NO_SECTION else home.section_names[label]


def find_doors(home: Home, max_width: int = MAX_WIDTH) -> list[Door]:
    """
    Return the doors of ``home``, sorted by name.

    :param max_width: the widest opening that counts as a door [cells].
    """
    free = ~np.asarray(home.walls, dtype=bool)
    labels = np.asarray(home.sections)
    found: list[tuple[tuple[Cell, ...], tuple[int, int], tuple[tuple[Cell, ...], ...]]] = []
    # Openings along x (a wall running along x, crossed along y), then along y (transposed).
    for transposed in (False, True):
        grid, grid_labels = (free.T, labels.T) if transposed else (free, labels)
        for cells, side_labels, sides in _openings(grid, grid_labels, max_width):
            if transposed:
                cells = [(r, c) for r, c in cells]
                sides = tuple([(r, c) for r, c in side] for side in sides)
            else:
                cells = [(c, r) for r, c in cells]
                sides = tuple([(c, r) for r, c in side] for side in sides)
            found.append((tuple(sorted(cells)), side_labels,
                          tuple(tuple(sorted(side)) for side in sides)))
    taken: set[Cell] = set()
    doors: list[tuple[tuple[str, str], tuple[Cell, ...], tuple]] = []
    for cells, (first, second), sides in sorted(found):
        if taken.intersection(cells):
            continue  # a corner opening found along both axes: keep one
        taken.update(cells)
        pair = [(section_name(home, first), sides[0]), (section_name(home, second), sides[1])]
        pair.sort(key=lambda entry: entry[0])
        doors.append(((pair[0][0], pair[1][0]), cells, (pair[0][1], pair[1][1])))
    doors.sort(key=lambda door: (door[0], door[1]))
    result: list[Door] = []
    count: Counter = Counter()
    for sections, cells, sides in doors:
        count[sections] += 1
        name = '|'.join(sections) + (f' {count[sections]}' if count[sections] > 1 else '')
        result.append(Door(name, cells, sections, sides))
    return result


def _openings(free: np.ndarray, labels: np.ndarray, max_width: int):
    """
    Yield ``(cells, (label, label), (side, side))`` of the doorways along axis 1.

    In array coordinates ``(row, column)``: an opening is a run along a row, crossed from
    the row below to the row above.
    """
    rows, cols = free.shape
    padded = np.pad(free, 1, constant_values=False)  # outside the map is wall

    def tunnel_row(row: int, c0: int, c1: int) -> bool:
        if not 0 <= row < rows:
            return False
        line = padded[row + 1]
        return bool(line[c0 + 1:c1 + 2].all() and not line[c0] and not line[c1 + 2])

    def side_free(row: int, c0: int, c1: int) -> bool:
        return 0 <= row < rows and bool(free[row, c0:c1 + 1].all())

    for row in range(rows):
        line = padded[row + 1].astype(np.int8)
        change = np.diff(line)
        for c0, end in zip(np.flatnonzero(change == 1), np.flatnonzero(change == -1)):
            c0, c1 = int(c0), int(end) - 1
            if c1 - c0 + 1 > max_width or tunnel_row(row - 1, c0, c1):
                continue  # too wide, or not the first row of its tunnel
            top = row
            while top - row < MAX_DEPTH and tunnel_row(top + 1, c0, c1):
                top += 1
            if tunnel_row(top + 1, c0, c1):
                continue  # deeper than a wall: a narrow room or corridor
            below, above = row - 1, top + 1
            if not (side_free(below, c0, c1) and side_free(above, c0, c1)):
                continue
            if not _cuts(free, row, top, c0, c1):
                continue
            width = c1 - c0 + 1
            first = _vote(free, labels, below, -1, c0, c1, width + VOTE_EXTRA)
            second = _vote(free, labels, above, 1, c0, c1, width + VOTE_EXTRA)
            if first is None or second is None or first == second:
                continue
            cells = [(r, c) for r in range(row, top + 1) for c in range(c0, c1 + 1)]
            sides = ([(below, c) for c in range(c0, c1 + 1)],
                     [(above, c) for c in range(c0, c1 + 1)])
            yield cells, (first, second), sides


def _cuts(free: np.ndarray, bottom: int, top: int, c0: int, c1: int) -> bool:
    """Return whether closing rows bottom..top over c0..c1 parts the rows beside them."""
    rows, cols = free.shape
    r0, r1 = max(bottom - 1 - CUT_MARGIN, 0), min(top + 1 + CUT_MARGIN, rows - 1)
    k0, k1 = max(c0 - CUT_MARGIN, 0), min(c1 + CUT_MARGIN, cols - 1)
    window = free[r0:r1 + 1, k0:k1 + 1].copy()
    window[bottom - r0:top - r0 + 1, c0 - k0:c1 - k0 + 1] = False
    components, _ = ndimage.label(window)
    below = set(components[bottom - 1 - r0, c0 - k0:c1 - k0 + 1].tolist())
    above = set(components[top + 1 - r0, c0 - k0:c1 - k0 + 1].tolist())
    return not below & above


def _vote(free: np.ndarray, labels: np.ndarray, start: int, direction: int, c0: int, c1: int,
          depth: int) -> Optional[int]:
    """Return the majority label of the free cells straight beyond an opening, or None."""
    rows = free.shape[0]
    votes: Counter = Counter()
    for c in range(c0, c1 + 1):
        r = start
        for _ in range(depth):
            if not 0 <= r < rows or not free[r, c]:
                break
            votes[int(labels[r, c])] += 1
            r += direction
    if not votes:
        return None
    return votes.most_common(1)[0][0]
