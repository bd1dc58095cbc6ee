"""
The ``joint`` method: geometric rooms, open-plan rooms split, all rooms named at once.

1. **Rooms**: the geometric rooms of the ``rooms`` method (distance-transform cores grown
   back to the walls, ``esni_core.room_geometry.room_regions``): no room crosses a wall.
   A corridor between rooms is a room of its own (``passages``), for the naming to judge.
2. **Open plan**: one geometric room may hold two sections with no wall between them (a
   kitchen and a living room). For each room and each section that furniture in it
   anchors, the room is cut where a line at equal walking distance from that furniture is
   shortest (the natural narrowing between the two parts), within the sizes such a room
   has; the cut is kept only if the home's naming becomes more probable by more than the
   knowledge base's ``rooms.split`` log-odds. Parts are never smaller than
   ``min_part_m2``.
3. **Names**: ``esni_core.room_types.name_rooms`` names every room at once from its
   objects, size, place (the hub, a corridor) and how many rooms of a kind a home has; a
   corridor, hall or storage room gets no section. Each name carries its confidence.
   While exploring, a room leans to the name it had in the last map (``previous``).
4. Rooms of one kind are ``bedroom``, ``bedroom_2``, … (largest first). Only free cells are
   labelled (furniture cells are -1, as in the other methods).
"""

from dataclasses import dataclass
from functools import partial
from typing import Callable, Iterable, Optional

from esni_core.knowledge import KnowledgeBase
from esni_core.room_geometry import (adjacency, DEFAULT_MIN_CORE, DEFAULT_MIN_ROOM_SIZE,
                                     distance_to_walls, room_regions)
from esni_core.room_names import number_rooms
from esni_core.room_types import (corridor_shaped, cost_rows, HomeNaming, name_rooms,
                                  NO_SECTION, object_evidence, Room, room_costs)
from esni_core.typed_rooms import describe_rooms
from esni_segmentation.rooms import space_mask
from esni_segmentation.segmentation import (check_occupancy, free_mask, kind,
                                            known_objects, Segmentation)
import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

DEFAULT_RESOLUTION = 0.25   # [m/cell]: the built-in homes'
DEFAULT_MIN_PART_M2 = 2.5   # [m²]: no open-plan part is smaller
_FOUR = ndimage.generate_binary_structure(2, 1)


@dataclass
class _Home:
    """The rooms of one home as the naming sees them (recomputed after each split)."""

    regions: np.ndarray       # int32 labels 1..K, 0 outside space
    rooms: list[Room]         # room k is regions == k + 1


def segment_joint(occupancy: np.ndarray, objects: Iterable, knowledge_base: KnowledgeBase, *,
                  resolution: float = DEFAULT_RESOLUTION,
                  min_room_size: int = DEFAULT_MIN_ROOM_SIZE,
                  min_core: int = DEFAULT_MIN_CORE,
                  min_part_m2: float = DEFAULT_MIN_PART_M2,
                  split: bool = True,
                  previous: Optional[Segmentation] = None) -> Segmentation:
    """
    Label every known free cell with the section of its room (see the module docstring).

    :param resolution: the map's cell size [m]; sizes are judged in square metres.
    :param min_room_size: geometric rooms smaller than this merge into a neighbour [cells].
    :param min_core: a distance-transform part smaller than this is not a room [cells].
    :param min_part_m2: the smallest part an open-plan room is split into [m²].
    :param split: split open-plan rooms (False: one section per geometric room).
    :param previous: the segmentation of the last map, while exploring: rooms lean to the
        names they had (``rooms.keep``), so that names do not flip back and forth.
    :returns: a Segmentation with method ``joint`` and a confidence per name.
    :raises ValueError: for a bad parameter or input.
    """
    if not resolution > 0 or not min_part_m2 > 0:
        raise ValueError(f'resolution ({resolution}) and min_part_m2 ({min_part_m2}) must be '
                         f'> 0')
    occupancy = check_occupancy(occupancy)
    objs = known_objects(objects, knowledge_base, occupancy.shape)
    space = space_mask(occupancy, objs, knowledge_base)
    edt = distance_to_walls(space)
    regions = room_regions(space, min_room_size=min_room_size, min_core=min_core,
                           passages=True)
    home = describe(regions, space, edt, objs, knowledge_base, resolution)
    if split:
        home = split_open_plan(home, space, edt, objs, knowledge_base, resolution,
                               max(1, int(round(min_part_m2 / resolution ** 2))))
    bias = None if previous is None else _kept_names(home, previous, knowledge_base)
    naming = name_rooms(home.rooms, knowledge_base, bias=bias)
    return _labelled(home, naming.sections, naming.confidence, free_mask(occupancy),
                     knowledge_base.section_names)


