"""
Home files: load, save and describe homes in ESNI's formats.

Three formats are read (see the package README for the full description):

- **ASCII YAML**: ``name``, ``resolution``, ``origin``, ``legend``, a ``layout`` block of
  ``#`` (wall), ``.`` (free, no ground-truth section) and section letters, ``spawn`` and
  ``objects`` (a list of ``{name, cell}`` or the word ``sampled``).
- **map_server pair**: a map_server YAML (``image``, ``resolution``, ``origin``, ``negate``,
  ``occupied_thresh``, ``free_thresh``) with ESNI extras under ``esni:``, plus the image.
- **floor-plan image** (PNG, PGM, …): white = walkable, scaled to a grid by area sampling.

Every loading error is a ``HomeFormatError`` (a ``ValueError``) whose message names the
file, the line/column, key or pixel, the bad value and what is accepted.
"""

import difflib
import functools
import math
import pathlib
from typing import Optional, Union

from esni_core import image_io
from esni_core.grid import bfs_distances, Cell, in_bounds
from esni_core.home import Home, NO_SECTION, PlacedObject
from esni_core.homes import builtin_home_path, BUILTIN_HOMES
from esni_core.knowledge import KnowledgeBase, load_knowledge_base
import numpy as np
import yaml

PathLike = Union[str, pathlib.Path]
_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)  # libyaml when available: ~10x faster

WALL = '#'
FREE = '.'
OBJECT_MODES = ('home', 'sampled', 'none')
IMAGE_SUFFIXES = ('.png', '.pgm', '.pnm', '.ppm', '.bmp', '.gif', '.jpg', '.jpeg', '.tif',
                  '.tiff', '.webp')
ASCII_KEYS = ('name', 'description', 'resolution', 'origin', 'legend', 'layout', 'spawn',
              'objects', 'object_seed', 'object_count')
MAP_SERVER_KEYS = ('image', 'mode', 'resolution', 'origin', 'negate', 'occupied_thresh',
                   'free_thresh', 'esni')
ESNI_KEYS = ('name', 'description', 'spawn', 'objects', 'object_seed', 'object_count',
             'sections_image', 'legend')
MAP_MODES = ('trinary', 'scale', 'raw')
DEFAULT_RESOLUTION = 0.25     # [m/cell]
DEFAULT_OCCUPIED_THRESH = 0.65
DEFAULT_FREE_THRESH = 0.25
FLOOR_PLAN_THRESHOLD = 200    # a pixel is white when every colour channel is >= this
FREE_PIXEL = 254              # map_saver's values: free 254, occupied 0
WALL_PIXEL = 0

# Markers of describe_home.
SPAWN_MARK = 'R'
KEY_MARK = '!'
FURNITURE_MARK = '+'
MOVABLE_MARK = '*'


class HomeFormatError(ValueError):
    """A home file that cannot be loaded: the message names file, place, value and fix."""

    def __init__(self, source: str, message: str):
        super().__init__(f'{source}: {message}')
        self.source = source
        self.detail = message


# --------------------------------------------------------------------------------------------
# Entry points


def load_home(name_or_path: PathLike, knowledge_base: Optional[KnowledgeBase] = None,
              seed: int = 0, objects: str = 'home', *,
              size: tuple[int, int] = (40, 40)) -> Home:
    """
    Load a built-in home by name, or a home file of any supported format.

    The format is chosen by content: a YAML file with ``layout`` is an ASCII home, one with
    ``image`` a map_server pair; an image file is a floor plan scaled to ``size``.

    :param name_or_path: a built-in name (``paper``, ``flat``, ``house``) or a file path.
    :param knowledge_base: the knowledge base objects are checked against (the shipped one
        if None).
    :param seed: seed for sampled objects.
    :param objects: ``home`` (the file's objects; sampled if the file says ``sampled``),
        ``sampled`` (replace them by ``placement.sample_objects(home, kb, seed)``) or
        ``none`` (no objects).
    :param size: ``(width, height)`` [cells] of the grid a floor-plan image is scaled to.
    :raises HomeFormatError: naming the file, the place and the bad value.
    """
    knowledge_base = knowledge_base or _shipped_knowledge_base()
    if objects not in OBJECT_MODES:
        raise ValueError(f'objects={objects!r}: expected one of {", ".join(OBJECT_MODES)}')
    path = _resolve(name_or_path)
    if path.suffix.lower() in IMAGE_SUFFIXES:
        home = load_floor_plan(path, size, knowledge_base, seed)
        if objects == 'none':
            home.objects = []
        return home
    text = _read_text(path)
    data = _parse_yaml(text, _source(path))
    if isinstance(data, dict) and 'image' in data and 'layout' not in data:
        return load_map_server_home(path, knowledge_base, seed, objects)
    if isinstance(data, dict) and 'layout' not in data:
        raise HomeFormatError(_source(path), 'not a home file: expected an ASCII home (a '
                              '`layout` key) or a map_server YAML (an `image` key)')
    return parse_ascii_home(text, knowledge_base, seed, objects, source=_source(path),
                            default_name=path.stem)


