"""
Sections for navigation: the section of a cell, the section path, boundary crossings.

Pure Python (numpy, networkx), no rclpy. Labels are int16 ``[y, x]`` arrays (-1: no
section) with ``names[i]`` the name of label ``i``, as in ``esni_interfaces/SectionMap`` and
``esni_segmentation.segmentation.Segmentation``. The section graph is a ``networkx.Graph``
whose nodes are section names and whose edges may carry ``boundary`` =
``{a: [cells of a next to b], b: [cells of b next to a]}`` (``esni_segmentation.graph``).

**The section of a cell.** A labelled cell has its label. A cell without one (furniture,
which segmentation leaves unlabelled, or a free cell that voting left unassigned) takes the
section of the *nearest labelled cell*, nearest by 4-connected steps through cells that are
not walls (furniture and free cells), so a cell never takes the section of the room on the
other side of a wall. Ties go to the first found in a BFS expanded in Direction order
(up, down, left, right): deterministic.
"""

from collections import deque
from typing import Optional, Sequence

from esni_core.grid import Cell, in_bounds, neighbours4
from esni_core.room_names import checked_given_names
from esni_navigator.errors import ErrorCode, PlanningError
from esni_navigator.search import Region, spread_labels
import networkx as nx
import numpy as np

NO_SECTION = -1

Crossing = tuple[Cell, Cell]  # (last cell in section a, first cell in section b), 4-adjacent


def section_of(labels: np.ndarray, names: list[str], cell: Cell,
               walls: Optional[np.ndarray] = None) -> str:
    """
    Return the section name of ``cell``, or '' if it has none.

    A cell without a label takes the section of the nearest labelled cell (module
    docstring), searching through cells that are not ``walls``.

    :param walls: bool ``[y, x]`` mask the search must not cross; None: no walls.
    """
    if not in_bounds(cell, labels.shape):
        return ''
    label = int(labels[cell[1], cell[0]])
    if label != NO_SECTION:
        return names[label]
    seen = {cell}
    queue = deque([cell])
    while queue:
        current = queue.popleft()
        for neighbour in neighbours4(current, labels.shape):
            x, y = neighbour
            if neighbour in seen or (walls is not None and walls[y, x]):
                continue
            if labels[y, x] != NO_SECTION:
                return names[int(labels[y, x])]
            seen.add(neighbour)
            queue.append(neighbour)
    return ''


def section_path(graph: nx.Graph, start_section: str, goal_section: str) -> Optional[list[str]]:
    """
    Return the fewest-hops section path from ``start_section`` to ``goal_section``.

    The paper's unweighted BFS on the section connectivity graph. Among equally short paths
    the lexicographically first (by section names) is returned: deterministic, independent
    of the graph's insertion order. (The esni planner chooses among all of them by route
    length: ``section_layers``.)

    :returns: the sections from start to goal inclusive, or None if they are not connected.
    :raises PlanningError: UNKNOWN_TARGET if a section is not in the graph.
    """
    layers = section_layers(graph, start_section, goal_section)
    if not layers:
        return None
    path = [start_section]
    for layer in layers[1:]:
        path.append(next(name for name in layer if graph.has_edge(path[-1], name)))
    return path


def section_layers(graph: nx.Graph, start_section: str, goal_section: str) -> list[list[str]]:
    """
    Return the sections on fewest-hops section paths, by their hop count from the start.

    Layer k holds (in name order) every section ``s`` with ``hops(start, s) = k`` and
    ``hops(start, s) + hops(s, goal) = hops(start, goal)``: every fewest-hops section path
    takes one section of each layer, moving along graph edges. Layer 0 is the start
    section, the last layer the goal section.

    :returns: the layers, or [] if the sections are not connected.
    :raises PlanningError: UNKNOWN_TARGET if a section is not in the graph.
    """
    for name in (start_section, goal_section):
        if name not in graph:
            known = ', '.join(sorted(map(str, graph.nodes))) or 'none'
            raise PlanningError(ErrorCode.UNKNOWN_TARGET,
                                f'section {name!r} is not in the section graph (sections: '
                                f'{known})')
    from_start = nx.single_source_shortest_path_length(graph, start_section)
    if goal_section not in from_start:
        return []
    to_goal = nx.single_source_shortest_path_length(graph, goal_section)
    total = from_start[goal_section]
    layers: list[list[str]] = [[] for _ in range(total + 1)]
    for name, hops in from_start.items():
        if hops + to_goal.get(name, total + 1) == total:
            layers[hops].append(name)
    return [sorted(layer) for layer in layers]


