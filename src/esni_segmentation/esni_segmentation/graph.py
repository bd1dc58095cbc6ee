"""
Boundary points and the section connectivity graph (paper, "Boundary Points").

A boundary point of section a towards section b is a cell of a with a 4-neighbour in b
(the paper: ``(x + i, y + j)`` with ``i, j ∈ {-1, 0, 1}`` and ``i + j ∈ {-1, 1}``). Labels
exist only on free cells, so two sections touch exactly where free cells of each are
4-neighbours: the robot can step from one to the other there.
"""

from typing import Optional

from esni_core.grid import Cell
from esni_segmentation.segmentation import NO_SECTION
import networkx as nx
import numpy as np

# The four neighbour offsets (dx, dy), in esni_core.grid Direction order.
_SHIFTS = ((0, 1), (0, -1), (-1, 0), (1, 0))


def boundary_pairs(labels: np.ndarray) -> np.ndarray:
    """
    Return every (a, b, x, y) with cell (x, y) in a and a 4-neighbour in b != a.

    :returns: an int64 array ``(K, 4)``, unique rows sorted by (a, b, y, x).
    """
    labels = np.asarray(labels)
    if labels.ndim != 2:
        raise ValueError(f'labels must be a 2-D array [y, x], got shape {labels.shape}')
    height, width = labels.shape
    rows = []
    for dx, dy in _SHIFTS:
        # Cell (x, y) and its neighbour (x + dx, y + dy), both on the map.
        ys = slice(max(0, -dy), height - max(0, dy))
        xs = slice(max(0, -dx), width - max(0, dx))
        nys = slice(max(0, dy), height - max(0, -dy))
        nxs = slice(max(0, dx), width - max(0, -dx))
        here, there = labels[ys, xs], labels[nys, nxs]
        hit = (here != NO_SECTION) & (there != NO_SECTION) & (here != there)
        y, x = np.nonzero(hit)
        rows.append(np.stack([here[y, x], there[y, x], x + xs.start, y + ys.start], axis=1))
    pairs = np.concatenate(rows).astype(np.int64) if rows else np.zeros((0, 4), np.int64)
    if pairs.size == 0:
        return pairs.reshape(0, 4)
    pairs = np.unique(pairs, axis=0)
    order = np.lexsort((pairs[:, 2], pairs[:, 3], pairs[:, 1], pairs[:, 0]))
    return pairs[order]


def boundary_points(labels: np.ndarray) -> dict[tuple[int, int], set[Cell]]:
    """
    Return ``{(a, b): cells of a with a 4-neighbour in b}`` for every touching a != b.

    Keys are label values (indices into the segmentation's names); cells are ``(x, y)``.
    Both ``(a, b)`` and ``(b, a)`` are present when a and b touch.
    """
    points: dict[tuple[int, int], set[Cell]] = {}
    for a, b, x, y in boundary_pairs(labels).tolist():
        points.setdefault((a, b), set()).add((x, y))
    return points


def section_graph(labels: np.ndarray, names: list[str],
                  points: Optional[dict[tuple[int, int], set[Cell]]] = None) -> nx.Graph:
    """
    Return the unweighted section connectivity graph.

    Nodes are all ``names`` (also sections without neighbours); an edge joins two sections
    whose free cells are 4-neighbours somewhere, with attribute ``boundary`` =
    ``{a: [cells of a next to b], b: [cells of b next to a]}`` (sorted by row, then column).

    :param points: ``boundary_points(labels)`` if already computed.
    """
    if points is None:
        points = boundary_points(labels)
    graph = nx.Graph()
    graph.add_nodes_from(names)
    for (a, b), cells in points.items():
        if a >= len(names) or b >= len(names):
            raise ValueError(f'label {max(a, b)} has no name ({len(names)} names)')
        if a < b:
            name_a, name_b = names[a], names[b]
            graph.add_edge(name_a, name_b, boundary={
                name_a: sorted(cells, key=_row_major),
                name_b: sorted(points[(b, a)], key=_row_major)})
    return graph


def _row_major(cell: Cell) -> tuple[int, int]:
    return (cell[1], cell[0])