# Loaded homes by (file, modification time, size, knowledge base, objects mode, seed or None):
# parsing a 40x40 home costs ~0.1 s, and an experiment resets the same home for every trial.
# Callers never modify a loaded Home, so one can serve many.
_HOME_CACHE: dict[tuple, Home] = {}
_HOME_CACHE_SIZE = 32


def load_home_cached(source: str, knowledge_base: KnowledgeBase, seed: int,
                     objects: str) -> Home:
    """
    Return ``load_home(source, knowledge_base, seed, objects)``, memoised.

    A file is read again when its modification time or size changes. The seed is part of
    the key only when the objects are sampled. The Home returned is shared: do not modify it.

    :raises ValueError: as ``load_home`` does.
    """
    path = builtin_home_path(source) if source in BUILTIN_HOMES else pathlib.Path(source)
    try:
        stat = path.stat()
        file_key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    except OSError:
        return load_home(source, knowledge_base, seed=seed, objects=objects)  # it explains
    key = (file_key, knowledge_base, objects)
    home = _HOME_CACHE.get(key + (None,)) or _HOME_CACHE.get(key + (seed,))
    if home is None:
        home = load_home(source, knowledge_base, seed=seed, objects=objects)
        seeded = objects == 'sampled' or home.metadata.get('objects') == 'sampled'
        while len(_HOME_CACHE) >= _HOME_CACHE_SIZE:
            _HOME_CACHE.pop(next(iter(_HOME_CACHE)))
        _HOME_CACHE[key + (seed if seeded else None,)] = home
    return home


def save_home(home: Home, path: PathLike, format: str = 'ascii',  # noqa: A002
              knowledge_base: Optional[KnowledgeBase] = None) -> list[pathlib.Path]:
    """
    Write ``home`` to ``path`` as an ASCII YAML home or a map_server pair.

    ``format='map_server'`` writes ``path`` (YAML), ``<stem>.pgm`` and, if the home has
    ground-truth sections, ``<stem>_sections.pgm`` beside it. Loading the result gives back
    an equal home (walls, sections, objects, spawn, resolution, origin, name).

    :param knowledge_base: gives the section letters when the home has no ``legend`` in its
        metadata (the shipped knowledge base if None).
    :returns: the files written.
    :raises ValueError: for an unknown format or a section without a letter.
    """
    path = pathlib.Path(path)
    if format == 'ascii':
        path.write_text(ascii_home_text(home, knowledge_base))
        return [path]
    if format == 'map_server':
        return _save_map_server(home, path)
    raise ValueError(f'unknown home format {format!r} (accepted: ascii, map_server)')


# --------------------------------------------------------------------------------------------
# ASCII YAML homes


def parse_ascii_home(text: str, knowledge_base: Optional[KnowledgeBase] = None,
                     seed: int = 0, objects: str = 'home', *, source: str = '<string>',
                     default_name: str = 'home') -> Home:
    """
    Build a Home from the text of an ASCII YAML home file.

    :param source: the file name used in error messages.
    :raises HomeFormatError: naming ``source``, the line/column or key and the bad value.
    """
    knowledge_base = knowledge_base or _shipped_knowledge_base()
    data = _parse_yaml(text, source)
    lines = _key_lines(text)
    err = _Errors(source, lines)
    if not isinstance(data, dict):
        err.fail(None, 'expected a mapping with keys ' + ', '.join(ASCII_KEYS))
    _check_keys(err, data, ASCII_KEYS, '')
    for key in ('layout', 'spawn'):
        if key not in data:
            err.fail(None, f'missing key `{key}`')
    name = _name(err, data, default_name)
    resolution = _resolution(err, data.get('resolution', DEFAULT_RESOLUTION), 'resolution')
    origin = _origin(err, data.get('origin', [0.0, 0.0]), 'origin')
    legend = _legend(err, data.get('legend'), knowledge_base, 'legend')
    walls, sections = _parse_layout(err, data['layout'], legend, knowledge_base,
                                    lines.get(('layout', 'block')))
    home = Home(name=name, walls=walls, sections=sections,
                section_names=knowledge_base.section_names, objects=[],
                spawn=(0, 0), resolution=resolution, origin=origin,
                metadata={'source': source, 'format': 'ascii', 'legend': legend})
    if 'description' in data:
        home.metadata['description'] = str(data['description'])
    home.spawn = _spawn(err, data['spawn'], walls, 'spawn')
    _fill_objects(err, home, data, knowledge_base, seed, objects)
    return home


def ascii_home_text(home: Home, knowledge_base: Optional[KnowledgeBase] = None) -> str:
    """
    Return the ASCII YAML text of ``home`` (what ``save_home`` writes).

    :raises ValueError: if a ground-truth section has no letter.
    """
    letters = _section_letters(home, knowledge_base)
    out = [f'name: {_scalar(home.name)}']
    if home.metadata.get('description'):
        out.append(f'description: {_scalar(home.metadata["description"])}')
    out.append(f'resolution: {_scalar(float(home.resolution))}')
    out.append(f'origin: [{_scalar(float(home.origin[0]))}, {_scalar(float(home.origin[1]))}]')
    legend = {letter: section for section, letter in letters.items()}
    if legend != _default_legend(knowledge_base):
        out.append('legend: {' + ', '.join(f'{_scalar(letter)}: {section}'
                                           for letter, section in legend.items()) + '}')
    out.append(f'spawn: [{home.spawn[0]}, {home.spawn[1]}]')
    out.append('layout: |')
    out.extend('  ' + line for line in layout_lines(home, letters))
    if home.objects:
        out.append('objects:')
        out.extend(f'  - {{name: {obj.name}, cell: [{obj.cell[0]}, {obj.cell[1]}]}}'
                   for obj in home.objects)
    else:
        out.append('objects: []')
    return '\n'.join(out) + '\n'


