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
   paths have the fewest hops, the route decides between them: the DP of step 2 runs over
   all of them at once (``sections.section_layers``: layer k holds every section k hops
   from the start on some fewest-hops path), so the BFS decides how many sections to pass
   and the route length which ones.
2. Waypoints: for each consecutive pair of sections a boundary crossing ``(p, q)``: ``p``
   a boundary point of one section, ``q`` its 4-neighbour in the next (the paper's boundary
   points, from the graph edge's ``boundary``). The crossings are chosen together so that
   the *whole* route is shortest, by a layered shortest path (a DP): layer i is section i
   of the section path, its entries are the start or the cells ``q`` of the previous
   crossing with the cost of the best route to them, its exits the cells ``p`` towards
   the next section (or the goal); every section of a layer of ``section_layers`` is done
   once. A leg entry -> exit costs what step 3 will make of it:
   the Manhattan distance when one of the two Manhattan paths is free, else the BFS
   distance inside the section. The minimum over all entries is exact and cheap: one BFS
   per section seeded with the entry costs (``search.offset_bfs``) plus a vectorised test
   of every (entry, exit) pair's Manhattan paths with prefix sums.
   ``choice='first'`` takes the first reachable crossing of each edge on the first section
   path (``sections.section_path``) instead: the naive reading of the paper, kept for
   comparison.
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
from esni_navigator.errors import check_free_cell, ErrorCode, PlanningError
from esni_navigator.search import Region, region_bfs, walk_back
from esni_navigator.sections import section_layers, section_path, SectionLayout, sections_along
import networkx as nx
import numpy as np

PLANNERS = ('esni', 'astar')
DEFAULT_PLANNER = 'esni'
CHOICES = ('shortest', 'first')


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
         choice: str = 'shortest') -> Plan:
    """
    Plan a route from ``start`` to ``goal`` with ``planner`` (one of ``PLANNERS``).

    Builds a ``SectionLayout`` for this one call; a caller that plans often on the same
    maps builds one and calls ``plan_on``.

    :param walkable: bool ``[y, x]``, True where the robot may go.
    :param labels: int16 ``[y, x]`` section labels (-1 none); may be None for ``astar``.
    :param names: section names for the labels.
    :param graph: section connectivity graph; may be None for ``astar``.
    :param choice: ``esni`` only: ``shortest`` (default) or ``first`` boundary crossings.
    :raises PlanningError: UNKNOWN_PLANNER, NO_MAP, INVALID_GOAL or UNREACHABLE.
    """
    layout = None
    if labels is not None and names is not None:
        layout = SectionLayout(walkable, labels, names, graph)
    return plan_on(planner, walkable, layout, start, goal, choice)


def plan_on(planner: str, walkable: np.ndarray, layout: Optional[SectionLayout], start: Cell,
            goal: Cell, choice: str = 'shortest') -> Plan:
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
    return _esni_plan(walkable, layout, start, goal, choice)


def check_cells(walkable: np.ndarray, start: Cell, goal: Cell) -> None:
    """
    Raise PlanningError unless both cells are on the map and walkable.

    :raises PlanningError: INVALID_GOAL for the goal, UNREACHABLE for the start.
    """
    height, width = walkable.shape
    check_free_cell(walkable, goal, 'goal cell')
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
               choice: str) -> Plan:
    notes: list[str] = []
    start_section, goal_section = layout.section_of(start), layout.section_of(goal)
    if not start_section or not goal_section:
        which = 'start' if not start_section else 'goal'
        cell = start if not start_section else goal
        notes.append(f'{which} cell {cell} has no section: A* on the known map')
        return _astar_plan(walkable, layout, start, goal, notes, 'esni')
    try:
        if choice == 'first':
            path = section_path(layout.graph, start_section, goal_section)
            layers = [[name] for name in path] if path else []
        else:
            layers = section_layers(layout.graph, start_section, goal_section)
    except PlanningError as error:
        layers = []
        notes.append(error.message)
    if not layers:
        notes.append(f'no section path {start_section} -> {goal_section}: A* on the known map')
        return _astar_plan(walkable, layout, start, goal, notes, 'esni')
    route = _route(walkable, layout, layers, start, goal, choice, notes)
    if route is None:
        return _astar_plan(walkable, layout, start, goal, notes, 'esni')
    path, sections, waypoints, route_length = route
    return Plan(path=path, section_path=sections, waypoints=waypoints, length=len(path) - 1,
                planner='esni', notes=notes, route_length=route_length)


