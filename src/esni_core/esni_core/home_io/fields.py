"""
The keys both YAML formats share, each checked by one function.

An ASCII home and a map_server YAML's ``esni:`` block both give a name, resolution, origin,
spawn and objects; checking them here means both formats accept the same values and say the
same thing about a wrong one (file line, bad value, "did you mean").
"""

import difflib
import math

from esni_core.grid import Cell, in_bounds
from esni_core.home import Home, PlacedObject
from esni_core.home_io.errors import short
from esni_core.knowledge import KnowledgeBase
from esni_core.placement import sample_objects
import yaml

DEFAULT_RESOLUTION = 0.25     # [m/cell]


def check_keys(err, data: dict, accepted, prefix: str) -> None:
    """Refuse a key not in ``accepted``, suggesting the closest one."""
    for key in data:
        if key not in accepted:
            close = difflib.get_close_matches(str(key), accepted, n=1)
            hint = f'; did you mean `{close[0]}`?' if close else ''
            err.fail(None, f'unknown key `{prefix}{key}` (accepted: {", ".join(accepted)})'
                     f'{hint}')


def check_top_level(err, data, accepted, required, what: str) -> None:
    """
    Refuse a home file whose top level is not a mapping of ``accepted`` keys with ``required``.

    :param what: the format, as the message names it (``a mapping``, ``a map_server mapping``).
    """
    if not isinstance(data, dict):
        err.fail(None, f'expected {what} with keys ' + ', '.join(accepted))
    check_keys(err, data, accepted, '')
    for key in required:
        if key not in data:
            err.fail(None, f'missing key `{key}`')


def parse_name(err, data, default: str) -> str:
    """Return ``data['name']`` (``default`` if absent), a non-empty string."""
    name = data.get('name', default)
    if not isinstance(name, str) or not name.strip():
        err.fail('name', f'expected a non-empty string, got {short(name)}')
    return name


def parse_resolution(err, value, key) -> float:
    """Return ``value`` as a resolution [m/cell]: a positive finite number."""
    if (not isinstance(value, (int, float)) or isinstance(value, bool) or not value > 0
            or not math.isfinite(value)):
        err.fail(key, f'expected a positive number of metres per cell, got {short(value)}')
    return float(value)


def parse_fraction(err, value, key) -> float:
    """Return ``value`` as a threshold in [0, 1]."""
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not 0 <= value <= 1:
        err.fail(key, f'expected a number in [0, 1], got {short(value)}')
    return float(value)


def parse_origin(err, value, key) -> tuple[float, float]:
    """Return ``[x, y]`` or ``[x, y, 0]`` [m] as ``(x, y)``; a non-zero yaw is refused."""
    if (not isinstance(value, list) or len(value) not in (2, 3)
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       and math.isfinite(v) for v in value)):
        err.fail(key, f'expected [x, y] or [x, y, yaw] in metres, got {short(value)}')
    if len(value) == 3 and value[2] != 0:
        err.fail(key, f'yaw {value[2]!r} is not supported: homes are axis-aligned (use 0)')
    return (float(value[0]), float(value[1]))


def _parse_cell(err, value, shape, key, index=None, what='cell') -> Cell:
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        err.fail(key, f'{what} must be [x, y] with integer x, y, got {short(value)}', index)
    cell = (value[0], value[1])
    if not in_bounds(cell, shape):
        err.fail(key, f'{what} {list(cell)} is outside the {shape[1]}x{shape[0]} grid '
                 f'(x must be 0..{shape[1] - 1}, y 0..{shape[0] - 1}; y counts up from the '
                 f'bottom row)', index)
    return cell


def parse_spawn(err, value, walls, key) -> Cell:
    """Return ``value`` as a cell in the grid of ``walls`` and not in a wall."""
    cell = _parse_cell(err, value, walls.shape, key, what='spawn')
    if walls[cell[1], cell[0]]:
        err.fail(key, f'spawn {list(cell)} is in a wall (spawn on a free cell)')
    return cell


def fill_objects(err, home: Home, data: dict, knowledge_base: KnowledgeBase, seed: int,
                 objects: str, prefix: str = '') -> None:
    """Read ``objects`` (list or ``sampled``) into ``home.objects``; check spawn vs furniture."""
    key = prefix + 'objects'
    value = data.get('objects', [])
    value = [] if value is None else value
    for extra in ('object_seed', 'object_count'):
        if extra in data:
            number = data[extra]
            if not isinstance(number, int) or isinstance(number, bool) or number < 0:
                err.fail(prefix + extra, f'expected an integer >= 0, got {short(number)}')
            if value != 'sampled':
                err.fail(prefix + extra, f'`{extra}` applies only with `objects: sampled`')
    if isinstance(value, str):
        if value != 'sampled':
            err.fail(key, f'expected a list of {{name: NAME, cell: [x, y]}} or the word '
                     f'`sampled`, got {short(value)}')
    elif not isinstance(value, list):
        err.fail(key, f'expected a list of {{name: NAME, cell: [x, y]}} or `sampled`, got '
                 f'{short(value)}')
    else:
        home.objects = _parse_objects(err, value, home, knowledge_base, key)
    if objects == 'none':
        home.objects = []
    elif objects == 'sampled' or value == 'sampled':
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
            got = sorted(item) if isinstance(item, dict) else short(item)
            err.fail(key, f'expected {{name: NAME, cell: [x, y]}}, got {got}', index)
        name = item['name']
        if not isinstance(name, str) or name not in knowledge_base.objects:
            err.fail(key, f'unknown object {name!r}{_suggest(name, knowledge_base, words)}',
                     index)
        cell = _parse_cell(err, item['cell'], home.shape, key, index)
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


def yaml_scalar(value) -> str:
    """Return ``value`` as the YAML text of one flow scalar (no document end marker)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=1 << 30).strip()
    if text.endswith('\n...'):
        text = text[:-4]
    elif text.endswith('...'):
        text = text[:-3].strip()
    return text
