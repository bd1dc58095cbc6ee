"""
The segmentation result and the one entry point that dispatches to the methods.

Inputs are the agent's view of the home (``esni_core.agent_view``): an occupancy array
(int8 ``[y, x]``: -1 unknown, 0 free, 100 occupied) and the remembered objects (anything with
``.name`` and ``.cell``, optionally ``.movable``). Conventions shared by every method:

- **Walls** are the occupied cells that do not hold a remembered immovable object. Only
  walls stop a line of sight (the discount, the key-object rule) and separate rooms;
  furniture and unknown cells do not.
- **Only known free cells get a label.** Walls, furniture cells and unknown cells are
  ``NO_SECTION`` (-1), as ``esni_interfaces/SectionMap`` documents; the evaluation scores
  free cells only, so this is consistent with it.
- Label ``i`` means ``names[i]``; ``names`` lists only sections that label at least one
  cell. A home may hold two rooms of one kind: ``bedroom`` and ``bedroom_2`` (see ``kind``,
  from ``esni_core.room_names``).
"""

from collections.abc import Mapping
from dataclasses import dataclass
import importlib
import inspect
from typing import Any, Iterable, Optional

from esni_core.agent_view import FREE, OCCUPIED
from esni_core.grid import Cell, in_bounds
from esni_core.knowledge import KnowledgeBase
# kind and numbered_name are esni_core's, so that the commander names rooms by the same rule.
from esni_core.room_names import kind, numbered_name, section_sizes  # noqa: F401
import numpy as np

NO_SECTION = -1
METHODS = ('voting', 'rooms', 'joint')


@dataclass
class Segmentation:
    """A section label per cell: ``labels[y, x]`` indexes ``names`` (-1 = no section)."""

    labels: np.ndarray   # int16 (height, width)
    names: list[str]
    method: str
    # How sure the method is of each name, in [0, 1], parallel to ``names``; None when the
    # method does not say (voting).
    confidence: Optional[list[float]] = None
    # The name the person gave each room ('' for none), parallel to ``names``; None when no
    # room has one (``esni_segmentation.corrections``).
    given_names: Optional[list[str]] = None

    @property
    def shape(self) -> tuple[int, int]:
        """Return ``(height, width)`` in cells."""
        return self.labels.shape

    def section_at(self, cell: Cell) -> str:
        """Return the section name of ``cell``, or '' if it has none (or lies off the map)."""
        if not in_bounds(cell, self.labels.shape):
            return ''
        index = int(self.labels[cell[1], cell[0]])
        return self.names[index] if index != NO_SECTION else ''

    def mask(self, name: str) -> np.ndarray:
        """Return the bool mask of section ``name`` (all False if absent)."""
        if name not in self.names:
            return np.zeros(self.labels.shape, dtype=bool)
        return self.labels == self.names.index(name)

    def cells(self, name: str) -> list[Cell]:
        """Return the cells of section ``name`` as ``(x, y)`` tuples, row by row."""
        ys, xs = np.nonzero(self.mask(name))
        return [(int(x), int(y)) for x, y in zip(xs, ys)]

    def sizes(self) -> dict[str, int]:
        """Return the number of cells of each section."""
        return dict(zip(self.names, section_sizes(self.labels, len(self.names))))


def object_list(objects: Any) -> list:
    """Return the objects of an iterable, or of a mapping's values (e.g. ``id -> object``)."""
    if objects is None:
        return []
    if isinstance(objects, Mapping):
        return list(objects.values())
    return list(objects)


def is_movable(obj: Any, knowledge_base: KnowledgeBase) -> bool:
    """Return whether ``obj`` is movable: its own ``.movable`` if it has one, else the kb's."""
    movable = getattr(obj, 'movable', None)
    if movable is not None:
        return bool(movable)
    info = knowledge_base.objects.get(obj.name)
    return bool(info.movable) if info is not None else True


def known_objects(objects: Iterable, knowledge_base: KnowledgeBase,
                  shape: tuple[int, int]) -> list:
    """
    Return the objects segmentation uses, in a fixed order.

    Objects the knowledge base does not know carry no section weights and are left out.
    The order (name, cell) makes the floating-point sums independent of memory order.

    :raises ValueError: for an object whose cell lies off the map.
    """
    kept = []
    for obj in object_list(objects):
        cell = (int(obj.cell[0]), int(obj.cell[1]))
        if not in_bounds(cell, shape):
            raise ValueError(f'object {obj.name!r} lies at {cell}, off the {shape[1]}x{shape[0]} '
                             f'map')
        if obj.name in knowledge_base.objects:
            kept.append(obj)
    return sorted(kept, key=lambda o: (o.name, int(o.cell[0]), int(o.cell[1])))