def layout_lines(home: Home, letters: Optional[dict[str, str]] = None) -> list[str]:
    """
    Return the layout rows of ``home``, top row (y = H-1) first.

    :param letters: section name -> letter (the knowledge base letters if None).
    """
    letters = letters if letters is not None else _section_letters(home, None)
    lookup = [letters.get(name, FREE) for name in home.section_names]
    rows = []
    for y in range(home.height - 1, -1, -1):
        row = []
        for x in range(home.width):
            if home.walls[y, x]:
                row.append(WALL)
            else:
                index = int(home.sections[y, x])
                row.append(FREE if index == NO_SECTION else lookup[index])
        rows.append(''.join(row))
    return rows


def _parse_layout(err, value, legend, knowledge_base, block_line):
    if not isinstance(value, str):
        err.fail('layout', f'expected a block string of rows (`layout: |`), got '
                 f'{_short(value)}')
    rows = [line.rstrip() for line in value.split('\n')]
    first = 0
    while first < len(rows) and not rows[first]:
        first += 1
    rows = rows[first:]
    while rows and not rows[-1]:
        rows.pop()
    if not rows:
        err.fail('layout', 'the layout is empty')
    accepted = ' '.join([WALL, FREE, *legend])
    width = len(rows[0])
    height = len(rows)
    walls = np.zeros((height, width), dtype=bool)
    sections = np.full((height, width), NO_SECTION, dtype=np.int16)
    index_of = {name: i for i, name in enumerate(knowledge_base.section_names)}

    def where(number):
        file_line = f' (file line {block_line + first + number})' if block_line else ''
        return f'layout line {number}{file_line}'

    for number, row in enumerate(rows, start=1):
        if len(row) != width:
            err.fail(None, f'{where(number)}: row is {len(row)} characters wide, line 1 is '
                     f'{width}: rows must all have the same width')
        y = height - number
        for column, char in enumerate(row, start=1):
            if char == WALL:
                walls[y, column - 1] = True
            elif char == FREE:
                continue
            elif char in legend:
                sections[y, column - 1] = index_of[legend[char]]
            else:
                err.fail(None, f'{where(number)}, column {column}: unknown letter {char!r} '
                         f'(accepted: {accepted})')
    return walls, sections


def _legend(err, value, knowledge_base, key):
    if value is None:
        return _default_legend(knowledge_base)
    if not isinstance(value, dict) or not value:
        err.fail(key, f'expected a mapping letter -> section, got {_short(value)}')
    legend = {}
    for letter, section in value.items():
        letter = str(letter)
        if len(letter) != 1 or letter in (WALL, FREE) or letter.isspace():
            err.fail(key, f'{letter!r}: a legend key is one character other than '
                     f'{WALL!r}, {FREE!r} and space')
        if section not in knowledge_base.sections:
            err.fail(key, f'{letter}: unknown section {section!r} (accepted: '
                     f'{", ".join(knowledge_base.section_names)})')
        legend[letter] = section
    return legend


def _default_legend(knowledge_base: Optional[KnowledgeBase]) -> dict[str, str]:
    knowledge_base = knowledge_base or _shipped_knowledge_base()
    return {section.letter: section.name for section in knowledge_base.sections.values()}


def _section_letters(home: Home, knowledge_base) -> dict[str, str]:
    """Return section name -> letter for every section used by ``home``."""
    legend = home.metadata.get('legend') or _default_legend(knowledge_base)
    letters = {section: letter for letter, section in legend.items()}
    used = {home.section_names[i] for i in np.unique(home.sections) if i != NO_SECTION}
    missing = sorted(used - set(letters))
    if missing:
        raise ValueError(f'home {home.name}: no layout letter for section(s) '
                         f'{", ".join(missing)} (add them to the legend)')
    return letters


# --------------------------------------------------------------------------------------------
# map_server pairs


