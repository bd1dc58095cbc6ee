"""
Plain floor-plan images: a picture of a home, scaled to a grid by area sampling.

How the paper made its homes, and the quickest way to a new one: any image where white is
walkable. The spawn rule lives here; a map_server map without ``esni.spawn`` uses it too.
"""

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


def load_floor_plan(image_path: PathLike, size: tuple[int, int] = (40, 40),
                    knowledge_base: Optional[KnowledgeBase] = None, seed: int = 0, *,
                    threshold: int = FLOOR_PLAN_THRESHOLD, name: Optional[str] = None,
                    resolution: float = DEFAULT_RESOLUTION) -> Home:
    """
    Load a plain floor-plan image as a home of ``size`` = ``(width, height)`` cells.

    A pixel is white when all its colour channels are >= ``threshold`` (and it is not
    transparent); a cell is free when more than half of the pixels it covers are white
    (area sampling). The grid border is made wall; the robot spawns in the largest closed
    free region (one not touching the image border, if there is one), on its cell nearest
    the bottom-right corner; free cells it cannot reach become walls. There are no
    ground-truth sections; objects are sampled with ``seed`` (see ``placement``).

    :raises HomeFormatError: naming the file and what is wrong.
    """
    knowledge_base = knowledge_base or shipped_knowledge_base()
    path = pathlib.Path(image_path)
    source = source_name(path)
    err = Errors(source, {})
    if (not isinstance(size, (tuple, list)) or len(size) != 2
            or not all(isinstance(v, int) and v >= 3 for v in size)):
        raise ValueError(f'{source}: size {size!r} must be (width, height), integers >= 3')
    width, height = size
    if not isinstance(threshold, int) or not 0 <= threshold <= 255:
        raise ValueError(f'{source}: threshold {threshold!r} must be an integer 0..255')
    pixels, maxval = read_image(path, err, None, rgba=True)
    white = image_io.white_mask(pixels, threshold, maxval)
    free = _area_sample(white, width, height)
    free = np.flipud(free)
    spawn = floor_plan_spawn(free)
    if spawn is None:
        raise HomeFormatError(source, f'no walkable area: no {width}x{height} cell is mostly '
                              f'white (every channel >= {threshold})')
    free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = False
    reachable = bfs_distances(free, spawn) >= 0
    home = Home(name=name or path.stem, walls=~reachable,
                sections=np.full(free.shape, NO_SECTION, dtype=np.int16),
                section_names=knowledge_base.section_names, objects=[], spawn=spawn,
                resolution=resolution, origin=(0.0, 0.0),
                metadata={'source': source, 'format': 'floor_plan',
                          'image_size': tuple(white.shape[::-1]),
                          'unreachable_cells_walled': int((free & ~reachable).sum()),
                          'objects': 'sampled', 'object_seed': seed})
    home.objects = sample_objects(home, knowledge_base, seed)
    return home


def _area_sample(white: np.ndarray, width: int, height: int) -> np.ndarray:
    """Return (height, width) bool, image orientation: cell free if > half its pixels white."""
    pixel_h, pixel_w = white.shape
    integral = np.zeros((pixel_h + 1, pixel_w + 1), dtype=np.int64)
    integral[1:, 1:] = white.astype(np.int64).cumsum(0).cumsum(1)
    cols = [min(pixel_w - 1, (i * pixel_w) // width) for i in range(width + 1)]
    rows = [min(pixel_h - 1, (j * pixel_h) // height) for j in range(height + 1)]
    free = np.zeros((height, width), dtype=bool)
    for j in range(height):
        r0 = rows[j]
        r1 = max(r0 + 1, (j + 1) * pixel_h // height)
        for i in range(width):
            c0 = cols[i]
            c1 = max(c0 + 1, (i + 1) * pixel_w // width)
            count = (integral[r1, c1] - integral[r0, c1] - integral[r1, c0]
                     + integral[r0, c0])
            free[j, i] = 2 * count > (r1 - r0) * (c1 - c0)
    return free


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
