"""
Grid geometry shared by every ESNI package: cells, moves, line of sight, BFS and A*.

Cells are ``(x, y)`` tuples, x = column, y = row, row 0 at the map origin (bottom). Arrays
are indexed ``[y, x]`` so that ``array.ravel()`` is the row-major order of
``nav_msgs/OccupancyGrid`` (index ``y * width + x``).
"""

from collections import deque
import enum
import heapq
from typing import Iterator, Optional

import numpy as np

Cell = tuple[int, int]


class Direction(enum.IntEnum):
    """The four moves of the grid robot; values match ``esni_interfaces/srv/Move``."""

    UP = 0
    DOWN = 1
    LEFT = 2
    RIGHT = 3

    @property
    def delta(self) -> Cell:
        """Return the ``(dx, dy)`` of one step in this direction."""
        return _DELTAS[self]

    @classmethod
    def parse(cls, value: 'str | int | Direction') -> 'Direction':
        """
        Return the direction named by ``value`` (UP/up/0, …).

        :raises ValueError: naming the value and the accepted ones.
        """
        if isinstance(value, str):
            try:
                return cls[value.strip().upper()]
            except KeyError:
                pass
        else:
            try:
                return cls(int(value))
            except ValueError:
                pass
        raise ValueError(f'unknown direction {value!r}: expected one of UP, DOWN, LEFT, RIGHT '
                         f'or 0-3')


_DELTAS = {Direction.UP: (0, 1), Direction.DOWN: (0, -1),
           Direction.LEFT: (-1, 0), Direction.RIGHT: (1, 0)}


def step(cell: Cell, direction: Direction) -> Cell:
    """Return the cell one move from ``cell`` in ``direction``."""
    dx, dy = direction.delta
    return (cell[0] + dx, cell[1] + dy)


def direction_between(a: Cell, b: Cell) -> Direction:
    """
    Return the move that takes 4-neighbour ``a`` to ``b``.

    :raises ValueError: if the cells are not 4-neighbours.
    """
    delta = (b[0] - a[0], b[1] - a[1])
    for direction, direction_delta in _DELTAS.items():
        if delta == direction_delta:
            return direction
    raise ValueError(f'cells {a} and {b} are not 4-neighbours')


def in_bounds(cell: Cell, shape: tuple[int, int]) -> bool:
    """Return whether ``cell`` lies on a grid of ``shape`` = ``(height, width)``."""
    return 0 <= cell[0] < shape[1] and 0 <= cell[1] < shape[0]


def neighbours4(cell: Cell, shape: tuple[int, int]) -> Iterator[Cell]:
    """Yield the in-bounds 4-neighbours of ``cell`` in Direction order (up, down, left, right)."""
    x, y = cell
    for dx, dy in ((0, 1), (0, -1), (-1, 0), (1, 0)):
        if 0 <= x + dx < shape[1] and 0 <= y + dy < shape[0]:
            yield (x + dx, y + dy)


def boundary_pairs(labels: np.ndarray, background: int = -1) -> np.ndarray:
    """
    Return every (a, b, x, y) with cell (x, y) labelled a and a 4-neighbour labelled b != a.

    Cells labelled ``background`` belong to nothing. The one rule of which labelled regions
    touch, for the section graph and for naming rooms by their neighbours.

    :returns: an int64 array ``(K, 4)``, unique rows sorted by (a, b, y, x).
    :raises ValueError: if ``labels`` is not 2-D.
    """
    labels = np.asarray(labels)
    if labels.ndim != 2:
        raise ValueError(f'labels must be a 2-D array [y, x], got shape {labels.shape}')
    height, width = labels.shape
    rows = []
    for dx, dy in _DELTAS.values():
        # Cell (x, y) and its neighbour (x + dx, y + dy), both on the map.
        ys = slice(max(0, -dy), height - max(0, dy))
        xs = slice(max(0, -dx), width - max(0, dx))
        nys = slice(max(0, dy), height - max(0, -dy))
        nxs = slice(max(0, dx), width - max(0, -dx))
        here, there = labels[ys, xs], labels[nys, nxs]
        hit = (here != background) & (there != background) & (here != there)
        y, x = np.nonzero(hit)
        rows.append(np.stack([here[y, x], there[y, x], x + xs.start, y + ys.start], axis=1))
    pairs = np.concatenate(rows).astype(np.int64) if rows else np.zeros((0, 4), np.int64)
    if pairs.size == 0:
        return pairs.reshape(0, 4)
    pairs = np.unique(pairs, axis=0)
    order = np.lexsort((pairs[:, 2], pairs[:, 3], pairs[:, 1], pairs[:, 0]))
    return pairs[order]


def line_cells(a: Cell, b: Cell) -> list[Cell]:
    """
    Return the Bresenham line from ``a`` to ``b``, both ends included.

    The line is traced from ``a``; it is not always the reverse of the line from ``b``.
    """
    x0, y0 = a
    x1, y1 = b
    dx, dy = abs(x1 - x0), -abs(y1 - y0)
    sx, sy = (1 if x1 >= x0 else -1), (1 if y1 >= y0 else -1)
    err = dx + dy
    cells = [(x0, y0)]
    while (x0, y0) != (x1, y1):
        e2 = 2 * err
        if e2 >= dy:
            err += dy
            x0 += sx
        if e2 <= dx:
            err += dx
            y0 += sy
        cells.append((x0, y0))
    return cells


def line_of_sight(blocked: np.ndarray, a: Cell, b: Cell) -> bool:
    """
    Return whether ``b`` is visible from ``a``: no blocked cell strictly between them.

    The end cells themselves may be blocked: a wall is seen, what lies behind it is not.
    """
    return not any(blocked[y, x] for x, y in line_cells(a, b)[1:-1])


