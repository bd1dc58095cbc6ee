"""
The ASCII YAML home: a ``layout`` block of characters, read and written.

The format people write by hand and the built-in homes use. ``ascii_home_text`` writes it
canonically, so loading and saving a built-in home gives back its file byte for byte. The
layout characters are also what ``describe_home`` draws.
"""

from typing import Optional

from esni_core.home import Home, NO_SECTION
from esni_core.home_io.errors import Errors, short
from esni_core.home_io.fields import (check_top_level, DEFAULT_RESOLUTION, fill_objects,
                                      parse_name, parse_origin, parse_resolution, parse_spawn,
                                      yaml_scalar)
from esni_core.home_io.reading import key_lines, parse_yaml, shipped_knowledge_base
from esni_core.knowledge import KnowledgeBase
import numpy as np

WALL = '#'
FREE = '.'
ASCII_KEYS = ('name', 'description', 'resolution', 'origin', 'legend', 'layout', 'spawn',
              'objects', 'object_seed', 'object_count')


def parse_ascii_home(text: str, knowledge_base: Optional[KnowledgeBase] = None,
                     seed: int = 0, objects: str = 'home', *, source: str = '<string>',
                     default_name: str = 'home') -> Home:
    """
    Build a Home from the text of an ASCII YAML home file.

    :param source: the file name used in error messages.
    :raises HomeFormatError: naming ``source``, the line/column or key and the bad value.
    """
    knowledge_base = knowledge_base or shipped_knowledge_base()
    data = parse_yaml(text, source)
    lines = key_lines(text)
    err = Errors(source, lines)
    check_top_level(err, data, ASCII_KEYS, ('layout', 'spawn'), 'a mapping')
    name = parse_name(err, data, default_name)
    resolution = parse_resolution(err, data.get('resolution', DEFAULT_RESOLUTION), 'resolution')
    origin = parse_origin(err, data.get('origin', [0.0, 0.0]), 'origin')
    legend = _legend(err, data.get('legend'), knowledge_base, 'legend')
    walls, sections = _parse_layout(err, data['layout'], legend, knowledge_base,
                                    lines.get(('layout', 'block')))
    home = Home(name=name, walls=walls, sections=sections,
                section_names=knowledge_base.section_names, objects=[],
                spawn=(0, 0), resolution=resolution, origin=origin,
                metadata={'source': source, 'format': 'ascii', 'legend': legend})
    if 'description' in data:
        home.metadata['description'] = str(data['description'])
    home.spawn = parse_spawn(err, data['spawn'], walls, 'spawn')
    fill_objects(err, home, data, knowledge_base, seed, objects)
    return home


def ascii_home_text(home: Home, knowledge_base: Optional[KnowledgeBase] = None) -> str:
    """
    Return the ASCII YAML text of ``home`` (what ``save_home`` writes).

    :raises ValueError: if a ground-truth section has no letter.
    """
    letters = section_letters(home, knowledge_base)
    out = [f'name: {yaml_scalar(home.name)}']
    if home.metadata.get('description'):
        out.append(f'description: {yaml_scalar(home.metadata["description"])}')
    out.append(f'resolution: {yaml_scalar(float(home.resolution))}')
    out.append(f'origin: [{yaml_scalar(float(home.origin[0]))}, '
               f'{yaml_scalar(float(home.origin[1]))}]')
    legend = {letter: section for section, letter in letters.items()}
    if legend != _default_legend(knowledge_base):
        out.append('legend: {' + ', '.join(f'{yaml_scalar(letter)}: {section}'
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
    letters = letters if letters is not None else section_letters(home, None)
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
                 f'{short(value)}')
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
        err.fail(key, f'expected a mapping letter -> section, got {short(value)}')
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
    knowledge_base = knowledge_base or shipped_knowledge_base()
    return {section.letter: section.name for section in knowledge_base.sections.values()}


def section_letters(home: Home, knowledge_base) -> dict[str, str]:
    """Return section name -> letter for every section used by ``home``."""
    legend = home.metadata.get('legend') or _default_legend(knowledge_base)
    letters = {section: letter for letter, section in legend.items()}
    used = {home.section_names[i] for i in np.unique(home.sections) if i != NO_SECTION}
    missing = sorted(used - set(letters))
    if missing:
        raise ValueError(f'home {home.name}: no layout letter for section(s) '
                         f'{", ".join(missing)} (add them to the legend)')
    return letters