def load_map_server_home(path: PathLike, knowledge_base: Optional[KnowledgeBase] = None,
                         seed: int = 0, objects: str = 'home') -> Home:
    """
    Load a map_server YAML + image pair with optional ESNI extras under ``esni:``.

    map_server semantics: ``p = (255 - value) / 255`` (``value / 255`` if ``negate``); a
    pixel is free if ``p < free_thresh``; occupied (``p > occupied_thresh``) and unknown
    pixels are walls. Image row 0 is the top of the map. Without ``esni.spawn`` the robot
    spawns on the free cell nearest the bottom-right corner; without ``esni.objects`` the
    objects are sampled.

    :raises HomeFormatError: naming the file, the key or pixel and the bad value.
    """
    knowledge_base = knowledge_base or _shipped_knowledge_base()
    path = pathlib.Path(path)
    source = _source(path)
    text = _read_text(path)
    data = _parse_yaml(text, source)
    err = _Errors(source, _key_lines(text))
    if not isinstance(data, dict):
        err.fail(None, 'expected a map_server mapping with keys ' + ', '.join(MAP_SERVER_KEYS))
    _check_keys(err, data, MAP_SERVER_KEYS, '')
    for key in ('image', 'resolution'):
        if key not in data:
            err.fail(None, f'missing key `{key}`')
    resolution = _resolution(err, data['resolution'], 'resolution')
    origin = _origin(err, data.get('origin', [0.0, 0.0, 0.0]), 'origin')
    mode = data.get('mode', 'trinary')
    if mode not in MAP_MODES:
        err.fail('mode', f'unknown mode {_short(mode)} (accepted: {", ".join(MAP_MODES)})')
    negate = data.get('negate', 0)
    if negate not in (0, 1) or isinstance(negate, float):
        err.fail('negate', f'expected 0 or 1, got {_short(negate)}')
    occupied = _fraction(err, data.get('occupied_thresh', DEFAULT_OCCUPIED_THRESH),
                         'occupied_thresh')
    free = _fraction(err, data.get('free_thresh', DEFAULT_FREE_THRESH), 'free_thresh')
    if free > occupied:
        err.fail('free_thresh', f'free_thresh {free:g} is above occupied_thresh {occupied:g}')
    extras = data.get('esni') or {}
    if not isinstance(extras, dict):
        err.fail('esni', f'expected a mapping with keys {", ".join(ESNI_KEYS)}, got '
                 f'{_short(extras)}')
    _check_keys(err, extras, ESNI_KEYS, 'esni.')
    image_path = _sibling(err, path, data['image'], 'image')
    pixels, maxval = _read_image(image_path, err, 'image')
    grey = pixels.mean(axis=2) if pixels.ndim == 3 else pixels.astype(float)
    if mode == 'raw':
        free_mask = grey == 0
    else:
        p = grey / maxval if negate else (maxval - grey) / maxval
        free_mask = p < free
    walls = np.flipud(~free_mask)
    sections = np.full(walls.shape, NO_SECTION, dtype=np.int16)
    legend = None
    if extras.get('sections_image') is not None:
        legend = _value_legend(err, extras.get('legend'), knowledge_base)
        sections_path = _sibling(err, path, extras['sections_image'], 'esni.sections_image')
        sections = _read_sections_image(err, sections_path, walls, legend, knowledge_base)
    elif extras.get('legend') is not None:
        err.fail('esni.legend', 'a legend needs esni.sections_image')
    name = _name(err, extras, path.stem)
    home = Home(name=name, walls=walls, sections=sections,
                section_names=knowledge_base.section_names, objects=[], spawn=(0, 0),
                resolution=resolution, origin=origin,
                metadata={'source': source, 'format': 'map_server',
                          'image': str(image_path)})
    if 'description' in extras:
        home.metadata['description'] = str(extras['description'])
    if legend is not None:
        home.metadata['value_legend'] = legend
    if 'spawn' in extras:
        home.spawn = _spawn(err, extras['spawn'], walls, 'esni.spawn')
    else:
        home.spawn = _default_spawn(err, walls)
    extras.setdefault('objects', 'sampled')
    _fill_objects(err, home, extras, knowledge_base, seed, objects, prefix='esni.')
    return home


def _value_legend(err, value, knowledge_base) -> dict[int, str]:
    if value is None:
        return {i + 1: name for i, name in enumerate(knowledge_base.section_names)}
    if not isinstance(value, dict) or not value:
        err.fail('esni.legend', f'expected a mapping grey/palette value -> section, got '
                 f'{_short(value)}')
    legend = {}
    for key, section in value.items():
        if not isinstance(key, int) or isinstance(key, bool) or not 1 <= key <= 65535:
            err.fail('esni.legend', f'{key!r}: legend keys are pixel values 1..65535 '
                     f'(0 means no section)')
        if section not in knowledge_base.sections:
            err.fail('esni.legend', f'{key}: unknown section {section!r} (accepted: '
                     f'{", ".join(knowledge_base.section_names)})')
        legend[key] = section
    return legend