def disc_offsets(radius: float) -> list[Cell]:
    """Return every ``(dx, dy)`` with ``dx² + dy² <= radius²``, nearest first."""
    r = int(np.floor(radius))
    offsets = [(dx, dy) for dx in range(-r, r + 1) for dy in range(-r, r + 1)
               if dx * dx + dy * dy <= radius * radius]
    return sorted(offsets, key=lambda o: (o[0] * o[0] + o[1] * o[1], o))


def bfs_distances(walkable: np.ndarray, start: Cell) -> np.ndarray:
    """
    Return 4-connected step distances from ``start`` over ``walkable`` cells.

    Computed by ``flat_offset_bfs`` on flat Python lists, several times faster than
    indexing the numpy array cell by cell.

    :returns: an int32 array shaped like ``walkable``, -1 where unreachable (everywhere if
        ``start`` is off the map or not walkable).
    """
    height, width = walkable.shape
    if not in_bounds(start, walkable.shape) or not walkable[start[1], start[0]]:
        return np.full(walkable.shape, -1, dtype=np.int32)
    dist = flat_offset_bfs(np.asarray(walkable).ravel().tolist(), width, height,
                           [(0, int(start[1]) * width + int(start[0]))])
    return np.asarray(dist, dtype=np.int32).reshape(height, width)


def flat_offset_bfs(allowed: list, width: int, height: int,
                    sources: list[tuple[int, int]]) -> list[int]:
    """
    Return distances from ``(cost, flat index)`` sources over the ``allowed`` flat cells.

    A cell's distance is ``min over sources s of cost(s) + steps(s -> cell)``, 4-connected
    steps on allowed cells only (a source itself counts as allowed). Flat index is
    ``y * width + x``. Sources are taken in cost order merged with the BFS queue (Dial's
    algorithm for unit steps), so each cell is settled once.

    :param allowed: ``width * height`` truth values, row-major.
    :param sources: ``(cost, flat index)`` pairs, cost >= 0 [steps].
    :returns: a flat list of distances, -1 where unreached.
    """
    size = height * width
    dist = [-1] * size
    pending = sorted(sources)
    queue: deque = deque()
    next_source = 0
    while queue or next_source < len(pending):
        if next_source < len(pending) and (not queue or pending[next_source][0]
                                           <= dist[queue[0]]):
            cost, index = pending[next_source]
            next_source += 1
            if dist[index] != -1 and dist[index] <= cost:
                continue
            dist[index] = cost
        else:
            index = queue.popleft()
        following = dist[index] + 1
        x = index % width
        if index + width < size and allowed[index + width] and dist[index + width] == -1:
            dist[index + width] = following
            queue.append(index + width)
        if index >= width and allowed[index - width] and dist[index - width] == -1:
            dist[index - width] = following
            queue.append(index - width)
        if x > 0 and allowed[index - 1] and dist[index - 1] == -1:
            dist[index - 1] = following
            queue.append(index - 1)
        if x < width - 1 and allowed[index + 1] and dist[index + 1] == -1:
            dist[index + 1] = following
            queue.append(index + 1)
    return dist


def path_from_distances(distances: np.ndarray, goal: Cell) -> Optional[list[Cell]]:
    """
    Walk back from ``goal`` down a ``bfs_distances`` field to its start.

    :returns: the cells from start to goal, or None if ``goal`` is unreachable.
    """
    if not in_bounds(goal, distances.shape) or distances[goal[1], goal[0]] < 0:
        return None
    path = [goal]
    cell = goal
    while distances[cell[1], cell[0]] > 0:
        want = distances[cell[1], cell[0]] - 1
        for neighbour in neighbours4(cell, distances.shape):
            if distances[neighbour[1], neighbour[0]] == want:
                cell = neighbour
                break
        path.append(cell)
    path.reverse()
    return path


def bfs_path(walkable: np.ndarray, start: Cell, goal: Cell) -> Optional[list[Cell]]:
    """Return a shortest 4-connected path from ``start`` to ``goal``, or None."""
    return path_from_distances(bfs_distances(walkable, start), goal)


def astar(walkable: np.ndarray, start: Cell, goal: Cell) -> Optional[list[Cell]]:
    """
    Return a shortest 4-connected path by A* with the Manhattan heuristic, or None.

    Ties are broken towards larger g (deeper nodes first), which keeps the open list small on
    open floors.
    """
    shape = walkable.shape
    for cell in (start, goal):
        if not in_bounds(cell, shape) or not walkable[cell[1], cell[0]]:
            return None
    gx, gy = goal
    g_cost = {start: 0}
    parent: dict[Cell, Cell] = {}
    open_heap = [(abs(start[0] - gx) + abs(start[1] - gy), 0, start)]
    closed = set()
    while open_heap:
        _, negative_g, cell = heapq.heappop(open_heap)
        if cell in closed:
            continue
        if cell == goal:
            path = [cell]
            while cell in parent:
                cell = parent[cell]
                path.append(cell)
            path.reverse()
            return path
        closed.add(cell)
        g = -negative_g + 1
        for neighbour in neighbours4(cell, shape):
            nx, ny = neighbour
            if not walkable[ny, nx] or neighbour in closed:
                continue
            if g < g_cost.get(neighbour, 1 << 60):
                g_cost[neighbour] = g
                parent[neighbour] = cell
                heapq.heappush(open_heap, (g + abs(nx - gx) + abs(ny - gy), -g, neighbour))
    return None


def path_length(path: list[Cell]) -> int:
    """Return the number of moves along a path of cells."""
    return max(len(path) - 1, 0)
