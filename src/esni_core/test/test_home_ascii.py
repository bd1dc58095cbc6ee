"""The ASCII YAML home format: good files, every error message, save/load round trips."""

from esni_core.home import Home, NO_SECTION, PlacedObject
from esni_core.home_io import (ascii_home_text, HomeFormatError, load_home,
                               parse_ascii_home, save_home)
from esni_core.knowledge import load_knowledge_base
from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest

TINY = """\
name: tiny
spawn: [4, 1]
layout: |
  ######
  #KK#L#
  #K..L#
  #WW#L#
  ######
objects:
  - {name: gas_cooker, cell: [1, 3]}
  - {name: apple, cell: [2, 2]}
"""
KB = load_knowledge_base()
ACCEPTED = '(accepted: # . K L B S W Y)'


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


def write(tmp_path, text, name='tiny.yaml'):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_tiny_home_loads_with_y_up(tmp_path, kb):
    home = load_home(write(tmp_path, TINY), kb)
    assert home.name == 'tiny' and home.shape == (5, 6)
    assert home.spawn == (4, 1) and home.resolution == 0.25 and home.origin == (0.0, 0.0)
    # the first text line is the top row (y = 4); row y = 3 is '#KK#L#'
    assert home.section_at((1, 3)) == 'kitchen' and home.section_at((1, 1)) == 'bathroom'
    assert home.section_at((2, 2)) == '' and home.sections[2, 2] == NO_SECTION
    assert home.walls[0].all() and home.walls[:, 0].all() and home.walls[3, 3]
    assert not home.walls[2, 2]
    assert home.objects == [PlacedObject('gas_cooker', (1, 3)), PlacedObject('apple', (2, 2))]
    assert home.section_names == kb.section_names
    assert home.metadata['format'] == 'ascii'


@pytest.mark.parametrize('old, new, message', [
    ('#K..L#', '#K.QL#',
     "layout line 3 (file line 6), column 4: unknown letter 'Q' " + ACCEPTED),
    ('#K..L#', '#K. L#', "layout line 3 (file line 6), column 4: unknown letter ' '"),
    ('#K..L#', '#K..L',
     'layout line 3 (file line 6): row is 5 characters wide, line 1 is 6: rows must all have '
     'the same width'),
    ('#WW#L#\n', '#WW#L#\n\n  ######\n', 'layout line 5 (file line 8): row is 0 characters'),
    ('spawn: [4, 1]', 'spawn: [6, 1]',
     'spawn (line 2): spawn [6, 1] is outside the 6x5 grid (x must be 0..5, y 0..4;'),
    ('spawn: [4, 1]', 'spawn: [4, -1]', 'spawn [4, -1] is outside the 6x5 grid'),
    ('spawn: [4, 1]', 'spawn: [0, 0]',
     'spawn (line 2): spawn [0, 0] is in a wall (spawn on a free cell)'),
    ('spawn: [4, 1]', 'spawn: [1, 3]', "spawn [1, 3] is on furniture 'gas_cooker'"),
    ('spawn: [4, 1]', 'spawn: [4.5, 1]',
     'spawn (line 2): spawn must be [x, y] with integer x, y, got [4.5, 1]'),
    ('spawn: [4, 1]', 'spwan: [4, 1]',
     'unknown key `spwan` (accepted: name, description, resolution, origin, legend, '
     'layout, spawn, objects, object_seed, object_count); did you mean `spawn`?'),
    ('spawn: [4, 1]\n', '', 'missing key `spawn`'),
    ('name: gas_cooker, cell: [1, 3]', 'name: stove, cell: [1, 3]',
     "objects[0] (line 10): unknown object 'stove' (did you mean gas_cooker? "
     "'stove' is one of its synonyms)"),
    ('name: apple', 'name: appel',
     "objects[1] (line 11): unknown object 'appel' (did you mean apple?)"),
    ('name: apple', 'name: spaceship',
     "unknown object 'spaceship' (not in the knowledge base"),
    ('cell: [1, 3]', 'cell: [0, 3]',
     "objects[0] (line 10): furniture 'gas_cooker' at [0, 3] is on a wall"),
    ('cell: [2, 2]', 'cell: [3, 3]', "object 'apple' at [3, 3] is on a wall"),
    ('cell: [2, 2]', 'cell: [2, 9]', 'objects[1] (line 11): cell [2, 9] is outside'),
    ('cell: [2, 2]', 'cell: [2]', 'cell must be [x, y] with integer x, y, got [2]'),
    ('cell: [2, 2]}', 'cell: [2, 2]}\n  - {name: fridge, cell: [1, 3]}',
     "objects[2] (line 12): two furniture on cell [1, 3]: 'gas_cooker' (objects[0]) "
     "and 'fridge'"),
    ('cell: [2, 2]', 'cell: [1, 3]',
     "movable 'apple' at [1, 3] lies on furniture 'gas_cooker' (objects[0])"),
    ('cell: [2, 2]}', 'cell: [2, 2]}\n  - {name: sofa, cell: [2, 2]}',
     "furniture 'sofa' at [2, 2] is on the cell of movable 'apple' (objects[1])"),
    ('{name: apple, cell: [2, 2]}', '{name: apple}',
     "objects[1] (line 11): expected {name: NAME, cell: [x, y]}, got ['name']"),
    ('{name: apple, cell: [2, 2]}', '{name: apple, cell: [2, 2], colour: red}',
     "got ['cell', 'colour', 'name']"),
    ('objects:\n  - {name: gas_cooker, cell: [1, 3]}\n  - {name: apple, cell: [2, 2]}\n',
     'objects: random\n',
     'objects (line 9): expected a list of {name: NAME, cell: [x, y]} or the word `sampled`, '
     "got 'random'"),
    ('objects:\n  - {name: gas_cooker, cell: [1, 3]}\n  - {name: apple, cell: [2, 2]}\n',
     'objects: 5\n', 'expected a list of {name: NAME, cell: [x, y]} or `sampled`'),
    ('name: tiny', 'name: tiny\nobject_seed: 3',
     'object_seed (line 2): `object_seed` applies only with `objects: sampled`'),
    ('name: tiny', 'name: tiny\nresolution: -1',
     'resolution (line 2): expected a positive number of metres per cell, got -1'),
    ('name: tiny', 'name: tiny\nresolution: fine', "got 'fine'"),
    ('name: tiny', 'name: tiny\norigin: [1, 2, 0.5]',
     'origin (line 2): yaw 0.5 is not supported'),
    ('name: tiny', 'name: tiny\norigin: [1]', 'expected [x, y] or [x, y, yaw]'),
    ('name: tiny', 'name: ""', 'name (line 1): expected a non-empty string'),
    ('name: tiny', 'name: tiny\nlegend: {K: garage}',
     "legend (line 2): K: unknown section 'garage' (accepted: kitchen, living_room"),
    ('name: tiny', "name: tiny\nlegend: {'#': kitchen}",
     "legend (line 2): '#': a legend key is one character other than '#', '.'"),
    ('name: tiny', 'name: tiny\nlegend: [K]', 'expected a mapping letter -> section'),
    ('name: tiny', 'name: tiny\nlegend: {k: kitchen}',
     "layout line 2 (file line 6), column 2: unknown letter 'K' (accepted: # . k)"),
    ('spawn: [4, 1]', 'spawn: [4, 1]\n  bad indent', 'not valid YAML'),
])
def test_ascii_errors(tmp_path, kb, old, new, message):
    assert old in TINY
    path = write(tmp_path, TINY.replace(old, new, 1))
    with pytest.raises(HomeFormatError) as caught:
        load_home(path, kb)
    assert str(caught.value).startswith(f'{path}: ')
    assert message in str(caught.value)


