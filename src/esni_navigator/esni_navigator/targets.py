"""
Resolve a navigation goal (a section, a remembered object or a cell) to one goal cell.

Pure Python (numpy, scipy), no rclpy.

**Section** ``name``, two choices (``SECTION_GOALS``); the default is ``inside``:

- ``inside``: the cell *well inside* the section: among the section's walkable cells (with
  the spread labels of ``SectionLayout.filled``), the one farthest from the section's
  border, i.e. the maximum of the city-block distance transform of the section's free
  cells (the border is every cell that is not a free cell of the section: walls,
  furniture, other sections, unknown, off the map). Ties go to the cell nearest to the
  centroid of the section, then to the lowest ``(y, x)``. If the robot cannot reach that
  cell, the best-ranked cell it can reach is taken.
  Why the default: "come to my bedroom" means being in the bedroom, not on its threshold;
  the cell does not depend on where the robot starts (the same request always ends in the
  same place, predictable for the user); it keeps the robot and what it drops out of
  doorways; and it is the cell least likely to be wrongly labelled, since segmentations
  err near borders. The price is a longer path, which the evaluation measures.
- ``nearest``: the section's cell nearest to the robot by path distance (ties: lowest
  ``(y, x)``), i.e. the robot stops as soon as it "reached the destination section", the
  paper's reading (its example trajectory ends at the studio/balcony boundary point).
  Without a robot cell it falls back to ``inside``.

A name with no exact match also matches the numbered sections of that kind (``bedroom`` ->
``bedroom_1``, ``bedroom_2``); the one nearest to the robot by path distance wins. Else it
matches the section the person gave that name (``Anna's room``: ``SectionMap.given_names``;
case and spaces aside).

**Object**: by ``object_id`` that object, else by name the remembered object of that
name nearest to the robot by path distance (ties: lowest id) among those not ``gone``
(the memory's negative evidence: the robot has since seen its cell without it). An object
asked for by id that is gone, or a name whose every remembered object is gone (the one
seen last is named), is OBJECT_GONE: "the cup is not where I last saw it, in the
kitchen" (``place`` says where the cell is, as a person would). The goal is the object's
approach cell (``esni_core.reach``, the rule the commander ranks objects by: its own cell
if it is movable and walkable, else a walkable 4-neighbour) nearest to the robot by path
distance (ties: Direction order).

**Cell**: the cell itself; it must be on the map and walkable.

Errors (``PlanningError``): UNKNOWN_TARGET for an unknown section or object (the message
names the target and the known ones), OBJECT_GONE for an object no longer where it was
seen, INVALID_GOAL for a cell off the map or not free, UNREACHABLE for a known target the
robot cannot reach on the known map.
"""

from dataclasses import dataclass
import re
from typing import Callable, Iterable, Optional, Protocol

from esni_core.grid import bfs_distances, Cell
from esni_core.reach import approach_cells
from esni_core.room_names import same_given_name
from esni_navigator.errors import check_free_cell, ErrorCode, PlanningError
from esni_navigator.sections import SectionLayout
import numpy as np
from scipy import ndimage

TARGET_KINDS = ('section', 'object', 'cell')
SECTION_GOALS = ('inside', 'nearest')


class KnownObject(Protocol):
    """What the navigator needs of a remembered object (esni_sim WorldObject fits)."""

    id: int  # noqa: A003 (the field name of esni_interfaces/Object)
    name: str
    cell: Cell
    movable: bool
    # and, optionally (esni_core.agent_view.KnownObject has them, WorldObject not):
    # gone: bool, last_seen_step: int


@dataclass(frozen=True)
class Target:
    """A resolved goal: the goal cell and what it stands for (for messages and results)."""

    cell: Cell
    kind: str              # section, object or cell
    name: str = ''         # section or object name
    object_id: int = 0
    description: str = ''  # e.g. "section bedroom", "object banana #4 at (3, 5)"
    object_cell: Optional[Cell] = None  # an object target: where the object lies


# place(cell) -> where a cell is as a person says it: "in the kitchen" ('' if not known).
Place = Callable[[Cell], str]


def is_gone(obj: KnownObject) -> bool:
    """Return whether memory says the object is no longer where it was seen."""
    return bool(getattr(obj, 'gone', False))


def gone_sentence(name: str, cell: Cell, place: Optional[Place] = None) -> str:
    """Return ``the cup is not where I last saw it, in the kitchen`` (else ``at (x, y)``)."""
    where = (place(cell) if place is not None else '') or f'at ({cell[0]}, {cell[1]})'
    return f'the {name.replace("_", " ")} is not where I last saw it, {where}'


