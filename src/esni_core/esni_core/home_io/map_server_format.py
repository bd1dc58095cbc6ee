"""
The map_server pair: a map_server YAML and its image, with ESNI extras under ``esni:``.

A map saved by nav2's map_saver loads as a home as it is (spawn and objects then default),
so map_server's own rules are followed: thresholds, ``negate``, ``mode`` and image row 0 at
the top of the map.
"""

import pathlib
from typing import Optional

from esni_core import image_io
from esni_core.grid import Cell
from esni_core.home import Home, NO_SECTION
from esni_core.home_io.errors import Errors, HomeFormatError, short
from esni_core.home_io.fields import (check_keys, check_top_level, fill_objects,
                                      parse_fraction, parse_name, parse_origin,
                                      parse_resolution, parse_spawn, yaml_scalar)
from esni_core.home_io.image_format import floor_plan_spawn
from esni_core.home_io.reading import (key_lines, parse_yaml, PathLike, read_image, read_text,
                                       shipped_knowledge_base, source_name)
from esni_core.knowledge import KnowledgeBase
import numpy as np

MAP_SERVER_KEYS = ('image', 'mode', 'resolution', 'origin', 'negate', 'occupied_thresh',
                   'free_thresh', 'esni')
ESNI_KEYS = ('name', 'description', 'spawn', 'objects', 'object_seed', 'object_count',
             'sections_image', 'legend')
MAP_MODES = ('trinary', 'scale', 'raw')
DEFAULT_OCCUPIED_THRESH = 0.65
DEFAULT_FREE_THRESH = 0.25
FREE_PIXEL = 254              # map_saver's values: free 254, occupied 0
WALL_PIXEL = 0


def load_map_server_home(path: PathLike, knowledge_base: Optional[KnowledgeBase] = None,
                         seed: int = 0, objects: str = 'home') -> Home:
    """
    Load a map_server YAML + image pair with optional ESNI extras under ``esni:``.

    map_server semantics: ``p = (255 - value) / 255`` (``value / 255`` if ``negate``); a
    pixel is free if ``p < free_thresh``; occupied (``p > occupied_thresh``) and unknown
    pixels are walls. Image row 0 is the top of the map. Without ``esni.spawn`` the spawn
    follows the floor-plan rule (``image_format.floor_plan_spawn``): the cell nearest the
    bottom-right corner of the largest free region; without ``esni.objects`` the objects are
    sampled.

    :raises HomeFormatError: naming the file, the key or pixel and the bad value.
    """
    knowledge_base = knowledge_base or shipped_knowledge_base()
    path = pathlib.Path(path)
    source = source_name(path)
    text = read_text(path)
    data = parse_yaml(text, source)
    err = Errors(source, key_lines(text))
    check_top_level(err, data, MAP_SERVER_KEYS, ('image', 'resolution'),
                    'a map_server mapping')
    resolution = parse_resolution(err, data['resolution'], 'resolution')
    origin = parse_origin(err, data.get('origin', [0.0, 0.0, 0.0]), 'origin')
    mode = data.get('mode', 'trinary')
    if mode not in MAP_MODES:
        err.fail('mode', f'unknown mode {short(mode)} (accepted: {", ".join(MAP_MODES)})')
    negate = data.get('negate', 0)
    if negate not in (0, 1) or isinstance(negate, float):
        err.fail('negate', f'expected 0 or 1, got {short(negate)}')
    occupied = parse_fraction(err, data.get('occupied_thresh', DEFAULT_OCCUPIED_THRESH),
                              'occupied_thresh')
    free = parse_fraction(err, data.get('free_thresh', DEFAULT_FREE_THRESH), 'free_thresh')
    if free > occupied:
        err.fail('free_thresh', f'free_thresh {free:g} is above occupied_thresh {occupied:g}')
    extras = data.get('esni') or {}
    if not isinstance(extras, dict):
        err.fail('esni', f'expected a mapping with keys {", ".join(ESNI_KEYS)}, got '
                 f'{short(extras)}')
    check_keys(err, extras, ESNI_KEYS, 'esni.')
    image_path = _sibling(err, path, data['image'], 'image')
    pixels, maxval = read_image(image_path, err, 'image')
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
    name = parse_name(err, extras, path.stem)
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
        home.spawn = parse_spawn(err, extras['spawn'], walls, 'esni.spawn')
    else:
        home.spawn = _default_spawn(err, walls)
    extras.setdefault('objects', 'sampled')
    fill_objects(err, home, extras, knowledge_base, seed, objects, prefix='esni.')
    return home


def _sibling(err, yaml_path: pathlib.Path, value, key) -> pathlib.Path:
    if not isinstance(value, str) or not value:
        err.fail(key, f'expected an image file name, got {short(value)}')
    path = pathlib.Path(value)
    return path if path.is_absolute() else yaml_path.parent / path


def _value_legend(err, value, knowledge_base) -> dict[int, str]:
    if value is None:
        return {i + 1: name for i, name in enumerate(knowledge_base.section_names)}
    if not isinstance(value, dict) or not value:
        err.fail('esni.legend', f'expected a mapping grey/palette value -> section, got '
                 f'{short(value)}')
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
    pixels, _ = read_image(path, err, 'esni.sections_image', palette=True)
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


def save_map_server(home: Home, path: pathlib.Path) -> list[pathlib.Path]:
    """Write ``home`` as a map_server pair (see ``save_home``); return the files written."""
    stem = path.with_suffix('')
    image = stem.with_name(stem.name + '.pgm')
    written = [path, image]
    pixels = np.where(np.flipud(home.walls), WALL_PIXEL, FREE_PIXEL).astype(np.uint8)
    image_io.write_pgm(image, pixels)
    out = [f'image: {image.name}', 'mode: trinary',
           f'resolution: {yaml_scalar(float(home.resolution))}',
           f'origin: [{yaml_scalar(float(home.origin[0]))}, '
           f'{yaml_scalar(float(home.origin[1]))}, 0.0]',
           'negate: 0', f'occupied_thresh: {DEFAULT_OCCUPIED_THRESH}',
           f'free_thresh: {DEFAULT_FREE_THRESH}', 'esni:', f'  name: {yaml_scalar(home.name)}']
    if home.metadata.get('description'):
        out.append(f'  description: {yaml_scalar(home.metadata["description"])}')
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


def _default_spawn(err, walls: np.ndarray) -> Cell:
    spawn = floor_plan_spawn(~walls)
    if spawn is None:
        err.fail(None, 'no free cell to spawn on')
    return spawn