class SectionLayout:
    """
    Sections prepared for planning on one walkable map.

    Built once per (map, section map, graph) and reused for every plan: it spreads labels
    onto unlabelled walkable cells (``filled``; see the module docstring: an unlabelled
    free cell belongs to the nearest labelled one), keeps the name index, the walkable mask
    of each section and the boundary crossings of each graph edge.

    :param walkable: bool ``[y, x]`` cells the robot may enter.
    :param labels: int16 ``[y, x]`` section labels, -1 none.
    :param names: section names, ``names[i]`` for label ``i``.
    :param graph: section connectivity graph (nodes: names); None to build none (only
        ``section_of`` and ``filled`` are then of use).
    :param given_names: the names the person gave the sections ('' for none), parallel to
        ``names`` (``SectionMap.given_names``); None or empty when no room has one.
    """

    def __init__(self, walkable: np.ndarray, labels: np.ndarray, names: list[str],
                 graph: Optional[nx.Graph] = None,
                 given_names: Optional[Sequence[str]] = None):
        if labels.shape != walkable.shape:
            raise ValueError(f'labels are {labels.shape[1]}x{labels.shape[0]} cells but the '
                             f'map is {walkable.shape[1]}x{walkable.shape[0]}')
        self.walkable = walkable
        self.labels = labels
        self.names = list(names)
        self.given_names = checked_given_names(given_names, self.names)
        self.index = {name: i for i, name in enumerate(self.names)}
        self.graph = graph
        self.filled = spread_labels(labels, walkable)
        self._masks: dict[str, np.ndarray] = {}
        self._regions: dict[Optional[str], Region] = {}
        self._crossings: dict[tuple[str, str], list[Crossing]] = {}
        blocked = (~walkable).astype(np.int32)
        height, width = walkable.shape
        # Blocked-cell prefix sums along rows and columns: a straight run is free in O(1).
        self._row_blocked = np.zeros((height, width + 1), dtype=np.int32)
        self._row_blocked[:, 1:] = np.cumsum(blocked, axis=1)
        self._column_blocked = np.zeros((height + 1, width), dtype=np.int32)
        self._column_blocked[1:, :] = np.cumsum(blocked, axis=0)

    def manhattan_clear(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """
        Return whether a Manhattan path (x first or y first) is free for every pair.

        :param starts: ``(k, 2)`` int array of ``x, y``.
        :param ends: ``(m, 2)`` int array of ``x, y``.
        :returns: bool ``(k, m)``: True where one of the two L-shaped paths from
            ``starts[i]`` to ``ends[j]`` has only walkable cells.
        """
        sx, sy = starts[:, 0][:, None], starts[:, 1][:, None]
        ex, ey = ends[:, 0][None, :], ends[:, 1][None, :]

        def row_free(y, xa, xb):
            low, high = np.minimum(xa, xb), np.maximum(xa, xb)
            return self._row_blocked[y, high + 1] - self._row_blocked[y, low] == 0

        def column_free(x, ya, yb):
            low, high = np.minimum(ya, yb), np.maximum(ya, yb)
            return self._column_blocked[high + 1, x] - self._column_blocked[low, x] == 0

        sx, sy, ex, ey = np.broadcast_arrays(sx, sy, ex, ey)
        x_first = row_free(sy, sx, ex) & column_free(ex, sy, ey)
        y_first = column_free(sx, sy, ey) & row_free(ey, sx, ex)
        return x_first | y_first

    def section_of(self, cell: Cell) -> str:
        """Return the section of ``cell`` ('' if none), unlabelled walkable cells included."""
        if not in_bounds(cell, self.labels.shape):
            return ''
        label = int(self.filled[cell[1], cell[0]])
        if label != NO_SECTION:
            return self.names[label]
        return section_of(self.labels, self.names, cell)

    def mask(self, name: str) -> np.ndarray:
        """Return the bool mask of the walkable cells of section ``name`` (spread labels)."""
        if name not in self._masks:
            if name not in self.index:
                self._masks[name] = np.zeros(self.walkable.shape, dtype=bool)
            else:
                self._masks[name] = self.walkable & (self.filled == self.index[name])
        return self._masks[name]

    def region(self, name: Optional[str]) -> Region:
        """Return the search ``Region`` of section ``name``; None: the whole walkable map."""
        if name not in self._regions:
            if name is None:
                region = Region(np.ones(self.walkable.shape, dtype=bool))
                region.allowed = self.walkable.ravel().tolist()
            else:
                region = Region(self.mask(name))
            self._regions[name] = region
        return self._regions[name]

    def crossings(self, a: str, b: str) -> list[Crossing]:
        """
        Return the walkable boundary crossings from section ``a`` into section ``b``.

        A crossing is a pair ``(p, q)``: ``p`` a walkable boundary point of ``a`` and ``q``
        a walkable 4-neighbour of ``p`` in ``b``. They come from the graph edge's
        ``boundary`` attribute, in its order (``p`` in ``boundary[a]`` order, ``q`` in
        Direction order); an edge without one, or whose boundary points are not walkable
        here, gets its crossings from the labels instead (row-major order).
        """
        key = (a, b)
        if key not in self._crossings:
            found = self._graph_crossings(a, b)
            if not found:
                found = self._label_crossings(a, b)
            self._crossings[key] = found
        return self._crossings[key]

    def _graph_crossings(self, a: str, b: str) -> list[Crossing]:
        if self.graph is None or not self.graph.has_edge(a, b):
            return []
        boundary = self.graph.edges[a, b].get('boundary')
        if not boundary or a not in boundary or b not in boundary:
            return []
        in_a, in_b = self.mask(a), self.mask(b)
        side_b = {(int(c[0]), int(c[1])) for c in boundary[b]}
        found = []
        for raw in boundary[a]:
            p = (int(raw[0]), int(raw[1]))
            if not in_bounds(p, in_a.shape) or not in_a[p[1], p[0]]:
                continue
            for q in neighbours4(p, in_a.shape):
                if q in side_b and in_b[q[1], q[0]]:
                    found.append((p, q))
        return found

    def _label_crossings(self, a: str, b: str) -> list[Crossing]:
        in_a, in_b = self.mask(a), self.mask(b)
        found = []
        for y, x in np.argwhere(in_a):
            p = (int(x), int(y))
            for q in neighbours4(p, in_a.shape):
                if in_b[q[1], q[0]]:
                    found.append((p, q))
        return found


def sections_along(path: list[Cell], layout: Optional[SectionLayout]) -> list[str]:
    """Return the sections a path passes through, in order, consecutive repeats merged."""
    if layout is None:
        return []
    result: list[str] = []
    for cell in path:
        name = layout.section_of(cell)
        if name and (not result or result[-1] != name):
            result.append(name)
    return result
