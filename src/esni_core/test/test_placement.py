"""Object placement: deterministic, every key object in its section, connectivity kept."""

from esni_core.grid import bfs_distances
from esni_core.home import Home, NO_SECTION
from esni_core.home_io import load_home, parse_ascii_home
from esni_core.homes import BUILTIN_HOMES
from esni_core.knowledge import load_knowledge_base
from esni_core.placement import sample_objects
from esni_core.room_geometry import room_regions
from esni_core.typed_rooms import typed_sections
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

KB = load_knowledge_base()
IMMOVABLE = {name for name, info in KB.objects.items() if not info.movable}
HOMES = {name: load_home(name, KB) for name in BUILTIN_HOMES}


def check_placement(home: Home, objects) -> None:
    """Assert the placement invariants of ``sample_objects``."""
    walkable = ~home.walls
    before = bfs_distances(walkable, home.spawn) >= 0
    furniture = [obj.cell for obj in objects if obj.name in IMMOVABLE]
    assert len(furniture) == len(set(furniture))
    assert home.spawn not in furniture
    blocked = home.walls.copy()
    for x, y in furniture:
        blocked[y, x] = True
    after = bfs_distances(~blocked, home.spawn) >= 0
    assert (after == (before & ~blocked)).all()  # no free cell cut off from the spawn
    cells = [obj.cell for obj in objects]
    assert len(cells) == len(set(cells))  # one object per cell
    for obj in objects:
        assert obj.name in KB.objects and before[obj.cell[1], obj.cell[0]]
        assert obj.id == 0


@pytest.mark.parametrize('name', BUILTIN_HOMES)
@pytest.mark.parametrize('seed', [0, 1])
def test_builtin_homes(name, seed):
    home = HOMES[name]
    objects = sample_objects(home, KB, seed)
    check_placement(home, objects)
    assert objects == sample_objects(home, KB, seed)  # deterministic
    sections = {home.section_names[i] for i in np.unique(home.sections) if i != NO_SECTION}
    keys = KB.key_objects()
    placed_keys = {obj.name: home.section_at(obj.cell) for obj in objects if obj.name in keys}
    assert placed_keys == {k: s for k, s in keys.items() if s in sections}
    names = [obj.name for obj in objects]
    assert len(names) == len(set(names))  # every kind once
    for obj in objects:
        # each object lands in a section its knowledge-base entry lists
        assert home.section_at(obj.cell) in KB.objects[obj.name].sections


def test_seeds_differ():
    home = HOMES['paper']
    assert sample_objects(home, KB, 0) != sample_objects(home, KB, 1)


def test_furniture_against_walls_on_paper():
    home = HOMES['paper']
    for obj in sample_objects(home, KB, 5):
        if obj.name in IMMOVABLE:
            x, y = obj.cell
            assert any(home.walls[ny, nx] for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1),
                                                         (x, y - 1))), obj


@pytest.mark.parametrize('count', [0, 2, 3, 10, 60])
def test_count(count):
    home = HOMES['paper']
    objects = sample_objects(home, KB, 3, count)
    assert len(objects) == count
    check_placement(home, objects)
    if count >= 3:
        assert {'toilet', 'bed', 'gas_cooker'} <= {obj.name for obj in objects}


def test_negative_count():
    with pytest.raises(ValueError, match='count -1 must be >= 0'):
        sample_objects(HOMES['flat'], KB, 0, -1)


def test_sectionless_home_gets_typed_rooms():
    paper = HOMES['paper']
    plain = Home('plain', paper.walls, np.full(paper.shape, NO_SECTION, dtype=np.int16),
                 KB.section_names, [], paper.spawn)
    typed = typed_sections(~plain.walls, KB, plain.resolution)
    # one section per geometric room, and those rooms are the paper home's six rooms
    regions = room_regions(~plain.walls, passages=True)
    assert regions.max() == 6
    for index in range(1, 7):
        assert len(np.unique(typed[regions == index])) == 1
        labels, counts = np.unique(paper.sections[regions == index], return_counts=True)
        assert counts.max() >= 0.97 * counts.sum()
    assert {'living_room', 'kitchen', 'bedroom', 'bathroom'} <= {
        KB.section_names[i] for i in np.unique(typed) if i != NO_SECTION}
    objects = sample_objects(plain, KB, 2)
    check_placement(plain, objects)
    assert {'toilet', 'bed', 'gas_cooker'} <= {obj.name for obj in objects}
    assert objects == sample_objects(plain, KB, 2)
    for obj in objects:  # each object in a typed room its knowledge-base entry lists
        assert KB.section_names[typed[obj.cell[1], obj.cell[0]]] in KB.objects[obj.name].sections


def test_narrow_and_tiny_homes():
    layout = 'layout: |\n  #######\n  #{0}{0}{0}{0}{0}#\n  #######\nspawn: [1, 1]\n'
    # a corridor is no room: without ground truth it gets no section, so no objects
    assert sample_objects(parse_ascii_home(layout.format('.'), KB), KB, 0) == []
    corridor = parse_ascii_home(layout.format('K'), KB)
    objects = sample_objects(corridor, KB, 0)
    check_placement(corridor, objects)
    # furniture can only fill the corridor from its dead end, never between spawn and a cell
    xs = sorted(obj.cell[0] for obj in objects if obj.name in IMMOVABLE)
    assert xs and xs == list(range(6 - len(xs), 6))
    single = parse_ascii_home('layout: |\n  ###\n  #K#\n  ###\nspawn: [1, 1]\n', KB)
    assert sample_objects(single, KB, 0) == []  # only the spawn cell: nothing fits


@st.composite
def random_homes(draw):
    """Draw a random walled grid with random ground-truth sections on its free cells."""
    height = draw(st.integers(3, 14))
    width = draw(st.integers(3, 14))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 16)))
    walls = rng.random((height, width)) < draw(st.sampled_from([0.1, 0.25, 0.4]))
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    free = np.argwhere(~walls)
    if len(free) == 0:
        walls[1, 1] = False
        free = np.argwhere(~walls)
    y, x = free[draw(st.integers(0, len(free) - 1))]
    if draw(st.booleans()):
        sections = rng.integers(0, 6, size=walls.shape).astype(np.int16)
    else:
        sections = np.full(walls.shape, NO_SECTION, dtype=np.int16)
    sections[walls] = NO_SECTION
    return Home('random', walls, sections, KB.section_names, [], (int(x), int(y)))


@settings(max_examples=40, derandomize=True, deadline=None)
@given(random_homes(), st.integers(0, 1000), st.sampled_from([None, 5, 40]))
def test_random_homes_keep_connectivity(home, seed, count):
    objects = sample_objects(home, KB, seed, count)
    check_placement(home, objects)
    assert objects == sample_objects(home, KB, seed, count)
    if count is not None:
        assert len(objects) <= count
