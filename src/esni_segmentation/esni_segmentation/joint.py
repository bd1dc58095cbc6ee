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
4. Rooms of one kind are ``bedroom``, ``bedroom_2``, … (largest first). Only free cells are
   labelled (furniture cells are -1, as in the other methods).
"""

from dataclasses import dataclass
from functools import partial
from typing import Callable, Iterable, Optional

from esni_core.grid import flat_offset_bfs
from esni_core.knowledge import KnowledgeBase
from esni_core.room_geometry import (adjacency, DEFAULT_MIN_CORE, DEFAULT_MIN_ROOM_SIZE,
                                     distance_to_walls, room_regions)
from esni_core.room_types import (corridor_shaped, HomeNaming, name_rooms, naming_cost,
                                  NO_SECTION, Room, room_costs)
from esni_segmentation.rooms import space_mask
from esni_segmentation.segmentation import (check_occupancy, free_mask, is_movable,
                                            known_objects, numbered_name, Segmentation)
import numpy as np
from scipy import ndimage

DEFAULT_RESOLUTION = 0.25   # [m/cell]: the built-in homes'
DEFAULT_MIN_PART_M2 = 2.5   # [m²]: no open-plan part is smaller
HUB_DEGREE = 3              # a hub opens onto at least this many rooms
_CUT_LEVELS = 8             # cut levels costed per split candidate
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
                  split: bool = True) -> Segmentation:
    """
    Label every known free cell with the section of its room (see the module docstring).

    :param resolution: the map's cell size [m]; sizes are judged in square metres.
    :param min_room_size: geometric rooms smaller than this merge into a neighbour [cells].
    :param min_core: a distance-transform part smaller than this is not a room [cells].
    :param min_part_m2: the smallest part an open-plan room is split into [m²].
    :param split: split open-plan rooms (False: one section per geometric room).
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
    naming = name_rooms(home.rooms, knowledge_base)
    return _labelled(home, naming.sections, naming.confidence, free_mask(occupancy),
                     knowledge_base.section_names)


def describe(regions: np.ndarray, space: np.ndarray, edt: np.ndarray, objects: list,
             knowledge_base: KnowledgeBase, resolution: float) -> _Home:
    """Return each region as a Room: its area, objects, whether it is narrow or the hub."""
    count = int(regions.max())
    area = np.bincount(regions[space], minlength=count + 1) * resolution ** 2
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
    rooms = [Room(float(area[k]), tuple(inside[k]),
                  hub=top >= HUB_DEGREE and int(degree[k]) == top,
                  narrow=corridor_shaped(float(area[k]), float(radius[k - 1]) * resolution,
                                         knowledge_base))
             for k in range(1, count + 1)]
    return _Home(regions, rooms)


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
    geometry: dict = {}
    for _ in range(2 * len(home.rooms)):
        naming = HomeNaming(room_costs(home.rooms, knowledge_base), knowledge_base)
        moves = sorted((move for move in _moves(home, naming, edt, objects, knowledge_base,
                                                resolution, min_part, geometry)
                        if move[0] < naming.cost - 1e-9), key=lambda move: move[0])
        after = None
        for batch in (moves, moves[:1]) if moves else ():
            regions, touched = home.regions.copy(), set()
            for _, rooms, apply in batch:
                if not rooms & touched:
                    apply(regions)
                    touched |= rooms
            candidate = describe(_renumbered(regions), space, edt, objects, knowledge_base,
                                 resolution)
            if naming_cost(room_costs(candidate.rooms, knowledge_base),
                           knowledge_base) < naming.cost - 1e-9:
                after = candidate
                break
        if after is None:
            return home
        home = after
    return home


def _moves(home: _Home, naming: HomeNaming, edt: np.ndarray, objects: list,
           knowledge_base: KnowledgeBase, resolution: float, min_part: int,
           geometry: dict) -> Iterable[tuple[float, set, Callable[[np.ndarray], None]]]:
    """
    Yield (cost of the home after the move, the rooms it changes, the move in place).

    The cost keeps the other rooms' names (``HomeNaming.changed``); ``geometry`` caches
    the cuts of rooms that did not change since the last round.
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
    for region, anchors in _anchor_groups(home, objects, knowledge_base):
        found = _best_cut(home.regions == region, region, home.rooms[region - 1], anchors,
                          naming, edt, objects, knowledge_base, resolution, min_part, geometry)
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
    Return whether two adjacent rooms may be one: their own objects name the same section.

    Both must hold objects (an empty room next to a room is as likely a hall), and the two
    must not hold the same key object twice (two toilets: two bathrooms).
    """
    if not first.objects or not second.objects:
        return False
    if int(np.argmin(first_costs[:-1])) != int(np.argmin(second_costs[:-1])):
        return False
    keys = knowledge_base.key_objects()
    return not (set(first.objects) & set(second.objects) & set(keys))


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
        if region and not is_movable(obj, knowledge_base):
            info = knowledge_base.objects[obj.name]
            section = max(info.sections, key=lambda name: (info.sections[name], name))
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