def _read_sections_image(err, path, walls, legend, knowledge_base):
    pixels, _ = _read_image(path, err, 'esni.sections_image', palette=True)
    if pixels.ndim != 2:
        err.fail('esni.sections_image', f'{path.name} must be a greyscale or palette image '
                 f'(its values index esni.legend)')
    if pixels.shape != walls.shape:
        err.fail('esni.sections_image', f'{path.name} is {pixels.shape[1]}x{pixels.shape[0]}'
                 f' pixels, the map is {walls.shape[1]}x{walls.shape[0]}')
    index_of = {name: i for i, name in enumerate(knowledge_base.section_names)}
    lookup = {0: NO_SECTION, **{value: index_of[name] for value, name in legend.items()}}
    flipped = np.flipud(pixels)
    sections = np.full(walls.shape, NO_SECTION, dtype=np.int16)
    height = walls.shape[0]
    for value in np.unique(flipped[~walls]):
        value = int(value)
        if value not in lookup:
            ys, xs = np.nonzero((flipped == value) & ~walls)
            accepted = ', '.join(['0 (no section)']
                                 + [f'{v} {name}' for v, name in legend.items()])
            raise HomeFormatError(str(path), f'pixel (column {xs[0]}, row {height - 1 - ys[0]})'
                                  f' (cell [{xs[0]}, {ys[0]}]): value {value} is not in '
                                  f'esni.legend (accepted: {accepted})')
        sections[(flipped == value) & ~walls] = lookup[value]
    return sections


def _save_map_server(home: Home, path: pathlib.Path) -> list[pathlib.Path]:
    stem = path.with_suffix('')
    image = stem.with_name(stem.name + '.pgm')
    written = [path, image]
    pixels = np.where(np.flipud(home.walls), WALL_PIXEL, FREE_PIXEL).astype(np.uint8)
    image_io.write_pgm(image, pixels)
    out = [f'image: {image.name}', 'mode: trinary',
           f'resolution: {_scalar(float(home.resolution))}',
           f'origin: [{_scalar(float(home.origin[0]))}, {_scalar(float(home.origin[1]))}, 0.0]',
           'negate: 0', f'occupied_thresh: {DEFAULT_OCCUPIED_THRESH}',
           f'free_thresh: {DEFAULT_FREE_THRESH}', 'esni:', f'  name: {_scalar(home.name)}']
    if home.metadata.get('description'):
        out.append(f'  description: {_scalar(home.metadata["description"])}')
    out.append(f'  spawn: [{home.spawn[0]}, {home.spawn[1]}]')
    used = [i for i in np.unique(home.sections) if i != NO_SECTION]
    if used:
        sections_image = stem.with_name(stem.name + '_sections.pgm')
        written.append(sections_image)
        legend = {int(i) + 1: home.section_names[int(i)] for i in used}
        values = np.where(home.sections == NO_SECTION, 0, home.sections + 1)
        image_io.write_pgm(sections_image, np.flipud(values).astype(np.uint8))
        out.append(f'  sections_image: {sections_image.name}')
        out.append('  legend: {' + ', '.join(f'{v}: {name}' for v, name in legend.items())
                   + '}')
    if home.objects:
        out.append('  objects:')
        out.extend(f'    - {{name: {obj.name}, cell: [{obj.cell[0]}, {obj.cell[1]}]}}'
                   for obj in home.objects)
    else:
        out.append('  objects: []')
    path.write_text('\n'.join(out) + '\n')
    return written


# --------------------------------------------------------------------------------------------
# Floor-plan images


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
    knowledge_base = knowledge_base or _shipped_knowledge_base()
    path = pathlib.Path(image_path)
    source = _source(path)
    err = _Errors(source, {})
    if (not isinstance(size, (tuple, list)) or len(size) != 2
            or not all(isinstance(v, int) and v >= 3 for v in size)):
        raise ValueError(f'{source}: size {size!r} must be (width, height), integers >= 3')
    width, height = size
    if not isinstance(threshold, int) or not 0 <= threshold <= 255:
        raise ValueError(f'{source}: threshold {threshold!r} must be an integer 0..255')
    pixels, maxval = _read_image(path, err, None, rgba=True)
    white = image_io.white_mask(pixels, threshold, maxval)
    free = _area_sample(white, width, height)
    free = np.flipud(free)
    spawn = _floor_plan_spawn(free)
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
    from esni_core.placement import sample_objects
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


def _floor_plan_spawn(free: np.ndarray) -> Optional[Cell]:
    """Pick the spawn: largest region not touching the border (else largest), bottom-right."""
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


def _default_spawn(err, walls: np.ndarray) -> Cell:
    spawn = _floor_plan_spawn(~walls)
    if spawn is None:
        err.fail(None, 'no free cell to spawn on')
    return spawn


# --------------------------------------------------------------------------------------------
# Describing a home


def section_adjacency(home: Home, blocked: Optional[np.ndarray] = None
                      ) -> dict[tuple[str, str], list[tuple[Cell, Cell]]]:
    """
    Return the ground-truth doors: section pair -> the 4-neighbour cell pairs joining them.

    A pair ``(a, b)`` is two free (not ``blocked``, default: not wall) cells that are
    4-neighbours and carry different ground-truth sections; keys are sorted name pairs,
    each cell pair is given in key order.
    """
    free = ~home.walls if blocked is None else ~blocked
    pairs: dict[tuple[str, str], list[tuple[Cell, Cell]]] = {}
    height, width = home.shape
    for y in range(height):
        for x in range(width):
            here = int(home.sections[y, x])
            if not free[y, x] or here == NO_SECTION:
                continue
            for nx, ny in ((x + 1, y), (x, y + 1)):
                if nx >= width or ny >= height or not free[ny, nx]:
                    continue
                there = int(home.sections[ny, nx])
                if there == NO_SECTION or there == here:
                    continue
                a, b = home.section_names[here], home.section_names[there]
                cells = ((x, y), (nx, ny))
                if b < a:
                    a, b, cells = b, a, cells[::-1]
                pairs.setdefault((a, b), []).append(cells)
    return dict(sorted(pairs.items()))