def _kept_names(home: _Home, previous: Segmentation,
                knowledge_base: KnowledgeBase) -> Optional[np.ndarray]:
    """
    Return the naming bias toward the names the rooms had in ``previous``.

    A room gets ``-rooms.keep`` times the share of its cells that ``previous`` gave each
    section kind; nothing if the map changed size.
    """
    if previous.labels.shape != home.regions.shape:
        return None
    sections = knowledge_base.section_names
    codes = np.array([sections.index(kind(name)) if kind(name) in sections else -1
                      for name in previous.names] + [-1])
    before = codes[previous.labels]                 # label -1 takes the last code: -1
    rooms = len(home.rooms)
    shares = np.zeros((rooms + 1, len(sections) + 1))
    had = (home.regions > 0) & (before >= 0)
    np.add.at(shares, (home.regions[had], before[had]), 1.0)
    cells = np.bincount(home.regions.ravel(), minlength=rooms + 1)[:, None]
    return -knowledge_base.room_priors.keep * (shares / np.maximum(cells, 1))[1:]


def describe(regions: np.ndarray, space: np.ndarray, edt: np.ndarray, objects: list,
             knowledge_base: KnowledgeBase, resolution: float) -> _Home:
    """Return the home's rooms as the naming sees them (``typed_rooms.describe_rooms``)."""
    return _Home(regions, describe_rooms(regions, space, resolution, knowledge_base, objects,
                                         edt))


def split_open_plan(home: _Home, space: np.ndarray, edt: np.ndarray, objects: list,
                    knowledge_base: KnowledgeBase, resolution: float,
                    min_part: int) -> _Home:
    """
    Split open-plan rooms, and join rooms that are one, while the naming gets more probable.

    In rounds: every split (one room cut around the furniture of one section) and every
    join (two adjacent rooms) is costed as the best naming of the home after it; the moves
    that lower the cost are made, best first, each room in one move at most, and the home
    is costed again. If the round's moves together do not lower the cost, only its best
    move is kept. A split pays ``rooms.split`` plus ``rooms.open_boundary`` per metre of cut.
    """
    cuts: dict = {}     # a room's cut geometry, for the rooms a round did not change
    graphs: dict = {}   # a room's cell graph, shared by its anchors
    naming = HomeNaming(room_costs(home.rooms, knowledge_base), knowledge_base)
    for _ in range(2 * len(home.rooms)):
        moves = sorted((move for move in _moves(home, naming, edt, objects, knowledge_base,
                                                resolution, min_part, cuts, graphs)
                        if move[0] < naming.cost - 1e-9), key=lambda move: move[0])
        for batch in (moves, moves[:1]) if moves else ():
            regions, touched = home.regions.copy(), set()
            for _, rooms, apply in batch:
                if not rooms & touched:
                    apply(regions)
                    touched |= rooms
            candidate = describe(_renumbered(regions), space, edt, objects, knowledge_base,
                                 resolution)
            candidate_naming = HomeNaming(room_costs(candidate.rooms, knowledge_base),
                                          knowledge_base)
            if candidate_naming.cost < naming.cost - 1e-9:
                home, naming = candidate, candidate_naming
                break
        else:
            return home
    return home