def _best_cut(room_mask: np.ndarray, region: int, room: Room, anchors: list[tuple[int, int]],
              naming: HomeNaming, edt: np.ndarray, objects: list,
              knowledge_base: KnowledgeBase, resolution: float, min_part: int,
              geometry: dict) -> Optional[tuple[float, np.ndarray]]:
    """
    Return (cost, part) of the best cut of one room at a walking distance t from anchors.

    The part is the room's cells within t of the anchors; the levels t that leave two parts
    of at least ``min_part`` cells are costed (``_best_level``) as the naming of the home
    with the two parts for the room plus the open boundary between them. Pieces of the
    rest smaller than ``min_part`` join the part.
    """
    ys, xs = np.nonzero(room_mask)
    y0, x0 = int(ys.min()), int(xs.min())
    box = room_mask[y0:ys.max() + 1, x0:xs.max() + 1]
    key = (tuple(anchors), y0, x0, box.shape, box.tobytes())
    if key not in geometry:
        geometry[key] = _cut_geometry(box, y0, x0, anchors, edt, objects, min_part)
    cut_geometry = geometry[key]
    if cut_geometry is None:
        return None
    distance, reached, total, levels, sizes, cut, inner, outer, placed = cut_geometry
    height, width = box.shape
    cell_m2 = resolution ** 2

    def cost(level: int) -> float:
        inside = int(sizes[level])
        near = tuple(name for d, name in placed if d <= level)
        far = tuple(name for d, name in placed if d > level)
        larger_is_part = inside >= total - inside
        part = Room(inside * cell_m2, near, hub=room.hub and larger_is_part,
                    narrow=corridor_shaped(inside * cell_m2, inner[level] * resolution,
                                           knowledge_base))
        rest = Room((total - inside) * cell_m2, far, hub=room.hub and not larger_is_part,
                    narrow=corridor_shaped((total - inside) * cell_m2,
                                           outer[level + 1] * resolution, knowledge_base))
        return naming.changed([region - 1], room_costs([part, rest], knowledge_base)) + \
            knowledge_base.room_priors.open_boundary * float(cut[level]) * resolution

    feasible = [t for t in range(levels - 1)
                if sizes[t] >= min_part and total - sizes[t] >= min_part]
    if not feasible:
        return None
    best = _best_level(feasible, cut, cost)
    part = reached & (distance <= best[1])
    rest, count = ndimage.label(reached & ~part, structure=_FOUR)
    pieces = np.bincount(rest.ravel(), minlength=count + 1)
    part |= np.isin(rest, [i for i in range(1, count + 1) if pieces[i] < min_part])
    whole = np.zeros(room_mask.shape, dtype=bool)
    whole[y0:y0 + height, x0:x0 + width] = part
    return best[0], whole


def _cut_geometry(box: np.ndarray, y0: int, x0: int, anchors: list[tuple[int, int]],
                  edt: np.ndarray, objects: list, min_part: int) -> Optional[tuple]:
    """
    Return what the cuts of one room at each walking distance from ``anchors`` leave.

    ``(distance, reached, total, levels, sizes, cut, inner, outer, placed)``: the distances
    in the room's box, the cells reached, their number, the number of levels, the cells
    within each level, the cut length at each, the largest distance to a wall within and
    beyond each, and ``(distance, name)`` of the objects inside; None if the room is too
    small for two parts.
    """
    height, width = box.shape
    sources = [(0, (y - y0) * width + (x - x0)) for x, y in anchors]
    distance = np.array(flat_offset_bfs(box.ravel().tolist(), width, height, sources),
                        dtype=np.int64).reshape(box.shape)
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
    radius = np.nan_to_num(ndimage.maximum(edt[y0:y0 + height, x0:x0 + width], distance,
                                           index=np.arange(levels)), nan=0.0)
    inner = np.maximum.accumulate(radius)
    outer = np.maximum.accumulate(radius[::-1])[::-1]
    placed = []
    for obj in objects:
        x, y = int(obj.cell[0]) - x0, int(obj.cell[1]) - y0
        if 0 <= x < width and 0 <= y < height and distance[y, x] >= 0:
            placed.append((int(distance[y, x]), obj.name))
    return distance, reached, total, levels, sizes, cut, inner, outer, placed


def _best_level(feasible: list[int], cut: np.ndarray,
                cost: Callable[[int], float]) -> tuple[float, int]:
    """
    Return (cost, level) of the cheapest cut among the ``feasible`` levels.

    A large room has hundreds: the local minima of the cut length (narrowings, at most
    ``_CUT_LEVELS`` of the shortest) and ``_CUT_LEVELS`` levels spread evenly are costed,
    then every level between the neighbours of the best of those.
    """
    minima = [t for t in feasible
              if (t == 0 or cut[t] <= cut[t - 1]) and (t + 1 >= cut.size or cut[t] <= cut[t + 1])]
    step = max(1, len(feasible) // _CUT_LEVELS)
    coarse = set(sorted(minima, key=lambda t: (cut[t], t))[:_CUT_LEVELS]) | set(feasible[::step])
    costs = {t: cost(t) for t in sorted(coarse)}
    centre = min(costs, key=lambda t: (costs[t], t))
    for t in feasible:
        if abs(t - centre) <= step and t not in costs:
            costs[t] = cost(t)
    level = min(costs, key=lambda t: (costs[t], t))
    return costs[level], level


def _labelled(home: _Home, sections: list[int], confidence: list[float], free: np.ndarray,
              section_names: list[str]) -> Segmentation:
    """Name the rooms (``bedroom``, ``bedroom_2``, … largest first) and label free cells."""
    by_section: dict[int, list[tuple[float, int]]] = {}
    for index, (room, section) in enumerate(zip(home.rooms, sections)):
        if section != NO_SECTION:
            by_section.setdefault(section, []).append((-room.area_m2, index))
    names, sureness = [], []
    label_of = np.full(len(home.rooms) + 1, NO_SECTION, dtype=np.int16)
    for section in sorted(by_section):
        for number, (_, index) in enumerate(sorted(by_section[section])):
            label_of[index + 1] = len(names)
            names.append(numbered_name(section_names[section], number))
            sureness.append(round(float(confidence[index]), 3))
    labels = np.where(free, label_of[home.regions], NO_SECTION).astype(np.int16)
    return Segmentation(labels, names, 'joint', sureness)