def robot_distances(walkable: np.ndarray, robot: Optional[Cell]) -> Optional[np.ndarray]:
    """Return BFS step distances from the robot (-1 unreachable), or None without a robot."""
    if robot is None:
        return None
    return bfs_distances(walkable, robot)


def resolve(kind: str, walkable: np.ndarray, layout: Optional[SectionLayout] = None,
            objects: Iterable[KnownObject] = (), robot: Optional[Cell] = None, name: str = '',
            object_id: int = 0, cell: Optional[Cell] = None,
            distances: Optional[np.ndarray] = None, section_goal: str = 'inside',
            place: Optional[Place] = None) -> Target:
    """
    Resolve a goal of ``kind`` (one of ``TARGET_KINDS``) to a goal cell.

    :param walkable: bool ``[y, x]`` cells the robot may enter.
    :param layout: the section map (needed for sections only).
    :param objects: remembered objects (for objects).
    :param robot: the robot's cell; None to resolve without path distances.
    :param distances: BFS distances from the robot, if already computed.
    :param section_goal: ``inside`` or ``nearest`` (module docstring).
    :param place: says where a gone object was (``gone_sentence``).
    :raises PlanningError: see the module docstring; NO_MAP for a section without a
        section map, INVALID_GOAL for an unknown kind.
    """
    if distances is None:
        distances = robot_distances(walkable, robot)
    if kind == 'section':
        if layout is None:
            raise PlanningError(ErrorCode.NO_MAP, f'no section map yet: cannot find section '
                                f'{name!r}')
        return resolve_section(layout, name, distances, section_goal)
    if kind == 'object':
        return resolve_object(walkable, list(objects), name, object_id, distances, place)
    if kind == 'cell':
        if cell is None:
            raise PlanningError(ErrorCode.INVALID_GOAL, 'a cell target needs a cell')
        return resolve_cell(walkable, cell, distances)
    raise PlanningError(ErrorCode.INVALID_GOAL, f'unknown target type {kind!r}: use one of '
                        f'{", ".join(TARGET_KINDS)}')


def section_goal_order(mask: np.ndarray) -> list[Cell]:
    """
    Return the cells of ``mask`` best first: deepest inside, then nearest the centroid.

    Depth is the city-block distance to the nearest cell outside ``mask`` (off the map
    counts as outside).
    """
    ys, xs = np.nonzero(mask)
    if ys.size == 0:
        return []
    padded = np.pad(mask, 1, constant_values=False)
    depth = ndimage.distance_transform_cdt(padded, metric='taxicab')[1:-1, 1:-1][ys, xs]
    centre_x, centre_y = xs.mean(), ys.mean()
    off_centre = np.abs(xs - centre_x) + np.abs(ys - centre_y)
    order = np.lexsort((xs, ys, off_centre, -depth))
    return [(int(xs[i]), int(ys[i])) for i in order]


def resolve_section(layout: SectionLayout, name: str, distances: Optional[np.ndarray] = None,
                    section_goal: str = 'inside') -> Target:
    """
    Resolve section ``name`` to its well-inside or nearest cell (module docstring).

    :raises PlanningError: UNKNOWN_TARGET naming the known sections, UNREACHABLE.
    :raises ValueError: for an unknown ``section_goal``.
    """
    if section_goal not in SECTION_GOALS:
        raise ValueError(f'unknown section goal {section_goal!r}: use one of '
                         f'{", ".join(SECTION_GOALS)}')
    names = [name] if name in layout.index else matching_sections(layout.names, name) or \
        [section for section, given in zip(layout.names, layout.given_names)
         if same_given_name(given, name)]
    if not names:
        known = ', '.join(layout.names) or 'none'
        given = [f'{given!r} ({section})' for section, given
                 in zip(layout.names, layout.given_names) if given]
        known += f'; named by the person: {", ".join(given)}' if given else ''
        raise PlanningError(ErrorCode.UNKNOWN_TARGET,
                            f'unknown section {name!r} (known sections: {known})')
    best: Optional[tuple[int, str, Cell]] = None
    for candidate in sorted(names):
        mask = layout.mask(candidate)
        if section_goal == 'nearest' and distances is not None:
            order = nearest_order(mask, distances)
        else:
            order = section_goal_order(mask)
        for cell in order:
            if distances is None or distances[cell[1], cell[0]] >= 0:
                cost = 0 if distances is None else int(distances[cell[1], cell[0]])
                if best is None or cost < best[0]:
                    best = (cost, candidate, cell)
                break
    if best is None:
        raise PlanningError(ErrorCode.UNREACHABLE, f'section {name!r} has no free cell the '
                            'robot can reach on the known map')
    _, chosen, cell = best
    return Target(cell=cell, kind='section', name=chosen, description=f'section {chosen}')


