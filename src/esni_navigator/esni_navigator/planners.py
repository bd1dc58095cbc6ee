"""
Grid planners: the paper's section planner (``esni``) and A* (``astar``).

Pure Python (numpy, networkx), no rclpy. ``plan()`` takes the walkable mask of the known map
(bool ``[y, x]``: free and not blocked), the section labels, names and graph, a start and a
goal cell, and returns a ``Plan`` or raises ``PlanningError``. Every returned path is
4-connected, enters walkable cells only and ends at the goal. The start cell must be
walkable (the robot stands on it; the node marks its own cell free).

``esni`` (the paper, "Navigation Trajectory"):

1. The start and goal sections (``SectionLayout.section_of``), then the section path by BFS
   on the unweighted section graph: fewest hops, as in the paper. When several section
   paths have the fewest hops, up to ``max_section_paths`` of them (lexicographic order,
   ``sections.shortest_section_paths``) are planned and the shortest route wins (ties: the
   first): the BFS decides how many sections to pass, the route decides between equals.
2. Waypoints: for each consecutive pair of sections a boundary crossing ``(p, q)``: ``p``
   a boundary point of one section, ``q`` its 4-neighbour in the next (the paper's boundary
   points, from the graph edge's ``boundary``). The crossings are chosen together so that
   the *whole* route is shortest, by a layered shortest path (a DP): layer i is section i
   of the section path, its entries are the start or the cells ``q`` of the previous
   crossing with the cost of the best route to them, its exits the cells ``p`` towards
   the next section (or the goal). A leg entry -> exit costs what step 3 will make of it:
   the Manhattan distance when one of the two Manhattan paths is free, else the BFS
   distance inside the section. The minimum over all entries is exact and cheap: one BFS
   per section seeded with the entry costs (``search.offset_bfs``) plus a vectorised test
   of every (entry, exit) pair's Manhattan paths with prefix sums.
   ``choice='first'`` takes the first reachable crossing of each edge and the first
   section path instead: the naive reading of the paper, kept for comparison.
3. Legs between consecutive waypoints: the paper's Manhattan path (x first, else y first)
   when all its cells are walkable; a leg that a wall or furniture blocks is the BFS path
   on the grid restricted to the section it crosses (the one the DP found). The crossing
   step ``p -> q`` joins the legs. Finally loops are cut (a Manhattan leg may touch a
   cell of the previous one), which can only shorten the path; ``Plan.route_length`` is
   the DP's length before that.

Fallbacks, each recorded in ``Plan.notes``: a section that cannot be crossed inside itself
(split by furniture, or a fragment of a segmentation) has its layer searched on the whole
known map; if the sections give no route at all (a cell without a section, a graph that
does not connect them, a crossing no layer reaches) the plan is A* on the whole known map.
Only when that fails too is the goal UNREACHABLE.

``astar``: ``esni_core.grid.astar`` on the known map, optimal; no sections needed.
"""

from dataclasses import dataclass, field
from typing import Optional

from esni_core.grid import astar, Cell, in_bounds
from esni_navigator.errors import ErrorCode, PlanningError
from esni_navigator.search import offset_bfs, walk_back
from esni_navigator.sections import SectionLayout, sections_along, shortest_section_paths
import networkx as nx
import numpy as np

PLANNERS = ('esni', 'astar')
DEFAULT_PLANNER = 'esni'
CHOICES = ('shortest', 'first')
MAX_SECTION_PATHS = 8


@dataclass
class Plan:
    """
    A planned route on the grid.

    ``path`` runs from the start to the goal cell, both included; ``waypoints`` are the
    boundary crossings it passes (``p, q`` per pair of consecutive sections; empty for
    ``astar``); ``length`` is the number of moves [steps].
    """

    path: list[Cell]
    section_path: list[str]
    waypoints: list[Cell]
    length: int
    planner: str = ''
    notes: list[str] = field(default_factory=list)  # fallbacks taken, for logs
    route_length: int = -1  # esni: moves through the waypoints before loops are cut [steps]

    @property
    def goal(self) -> Cell:
        """Return the last cell of the path."""
        return self.path[-1]