def _moves(home: _Home, naming: HomeNaming, edt: np.ndarray, objects: list,
           knowledge_base: KnowledgeBase, resolution: float, min_part: int,
           cuts: dict, graphs: dict
           ) -> Iterable[tuple[float, set, Callable[[np.ndarray], None]]]:
    """
    Yield (cost of the home after the move, the rooms it changes, the move in place).

    The cost keeps the other rooms' names (``HomeNaming.changed``); ``cuts`` and ``graphs``
    cache the cut geometry and cell graph of rooms that did not change since the last round.
    """
    costs = naming.costs
    for (a, b) in sorted(adjacency(home.regions)):
        first, second = home.rooms[a - 1], home.rooms[b - 1]
        if not _one_room(first, second, costs[a - 1], costs[b - 1], knowledge_base):
            continue
        joined = Room(first.area_m2 + second.area_m2, first.objects + second.objects,
                      hub=first.hub or second.hub, narrow=first.narrow and second.narrow)
        yield (naming.changed([a - 1, b - 1], room_costs([joined], knowledge_base)), {a, b},
               partial(_join, a=a, b=b))
    priors = knowledge_base.room_priors
    boxes = ndimage.find_objects(home.regions)
    for region, anchors in _anchor_groups(home, objects, knowledge_base):
        box = boxes[region - 1]
        found = _best_cut(home.regions[box] == region, box, region, home.rooms[region - 1],
                          anchors, naming, edt, objects, knowledge_base, resolution, min_part,
                          cuts, graphs)
        if found is not None:
            cost, part = found
            yield cost + priors.split, {region}, partial(_split, part=part)


def _join(regions: np.ndarray, a: int, b: int) -> None:
    regions[regions == b] = a


def _split(regions: np.ndarray, part: np.ndarray) -> None:
    regions[part] = int(regions.max()) + 1


def _renumbered(regions: np.ndarray) -> np.ndarray:
    """Return ``regions`` numbered 1..K again (0 stays outside space)."""
    values, renumbered = np.unique(regions, return_inverse=True)
    renumbered = renumbered.reshape(regions.shape).astype(np.int32)
    return renumbered if values[0] == 0 else renumbered + 1


def _one_room(first: Room, second: Room, first_costs: np.ndarray, second_costs: np.ndarray,
              knowledge_base: KnowledgeBase) -> bool:
    """
    Return whether two adjacent rooms may be one: their furniture names the same section.

    Each must hold furniture most typical of that section, and be best named it on its
    own (an empty room, or one with only things people carry about, next to a room is as
    likely a hall or a room of its own), and the two must not hold the same key object
    twice (two toilets: two bathrooms).
    """
    best = int(np.argmin(first_costs[:-1]))
    if best != int(np.argmin(second_costs[:-1])):
        return False
    section = knowledge_base.section_names[best]
    if not all(section in {_anchor_section(name, knowledge_base) for name in room.objects}
               for room in (first, second)):
        return False
    keys = knowledge_base.key_objects()
    return not (set(first.objects) & set(second.objects) & set(keys))


def _anchor_section(name: str, knowledge_base: KnowledgeBase) -> Optional[str]:
    """
    Return the section a piece of furniture anchors: the one it is most typical of.

    None for a movable object: people carry it about, so it anchors nothing.
    """
    info = knowledge_base.objects[name]
    if info.movable:
        return None
    return max(info.sections, key=lambda section: (info.sections[section], section))


