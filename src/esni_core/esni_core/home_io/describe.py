"""
``describe_home``: a loaded home as text (what ``./esni demo`` prints), and its doors.

Apart from the formats because it reads a Home whatever file it came from; it only borrows
the ASCII layout characters to draw it.
"""

from typing import Optional

from esni_core.grid import bfs_distances, Cell, in_bounds
from esni_core.home import Home, NO_SECTION
from esni_core.home_io.ascii_format import FREE, layout_lines, section_letters, WALL
from esni_core.home_io.reading import shipped_knowledge_base
from esni_core.knowledge import KnowledgeBase
import numpy as np

# Markers of describe_home.
SPAWN_MARK = 'R'
KEY_MARK = '!'
FURNITURE_MARK = '+'
MOVABLE_MARK = '*'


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
    knowledge_base = knowledge_base or shipped_knowledge_base()
    letters = section_letters(home, knowledge_base)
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
