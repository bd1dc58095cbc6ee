"""
Breadth-first searches on flat cell indices, the inner loops of the planners.

``esni_core.grid`` has the BFS (``bfs_distances``, and ``flat_offset_bfs`` on flat Python
lists, index ``y * width + x``) and A*. The searches here add what the section planner
needs:

- ``offset_bfs``: distances from several sources that start with different costs (Dial's
  algorithm on a unit-weight grid: one pass for a whole layer of candidate boundary points);
  ``region_bfs`` runs it on a ``Region``, the bounding rectangle of a section;
- ``walk_back``: the path down such a distance field to the source it came from;
- ``spread_labels``: every unlabelled cell takes the label of the nearest labelled cell.
"""

from collections import deque
from typing import Iterable, Optional

from esni_core.grid import Cell, flat_offset_bfs
import numpy as np


def _neighbours(index: int, width: int, size: int) -> list[int]:
    """Return the flat 4-neighbours of ``index`` in Direction order (up, down, left, right)."""
    x = index % width
    result = []
    if index + width < size:
        result.append(index + width)
    if index >= width:
        result.append(index - width)
    if x > 0:
        result.append(index - 1)
    if x < width - 1:
        result.append(index + 1)
    return result


class Region:
    """
    The bounding rectangle of a mask, with the mask's cells inside it as a flat list.

    Searches inside one section run on its rectangle only, so their cost is the section's
    size, not the map's.

    :param mask: bool ``[y, x]`` cells a search may enter.
    :param extra: cells the rectangle must contain too (e.g. sources).
    """

    def __init__(self, mask: np.ndarray, extra: Iterable[Cell] = ()):
        ys, xs = np.nonzero(mask)
        extra = list(extra)
        xs = np.concatenate([xs, [c[0] for c in extra]]).astype(np.int64)
        ys = np.concatenate([ys, [c[1] for c in extra]]).astype(np.int64)
        if xs.size == 0:
            self.x0 = self.y0 = self.width = self.height = 0
            self.allowed: list[bool] = []
            return
        self.x0, self.y0 = int(xs.min()), int(ys.min())
        self.width, self.height = int(xs.max()) - self.x0 + 1, int(ys.max()) - self.y0 + 1
        self.allowed = mask[self.y0:self.y0 + self.height,
                            self.x0:self.x0 + self.width].ravel().tolist()

    def index(self, cell: Cell) -> int:
        """Return the flat index of ``cell`` in the rectangle, or -1 outside it."""
        x, y = cell[0] - self.x0, cell[1] - self.y0
        if 0 <= x < self.width and 0 <= y < self.height:
            return y * self.width + x
        return -1

    def cell(self, index: int) -> Cell:
        """Return the map cell of a flat index of the rectangle."""
        return (self.x0 + index % self.width, self.y0 + index // self.width)


def offset_bfs(mask: np.ndarray, sources: Iterable[tuple[int, Cell]]) -> list[int]:
    """
    Return 4-connected distances inside ``mask`` from sources with start costs.

    A cell's distance is ``min over sources s of cost(s) + steps(s -> cell)``, steps taken
    on ``mask`` cells only (a source itself counts as inside).

    :param mask: bool ``[y, x]`` array of the cells the search may enter.
    :param sources: ``(cost, (x, y))`` pairs, cost >= 0 [steps].
    :returns: a flat list (index ``y * width + x``) of distances, -1 where unreached.
    """
    height, width = mask.shape
    flat = [(int(cost), cell[1] * width + cell[0]) for cost, cell in sources]
    return flat_offset_bfs(mask.ravel().tolist(), width, height, flat)


def region_bfs(region: Region, sources: Iterable[tuple[int, Cell]]) -> list[int]:
    """
    Return ``offset_bfs`` distances on a ``Region``, as a flat list of the rectangle.

    Sources outside the rectangle are ignored.
    """
    flat = []
    for cost, cell in sources:
        index = region.index(cell)
        if index >= 0:
            flat.append((int(cost), index))
    return flat_offset_bfs(region.allowed, region.width, region.height, flat)


def walk_back(dist: list[int], width: int, source_costs: dict[int, int],
              target: int) -> Optional[list[int]]:
    """
    Return the flat cells from a source down to ``target`` along an ``offset_bfs`` field.

    :param source_costs: flat index -> start cost of the sources of the search.
    :returns: indices from the source to ``target``, or None if ``target`` is unreached.
    """
    if dist[target] < 0:
        return None
    size = len(dist)
    path = [target]
    index = target
    while source_costs.get(index) != dist[index]:
        want = dist[index] - 1
        for neighbour in _neighbours(index, width, size):
            if dist[neighbour] == want:
                index = neighbour
                break
        else:  # pragma: no cover - a field from offset_bfs always leads down to a source
            raise ValueError(f'distance field has no descent from flat cell {index}')
        path.append(index)
    path.reverse()
    return path


def spread_labels(labels: np.ndarray, passable: np.ndarray) -> np.ndarray:
    """
    Give every unlabelled passable cell the label of the nearest labelled passable cell.

    Nearest is by 4-connected steps over ``passable`` cells; ties go to the label that
    reaches the cell first in a BFS seeded in row-major order and expanded in Direction
    order (deterministic). Cells that no label reaches stay -1; cells off ``passable`` keep
    their label.

    :returns: a new int16 array.
    """
    result = labels.astype(np.int16, copy=True)
    unlabelled = passable & (result < 0)
    if not unlabelled.any():
        return result
    height, width = labels.shape
    size = height * width
    flat = result.ravel().tolist()
    todo = unlabelled.ravel().tolist()
    seeds = np.flatnonzero(passable.ravel() & (result.ravel() >= 0)).tolist()
    queue = deque(seeds)
    while queue:
        index = queue.popleft()
        label = flat[index]
        for neighbour in _neighbours(index, width, size):
            if todo[neighbour]:
                todo[neighbour] = False
                flat[neighbour] = label
                queue.append(neighbour)
    return np.asarray(flat, dtype=np.int16).reshape(height, width)
