"""
The paper's histogram voting, faithfully, vectorised with numpy.

Every known free cell has one bin per knowledge-base section. Every remembered object o
adds ``weight(o, s) / (N · d²)`` to the bin of each section s the knowledge base lists for
it, where d is the Euclidean distance between cell and object [cells] and N is 1 if the
object *sees* the cell and ``discount`` otherwise. The cell takes the section of the largest
bin, except that a key object (toilet, bed, gas cooker) that sees the cell decides it
outright.

Decisions where the paper is silent (documented in the package README too):

- **Sight**: object o sees cell c when the Bresenham line ``esni_core.grid.line_cells(o, c)``
  (traced from the object) has no wall strictly between them, and ``|c - o| <=
  sight_range``. Walls are occupied cells without a remembered immovable object; furniture
  and unknown cells do not stop the line. A line longer than ``sight_range`` counts as
  crossing a wall: this bounds the cost at O(objects · sight_range²) and changes nothing in
  practice (64 cells = 16 m at 0.25 m/cell; 0 = unlimited, the exact paper rule).
- **d = 0** (an object on the cell itself, e.g. a banana on the floor): d² is taken as
  ``max(d², 0.5)``, so an object on a cell counts twice as much as one next to it.
- **Two key objects of different sections see one cell**: the nearer one decides; at equal
  distance the section first in the knowledge base.
- **No votes at all** (no known object): the cell gets no section.
- **Equal bins**: bins are computed up to rounding (below), so two bins equal in exact
  arithmetic (a symmetric placement) go to either section.

Cost: the lines from a cell to every offset within ``sight_range`` are the same for every
object (Bresenham depends only on the offset), so they are built once as a sparse matrix
``lines`` (offsets × window cells). For an object, ``lines @ window_walls`` counts the walls
on every line at once; zero means visible. The discounted votes of all objects everywhere
are, per section, the objects' weights convolved with the ``1 / d²`` kernel: one FFT
convolution per section; the visible cells (within ``sight_range``) are then topped up per
object. Bins therefore match the direct sums up to rounding (~1e-12 relative).
"""

from dataclasses import dataclass
import functools
import math
from typing import Iterable, Optional

from esni_core.knowledge import KnowledgeBase
from esni_segmentation.segmentation import (check_occupancy, compact, free_mask, known_objects,
                                            NO_SECTION, Segmentation, wall_mask)
import numpy as np
from scipy import fft, sparse

DEFAULT_DISCOUNT = 10.0
DEFAULT_SIGHT_RANGE = 64   # [cells]
MIN_D2 = 0.5               # d² used for an object on the cell itself [cells²]


@dataclass
class SightLines:
    """
    The Bresenham lines from (0, 0) to every offset within ``radius``.

    ``matrix[t, j]`` is 1 if window cell j lies strictly between (0, 0) and offset t; window
    cell j is ``(j % side - half, j // side - half)`` with ``half = floor(radius)`` and
    ``side = 2 · half + 1``.
    """

    radius: float
    dx: np.ndarray        # int64 (T,)
    dy: np.ndarray        # int64 (T,)
    inv_d2: np.ndarray    # float64 (T,): 1 / max(d², MIN_D2)
    d2: np.ndarray        # float64 (T,)
    matrix: sparse.csr_matrix

    @property
    def half(self) -> int:
        """Return the window's half width ``floor(radius)`` [cells]."""
        return int(math.floor(self.radius))

    @property
    def side(self) -> int:
        """Return the window width ``2 · half + 1`` [cells]."""
        return 2 * self.half + 1


