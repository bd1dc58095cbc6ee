"""
Geometric rooms: split free space into rooms at its narrowings, never across a wall.

The distance-transform method of Bormann et al. (ICRA 2016, as in ipa_room_segmentation),
made hierarchical: ``room_cores`` raises a threshold on the distance to the walls until the
space falls apart at doorways, ``flood`` grows the cores back (a watershed on the distance
transform, so rooms meet where a passage is narrowest) and ``merge_small`` folds slivers
into a neighbour. Segmentation names these rooms; the floor-plan loader types them.
"""

from collections import Counter
from typing import Optional

import numpy as np
from scipy import ndimage

DEFAULT_MIN_ROOM_SIZE = 16   # [cells]: 1 m² at 0.25 m/cell
DEFAULT_MIN_CORE = 4         # [cells]
_FOUR = ndimage.generate_binary_structure(2, 1)


def distance_to_walls(space: np.ndarray) -> np.ndarray:
    """
    Return the Euclidean distance of each space cell to the nearest non-space cell.

    Cells off the map count as non-space; non-space cells are 0.
    """
    return ndimage.distance_transform_edt(np.pad(space, 1))[1:-1, 1:-1]


def room_cores(space: np.ndarray, edt: np.ndarray, min_core: int = DEFAULT_MIN_CORE,
               min_passage: Optional[int] = None
               ) -> list[tuple[tuple[slice, slice], np.ndarray]]:
    """
    Return the room cores as ``(bbox slices, bool mask within the bbox)`` pairs.

    Every connected component of ``space`` yields at least one core. Where a component
    falls apart, what lay between the parts and away from them (more than two cells from
    any) is a passage; with ``min_passage``, a passage of that many cells or more is a core
    of its own, so that a corridor is a room rather than shared out among the rooms it
    joins.
    """
    cores = []
    labels, count = ndimage.label(space, structure=_FOUR)
    stack = []
    for index, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is not None:
            stack.append((box, labels[box] == index, 1))
    while stack:
        box, mask, level = stack.pop()
        deeper = mask & (edt[box] >= level + 1)
        parts, count = ndimage.label(deeper, structure=_FOUR)
        sizes = np.bincount(parts.ravel(), minlength=count + 1)
        big = [i for i in range(1, count + 1) if sizes[i] >= min_core]
        if not big:
            cores.append((box, mask))
            continue
        if min_passage is not None and len(big) > 1:
            cores.extend(_passages(box, mask, np.isin(parts, big), min_passage))
        for index, part_box in enumerate(ndimage.find_objects(parts), start=1):
            if index in big:
                absolute = tuple(slice(outer.start + inner.start, outer.start + inner.stop)
                                 for outer, inner in zip(box, part_box))
                stack.append((absolute, parts[part_box] == index, level + 1))
    # Deterministic numbering: by the first cell of each core in row-major order.
    cores.sort(key=lambda core: _first_cell(core))
    return cores


def _passages(box: tuple[slice, slice], mask: np.ndarray, parts: np.ndarray,
              min_passage: int) -> list[tuple[tuple[slice, slice], np.ndarray]]:
    """Return the pieces of ``mask`` more than two cells from ``parts``, of min_passage+."""
    near = ndimage.binary_dilation(parts, structure=_FOUR, iterations=2)
    pieces, count = ndimage.label(mask & ~near, structure=_FOUR)
    sizes = np.bincount(pieces.ravel(), minlength=count + 1)
    found = []
    for index, piece_box in enumerate(ndimage.find_objects(pieces), start=1):
        if piece_box is not None and sizes[index] >= min_passage:
            absolute = tuple(slice(outer.start + inner.start, outer.start + inner.stop)
                             for outer, inner in zip(box, piece_box))
            found.append((absolute, pieces[piece_box] == index))
    return found


def _first_cell(core) -> tuple[int, int]:
    box, mask = core
    ys, xs = np.nonzero(mask)
    return (int(ys[0]) + box[0].start, int(xs[0]) + box[1].start)