def check_occupancy(occupancy: np.ndarray) -> np.ndarray:
    """
    Return ``occupancy`` as a 2-D int array.

    :raises ValueError: if it is not 2-D.
    """
    occupancy = np.asarray(occupancy)
    if occupancy.ndim != 2 or occupancy.size == 0:
        raise ValueError(f'occupancy must be a non-empty 2-D array [y, x], got shape '
                         f'{occupancy.shape}')
    return occupancy.astype(np.int16, copy=False)


def furniture_mask(occupancy: np.ndarray, objects: Iterable,
                   knowledge_base: KnowledgeBase) -> np.ndarray:
    """Return the occupied cells that hold a remembered immovable object (furniture)."""
    occupancy = check_occupancy(occupancy)
    mask = np.zeros(occupancy.shape, dtype=bool)
    for obj in object_list(objects):
        x, y = int(obj.cell[0]), int(obj.cell[1])
        if in_bounds((x, y), occupancy.shape) and not is_movable(obj, knowledge_base):
            mask[y, x] = True
    return mask & (occupancy >= OCCUPIED)


def wall_mask(occupancy: np.ndarray, objects: Iterable,
              knowledge_base: KnowledgeBase) -> np.ndarray:
    """Return the walls: occupied cells that do not hold a remembered immovable object."""
    occupancy = check_occupancy(occupancy)
    return (occupancy >= OCCUPIED) & ~furniture_mask(occupancy, objects, knowledge_base)


def free_mask(occupancy: np.ndarray) -> np.ndarray:
    """Return the known free cells (the only cells that get a label)."""
    return check_occupancy(occupancy) == FREE


def compact(labels: np.ndarray, names: list[str], method: str) -> Segmentation:
    """
    Return a Segmentation keeping only the names that label at least one cell.

    Labels are renumbered in the order of ``names``.
    """
    labels = np.asarray(labels)
    used = np.zeros(len(names), dtype=bool)
    present = np.unique(labels[labels >= 0])
    used[present] = True
    remap = np.full(len(names) + 1, NO_SECTION, dtype=np.int16)  # last entry: NO_SECTION
    remap[np.nonzero(used)[0]] = np.arange(int(used.sum()), dtype=np.int16)
    out = remap[np.where(labels >= 0, labels, len(names))]
    return Segmentation(out.astype(np.int16), [n for n, u in zip(names, used) if u], method)


def segment(method: str, occupancy: np.ndarray, objects: Iterable,
            knowledge_base: KnowledgeBase, *, resolution: Optional[float] = None,
            **params: Any) -> Segmentation:
    """
    Segment the agent's map into sections with ``method`` (``joint``, ``rooms`` or ``voting``).

    :param occupancy: int8 ``[y, x]`` array, -1 unknown / 0 free / 100 occupied.
    :param objects: remembered objects (``.name``, ``.cell``, optional ``.movable``), or a
        mapping whose values are such objects.
    :param resolution: the map's cell size [m], a fact of the map rather than a parameter:
        given to the methods that judge sizes in metres (joint); the others work in cells.
    :param params: the method's parameters (``joint.segment_joint``, ``rooms.segment_rooms``,
        ``voting.segment_voting``); unknown names raise.
    :raises ValueError: for an unknown method or parameter, or a malformed input.
    """
    if method not in METHODS:
        raise ValueError(f'unknown segmentation method {method!r}: use one of '
                         f'{", ".join(METHODS)}')
    # Imported here: the method modules import this one for the shared conventions.
    module = importlib.import_module(f'esni_segmentation.{method}')
    function = getattr(module, f'segment_{method}')
    accepted = _keyword_names(function)
    unknown = sorted(set(params) - accepted)
    if unknown:
        raise ValueError(f'method {method} has no parameter {", ".join(unknown)} (accepted: '
                         f'{", ".join(sorted(accepted))})')
    if resolution is not None and 'resolution' in accepted:
        params['resolution'] = resolution
    return function(occupancy, objects, knowledge_base, **params)


def _keyword_names(function) -> set[str]:
    return {name for name, parameter in inspect.signature(function).parameters.items()
            if parameter.kind == inspect.Parameter.KEYWORD_ONLY}
