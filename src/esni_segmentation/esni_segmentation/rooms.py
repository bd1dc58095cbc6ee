"""
The ``rooms`` method: split the known space into rooms geometrically, then label rooms.

1. **Space** = known free cells and furniture cells (furniture stands inside rooms; it must
   not split them). Walls and unknown cells are not space.
2. **Cores** (the distance-transform method of Bormann et al., ICRA 2016, as in
   ipa_room_segmentation, made hierarchical): with ``edt`` the Euclidean distance of each
   space cell to the nearest non-space cell, the set ``edt >= t`` falls apart at doorways
   and narrow passages as t grows (a 2-cell door disappears at t = 2). Starting from each
   connected component of space, raise t one cell at a time; a component that splits into
   two or more parts of at least ``min_core`` cells is split and each part followed on; a
   component that only shrinks is followed until it vanishes. What is left at the end of each
   branch is one room core. Each room thus gets the threshold that separates it, so a
   narrow closet and a wide hall are both found.
3. **Grow back** by flooding: from the highest level down to 1, every core grows (4-connected,
   breadth first) into the unlabelled cells of ``edt >= t`` next to it: a watershed on the
   distance transform, so rooms meet where the passage is narrowest (in the doorway).
   Labels only grow through space: **no room crosses a wall**.
4. **Merge** rooms smaller than ``min_room_size`` cells into the neighbour they share the
   longest border with.
5. **Label** each room with ONE section: key objects inside it decide (the most key objects;
   ties by the summed weights); otherwise the section with the largest sum of
   knowledge-base weights over the objects inside it; exact ties by the paper's voting
   (majority of voted cells in the room). A room without objects gets the voting method's
   majority section inside it (``empty_rooms='vote'``; it is then merged into an adjacent
   room of that section if there is one, as an alcove of it) or stays unlabelled
   (``empty_rooms='none'``).
6. **Names**: one section per room; rooms of one kind are ``bedroom``, ``bedroom_2``, … (the
   largest first).

A room is never split between labels. Only free cells are labelled (furniture cells are -1
like in voting).

One function per step, in that order in ``segment_rooms``: ``space_mask`` (1);
``esni_core.room_geometry.room_regions`` (2-4, shared with the floor-plan loader);
``room_evidence``, ``room_kinds`` (with ``RoomVotes``, the voting run only when a room
needs it) and ``merge_alcoves`` (5); ``name_rooms`` (6).
"""

from dataclasses import dataclass
from typing import Iterable, Optional

from esni_core.knowledge import KnowledgeBase
from esni_core.room_geometry import (adjacency, DEFAULT_MIN_CORE, DEFAULT_MIN_ROOM_SIZE,
                                     room_regions)
from esni_core.room_names import number_rooms
from esni_segmentation.segmentation import (check_occupancy, compact, free_mask,
                                            furniture_mask, known_objects, NO_SECTION,
                                            Segmentation)
from esni_segmentation.voting import DEFAULT_DISCOUNT, DEFAULT_SIGHT_RANGE, histograms
import numpy as np

EMPTY_ROOMS = ('vote', 'none')


def space_mask(occupancy: np.ndarray, objects: Iterable,
               knowledge_base: KnowledgeBase) -> np.ndarray:
    """Return the cells rooms are made of: known free cells and furniture cells."""
    occupancy = check_occupancy(occupancy)
    return free_mask(occupancy) | furniture_mask(occupancy, objects, knowledge_base)