def flood(seeds: np.ndarray, edt: np.ndarray, space: np.ndarray) -> np.ndarray:
    """
    Grow labelled seeds into ``space`` level by level of ``edt`` (highest first).

    At each level, labels spread breadth first (4-connected) through the unlabelled space
    cells with ``edt >= level``; a cell reached by two labels in the same wave takes the one
    of its up, down, left, right neighbour, in that order.

    :param seeds: int32 labels, 0 = unlabelled.
    :returns: int32 labels; space cells connected to a seed are all labelled.
    """
    labels = seeds.copy()
    top = int(np.floor(edt.max())) if edt.size else 0
    for level in range(top, 0, -1):
        allowed = space & (edt >= level)
        while True:
            open_cells = allowed & (labels == 0)
            if not open_cells.any():
                break
            grown = np.zeros_like(labels)
            # Neighbour above (y + 1), below, left (x - 1), right: Direction order.
            grown[:-1, :] = labels[1:, :]
            _fill(grown[1:, :], labels[:-1, :])
            _fill(grown[:, 1:], labels[:, :-1])
            _fill(grown[:, :-1], labels[:, 1:])
            grown[~open_cells] = 0
            if not grown.any():
                break
            labels = np.where(grown > 0, grown, labels)
    return labels


def _fill(target: np.ndarray, source: np.ndarray) -> None:
    np.copyto(target, source, where=target == 0)


def adjacency(regions: np.ndarray) -> Counter:
    """Return ``Counter({(a, b): shared 4-border length})`` for labels a != b, both > 0."""
    pairs = Counter()
    for here, there in ((regions[:-1, :], regions[1:, :]), (regions[:, :-1], regions[:, 1:])):
        hit = (here > 0) & (there > 0) & (here != there)
        a, b = here[hit], there[hit]
        low, high = np.minimum(a, b), np.maximum(a, b)
        keys, counts = np.unique(np.stack([low, high], axis=1), axis=0, return_counts=True) \
            if low.size else (np.zeros((0, 2), int), np.zeros(0, int))
        for (x, y), n in zip(keys.tolist(), counts.tolist()):
            pairs[(x, y)] += n
    return pairs


def merge_small(regions: np.ndarray, min_room_size: int) -> np.ndarray:
    """
    Merge regions smaller than ``min_room_size`` cells into their longest-border neighbour.

    The smallest region goes first; a small region without neighbours stays.
    """
    regions = regions.copy()
    stuck = set()
    while True:
        sizes = np.bincount(regions.ravel(), minlength=int(regions.max()) + 1)
        small = [(int(sizes[i]), i) for i in range(1, sizes.size)
                 if 0 < sizes[i] < min_room_size and i not in stuck]
        if not small:
            return regions
        _, region = min(small)
        borders = {(b if a == region else a): n for (a, b), n in adjacency(regions).items()
                   if region in (a, b)}
        if not borders:
            stuck.add(region)
            continue
        target = max(borders, key=lambda r: (borders[r], -r))
        regions[regions == region] = target


def room_regions(space: np.ndarray, *, min_room_size: int = DEFAULT_MIN_ROOM_SIZE,
                 min_core: int = DEFAULT_MIN_CORE, passages: bool = False) -> np.ndarray:
    """
    Return the rooms of ``space``: int32 labels 1..K (0 outside space), numbered 1..K.

    :param passages: make corridors of ``min_room_size`` cells or more rooms of their own
        (``room_cores``' ``min_passage``), rather than sharing them out among their rooms.
    :raises ValueError: for sizes below 1.
    """
    if min_room_size < 1 or min_core < 1:
        raise ValueError(f'min_room_size ({min_room_size}) and min_core ({min_core}) must be '
                         f'>= 1 cell')
    space = np.asarray(space, dtype=bool)
    edt = distance_to_walls(space)
    seeds = np.zeros(space.shape, dtype=np.int32)
    cores = room_cores(space, edt, min_core, min_room_size if passages else None)
    for number, (box, mask) in enumerate(cores, start=1):
        seeds[box][mask] = number
    regions = merge_small(flood(seeds, edt, space), min_room_size)
    # Renumber 1..K in order of first cell.
    present = [int(r) for r in _unique_in_order(regions) if r > 0]
    remap = np.zeros(int(regions.max()) + 1, dtype=np.int32)
    remap[present] = np.arange(1, len(present) + 1, dtype=np.int32)
    return remap[regions]


def _unique_in_order(array: np.ndarray) -> np.ndarray:
    values, first = np.unique(array.ravel(), return_index=True)
    return values[np.argsort(first)]