@functools.lru_cache(maxsize=4)
def sight_lines(radius: float) -> SightLines:
    """
    Return the sight lines for every offset with ``dx² + dy² <= radius²`` (cached).

    The lines are ``esni_core.grid.line_cells((0, 0), offset)``, reproduced by running the
    same error-accumulating Bresenham for every offset at once.
    """
    if not radius >= 1:
        raise ValueError(f'sight radius must be >= 1 cell, got {radius}')
    half = int(math.floor(radius))
    span = np.arange(-half, half + 1)
    grid_dx, grid_dy = np.meshgrid(span, span)
    inside = grid_dx ** 2 + grid_dy ** 2 <= radius * radius
    dx, dy = grid_dx[inside].astype(np.int64), grid_dy[inside].astype(np.int64)
    side = 2 * half + 1
    rows, cols = [], []
    x, y = np.zeros_like(dx), np.zeros_like(dy)
    adx, ady = np.abs(dx), -np.abs(dy)
    sx, sy = np.where(dx >= 0, 1, -1), np.where(dy >= 0, 1, -1)
    err = adx + ady
    index = np.arange(dx.size)
    while True:
        active = (x != dx) | (y != dy)
        if not active.any():
            break
        e2 = 2 * err
        move_x = (e2 >= ady) & active
        move_y = (e2 <= adx) & active
        err = err + np.where(move_x, ady, 0) + np.where(move_y, adx, 0)
        x = x + np.where(move_x, sx, 0)
        y = y + np.where(move_y, sy, 0)
        between = active & ((x != dx) | (y != dy))   # strictly between: not the end cell
        rows.append(index[between])
        cols.append((y[between] + half) * side + (x[between] + half))
    rows_all = np.concatenate(rows) if rows else np.zeros(0, dtype=np.int64)
    cols_all = np.concatenate(cols) if cols else np.zeros(0, dtype=np.int64)
    matrix = sparse.csr_matrix((np.ones(rows_all.size, dtype=np.float32), (rows_all, cols_all)),
                               shape=(dx.size, side * side))
    d2 = (dx * dx + dy * dy).astype(np.float64)
    return SightLines(float(radius), dx, dy, 1.0 / np.maximum(d2, MIN_D2), d2, matrix)


@functools.lru_cache(maxsize=4)
def _kernel_spectrum(shape: tuple[int, int]) -> tuple[tuple[int, int], np.ndarray]:
    """
    Return the FFT size and the spectrum of ``1 / max(d², MIN_D2)`` for a map (cached).

    The kernel covers every offset between two cells of the map, ``(2H - 1) x (2W - 1)``;
    a circular convolution of that size is exact on the map's cells (no wrap-around).
    """
    height, width = shape
    size = (fft.next_fast_len(2 * height - 1, real=True),
            fft.next_fast_len(2 * width - 1, real=True))
    dy = np.arange(-(height - 1), height, dtype=np.float64)
    dx = np.arange(-(width - 1), width, dtype=np.float64)
    kernel = 1.0 / np.maximum(dy[:, None] ** 2 + dx[None, :] ** 2, MIN_D2)
    return size, fft.rfft2(kernel, s=size)


def far_field(density: np.ndarray) -> np.ndarray:
    """
    Return ``Σ_o density[o] / max(|c - o|², MIN_D2)`` for every cell c, per layer.

    :param density: ``(S, H, W)``: the summed weights of the objects on each cell, per section.
    :returns: ``(S, H, W)`` float64.
    """
    _, height, width = density.shape
    size, spectrum = _kernel_spectrum((height, width))
    full = fft.irfft2(fft.rfft2(density, s=size) * spectrum, s=size)
    return full[:, height - 1:2 * height - 1, width - 1:2 * width - 1]


def sight_radius(sight_range: Optional[float], shape: tuple[int, int]) -> float:
    """
    Return the sight radius [cells]: ``sight_range``, capped at the map diagonal.

    0 or None means unlimited: the map diagonal (no two cells are farther apart).
    """
    diagonal = float(max(1, math.ceil(math.hypot(shape[0], shape[1]))))
    if not sight_range or sight_range <= 0:
        return diagonal
    return max(1.0, min(float(sight_range), diagonal))


def visibility(walls: np.ndarray, cells: list[tuple[int, int]],
               lines: SightLines) -> np.ndarray:
    """
    Return, per cell, which offsets of ``lines`` it sees: bool ``(len(cells), T)``.

    A target off the map is reported visible; callers drop off-map targets.
    """
    half, side = lines.half, lines.side
    padded = np.pad(walls.astype(np.float32), half)
    windows = np.empty((side * side, len(cells)), dtype=np.float32)
    for column, (x, y) in enumerate(cells):
        windows[:, column] = padded[y:y + side, x:x + side].ravel()
    if not cells:
        return np.zeros((0, lines.dx.size), dtype=bool)
    return (lines.matrix @ windows).T == 0


