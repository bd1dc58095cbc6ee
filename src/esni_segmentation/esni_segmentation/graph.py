"""
Boundary points and the section connectivity graph (paper, "Boundary Points").

A boundary point of section a towards section b is a cell of a with a 4-neighbour in b
(the paper: ``(x + i, y + j)`` with ``i, j ∈ {-1, 0, 1}`` and ``i + j ∈ {-1, 1}``). Labels
exist only on free cells, so two sections touch exactly where free cells of each are
4-neighbours: the robot can step from one to the other there.
"""

from typing import Optional

from esni_core.grid import boundary_pairs, Cell
from esni_segmentation.segmentation import NO_SECTION
import networkx as nx
import numpy as np


def boundary_points(labels: np.ndarray) -> dict[tuple[int, int], set[Cell]]:
    """
    Return ``{(a, b): cells of a with a 4-neighbour in b}`` for every touching a != b.

    Keys are label values (indices into the segmentation's names); cells are ``(x, y)``.
    Both ``(a, b)`` and ``(b, a)`` are present when a and b touch.
    """
    points: dict[tuple[int, int], set[Cell]] = {}
    for a, b, x, y in boundary_pairs(labels, NO_SECTION).tolist():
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