def plan(planner: str, walkable: np.ndarray, labels: Optional[np.ndarray],
         names: Optional[list[str]], graph: Optional[nx.Graph], start: Cell, goal: Cell,
         choice: str = 'shortest', max_section_paths: int = MAX_SECTION_PATHS) -> Plan:
    """
    Plan a route from ``start`` to ``goal`` with ``planner`` (one of ``PLANNERS``).

    Builds a ``SectionLayout`` for this one call; a caller that plans often on the same
    maps builds one and calls ``plan_on``.

    :param walkable: bool ``[y, x]``, True where the robot may go.
    :param labels: int16 ``[y, x]`` section labels (-1 none); may be None for ``astar``.
    :param names: section names for the labels.
    :param graph: section connectivity graph; may be None for ``astar``.
    :param choice: ``esni`` only: ``shortest`` (default) or ``first`` boundary crossings.
    :param max_section_paths: ``esni`` only: how many fewest-hops section paths to try.
    :raises PlanningError: UNKNOWN_PLANNER, NO_MAP, INVALID_GOAL or UNREACHABLE.
    """
    layout = None
    if labels is not None and names is not None:
        layout = SectionLayout(walkable, labels, names, graph)
    return plan_on(planner, walkable, layout, start, goal, choice, max_section_paths)


def plan_on(planner: str, walkable: np.ndarray, layout: Optional[SectionLayout], start: Cell,
            goal: Cell, choice: str = 'shortest',
            max_section_paths: int = MAX_SECTION_PATHS) -> Plan:
    """
    Plan like ``plan`` with a prepared ``SectionLayout`` (None: no section map).

    :raises PlanningError: UNKNOWN_PLANNER, NO_MAP, INVALID_GOAL or UNREACHABLE.
    """
    if planner not in PLANNERS:
        raise PlanningError(ErrorCode.UNKNOWN_PLANNER,
                            f'unknown planner {planner!r}: use one of {", ".join(PLANNERS)}')
    if choice not in CHOICES:
        raise ValueError(f'unknown waypoint choice {choice!r}: use one of {", ".join(CHOICES)}')
    check_cells(walkable, start, goal)
    if planner == 'astar':
        return _astar_plan(walkable, layout, start, goal)
    if layout is None or layout.graph is None:
        raise PlanningError(ErrorCode.NO_MAP, 'the esni planner needs a section map and a '
                            'section graph; none yet (the astar planner needs only /map)')
    return _esni_plan(walkable, layout, start, goal, choice, max_section_paths)


def check_cells(walkable: np.ndarray, start: Cell, goal: Cell) -> None:
    """
    Raise PlanningError unless both cells are on the map and walkable.

    :raises PlanningError: INVALID_GOAL for the goal, UNREACHABLE for the start.
    """
    height, width = walkable.shape
    if not in_bounds(goal, walkable.shape):
        raise PlanningError(ErrorCode.INVALID_GOAL, f'goal cell {tuple(goal)} is outside the '
                            f'{width}x{height} map')
    if not walkable[goal[1], goal[0]]:
        raise PlanningError(ErrorCode.INVALID_GOAL, f'goal cell {tuple(goal)} is not free on '
                            'the known map (wall, furniture or unknown)')
    if not in_bounds(start, walkable.shape) or not walkable[start[1], start[0]]:
        raise PlanningError(ErrorCode.UNREACHABLE, f'start cell {tuple(start)} is not free on '
                            f'the known {width}x{height} map: no path from it')


def _astar_plan(walkable: np.ndarray, layout: Optional[SectionLayout], start: Cell,
                goal: Cell, notes: Optional[list[str]] = None, planner: str = 'astar') -> Plan:
    path = astar(walkable, start, goal)
    if path is None:
        raise PlanningError(ErrorCode.UNREACHABLE, f'no path from {tuple(start)} to goal cell '
                            f'{tuple(goal)} on the known map')
    return Plan(path=path, section_path=sections_along(path, layout), waypoints=[],
                length=len(path) - 1, planner=planner, notes=list(notes or []))