def describe_home(home: Home, knowledge_base: Optional[KnowledgeBase] = None) -> str:
    """
    Return a text picture of ``home``: layout, legend, sections, doors and objects.

    The layout shows walls, section letters (``.`` where there is no ground-truth section),
    the spawn ``R`` and object markers (``!`` key object, ``+`` furniture, ``*`` movable).
    """
    knowledge_base = knowledge_base or _shipped_knowledge_base()
    letters = _section_letters(home, knowledge_base)
    grid = [list(row) for row in layout_lines(home, letters)]
    top = home.height - 1
    for obj in home.objects:
        info = knowledge_base.objects.get(obj.name)
        mark = (MOVABLE_MARK if info is None or info.movable
                else KEY_MARK if info.key else FURNITURE_MARK)
        x, y = obj.cell
        shown = grid[top - y][x] if in_bounds(obj.cell, home.shape) else None
        if shown is not None and shown not in (KEY_MARK, FURNITURE_MARK):
            grid[top - y][x] = mark
    grid[top - home.spawn[1]][home.spawn[0]] = SPAWN_MARK
    label = len(str(top))
    out = [f"Home '{home.name}': {home.width} x {home.height} cells at "
           f'{home.resolution:g} m/cell ({home.width * home.resolution:g} x '
           f'{home.height * home.resolution:g} m), origin ({home.origin[0]:g}, '
           f'{home.origin[1]:g}), spawn {list(home.spawn)}']
    if home.metadata.get('description'):
        out.append(str(home.metadata['description']))
    if home.metadata.get('source'):
        out.append(f'source: {home.metadata["source"]} ({home.metadata.get("format", "")})')
    out.append('')
    pad = ' ' * (label + 1)
    out.append(pad + ''.join(str(x // 10 % 10) if x % 10 == 0 else ' '
                             for x in range(home.width)).rstrip())
    out.append(pad + ''.join(str(x % 10) for x in range(home.width)))
    for i, row in enumerate(grid):
        out.append(f'{top - i:>{label}} ' + ''.join(row))
    out.append('')
    legend = [f'{WALL} wall', f'{FREE} free (no section)']
    legend += [f'{letter} {name}' for name, letter in letters.items()]
    legend += [f'{SPAWN_MARK} spawn', f'{KEY_MARK} key object', f'{FURNITURE_MARK} furniture',
               f'{MOVABLE_MARK} movable object']
    out.append('legend: ' + ', '.join(legend))
    walkable = ~home.walls
    immovable = {name for name, info in knowledge_base.objects.items() if not info.movable}
    blocked = home.blocked(immovable)
    reachable = bfs_distances(~blocked, home.spawn) >= 0
    out.append(f'free cells: {int(walkable.sum())} ({int((walkable & ~blocked).sum())} '
               f'walkable, {int(reachable.sum())} reachable from spawn)')
    out.append('')
    out.append('sections:')
    counts = dict.fromkeys(home.section_names, 0)
    for obj in home.objects:
        section = home.section_at(obj.cell)
        if section:
            counts[section] += 1
    unlabelled = int(((home.sections == NO_SECTION) & walkable).sum())
    for index, name in enumerate(home.section_names):
        cells = int((home.sections == index).sum())
        if cells:
            out.append(f'  {letters.get(name, "?")} {name:<12} {cells:>5} cells '
                       f'{counts[name]:>3} objects')
    if unlabelled:
        out.append(f'  {FREE} {"(none)":<12} {unlabelled:>5} cells')
    doors = section_adjacency(home, blocked)
    if doors:
        out.append('')
        out.append('doors (sections joined by walkable neighbour cells):')
        for (a, b), cells in doors.items():
            shown = ', '.join(f'{list(p)}|{list(q)}' for p, q in cells[:3])
            more = ' …' if len(cells) > 3 else ''
            out.append(f'  {a} - {b}: {len(cells)} cell pair(s) {shown}{more}')
    out.append('')
    out.append(f'objects ({len(home.objects)}):')
    for number, obj in enumerate(home.objects, start=1):
        info = knowledge_base.objects.get(obj.name)
        kind = ('unknown' if info is None else 'movable' if info.movable
                else f'key object of {info.key_section}' if info.key else 'furniture')
        cell = f'[{obj.cell[0]}, {obj.cell[1]}]'
        out.append(f'  {obj.id or number:>3} {obj.name:<16} {cell:<9} '
                   f'{home.section_at(obj.cell) or "-":<12} {kind}')
    return '\n'.join(out)


# --------------------------------------------------------------------------------------------
# Shared parsing helpers


class _Errors:
    """Raise HomeFormatError with the file line of a key when it is known."""

    def __init__(self, source: str, lines: dict):
        self.source = source
        self.lines = lines

    def fail(self, key: Optional[str], message: str, index: Optional[int] = None):
        where = ''
        if key is not None:
            line = self.lines.get((key, index) if index is not None else key)
            item = f'[{index}]' if index is not None else ''
            where = f'{key}{item}' + (f' (line {line})' if line else '') + ': '
        raise HomeFormatError(self.source, where + message)


def _key_lines(text: str) -> dict:
    """Map top-level keys (and ``esni.`` keys, list items) to their 1-based file lines."""
    try:
        root = yaml.compose(text, Loader=_LOADER)
    except yaml.YAMLError:
        return {}
    lines: dict = {}

    def visit(node, prefix):
        if not isinstance(node, yaml.MappingNode):
            return
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                continue
            key = prefix + str(key_node.value)
            lines[key] = key_node.start_mark.line + 1
            if isinstance(value_node, yaml.ScalarNode) and value_node.style == '|':
                lines[(key, 'block')] = value_node.start_mark.line + 1
            if isinstance(value_node, yaml.SequenceNode):
                for i, item in enumerate(value_node.value):
                    lines[(key, i)] = item.start_mark.line + 1
            if key == 'esni':
                visit(value_node, 'esni.')

    visit(root, '')
    return lines


def _check_keys(err, data: dict, accepted, prefix: str) -> None:
    for key in data:
        if key not in accepted:
            close = difflib.get_close_matches(str(key), accepted, n=1)
            hint = f'; did you mean `{close[0]}`?' if close else ''
            err.fail(None, f'unknown key `{prefix}{key}` (accepted: {", ".join(accepted)})'
                     f'{hint}')


def _name(err, data, default: str) -> str:
    name = data.get('name', default)
    if not isinstance(name, str) or not name.strip():
        err.fail('name', f'expected a non-empty string, got {_short(name)}')
    return name


def _resolution(err, value, key) -> float:
    if (not isinstance(value, (int, float)) or isinstance(value, bool) or not value > 0
            or not math.isfinite(value)):
        err.fail(key, f'expected a positive number of metres per cell, got {_short(value)}')
    return float(value)


def _fraction(err, value, key) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not 0 <= value <= 1:
        err.fail(key, f'expected a number in [0, 1], got {_short(value)}')
    return float(value)


def _origin(err, value, key) -> tuple[float, float]:
    if (not isinstance(value, list) or len(value) not in (2, 3)
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       and math.isfinite(v) for v in value)):
        err.fail(key, f'expected [x, y] or [x, y, yaw] in metres, got {_short(value)}')
    if len(value) == 3 and value[2] != 0:
        err.fail(key, f'yaw {value[2]!r} is not supported: homes are axis-aligned (use 0)')
    return (float(value[0]), float(value[1]))