def _route(walkable: np.ndarray, layout: SectionLayout, layers: list[list[str]], start: Cell,
           goal: Cell, choice: str, notes: list[str]):
    """
    Return ``(path, section_path, waypoints, route_length)``, or None (reason in notes).

    The layered shortest path over the sections of ``layers`` (layer k: the sections k hops
    from the start on a fewest-hops section path; layer 0 holds the start section, the last
    one the goal section). A section's entries are the start, or the cells ``q`` across
    a boundary from a section of the previous layer, each with the cost of the best route
    to it; its exits are its boundary points ``p`` towards sections of the next layer (or
    the goal). The cost of a leg entry -> exit is the Manhattan distance when a Manhattan
    path is free, else the BFS distance inside the section; both minima over all entries
    are exact: the BFS term is one multi-source search seeded with the entry costs, the
    Manhattan term a vectorised test of every (entry, exit) pair with prefix sums.
    Sections are taken in name order and only a strictly cheaper route replaces a found
    one, so ties go to the first (deterministic).
    """
    entries: dict[str, dict[Cell, int]] = {layers[0][0]: {start: 0}}
    parents: dict[tuple[str, Cell], tuple[str, Cell]] = {}  # (section, q) -> (section, p)
    fields: dict[str, tuple] = {}  # section -> (exit -> (cost, kind, entry), field)
    for k, layer in enumerate(layers):
        following = layers[k + 1] if k + 1 < len(layers) else []
        for name in layer:
            if not entries.get(name):
                continue
            crossings = {t: layout.crossings(name, t) for t in following
                         if layout.graph.has_edge(name, t)}
            if following:
                exits = list(dict.fromkeys(p for found in crossings.values() for p, _ in found))
                what = f'no boundary point to {" or ".join(crossings)}'
            else:
                exits, what = [goal], 'goal not'
            if not exits:
                notes.append(f'no walkable boundary points from {name} to '
                             f'{" or ".join(crossings) or "the next sections"}')
                continue
            layer_costs = _leg_costs(walkable, layout, name, entries[name], exits)
            if not layer_costs[0]:
                notes.append(f'{what} reached inside {name} (split section): searched the whole '
                             'known map')
                layer_costs = _leg_costs(walkable, layout, None, entries[name], exits)
                if not layer_costs[0]:
                    notes.append(f'{what} reached from {name}')
                    continue
            fields[name] = layer_costs
            costs = layer_costs[0]
            for t, found in crossings.items():
                reached = [(p, q) for p, q in found if p in costs]
                if choice == 'first':
                    reached = reached[:1]
                targets = entries.setdefault(t, {})
                for p, q in reached:
                    cost = costs[p][0] + 1
                    if q not in targets or cost < targets[q]:
                        targets[q] = cost
                        parents[t, q] = (name, p)
    goal_section = layers[-1][0]
    if goal_section not in fields or goal not in fields[goal_section][0]:
        notes.append(f'the sections give no route to {goal}: A* on the known map')
        return None
    route_length = fields[goal_section][0][goal][0]
    legs: list[list[Cell]] = []
    waypoints: list[Cell] = []
    sections = [goal_section]
    section, target = goal_section, goal
    while True:
        costs, field = fields[section]
        _, kind, entry = costs[target]
        leg = manhattan_leg(walkable, entry, target) if kind == 'manhattan' else \
            field.path_to(target)
        legs.append(leg)
        if (section, leg[0]) not in parents:
            break  # leg[0] is the start
        section, target = parents[section, leg[0]]
        waypoints[:0] = [target, leg[0]]
        sections.insert(0, section)
    legs.reverse()
    path = [start]
    for i, leg in enumerate(legs):
        if i:
            path.append(leg[0])  # the step p -> q across the boundary
        path.extend(leg[1:])
    return _cut_loops(path), sections, waypoints, route_length


def _leg_costs(walkable: np.ndarray, layout: SectionLayout, section: Optional[str],
               entries: dict[Cell, int], exits: list[Cell]):
    """
    Return ``(exit -> (cost, kind, entry), field)`` for the reachable exits.

    ``kind`` is ``manhattan`` (the leg is the free Manhattan path from ``entry``) or
    ``bfs`` (the leg walks back down ``field``, the search inside ``section``'s region;
    None: the whole walkable map).
    """
    region = layout.region(section)
    sources = [(cost, cell) for cell, cost in entries.items()]
    field = _Field(region, region_bfs(region, sources), entries)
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
        searched = field.at(cell)
        if clear[best_entry[j], j] and (searched < 0 or best_total[j] <= searched):
            entry = tuple(int(v) for v in entry_cells[best_entry[j]])
            result[cell] = (int(best_total[j]), 'manhattan', entry)
        elif searched >= 0:
            result[cell] = (searched, 'bfs', None)
    return result, field


class _Field:
    """An ``offset_bfs`` distance field on a region, with the walk back to its sources."""

    def __init__(self, region: Region, dist: list[int], entries: dict[Cell, int]):
        self.region = region
        self.dist = dist
        self.source_costs = {region.index(cell): cost for cell, cost in entries.items()
                             if region.index(cell) >= 0}

    def at(self, cell: Cell) -> int:
        index = self.region.index(cell)
        return self.dist[index] if index >= 0 else -1

    def path_to(self, cell: Cell) -> list[Cell]:
        indices = walk_back(self.dist, self.region.width, self.source_costs,
                            self.region.index(cell))
        return [self.region.cell(index) for index in indices]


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
