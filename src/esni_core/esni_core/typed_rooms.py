"""
The rooms of a map without ground truth, typed by size and place alone.

A floor plan has walls but no sections and no objects yet, and objects must be placed in
rooms of a plausible kind. The rooms are the geometric rooms segmentation uses
(``room_geometry.room_regions``, corridors as rooms of their own) and their kinds come from
the same joint naming (``room_types.name_rooms``, no objects seen): the knowledge base's
priors on area, on the hub most rooms open onto, on corridor shape and on how many rooms of
a kind a home has. So a
large room with two medium rooms and a small one becomes a living room, a kitchen, a
bedroom and a bathroom; a corridor gets no section.
"""

from typing import Iterable, Optional

from esni_core.knowledge import KnowledgeBase
from esni_core.room_geometry import adjacency, DEFAULT_MIN_CORE, distance_to_walls, room_regions
from esni_core.room_types import corridor_shaped, name_rooms, NO_SECTION, Room
import numpy as np
from scipy import ndimage

HUB_DEGREE = 3          # a hub opens onto at least this many rooms
MIN_ROOM_M2 = 1.0       # [m²]: smaller geometric rooms merge into a neighbour


def describe_rooms(regions: np.ndarray, space: np.ndarray, resolution: float,
                   knowledge_base: KnowledgeBase, objects: Iterable = (),
                   edt: Optional[np.ndarray] = None) -> list[Room]:
    """
    Return each region as a Room: its area, objects, whether it is the hub or narrow.

    The hub is the room with the most neighbours, if it has at least ``HUB_DEGREE``;
    narrow is ``room_types.corridor_shaped`` of its area and inscribed radius. Segmentation
    describes its rooms the same way, with the objects it knows.

    :param regions: int32 labels 1..K (0 outside space), as ``room_regions`` returns them.
    :param resolution: the cell size [m].
    :param objects: known objects (``.name``, ``.cell`` as (x, y)) to put in their rooms.
    :param edt: ``room_geometry.distance_to_walls(space)``, if already computed.
    :returns: K rooms; room k is ``regions == k + 1``.
    """
    count = int(regions.max()) if regions.size else 0
    area = np.bincount(regions[space], minlength=count + 1) * resolution ** 2
    edt = distance_to_walls(space) if edt is None else edt
    radius = ndimage.maximum(edt, regions, index=np.arange(1, count + 1)) \
        if count else np.zeros(0)
    inside: list[list[str]] = [[] for _ in range(count + 1)]
    for obj in objects:
        inside[int(regions[int(obj.cell[1]), int(obj.cell[0])])].append(obj.name)
    degree = np.zeros(count + 1, dtype=int)
    for a, b in adjacency(regions):
        degree[a] += 1
        degree[b] += 1
    top = int(degree.max()) if count else 0
    return [Room(float(area[k]), tuple(inside[k]),
                 hub=top >= HUB_DEGREE and int(degree[k]) == top,
                 narrow=bool(corridor_shaped(float(area[k]), float(radius[k - 1]) * resolution,
                                             knowledge_base)))
            for k in range(1, count + 1)]


def typed_sections(space: np.ndarray, knowledge_base: KnowledgeBase,
                   resolution: float) -> np.ndarray:
    """
    Return the section of every space cell: its room's most probable kind (see module doc).

    :param space: bool ``[y, x]``, the free cells to split into rooms.
    :param resolution: the cell size [m]; room sizes are judged in square metres.
    :returns: int16 index into ``knowledge_base.section_names`` per cell, NO_SECTION outside
        space and in rooms named none (corridors, halls).
    :raises ValueError: for a resolution that is not > 0.
    """
    if not resolution > 0:
        raise ValueError(f'resolution {resolution!r} must be > 0 metres per cell')
    space = np.asarray(space, dtype=bool)
    min_room_size = max(1, int(round(MIN_ROOM_M2 / resolution ** 2)))
    regions = room_regions(space, min_room_size=min_room_size, min_core=DEFAULT_MIN_CORE,
                           passages=True)
    naming = name_rooms(describe_rooms(regions, space, resolution, knowledge_base),
                        knowledge_base, objects_seen=False)
    lookup = np.array([NO_SECTION] + naming.sections, dtype=np.int16)
    return lookup[regions]