def _esni_plan(walkable: np.ndarray, layout: SectionLayout, start: Cell, goal: Cell,
               choice: str, max_section_paths: int) -> Plan:
    notes: list[str] = []
    start_section, goal_section = layout.section_of(start), layout.section_of(goal)
    if not start_section or not goal_section:
        which = 'start' if not start_section else 'goal'
        cell = start if not start_section else goal
        notes.append(f'{which} cell {cell} has no section: A* on the known map')
        return _astar_plan(walkable, layout, start, goal, notes, 'esni')
    limit = 1 if choice == 'first' else max_section_paths
    try:
        candidates = shortest_section_paths(layout.graph, start_section, goal_section, limit)
    except PlanningError as error:
        candidates = []
        notes.append(error.message)
    if not candidates:
        notes.append(f'no section path {start_section} -> {goal_section}: A* on the known map')
        return _astar_plan(walkable, layout, start, goal, notes, 'esni')
    best = None
    failures: list[str] = []
    for sections in candidates:
        attempt: list[str] = []
        route = _route(walkable, layout, sections, start, goal, choice, attempt)
        if route is None:
            failures += attempt
        elif best is None or route[2] < best[1][2]:
            best = (sections, route, attempt)
    if best is None:
        return _astar_plan(walkable, layout, start, goal, notes + failures, 'esni')
    sections, (path, waypoints, route_length), attempt = best
    return Plan(path=path, section_path=sections, waypoints=waypoints, length=len(path) - 1,
                planner='esni', notes=notes + attempt, route_length=route_length)