def _anchor_groups(home: _Home, objects: list, knowledge_base: KnowledgeBase
                   ) -> list[tuple[int, list[tuple[int, int]]]]:
    """
    Return (region, anchor cells) to cut around: each piece of furniture, and all of a kind.

    Furniture anchors the section it is most typical of; movable objects anchor nothing.
    Only rooms that may hold two sections are cut: furniture of two sections is in them,
    or they are larger than a room of the one section their furniture names usually is
    (its median area times e^(2 spreads)).
    """
    by_section: dict[tuple[int, str], list[tuple[int, int]]] = {}
    for obj in objects:
        x, y = int(obj.cell[0]), int(obj.cell[1])
        region = int(home.regions[y, x])
        section = _anchor_section(obj.name, knowledge_base)
        if region and section is not None:
            by_section.setdefault((region, section), []).append((x, y))
    kinds: dict[int, set[str]] = {}
    for region, section in by_section:
        kinds.setdefault(region, set()).add(section)
    priors = knowledge_base.room_priors.sections
    groups = []
    for (region, section), cells in sorted(by_section.items()):
        prior = priors.get(section)
        large = prior is not None and home.rooms[region - 1].area_m2 > \
            prior.area_m2 * np.exp(2 * prior.area_spread)
        if len(kinds[region]) < 2 and not large:
            continue
        groups.extend((region, [cell]) for cell in cells)
        if len(cells) > 1:
            groups.append((region, cells))
    return groups


def _best_cut(room_mask: np.ndarray, box: tuple[slice, slice], region: int, room: Room,
              anchors: list[tuple[int, int]], naming: HomeNaming, edt: np.ndarray,
              objects: list, knowledge_base: KnowledgeBase, resolution: float, min_part: int,
              cuts: dict, graphs: dict) -> Optional[tuple[float, np.ndarray]]:
    """
    Return (cost, part) of the best cut of one room at a walking distance t from anchors.

    The part is the room's cells within t of the anchors. Every t that leaves two parts of
    at least ``min_part`` cells is costed at once: the naming of the home with the two
    parts for the room (``HomeNaming.changed_to_pairs``) plus the open boundary between
    them. Pieces of the rest smaller than ``min_part`` join the part.

    :param box: the room's bounding box in the map; ``room_mask`` is the room within it.
    """
    key = (tuple(anchors), box[0].start, box[1].start, room_mask.shape, room_mask.tobytes())
    if key not in cuts:
        cuts[key] = _cut_geometry(room_mask, box, anchors, edt, objects, knowledge_base,
                                  min_part, graphs)
    if cuts[key] is None:
        return None
    distance, total, sizes, cut, inner, outer, evidence, found = cuts[key]
    feasible = np.flatnonzero((sizes[:-1] >= min_part) & (total - sizes[:-1] >= min_part))
    if not feasible.size:
        return None
    cell_m2 = resolution ** 2
    inside, outside = sizes[feasible] * cell_m2, (total - sizes[feasible]) * cell_m2
    larger = inside >= outside
    near, far = evidence[feasible], evidence[-1][None, :] - evidence[feasible]
    part = cost_rows(inside, near, found[feasible] > 0, room.hub & larger,
                     corridor_shaped(inside, inner[feasible] * resolution, knowledge_base),
                     knowledge_base)
    rest = cost_rows(outside, far, found[-1] - found[feasible] > 0, room.hub & ~larger,
                     corridor_shaped(outside, outer[feasible + 1] * resolution,
                                     knowledge_base), knowledge_base)
    costs = naming.changed_to_pairs(region - 1, part, rest) + \
        knowledge_base.room_priors.open_boundary * cut[feasible] * resolution
    best = int(np.argmin(costs))
    reached = distance >= 0
    cells = reached & (distance <= feasible[best])
    pieces, count = ndimage.label(reached & ~cells, structure=_FOUR)
    sizes_of = np.bincount(pieces.ravel(), minlength=count + 1)
    cells |= np.isin(pieces, [i for i in range(1, count + 1) if sizes_of[i] < min_part])
    whole = np.zeros(edt.shape, dtype=bool)
    whole[box] = cells
    return float(costs[best]), whole


