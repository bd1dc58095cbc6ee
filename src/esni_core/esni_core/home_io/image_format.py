"""
Plain floor-plan images: a picture of a home, cut into cells of a known size.

How the paper made its homes, and the quickest way to a new one: any image where white is
walkable. The picture's scale (pixels per metre) is given, or measured from its doors of a
given width, or guessed from doors of a common width; the grid keeps the picture's aspect
ratio. The spawn rule lives here; a map_server map without ``esni.spawn`` uses it too.
"""

from dataclasses import dataclass
import logging
import math
import pathlib
from typing import Optional

from esni_core import image_io
from esni_core.grid import bfs_distances, Cell
from esni_core.home import Home, NO_SECTION
from esni_core.home_io.errors import Errors, HomeFormatError
from esni_core.home_io.fields import DEFAULT_RESOLUTION
from esni_core.home_io.reading import PathLike, read_image, shipped_knowledge_base, source_name
from esni_core.knowledge import KnowledgeBase
from esni_core.placement import sample_objects
import numpy as np

IMAGE_SUFFIXES = ('.png', '.pgm', '.pnm', '.ppm', '.bmp', '.gif', '.jpg', '.jpeg', '.tif',
                  '.tiff', '.webp')
FLOOR_PLAN_THRESHOLD = 200    # a pixel is white when every colour channel is >= this
DEFAULT_DOOR_WIDTH = 0.8      # [m]: a common interior door, the guess when no scale is given
FALLBACK_CELLS = 40           # [cells]: the longer side when there is no door to measure
MEASURED_PIXELS = 250_000     # openings are measured on a copy of at most this many pixels
_LOG = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlanScale:
    """
    How large a floor-plan picture is, and the cell size wanted.

    Give ``pixels_per_metre`` if the plan's scale is known, else ``door_width``: the
    picture's scale is then measured from its doors (see ``opening_widths``). With neither,
    doors are taken to be ``DEFAULT_DOOR_WIDTH`` wide.
    """

    resolution: float = DEFAULT_RESOLUTION    # [m/cell] of the grid
    pixels_per_metre: Optional[float] = None  # [px/m] of the picture
    door_width: Optional[float] = None        # [m]: the width of the plan's doors

    def __post_init__(self):
        for name in ('resolution', 'pixels_per_metre', 'door_width'):
            value = getattr(self, name)
            if value is None and name != 'resolution':
                continue
            if (isinstance(value, bool) or not isinstance(value, (int, float))
                    or not math.isfinite(value) or value <= 0):
                raise ValueError(f'{name} {value!r} must be a number > 0')
        if self.pixels_per_metre is not None and self.door_width is not None:
            raise ValueError(f'give pixels_per_metre ({self.pixels_per_metre:g}) or door_width '
                             f'({self.door_width:g} m), not both: the door width is only for '
                             f'measuring an unknown scale')


def load_floor_plan(image_path: PathLike, knowledge_base: Optional[KnowledgeBase] = None,
                    seed: int = 0, *, scale: PlanScale = PlanScale(),
                    threshold: int = FLOOR_PLAN_THRESHOLD, name: Optional[str] = None) -> Home:
    """
    Load a plain floor-plan image as a home of ``scale.resolution`` metres per cell.

    A pixel is white when all its colour channels are >= ``threshold`` (and it is not
    transparent). The white margin is cut off (the grid starts at the drawing's bounding
    box) and the rest cut into square cells of ``pixels_per_metre * resolution`` pixels, so
    the grid keeps the picture's aspect ratio. A cell is a wall when at least half its
    pixels are not white, or when a line of them crosses it from side to side and neither
    cell beside it across that line is a wall already: a wall thinner than a cell is kept
    (one cell thick) and logged as a warning. The grid border is made wall; the robot spawns
    in the largest closed free region (one not touching the image border, if there is one),
    on its cell nearest the bottom-right corner; free cells it cannot reach become walls.
    There are no ground-truth sections; objects are sampled with ``seed`` (see
    ``placement``). ``metadata`` says the scale used and how it was found.

    :raises HomeFormatError: naming the file and what is wrong.
    :raises ValueError: for a bad threshold.
    """
    knowledge_base = knowledge_base or shipped_knowledge_base()
    path = pathlib.Path(image_path)
    source = source_name(path)
    if not isinstance(threshold, int) or not 0 <= threshold <= 255:
        raise ValueError(f'{source}: threshold {threshold!r} must be an integer 0..255')
    pixels, maxval = read_image(path, Errors(source, {}), None, rgba=True)
    white = _drawing(image_io.white_mask(pixels, threshold, maxval))
    pixels_per_metre, how = _pixels_per_metre(white, scale, source)
    per_cell = pixels_per_metre * scale.resolution
    if per_cell < 1:
        raise HomeFormatError(source, f'a cell of {scale.resolution:g} m is {per_cell:.2f} px '
                              f'at {pixels_per_metre:.3g} px/m ({how}): the grid would be '
                              f'finer than the picture; use a resolution of at least '
                              f'{1 / pixels_per_metre:.3g} m per cell')
    walls, thin = _sample(white, per_cell)
    if thin:
        _LOG.warning('%s: %s', source, _thin_wall_warning(thin, per_cell, pixels_per_metre,
                                                          scale.resolution))
    free = np.flipud(~walls)
    spawn = floor_plan_spawn(free)
    if spawn is None:
        raise HomeFormatError(source, f'no walkable area: no cell of {per_cell:.3g} px is '
                              f'mostly white (every channel >= {threshold}) away from the '
                              f'border')
    free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = False
    reachable = bfs_distances(free, spawn) >= 0
    home = Home(name=name or path.stem, walls=~reachable,
                sections=np.full(free.shape, NO_SECTION, dtype=np.int16),
                section_names=knowledge_base.section_names, objects=[], spawn=spawn,
                resolution=scale.resolution, origin=(0.0, 0.0),
                metadata={'source': source, 'format': 'floor_plan',
                          'image_size': tuple(pixels.shape[1::-1]),
                          'pixels_per_metre': pixels_per_metre, 'scale': how,
                          'thin_wall_cells': len(thin),
                          'unreachable_cells_walled': int((free & ~reachable).sum()),
                          'objects': 'sampled', 'object_seed': seed})
    home.objects = sample_objects(home, knowledge_base, seed)
    return home