@dataclass
class Votes:
    """The voting histograms of every cell and the key-object decisions."""

    sections: list[str]   # the bins, in knowledge-base order
    bins: np.ndarray      # float64 (S, H, W)
    key: np.ndarray       # int16 (H, W): bin index decided by a key object, -1 none
    key_d2: np.ndarray    # float64 (H, W): d² to that key object (inf where none)

    def labels(self, free: np.ndarray) -> np.ndarray:
        """Return int16 labels into ``sections`` for the ``free`` cells (-1 elsewhere)."""
        voted = self.bins.sum(axis=0) > 0
        best = np.argmax(self.bins, axis=0).astype(np.int16)
        labels = np.where(voted, best, NO_SECTION).astype(np.int16)
        labels = np.where(self.key >= 0, self.key, labels)
        return np.where(free, labels, NO_SECTION).astype(np.int16)


def histograms(occupancy: np.ndarray, objects: Iterable, knowledge_base: KnowledgeBase, *,
               discount: float = DEFAULT_DISCOUNT,
               sight_range: Optional[float] = DEFAULT_SIGHT_RANGE) -> Votes:
    """
    Return the voting histograms of every cell (see the module docstring).

    :param discount: N, the factor dividing the vote of an object that does not see the
        cell (>= 1; 1 = no discount).
    :param sight_range: the longest line of sight [cells]; 0 or None = unlimited.
    :raises ValueError: for a discount below 1 or a malformed input.
    """
    occupancy = check_occupancy(occupancy)
    if not discount >= 1.0:
        raise ValueError(f'discount must be >= 1, got {discount}')
    shape = occupancy.shape
    height, width = shape
    sections = knowledge_base.section_names
    section_index = {name: i for i, name in enumerate(sections)}
    objs = known_objects(objects, knowledge_base, shape)
    walls = wall_mask(occupancy, objs, knowledge_base)
    bins = np.zeros((len(sections), height * width), dtype=np.float64)
    key = np.full(height * width, NO_SECTION, dtype=np.int16)
    key_d2 = np.full(height * width, np.inf)
    if not objs:
        return Votes(sections, bins.reshape(len(sections), height, width),
                     key.reshape(shape), key_d2.reshape(shape))
    weights = np.zeros((len(sections), len(objs)))
    for column, obj in enumerate(objs):
        for section, weight in knowledge_base.objects[obj.name].sections.items():
            weights[section_index[section], column] = weight
    cells = [(int(o.cell[0]), int(o.cell[1])) for o in objs]

    # Far field: every object votes w / (N d²) on every cell: per section, the weights
    # placed on their cells convolved with the 1 / d² kernel (by FFT: one pass per section,
    # whatever the number of objects).
    density = np.zeros((len(sections), height, width))
    for column, (ox, oy) in enumerate(cells):
        density[:, oy, ox] += weights[:, column]
    bins += far_field(density).reshape(len(sections), -1) / discount

    # Near field: where the object sees the cell, top the vote up from w / (N d²) to w / d².
    lines = sight_lines(sight_radius(sight_range, shape))
    seen = visibility(walls, cells, lines)
    for column, (obj, (ox, oy)) in enumerate(zip(objs, cells)):
        tx, ty = ox + lines.dx, oy + lines.dy
        keep = seen[column] & (tx >= 0) & (tx < width) & (ty >= 0) & (ty < height)
        flat = ty[keep] * width + tx[keep]
        inverse = lines.inv_d2[keep]
        if discount != 1.0:
            for row in np.nonzero(weights[:, column])[0]:
                bins[row, flat] += weights[row, column] * (1.0 - 1.0 / discount) * inverse
        info = knowledge_base.objects[obj.name]
        if info.key:
            section = section_index[info.key_section]
            d2 = lines.d2[keep]
            current_d2, current = key_d2[flat], key[flat]
            better = (d2 < current_d2) | ((d2 == current_d2) & (section < current))
            key_d2[flat[better]] = d2[better]
            key[flat[better]] = section
    return Votes(sections, bins.reshape(len(sections), height, width), key.reshape(shape),
                 key_d2.reshape(shape))


def segment_voting(occupancy: np.ndarray, objects: Iterable, knowledge_base: KnowledgeBase, *,
                   discount: float = DEFAULT_DISCOUNT,
                   sight_range: Optional[float] = DEFAULT_SIGHT_RANGE) -> Segmentation:
    """
    Label every known free cell by histogram voting (the paper's method).

    :returns: a Segmentation whose names are the knowledge-base sections that label at least
        one cell, in knowledge-base order; method ``voting``.
    """
    occupancy = check_occupancy(occupancy)
    votes = histograms(occupancy, objects, knowledge_base, discount=discount,
                       sight_range=sight_range)
    return compact(votes.labels(free_mask(occupancy)), votes.sections, 'voting')