@pytest.mark.parametrize('text, message', [
    ('- 1\n- 2\n', 'expected a mapping with keys name, description'),
    ('layout: [a, b]\nspawn: [0, 0]\n', 'layout \\(line 1\\): expected a block string'),
    ('layout: |\n\n\nspawn: [0, 0]\n', 'layout \\(line 1\\): the layout is empty'),
])
def test_ascii_structure_errors(kb, text, message):
    with pytest.raises(HomeFormatError, match='^x.yaml: ' + message):
        parse_ascii_home(text, kb, source='x.yaml')


def test_file_level_errors(tmp_path, kb):
    with pytest.raises(HomeFormatError, match='nope.yaml: no such file, and not a built-in home '
                       r'\(built-in homes: paper, flat, house; real homes: real/he_0b9a23c7, '):
        load_home(str(tmp_path / 'nope.yaml'), kb)
    with pytest.raises(HomeFormatError, match='not a home file: expected an ASCII home'):
        load_home(write(tmp_path, 'name: x\nspawn: [1, 1]\n'), kb)
    with pytest.raises(HomeFormatError, match='cannot read'):
        load_home(tmp_path, kb)
    with pytest.raises(ValueError, match="objects='all': expected one of home, sampled, none"):
        load_home(write(tmp_path, TINY), kb, objects='all')


def test_custom_legend_and_free_cells(tmp_path, kb):
    text = TINY.replace('name: tiny', 'name: tiny\nlegend: {k: kitchen, "1": bathroom, L: '
                        'living_room}').replace('#KK#L#', '#kk#L#').replace('#WW#L#', '#11#L#')
    text = text.replace('#K..L#', '#k..L#')
    home = load_home(write(tmp_path, text), kb)
    assert home.section_at((1, 3)) == 'kitchen' and home.section_at((2, 1)) == 'bathroom'
    saved = ascii_home_text(home, kb)
    assert 'legend: {k: kitchen, ' in saved and '#kk#L#' in saved
    again = parse_ascii_home(saved, kb)
    assert (again.sections == home.sections).all()