def segment_rooms(occupancy: np.ndarray, objects: Iterable, knowledge_base: KnowledgeBase, *,
                  min_room_size: int = DEFAULT_MIN_ROOM_SIZE,
                  min_core: int = DEFAULT_MIN_CORE, empty_rooms: str = 'vote',
                  discount: float = DEFAULT_DISCOUNT,
                  sight_range: Optional[float] = DEFAULT_SIGHT_RANGE) -> Segmentation:
    """
    Label every known free cell with the section of its room (see the module docstring).

    :param min_room_size: rooms smaller than this are merged into a neighbour [cells].
    :param min_core: a distance-transform part smaller than this is not a room [cells].
    :param empty_rooms: ``vote`` (a room without objects takes the voting majority) or
        ``none`` (it stays unlabelled).
    :param discount: N of the voting used for ties and empty rooms.
    :param sight_range: sight range of that voting [cells].
    :returns: a Segmentation with method ``rooms``.
    :raises ValueError: for a bad parameter or input.
    """
    if empty_rooms not in EMPTY_ROOMS:
        raise ValueError(f'empty_rooms={empty_rooms!r}: use one of {", ".join(EMPTY_ROOMS)}')
    occupancy = check_occupancy(occupancy)
    objs = known_objects(objects, knowledge_base, occupancy.shape)
    # Steps 1-4: the geometric rooms.
    space = space_mask(occupancy, objs, knowledge_base)
    regions = room_regions(space, min_room_size=min_room_size, min_core=min_core)
    free = free_mask(occupancy)
    # Step 5: one section kind per room, alcoves merged into their room.
    votes = RoomVotes(occupancy, objs, knowledge_base, regions, free, discount, sight_range)
    evidence = room_evidence(regions, objs, knowledge_base)
    kinds = room_kinds(evidence, votes, empty_rooms)
    rooms = merge_alcoves(regions, evidence.has_objects, kinds)
    # Step 6: names, then the labels of the free cells.
    names, section_of = name_rooms(regions, free, kinds, rooms, knowledge_base.section_names)
    labels = np.where(free, section_of[regions], NO_SECTION).astype(np.int16)
    return compact(labels, names, 'rooms')


@dataclass(frozen=True)
class RoomEvidence:
    """What the objects inside each room say; row r is room r (row 0: outside space)."""

    keys: np.ndarray         # int64 [room, section]: key objects of that section inside
    weights: np.ndarray      # float [room, section]: summed knowledge-base weights inside
    has_objects: np.ndarray  # bool [room]: any known object inside


def room_evidence(regions: np.ndarray, objects: Iterable,
                  knowledge_base: KnowledgeBase) -> RoomEvidence:
    """Count the key objects and sum the section weights of the objects in each room."""
    sections = knowledge_base.section_names
    count = int(regions.max())
    keys = np.zeros((count + 1, len(sections)), dtype=np.int64)
    weights = np.zeros((count + 1, len(sections)))
    has_objects = np.zeros(count + 1, dtype=bool)
    for obj in objects:
        region = int(regions[int(obj.cell[1]), int(obj.cell[0])])
        if region == 0:
            continue
        info = knowledge_base.objects[obj.name]
        has_objects[region] = True
        for section, weight in info.sections.items():
            weights[region, sections.index(section)] += weight
        if info.key:
            keys[region, sections.index(info.key_section)] += 1
    return RoomEvidence(keys, weights, has_objects)


class RoomVotes:
    """
    The voting method's verdict per room, for ties and empty rooms.

    The voting runs on first use only: rooms with decisive objects never need it.
    """

    def __init__(self, occupancy: np.ndarray, objects: list, knowledge_base: KnowledgeBase,
                 regions: np.ndarray, free: np.ndarray, discount: float,
                 sight_range: Optional[float]):
        self._inputs = (occupancy, objects, knowledge_base, discount, sight_range)
        self._regions = regions
        self._free = free
        self._sections = len(knowledge_base.section_names)
        self._counts: Optional[np.ndarray] = None

    def counts(self) -> np.ndarray:
        """Return the voting method's cell count per (room, section), computed once."""
        if self._counts is None:
            occupancy, objects, knowledge_base, discount, sight_range = self._inputs
            votes = histograms(occupancy, objects, knowledge_base, discount=discount,
                               sight_range=sight_range)
            labels = votes.labels(self._free)
            voted = (labels >= 0) & (self._regions > 0)
            count = int(self._regions.max())
            counts = np.bincount(self._regions[voted] * self._sections + labels[voted],
                                 minlength=(count + 1) * self._sections)
            self._counts = counts.reshape(count + 1, self._sections)
        return self._counts

    def majority(self, region: int, among: Optional[list[int]] = None) -> int:
        """
        Return the section most voted cells of ``region`` have (among ``among`` if given).

        :returns: a section index; with no voted cell NO_SECTION, or ``min(among)``.
        """
        counts = self.counts()[region]
        if among is not None:
            counts = np.where(np.isin(np.arange(self._sections), among), counts, -1)
        if counts.max() <= 0:
            return NO_SECTION if among is None else min(among)
        return int(np.argmax(counts))