def _cell(err, value, shape, key, index=None, what='cell') -> Cell:
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        err.fail(key, f'{what} must be [x, y] with integer x, y, got {_short(value)}', index)
    cell = (value[0], value[1])
    if not in_bounds(cell, shape):
        err.fail(key, f'{what} {list(cell)} is outside the {shape[1]}x{shape[0]} grid '
                 f'(x must be 0..{shape[1] - 1}, y 0..{shape[0] - 1}; y counts up from the '
                 f'bottom row)', index)
    return cell


def _spawn(err, value, walls, key) -> Cell:
    cell = _cell(err, value, walls.shape, key, what='spawn')
    if walls[cell[1], cell[0]]:
        err.fail(key, f'spawn {list(cell)} is in a wall (spawn on a free cell)')
    return cell


def _fill_objects(err, home: Home, data: dict, knowledge_base: KnowledgeBase, seed: int,
                  objects: str, prefix: str = '') -> None:
    """Read ``objects`` (list or ``sampled``) into ``home.objects``; check spawn vs furniture."""
    key = prefix + 'objects'
    value = data.get('objects', [])
    value = [] if value is None else value
    for extra in ('object_seed', 'object_count'):
        if extra in data:
            number = data[extra]
            if not isinstance(number, int) or isinstance(number, bool) or number < 0:
                err.fail(prefix + extra, f'expected an integer >= 0, got {_short(number)}')
            if value != 'sampled':
                err.fail(prefix + extra, f'`{extra}` applies only with `objects: sampled`')
    if isinstance(value, str):
        if value != 'sampled':
            err.fail(key, f'expected a list of {{name: NAME, cell: [x, y]}} or the word '
                     f'`sampled`, got {_short(value)}')
    elif not isinstance(value, list):
        err.fail(key, f'expected a list of {{name: NAME, cell: [x, y]}} or `sampled`, got '
                 f'{_short(value)}')
    else:
        home.objects = _parse_objects(err, value, home, knowledge_base, key)
    if objects == 'none':
        home.objects = []
    elif objects == 'sampled' or value == 'sampled':
        from esni_core.placement import sample_objects
        object_seed = data.get('object_seed', seed) if objects == 'home' else seed
        home.objects = sample_objects(home, knowledge_base, object_seed,
                                      data.get('object_count'))
        home.metadata['objects'] = 'sampled'
        home.metadata['object_seed'] = object_seed
    immovable = {name for name, info in knowledge_base.objects.items() if not info.movable}
    for obj in home.objects:
        if obj.cell == home.spawn and obj.name in immovable:
            err.fail(prefix + 'spawn', f'spawn {list(home.spawn)} is on furniture '
                     f'{obj.name!r} (spawn on a free cell)')