def test_sampled_objects_from_the_file(tmp_path, kb):
    text = TINY.split('objects:')[0] + 'objects: sampled\nobject_seed: 7\nobject_count: 3\n'
    path = write(tmp_path, text)
    first = load_home(path, kb)
    assert len(first.objects) == 3
    assert first.objects == load_home(path, kb, seed=99).objects  # object_seed wins
    assert first.metadata['objects'] == 'sampled' and first.metadata['object_seed'] == 7
    override = load_home(path, kb, seed=1, objects='sampled')
    assert override.metadata['object_seed'] == 1 and len(override.objects) == 3
    assert load_home(path, kb, objects='none').objects == []


@pytest.mark.parametrize('text, message', [
    ('objects: sampled\nobject_count: -1\n', 'object_count \\(line 10\\): expected an integer'),
    ('objects: sampled\nobject_seed: x\n',
     "object_seed \\(line 10\\): expected an integer >= 0, got 'x'"),
])
def test_sampled_errors(kb, text, message):
    with pytest.raises(HomeFormatError, match=message):
        parse_ascii_home(TINY.split('objects:')[0] + text, kb, source='t.yaml')


def test_objects_mode_sampled_replaces_listed_objects(tmp_path, kb):
    path = write(tmp_path, TINY)
    home = load_home(path, kb, seed=3, objects='sampled')
    assert home.objects != load_home(path, kb).objects
    assert home.objects == load_home(path, kb, seed=3, objects='sampled').objects


def test_save_load_round_trip(tmp_path, kb):
    home = load_home(write(tmp_path, TINY), kb)
    home.metadata['description'] = "a tiny home: it's small"
    out = tmp_path / 'out.yaml'
    assert save_home(home, out) == [out]
    again = load_home(out, kb)
    assert_same_home(home, again)
    assert again.metadata['description'] == "a tiny home: it's small"
    assert out.read_text() == ascii_home_text(again, kb)
    with pytest.raises(ValueError, match="unknown home format 'svg'"):
        save_home(home, out, format='svg')


def assert_same_home(a: Home, b: Home) -> None:
    assert a.name == b.name
    assert (a.walls == b.walls).all() and a.walls.dtype == b.walls.dtype == bool
    assert (a.sections == b.sections).all()
    assert a.section_names == b.section_names
    assert a.objects == b.objects
    assert a.spawn == b.spawn and a.resolution == b.resolution and a.origin == b.origin


@st.composite
def random_homes(draw):
    """Draw a random (not necessarily connected) home with valid objects."""
    kb = KB
    height = draw(st.integers(1, 9))
    width = draw(st.integers(1, 9))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 16)))
    walls = rng.random((height, width)) < draw(st.sampled_from([0.0, 0.3, 0.6]))
    free = np.argwhere(~walls)
    if len(free) == 0:
        walls[0, 0] = False
        free = np.argwhere(~walls)
    sections = rng.integers(-1, 6, size=walls.shape).astype(np.int16)
    sections[walls] = NO_SECTION
    order = rng.permutation(len(free))
    spawn_y, spawn_x = free[order[0]]
    names = sorted(kb.objects)
    objects = []
    for i in order[1:draw(st.integers(1, 6))]:
        y, x = free[i]
        objects.append(PlacedObject(names[int(rng.integers(len(names)))], (int(x), int(y))))
    resolution = draw(st.sampled_from([0.05, 0.25, 1.0]))
    origin = (draw(st.sampled_from([0.0, -1.5, 2.25])), draw(st.sampled_from([0.0, 3.5])))
    return Home('random', walls, sections, kb.section_names, objects,
                (int(spawn_x), int(spawn_y)), resolution, origin)


@settings(max_examples=40, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(random_homes(), st.sampled_from(['ascii', 'map_server']))
def test_random_homes_round_trip(tmp_path, home, format):  # noqa: A002
    path = tmp_path / 'home.yaml'
    save_home(home, path, format=format)
    assert_same_home(home, load_home(path))


@settings(max_examples=150, derandomize=True, deadline=None)
@given(st.lists(st.text(alphabet='#.KLBQ x', min_size=0, max_size=6), min_size=0, max_size=5),
       st.tuples(st.integers(-1, 6), st.integers(-1, 6)))
def test_fuzzed_layouts_load_or_fail_cleanly(rows, spawn):
    kb = KB
    text = 'layout: |\n' + ''.join(f'  {row}\n' for row in rows) + f'spawn: {list(spawn)}\n'
    try:
        home = parse_ascii_home(text, kb, source='fuzz.yaml')
    except HomeFormatError as error:
        assert str(error).startswith('fuzz.yaml: ')
    else:
        stripped = [row.rstrip() for row in rows]
        while stripped and not stripped[0]:
            stripped.pop(0)
        while stripped and not stripped[-1]:
            stripped.pop()
        assert home.shape == (len(stripped), len(stripped[0]))
        assert not home.walls[home.spawn[1], home.spawn[0]]
        assert ''.join(stripped).count('#') == int(home.walls.sum())