def _route(walkable: np.ndarray, layout: SectionLayout, sections: list[str], start: Cell,
           goal: Cell, choice: str, notes: list[str]):
    """
    Return ``(path, waypoints, route_length)`` through ``sections`` or None (see notes).

    A layered shortest path. Layer i is ``sections[i]``: its entries are the start (layer
    0) or the cells ``q`` just across the previous boundary, each with the cost of the best
    route to it; its exits are the boundary points ``p`` towards the next section (or the
    goal). The cost of a leg entry -> exit is the Manhattan distance when a Manhattan path
    is free, else the BFS distance inside the section; both minima over all entries are
    exact: the BFS term is one multi-source search seeded with the entry costs, the
    Manhattan term a vectorised test of every (entry, exit) pair with prefix sums.
    """
    width = walkable.shape[1]
    layers = []       # per section: (exit -> (cost, kind, entry), dist field, source costs)
    parents = []      # per boundary: entry q -> exit p of the previous section
    entries = {start: 0}
    for i, name in enumerate(sections):
        last = i + 1 == len(sections)
        candidates = [] if last else layout.crossings(name, sections[i + 1])
        exits = [goal] if last else list(dict.fromkeys(p for p, _ in candidates))
        if not exits:
            notes.append(f'no walkable boundary points {name} -> {sections[i + 1]}: A* on the '
                         'known map')
            return None
        layer = _leg_costs(walkable, layout, layout.mask(name), entries, exits)
        if not layer[0]:
            what = 'goal not' if last else f'no boundary point to {sections[i + 1]}'
            notes.append(f'{what} reached inside {name} (split section): searched the whole '
                         'known map')
            layer = _leg_costs(walkable, layout, walkable, entries, exits)
            if not layer[0]:
                notes.append(f'{what} reached from {name}: A* on the known map')
                return None
        layers.append(layer)
        if last:
            break
        reached = [(p, q) for p, q in candidates if p in layer[0]]
        if choice == 'first':
            reached = reached[:1]
        entries, parent = {}, {}
        for p, q in reached:
            cost = layer[0][p][0] + 1
            if q not in entries or cost < entries[q]:
                entries[q], parent[q] = cost, p
        parents.append(parent)
    route_length = layers[-1][0][goal][0]
    legs: list[list[Cell]] = []
    waypoints: list[Cell] = []
    target = goal
    for i in range(len(sections) - 1, -1, -1):
        costs, dist, source_costs = layers[i]
        _, kind, entry = costs[target]
        if kind == 'manhattan':
            leg = manhattan_leg(walkable, entry, target)
        else:
            leg = [(index % width, index // width)
                   for index in walk_back(dist, width, source_costs, target[1] * width
                                          + target[0])]
        legs.append(leg)
        if i == 0:
            break
        entry = leg[0]
        exit_cell = parents[i - 1][entry]
        waypoints[:0] = [exit_cell, entry]
        target = exit_cell
    legs.reverse()
    path = [start]
    for i, leg in enumerate(legs):
        if i:
            path.append(leg[0])  # the step p -> q across the boundary
        path.extend(leg[1:])
    return _cut_loops(path), waypoints, route_length


def _leg_costs(walkable: np.ndarray, layout: SectionLayout, mask: np.ndarray,
               entries: dict[Cell, int], exits: list[Cell]):
    """
    Return ``(exit -> (cost, kind, entry), dist, source_costs)`` for reachable exits.

    ``kind`` is ``manhattan`` (the leg is the free Manhattan path from ``entry``) or
    ``bfs`` (the leg is the walk back down ``dist``, the search inside ``mask``).
    """
    width = walkable.shape[1]
    sources = [(cost, cell) for cell, cost in entries.items()]
    source_costs = {cell[1] * width + cell[0]: cost for cell, cost in entries.items()}
    dist = offset_bfs(mask, sources)
    entry_cells = np.array(list(entries), dtype=np.int64).reshape(-1, 2)
    entry_costs = np.array(list(entries.values()), dtype=np.int64)
    exit_cells = np.array(exits, dtype=np.int64).reshape(-1, 2)
    clear = layout.manhattan_clear(entry_cells, exit_cells)
    manhattan = (np.abs(entry_cells[:, None, 0] - exit_cells[None, :, 0])
                 + np.abs(entry_cells[:, None, 1] - exit_cells[None, :, 1]))
    total = np.where(clear, entry_costs[:, None] + manhattan, np.iinfo(np.int64).max)
    best_entry = total.argmin(axis=0)
    best_total = total[best_entry, np.arange(len(exits))]
    result = {}
    for j, cell in enumerate(exits):
        searched = dist[cell[1] * width + cell[0]]
        if clear[best_entry[j], j] and (searched < 0 or best_total[j] <= searched):
            entry = tuple(int(v) for v in entry_cells[best_entry[j]])
            result[cell] = (int(best_total[j]), 'manhattan', entry)
        elif searched >= 0:
            result[cell] = (searched, 'bfs', None)
    return result, dist, source_costs


def manhattan_leg(walkable: np.ndarray, a: Cell, b: Cell) -> Optional[list[Cell]]:
    """
    Return the Manhattan path from ``a`` to ``b`` (x first, else y first) if all walkable.

    :returns: the cells from ``a`` to ``b`` inclusive, or None if both L-shapes are blocked.
    """
    for x_first in (True, False):
        cells = [a]
        x, y = a
        sx = 1 if b[0] >= x else -1
        sy = 1 if b[1] >= y else -1
        for axis in ((0, 1) if x_first else (1, 0)):
            if axis == 0:
                while x != b[0]:
                    x += sx
                    cells.append((x, y))
            else:
                while y != b[1]:
                    y += sy
                    cells.append((x, y))
        if all(walkable[cy, cx] for cx, cy in cells):
            return cells
    return None


def _cut_loops(path: list[Cell]) -> list[Cell]:
    """Return ``path`` with every revisit cut out (a shorter, still 4-connected path)."""
    result: list[Cell] = []
    position: dict[Cell, int] = {}
    for cell in path:
        if cell in position:
            keep = position[cell] + 1
            for removed in result[keep:]:
                del position[removed]
            del result[keep:]
            continue
        position[cell] = len(result)
        result.append(cell)
    return result


def path_problem(walkable: np.ndarray, path: list[Cell], start: Cell, goal: Cell) -> str:
    """
    Return why ``path`` is not a valid route from ``start`` to ``goal``, or ''.

    Valid: starts at ``start``, ends at ``goal``, every step to a 4-neighbour, every cell
    on the map and walkable.
    """
    if not path:
        return 'empty path'
    if tuple(path[0]) != tuple(start):
        return f'path starts at {path[0]}, not at {start}'
    if tuple(path[-1]) != tuple(goal):
        return f'path ends at {path[-1]}, not at the goal {goal}'
    for i, cell in enumerate(path):
        if not in_bounds(cell, walkable.shape) or not walkable[cell[1], cell[0]]:
            return f'path cell {i} {cell} is not walkable'
        if i and abs(cell[0] - path[i - 1][0]) + abs(cell[1] - path[i - 1][1]) != 1:
            return f'path steps from {path[i - 1]} to {cell}: not 4-neighbours'
    return ''