def room_kinds(evidence: RoomEvidence, votes: RoomVotes, empty_rooms: str) -> np.ndarray:
    """
    Return the section index of each room (NO_SECTION for none; index 0 unused).

    Key objects decide (ties: summed weights), else the largest summed weight (exact ties:
    the vote), else, for a room without objects, the vote if ``empty_rooms`` is ``vote``.
    """
    keys, weights = evidence.keys, evidence.weights
    count = keys.shape[0] - 1
    kinds = np.full(count + 1, NO_SECTION, dtype=np.int64)
    for region in range(1, count + 1):
        if keys[region].any():
            best = np.flatnonzero(keys[region] == keys[region].max())
            if best.size > 1:
                top = weights[region, best]
                best = best[top == top.max()]
            kinds[region] = int(best[0])
        elif weights[region].sum() > 0:
            best = np.flatnonzero(weights[region] == weights[region].max())
            kinds[region] = int(best[0]) if best.size == 1 else \
                votes.majority(region, best.tolist())
        elif empty_rooms == 'vote':
            kinds[region] = votes.majority(region)
    return kinds


def merge_alcoves(regions: np.ndarray, has_objects: np.ndarray,
                  kinds: np.ndarray) -> dict[int, list[int]]:
    """
    Merge each object-less room into the adjacent room of its kind it shares most border with.

    An object-less room voted like an adjacent room is an alcove of it.

    :returns: the merged rooms: a representative region -> its regions, in region order.
    """
    count = int(regions.max())
    parent = list(range(count + 1))

    def root(r: int) -> int:
        while parent[r] != r:
            parent[r] = parent[parent[r]]
            r = parent[r]
        return r

    borders = adjacency(regions)
    for region in range(1, count + 1):
        if has_objects[region] or kinds[region] == NO_SECTION:
            continue
        same = [(n, b if a == region else a) for (a, b), n in borders.items()
                if region in (a, b) and kinds[b if a == region else a] == kinds[region]]
        if same:
            _, target = max(same, key=lambda item: (item[0], -item[1]))
            parent[root(region)] = root(target)
    rooms: dict[int, list[int]] = {}
    for region in range(1, count + 1):
        rooms.setdefault(root(region), []).append(region)
    return rooms


def name_rooms(regions: np.ndarray, free: np.ndarray, kinds: np.ndarray,
               rooms: dict[int, list[int]], sections: list[str]
               ) -> tuple[list[str], np.ndarray]:
    """
    Name the merged rooms: rooms of one kind ``bedroom``, ``bedroom_2``, … largest first.

    :returns: the names (by section, then size) and, per region, the index of its name
        (int16, NO_SECTION for an unlabelled room).
    """
    count = int(regions.max())
    area = np.bincount(regions[free], minlength=count + 1)
    merged = sorted(rooms.items(), key=lambda item: min(item[1]))   # ties: the first room
    names, name_of = number_rooms([int(kinds[top]) for top, _ in merged],
                                  [int(area[members].sum()) for _, members in merged],
                                  sections)
    section_of = np.full(count + 1, NO_SECTION, dtype=np.int16)
    for (_, members), name in zip(merged, name_of):
        section_of[members] = name
    return names, section_of