def nearest_order(mask: np.ndarray, distances: np.ndarray) -> list[Cell]:
    """Return the reachable cells of ``mask`` nearest first (ties: lowest ``(y, x)``)."""
    ys, xs = np.nonzero(mask & (distances >= 0))
    order = np.lexsort((xs, ys, distances[ys, xs]))
    return [(int(xs[i]), int(ys[i])) for i in order]


def matching_sections(names: list[str], name: str) -> list[str]:
    """Return the numbered sections of kind ``name`` (``bedroom_1``, ``bedroom_2``, …)."""
    pattern = re.compile(rf'^{re.escape(name)}_\d+$')
    return [candidate for candidate in names if pattern.match(candidate)]


def resolve_object(walkable: np.ndarray, objects: list[KnownObject], name: str = '',
                   object_id: int = 0, distances: Optional[np.ndarray] = None,
                   place: Optional[Place] = None) -> Target:
    """
    Resolve a remembered object (by id, else nearest by name, not gone) to a cell next to it.

    :raises PlanningError: UNKNOWN_TARGET naming the remembered objects, OBJECT_GONE
        (module docstring), UNREACHABLE.
    """
    if object_id:
        matches = [obj for obj in objects if int(obj.id) == int(object_id)]
        if not matches:
            known = ', '.join(f'{obj.name} #{obj.id}'
                              for obj in sorted(objects, key=lambda o: o.id)) or 'none'
            raise PlanningError(ErrorCode.UNKNOWN_TARGET, f'no remembered object with id '
                                f'{object_id} (remembered: {known})')
        what = f'object #{object_id}'
        if is_gone(matches[0]):
            raise PlanningError(ErrorCode.OBJECT_GONE, gone_sentence(
                matches[0].name, matches[0].cell, place))
    else:
        matches = [obj for obj in objects if obj.name == name]
        if not matches:
            known = ', '.join(sorted({obj.name for obj in objects})) or 'none'
            raise PlanningError(ErrorCode.UNKNOWN_TARGET, f'no remembered object named '
                                f'{name!r} (remembered: {known})')
        here = [obj for obj in matches if not is_gone(obj)]
        if not here:
            last = max(matches, key=lambda o: (getattr(o, 'last_seen_step', 0), -o.id))
            raise PlanningError(ErrorCode.OBJECT_GONE, gone_sentence(last.name, last.cell,
                                                                     place))
        matches = here
        what = f'object {name!r}'
    best: Optional[tuple[int, int, Cell, KnownObject]] = None
    for obj in sorted(matches, key=lambda o: o.id):
        for cell in approach_cells(walkable, obj.cell, obj.movable):
            if distances is None:
                cost = 0
            else:
                cost = int(distances[cell[1], cell[0]])
                if cost < 0:
                    continue
            if best is None or (cost, obj.id) < best[:2]:
                best = (cost, int(obj.id), cell, obj)
    if best is None:
        where = ', '.join(f'#{obj.id} at {tuple(obj.cell)}' for obj in matches)
        raise PlanningError(ErrorCode.UNREACHABLE, f'{what} ({where}): no free cell next to '
                            'it that the robot can reach on the known map')
    _, _, cell, obj = best
    return Target(cell=cell, kind='object', name=obj.name, object_id=int(obj.id),
                  description=f'object {obj.name} #{obj.id} at {tuple(obj.cell)}',
                  object_cell=(int(obj.cell[0]), int(obj.cell[1])))


def resolve_cell(walkable: np.ndarray, cell: Cell,
                 distances: Optional[np.ndarray] = None) -> Target:
    """
    Check that ``cell`` is a walkable, reachable goal; return it as a Target.

    :raises PlanningError: INVALID_GOAL off the map or not free, UNREACHABLE.
    """
    cell = (int(cell[0]), int(cell[1]))
    check_free_cell(walkable, cell)
    if distances is not None and distances[cell[1], cell[0]] < 0:
        raise PlanningError(ErrorCode.UNREACHABLE, f'cell {cell} cannot be reached from the '
                            "robot's cell on the known map")
    return Target(cell=cell, kind='cell', description=f'cell {cell}')