def _cut_geometry(room_mask: np.ndarray, box: tuple[slice, slice],
                  anchors: list[tuple[int, int]], edt: np.ndarray, objects: list,
                  knowledge_base: KnowledgeBase, min_part: int,
                  graphs: dict) -> Optional[tuple]:
    """
    Return what the cuts of one room at each walking distance from ``anchors`` leave.

    ``(distance, total, sizes, cut, inner, outer, evidence, found)``, per level t: the cells
    within t (cumulative), the cut length, the largest distance to a wall within t and
    beyond it, and the summed ``object_evidence`` and number of the objects within t (last
    row: all of them); None if the room is too small for two parts.
    """
    y0, x0 = box[0].start, box[1].start
    height, width = room_mask.shape
    distance = walking_distance(room_mask, [(y - y0) * width + (x - x0) for x, y in anchors],
                                graphs)
    reached = distance >= 0
    total = int(reached.sum())
    if total < 2 * min_part:
        return None
    levels = int(distance.max()) + 1
    sizes = np.cumsum(np.bincount(distance[reached], minlength=levels))
    cut = np.zeros(levels, dtype=np.int64)
    for here, there in ((distance[:-1, :], distance[1:, :]), (distance[:, :-1], distance[:, 1:])):
        step = (here >= 0) & (there >= 0) & (np.abs(here - there) == 1)
        cut += np.bincount(np.minimum(here, there)[step], minlength=levels)[:levels]
    radius = np.nan_to_num(ndimage.maximum(edt[box], distance, index=np.arange(levels)),
                           nan=0.0)
    inner = np.maximum.accumulate(radius)
    outer = np.maximum.accumulate(radius[::-1])[::-1]
    evidence = np.zeros((levels, len(knowledge_base.section_names) + 1))
    found = np.zeros(levels)
    for obj in objects:
        x, y = int(obj.cell[0]) - x0, int(obj.cell[1]) - y0
        if 0 <= x < width and 0 <= y < height and distance[y, x] >= 0:
            evidence[distance[y, x]] += object_evidence([obj.name], knowledge_base)
            found[distance[y, x]] += 1
    return (distance, total, sizes, cut, inner, outer, np.cumsum(evidence, axis=0),
            np.cumsum(found))


def walking_distance(mask: np.ndarray, sources: list[int],
                     graphs: Optional[dict] = None) -> np.ndarray:
    """
    Return the 4-connected step distance of each ``mask`` cell to the nearest source.

    :param sources: flat indices (``y * width + x``) of cells of ``mask``.
    :param graphs: a cache of the masks' cell graphs (one room is cut around several
        anchors).
    :returns: int64 distances shaped like ``mask``, -1 where no source is reached.
    """
    key = (mask.shape, mask.tobytes())
    if graphs is None or key not in graphs:
        flat = mask.ravel()
        index = np.full(flat.size, -1)
        index[flat] = np.arange(int(flat.sum()))
        grid = index.reshape(mask.shape)
        edges = np.concatenate([np.stack([grid[:, :-1].ravel(), grid[:, 1:].ravel()]),
                                np.stack([grid[:-1, :].ravel(), grid[1:, :].ravel()])], axis=1)
        edges = edges[:, (edges >= 0).all(axis=0)]
        count = int(flat.sum())
        graph = csr_matrix((np.ones(edges.shape[1]), (edges[0], edges[1])),
                           shape=(count, count))
        if graphs is not None:
            graphs[key] = (flat, index, graph)
    else:
        flat, index, graph = graphs[key]
    steps = dijkstra(graph, directed=False, indices=index[sources], min_only=True,
                     unweighted=True)
    distance = np.full(flat.size, -1, dtype=np.int64)
    distance[flat] = np.where(np.isfinite(steps), steps, -1).astype(np.int64)
    return distance.reshape(mask.shape)


def _labelled(home: _Home, sections: list[int], confidence: list[float], free: np.ndarray,
              section_names: list[str]) -> Segmentation:
    """Name the rooms (``bedroom``, ``bedroom_2``, … largest first) and label free cells."""
    names, name_of = number_rooms(sections, [room.area_m2 for room in home.rooms],
                                  section_names)
    sureness = [0.0] * len(names)
    for room, name in enumerate(name_of):
        if name >= 0:
            sureness[name] = round(float(confidence[room]), 3)
    label_of = np.array([NO_SECTION] + name_of, dtype=np.int16)
    labels = np.where(free, label_of[home.regions], NO_SECTION).astype(np.int16)
    return Segmentation(labels, names, 'joint', sureness)