def _drawing(white: np.ndarray) -> np.ndarray:
    """Return ``white`` cut to the bounding box of its other pixels (all if none)."""
    ys, xs = np.nonzero(~white)
    if not ys.size:
        return white
    return white[ys.min():ys.max() + 1, xs.min():xs.max() + 1]


def _pixels_per_metre(white: np.ndarray, scale: PlanScale, source: str) -> tuple[float, str]:
    """Return the picture's scale [px/m] and how it was found, for metadata and messages."""
    if scale.pixels_per_metre is not None:
        return float(scale.pixels_per_metre), 'given'
    widths = opening_widths(white)
    door = scale.door_width if scale.door_width is not None else DEFAULT_DOOR_WIDTH
    if widths:
        median = float(np.median(widths))
        how = (f'doors {door:g} m wide' if scale.door_width is not None else
               f'doors assumed {door:g} m wide') + f': median of {len(widths)} openings ' \
            f'{median:.1f} px'
        return median / door, how
    if scale.door_width is not None:
        raise HomeFormatError(source, f'no door to measure: no narrowing splits the plan into '
                              f'rooms, so door_width ({door:g} m) cannot give its scale; give '
                              f'pixels_per_metre')
    longer = max(white.shape)
    _LOG.warning('%s: no scale given and no door to measure it by: the longer side (%d px) '
                 'is made %d cells; give pixels_per_metre or door_width', source, longer,
                 FALLBACK_CELLS)
    return longer / (FALLBACK_CELLS * scale.resolution), f'guessed: longer side ' \
        f'{FALLBACK_CELLS} cells'