def _parse_objects(err, items, home, knowledge_base, key) -> list[PlacedObject]:
    placed = []
    furniture_at: dict[Cell, tuple[str, int]] = {}
    movable_at: dict[Cell, tuple[str, int]] = {}
    words = knowledge_base.vocabulary()
    for index, item in enumerate(items):
        if not isinstance(item, dict) or set(item) != {'name', 'cell'}:
            got = sorted(item) if isinstance(item, dict) else _short(item)
            err.fail(key, f'expected {{name: NAME, cell: [x, y]}}, got {got}', index)
        name = item['name']
        if not isinstance(name, str) or name not in knowledge_base.objects:
            err.fail(key, f'unknown object {name!r}{_suggest(name, knowledge_base, words)}',
                     index)
        cell = _cell(err, item['cell'], home.shape, key, index)
        info = knowledge_base.objects[name]
        kind = 'object' if info.movable else 'furniture'
        if home.walls[cell[1], cell[0]]:
            err.fail(key, f'{kind} {name!r} at {list(cell)} is on a wall (objects lie on '
                     f'free cells)', index)
        if info.movable:
            if cell in furniture_at:
                other, other_index = furniture_at[cell]
                err.fail(key, f'movable {name!r} at {list(cell)} lies on furniture {other!r} '
                         f'({key}[{other_index}]); movable objects lie on free cells', index)
            movable_at.setdefault(cell, (name, index))
        else:
            if cell in furniture_at:
                other, other_index = furniture_at[cell]
                err.fail(key, f'two furniture on cell {list(cell)}: {other!r} '
                         f'({key}[{other_index}]) and {name!r}', index)
            if cell in movable_at:
                other, other_index = movable_at[cell]
                err.fail(key, f'furniture {name!r} at {list(cell)} is on the cell of movable '
                         f'{other!r} ({key}[{other_index}]); movable objects lie on free '
                         f'cells', index)
            furniture_at[cell] = (name, index)
        placed.append(PlacedObject(name, cell))
    return placed


def _suggest(name, knowledge_base: KnowledgeBase, words) -> str:
    if isinstance(name, str):
        word = words.get(name.lower())
        if word and word[0] == 'object':
            return f' (did you mean {word[1]}? {name!r} is one of its synonyms)'
        close = difflib.get_close_matches(name, list(knowledge_base.objects), n=3, cutoff=0.6)
        if close:
            return f' (did you mean {" or ".join(close)}?)'
    return ' (not in the knowledge base; see esni_core/data/knowledge_base.yaml)'


@functools.lru_cache(maxsize=1)
def _shipped_knowledge_base() -> KnowledgeBase:
    """Return the shipped knowledge base, parsed once (callers do not modify it)."""
    return load_knowledge_base()


def _resolve(name_or_path: PathLike) -> pathlib.Path:
    if isinstance(name_or_path, str) and name_or_path in BUILTIN_HOMES:
        return builtin_home_path(name_or_path)
    path = pathlib.Path(name_or_path)
    if not path.exists():
        raise HomeFormatError(str(name_or_path), f'no such file, and not a built-in home '
                              f'(built-in homes: {", ".join(BUILTIN_HOMES)})')
    return path


def _source(path: pathlib.Path) -> str:
    try:
        if path.parent.resolve() == builtin_home_path(BUILTIN_HOMES[0]).parent.resolve():
            return path.name
    except OSError:
        pass
    return str(path)


def _read_text(path: pathlib.Path) -> str:
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, 'strerror', None) or str(error)
        raise HomeFormatError(_source(path), f'cannot read: {reason}') from None


def _parse_yaml(text: str, source: str):
    try:
        return yaml.load(text, Loader=_LOADER)  # noqa: S506 (a safe loader)
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f'line {mark.line + 1}, column {mark.column + 1}: ' if mark else ''
        problem = getattr(error, 'problem', None) or str(error)
        raise HomeFormatError(source, f'{where}not valid YAML: {problem}') from None


def _sibling(err, yaml_path: pathlib.Path, value, key) -> pathlib.Path:
    if not isinstance(value, str) or not value:
        err.fail(key, f'expected an image file name, got {_short(value)}')
    path = pathlib.Path(value)
    return path if path.is_absolute() else yaml_path.parent / path


def _read_image(path: pathlib.Path, err, key, rgba=False, palette=False):
    try:
        return image_io.read_image(path, rgba=rgba, palette=palette)
    except FileNotFoundError:
        err.fail(key, f'image {str(path)!r} not found')
    except image_io.ImageFormatError as error:
        raise HomeFormatError(str(path), str(error)) from None


def _scalar(value) -> str:
    text = yaml.safe_dump(value, default_flow_style=True, width=1 << 30).strip()
    if text.endswith('\n...'):
        text = text[:-4]
    elif text.endswith('...'):
        text = text[:-3].strip()
    return text


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + '...'