def opening_widths(white: np.ndarray) -> list[float]:
    """
    Return the widths [px] of the openings between the rooms of a floor-plan picture.

    The rooms are ``room_geometry.room_regions`` of the white pixels inside the plan (not
    connected to the picture's border; all of them if none is), rooms under 1 % of that
    area merged away. An opening is where two rooms meet; its width is twice the largest
    distance to a wall along that border (the watershed puts the border across a door, at
    its narrowest). Pictures over ``MEASURED_PIXELS`` are measured on a copy of f x f
    blocks, a block white only if all its pixels are, so that thin walls stay.
    """
    # Imported here, as in placement: scipy is slow to import and only this needs it.
    from esni_core.room_geometry import distance_to_walls, room_regions
    from scipy import ndimage
    factor = max(1, math.ceil(math.sqrt(white.size / MEASURED_PIXELS)))
    if factor > 1:
        white = _blocks_all_white(white, factor)
    labels, _ = ndimage.label(white)
    outside = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
    inside = white & ~np.isin(labels, outside)
    if not inside.any():
        inside = white
    edt = distance_to_walls(inside)
    regions = room_regions(inside, min_room_size=max(1, int(inside.sum()) // 100))
    widest: dict[tuple[int, int], float] = {}
    for axis in (0, 1):
        here, there = _pairs(regions, axis)
        near, far = _pairs(edt, axis)
        hit = (here > 0) & (there > 0) & (here != there)
        depth = np.minimum(near[hit], far[hit])
        for a, b, d in zip(np.minimum(here, there)[hit], np.maximum(here, there)[hit], depth):
            widest[(int(a), int(b))] = max(widest.get((int(a), int(b)), 0.0), float(d))
    # 2d - 0.5: a gap of w pixels has distances up to w/2 (w even) or (w + 1)/2 (w odd);
    # a block of the copy is white only inside the opening, which loses f - 1 px on average.
    return sorted(factor * (2 * d - 0.5) + factor - 1 for d in widest.values())


def _pairs(array: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the array without its last and without its first row (axis 0) or column."""
    if axis == 0:
        return array[:-1, :], array[1:, :]
    return array[:, :-1], array[:, 1:]


def _blocks_all_white(white: np.ndarray, factor: int) -> np.ndarray:
    """Return one pixel per ``factor`` x ``factor`` block: white if all of the block is."""
    height, width = (-(-n // factor) * factor for n in white.shape)
    padded = np.ones((height, width), dtype=bool)
    padded[:white.shape[0], :white.shape[1]] = white
    return padded.reshape(height // factor, factor, width // factor, factor).all(axis=(1, 3))


def _sample(white: np.ndarray, per_cell: float) -> tuple[np.ndarray, list[int]]:
    """
    Return walls (bool, image orientation) of cells ``per_cell`` px wide, and thin walls.

    The last row and column of cells are completed with white. The second value has, per
    cell made wall because a thin wall crosses it, the number of pixel lines of that wall.
    """
    rows, cols = _edges(white.shape[0], per_cell), _edges(white.shape[1], per_cell)
    dark = np.zeros((rows[-1], cols[-1]), dtype=np.int32)
    dark[:white.shape[0], :white.shape[1]] = ~white
    heights, widths = np.diff(rows), np.diff(cols)
    in_row = np.add.reduceat(dark, cols[:-1], axis=1)   # per pixel row and cell column
    in_column = np.add.reduceat(dark, rows[:-1], axis=0)
    count = np.add.reduceat(in_row, rows[:-1], axis=0)
    walls = 2 * count >= heights[:, None] * widths[None, :]
    # Pixel lines fully dark across a cell: a horizontal wall (rows) or a vertical one.
    across_rows = np.add.reduceat((in_row == widths[None, :]).astype(np.int32), rows[:-1],
                                  axis=0)
    across_columns = np.add.reduceat((in_column == heights[:, None]).astype(np.int32),
                                     cols[:-1], axis=1)
    padded = np.pad(walls, 1)
    kept_above_below = padded[:-2, 1:-1] | padded[2:, 1:-1]
    kept_left_right = padded[1:-1, :-2] | padded[1:-1, 2:]
    rows_thin = (across_rows > 0) & ~walls & ~kept_above_below
    columns_thin = (across_columns > 0) & ~walls & ~kept_left_right
    thin = rows_thin | columns_thin
    lines = np.where(rows_thin & columns_thin, np.minimum(across_rows, across_columns),
                     np.where(rows_thin, across_rows, across_columns))
    return walls | thin, lines[thin].tolist()


def _edges(pixels: int, per_cell: float) -> np.ndarray:
    """Return the pixel edges of the cells along a side of ``pixels`` (per_cell >= 1)."""
    cells = max(1, math.ceil(pixels / per_cell - 1e-6))
    return np.round(np.arange(cells + 1) * per_cell).astype(np.int64)


def _thin_wall_warning(lines: list[int], per_cell: float, pixels_per_metre: float,
                       resolution: float) -> str:
    thickness = float(np.median(lines))
    return (f'walls of about {thickness:g} px ({thickness / pixels_per_metre:.2f} m) are '
            f'thinner than a cell ({per_cell:.3g} px = {resolution:g} m): {len(lines)} cells '
            f'they cross were made wall so that rooms stay closed, one cell thick; rooms '
            f'beside them may lose up to a cell; a smaller resolution follows them closer')


def floor_plan_spawn(free: np.ndarray) -> Optional[Cell]:
    """
    Pick the spawn cell of ``free`` (bool ``[y, x]``, row 0 at the bottom); None if none.

    Cells on the grid border are left out. Of the 4-connected regions of the others, the
    largest closed one (no free border cell beside it: not open to the outside) is taken, or
    the largest open one when none is closed (equal sizes: the region found last scanning
    rows from y = 0). The spawn is its cell nearest the bottom-right corner cell
    ``(width - 1, 0)`` by squared distance (ties: lowest y, then lowest x).
    """
    height, width = free.shape
    interior = free.copy()
    interior[0, :] = interior[-1, :] = interior[:, 0] = interior[:, -1] = False
    labels = np.full(free.shape, -1, dtype=np.int32)
    regions = []  # (closed, size, label)
    for y, x in zip(*np.nonzero(interior)):
        if labels[y, x] >= 0:
            continue
        distances = bfs_distances(interior & (labels < 0), (int(x), int(y)))
        member = distances >= 0
        labels[member] = len(regions)
        touches = _touches_border(member, free)
        regions.append((not touches, int(member.sum()), len(regions)))
    if not regions:
        return None
    _, _, best = max(regions)
    ys, xs = np.nonzero(labels == best)
    distance = (xs - (width - 1)) ** 2 + ys ** 2
    i = int(np.argmin(distance))
    return (int(xs[i]), int(ys[i]))


def _touches_border(member: np.ndarray, free: np.ndarray) -> bool:
    """Return whether the region reaches a free cell of the image border (open to outside)."""
    border = np.zeros(free.shape, dtype=bool)
    border[0, :] = border[-1, :] = border[:, 0] = border[:, -1] = True
    near = np.zeros(free.shape, dtype=bool)
    near[1:, :] |= member[:-1, :]
    near[:-1, :] |= member[1:, :]
    near[:, 1:] |= member[:, :-1]
    near[:, :-1] |= member[:, 1:]
    return bool((near & border & free).any())
