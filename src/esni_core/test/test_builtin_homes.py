"""The built-in homes: closed, connected, all sections, key objects in place, paper doors."""

from esni_core.grid import bfs_distances
from esni_core.home import NO_SECTION
from esni_core.home_io import ascii_home_text, describe_home, load_home, section_adjacency
from esni_core.homes import builtin_home_path, BUILTIN_HOMES, DEFAULT_HOME
from esni_core.knowledge import load_knowledge_base
import numpy as np
import pytest

KB = load_knowledge_base()
IMMOVABLE = {name for name, info in KB.objects.items() if not info.movable}
ALL_SECTIONS = set(KB.section_names)
EXPECTED = {
    'paper': ((40, 40), ALL_SECTIONS),
    'flat': ((16, 20), {'kitchen', 'living_room', 'bedroom', 'bathroom'}),
    'house': ((60, 80), ALL_SECTIONS),
}
PAPER_DOORS = {('balcony', 'bedroom'), ('balcony', 'studio'), ('bathroom', 'bedroom'),
               ('bedroom', 'kitchen'), ('kitchen', 'living_room'), ('kitchen', 'studio')}
PAPER_MOVABLE = ['banana', 'apple', 'computer', 'cloth', 'toothbrush', 'cup', 'book',
                 'medicine', 'phone', 'remote', 'glasses', 'keys', 'water_bottle', 'blanket',
                 'newspaper', 'towel', 'orange']
PAPER_FURNITURE = ['bed', 'toilet', 'gas_cooker', 'sofa', 'tv', 'dining_table', 'fridge', 'sink',
                   'bathtub', 'desk', 'bookshelf', 'wardrobe', 'washing_machine', 'plant',
                   'deck_chair']


@pytest.fixture(scope='module', params=BUILTIN_HOMES)
def home(request):
    return load_home(request.param, KB)


def test_names_and_default():
    assert DEFAULT_HOME == 'paper' and set(BUILTIN_HOMES) == set(EXPECTED)
    assert builtin_home_path('flat').name == 'flat.yaml'
    with pytest.raises(ValueError, match="unknown built-in home 'castle' \\(built-in homes: "
                       'paper, flat, house; real homes: real/he_0b9a23c7, '):
        builtin_home_path('castle')


def test_size_and_sections(home):
    shape, sections = EXPECTED[home.name]
    assert home.shape == shape
    present = {home.section_names[i] for i in np.unique(home.sections) if i != NO_SECTION}
    assert present == sections


def test_closed_by_walls(home):
    assert home.walls[0].all() and home.walls[-1].all()
    assert home.walls[:, 0].all() and home.walls[:, -1].all()


def test_every_free_cell_reachable_from_spawn(home):
    blocked = home.blocked(IMMOVABLE)
    assert not blocked[home.spawn[1], home.spawn[0]]
    reachable = bfs_distances(~blocked, home.spawn) >= 0
    assert (reachable == ~blocked).all()
    # furniture cells can be reached next to (the robot can walk up to every furniture)
    for obj in home.objects:
        x, y = obj.cell
        if obj.name in IMMOVABLE:
            assert any(reachable[ny, nx] for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1),
                                                        (x, y - 1))), obj
        else:
            assert reachable[y, x], obj


def test_spawn_in_the_bottom_right_corner(home):
    x, y = home.spawn
    assert x >= home.width - 4 and y <= 3


def test_key_objects_inside_their_sections(home):
    keys = KB.key_objects()
    present = {home.section_names[i] for i in np.unique(home.sections) if i != NO_SECTION}
    placed = {}
    for obj in home.objects:
        if obj.name in keys:
            assert home.section_at(obj.cell) == keys[obj.name], obj
            placed.setdefault(keys[obj.name], []).append(obj)
    assert set(placed) == {section for section in keys.values() if section in present}


def test_objects_are_known_and_on_free_cells(home):
    furniture_cells = [obj.cell for obj in home.objects if obj.name in IMMOVABLE]
    assert len(furniture_cells) == len(set(furniture_cells))
    for obj in home.objects:
        assert obj.name in KB.objects and not home.walls[obj.cell[1], obj.cell[0]]
        assert obj.cell not in furniture_cells or obj.name in IMMOVABLE


def test_file_is_canonical(home):
    """Loading and saving a built-in home gives back its file byte for byte."""
    assert ascii_home_text(home, KB) == builtin_home_path(home.name).read_text()


def _doorway_cells(walls):
    """Return free cells in a gap of one or two cells between walls (doorways, corridors)."""
    height, width = walls.shape
    cells = set()
    for y in range(1, height - 1):
        for x in range(1, width - 1):
            if walls[y, x]:
                continue
            for dx, dy in ((1, 0), (0, 1)):
                def wall(k, x=x, y=y, dx=dx, dy=dy):
                    cx, cy = x + k * dx, y + k * dy
                    return not (0 <= cx < width and 0 <= cy < height) or walls[cy, cx]
                if (wall(-1) and wall(1)) or (wall(-1) and wall(2)) or (wall(-2) and wall(1)):
                    cells.add((x, y))
    return cells


def test_furniture_never_blocks_a_doorway(home):
    doorways = _doorway_cells(home.walls)
    for obj in home.objects:
        if obj.name in IMMOVABLE:
            x, y = obj.cell
            near = {(x, y), (x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)}
            assert not near & doorways, obj


def test_paper_home():
    home = load_home('paper', KB)
    names = [obj.name for obj in home.objects]
    assert len(names) >= 25
    assert set(PAPER_MOVABLE) <= set(names) and set(PAPER_FURNITURE) <= set(names)
    assert home.spawn == (37, 1) and home.section_at(home.spawn) == 'living_room'
    doors = section_adjacency(home, home.blocked(IMMOVABLE))
    assert set(doors) == PAPER_DOORS
    for cells in doors.values():
        assert 1 <= len(cells) <= 2  # doorways one or two cells wide
    # the paper's route bedroom -> kitchen -> studio -> balcony exists door by door
    for pair in [('bedroom', 'kitchen'), ('kitchen', 'studio'), ('balcony', 'studio')]:
        assert pair in doors
    assert ('balcony', 'living_room') not in doors
    # the bathroom is next to the kitchen with a wall between them and no door
    assert ('bathroom', 'kitchen') not in doors
    bath, kitchen = home.section_mask('bathroom'), home.section_mask('kitchen')
    through_wall = bath[:, :-2] & home.walls[:, 1:-1] & kitchen[:, 2:]
    assert through_wall.sum() >= 5
    # the kitchen holds more than 8 objects (the paper's wall-discount example)
    assert sum(home.section_at(obj.cell) == 'kitchen' for obj in home.objects) > 8


def test_house_two_bedrooms_and_a_corridor():
    home = load_home('house', KB)
    corridor = (home.sections == NO_SECTION) & ~home.walls
    assert corridor.sum() >= 100
    bedroom = home.section_mask('bedroom')
    rooms = []
    left = bedroom.copy()
    while left.any():
        y, x = np.argwhere(left)[0]
        room = bfs_distances(left, (int(x), int(y))) >= 0
        rooms.append(room)
        left &= ~room
    assert len(rooms) == 2
    beds = [obj.cell for obj in home.objects if obj.name == 'bed']
    assert all(any(room[y, x] for x, y in beds) for room in rooms)


def test_describe_paper():
    home = load_home('paper', KB)
    text = describe_home(home, KB)
    lines = text.splitlines()
    assert lines[0].startswith("Home 'paper': 40 x 40 cells at 0.25 m/cell (10 x 10 m)")
    assert 'spawn [37, 1]' in lines[0]
    top = next(i for i, line in enumerate(lines) if line.startswith('39 '))
    grid = [line[3:] for line in lines[top:top + 40]]
    assert grid[0] == '#' * 40 and grid[-1] == '#' * 40
    assert grid[39 - 1][37] == 'R'
    assert grid[39 - 25][1] == '!'  # the bed at [1, 25]
    assert grid[39 - 38][1] == '+'  # the washing machine at [1, 38]
    assert grid[39 - 11][16] == '*'  # the banana at [16, 11]
    assert 'legend: # wall, . free (no section), K kitchen, L living_room' in text
    assert 'R spawn, ! key object, + furniture, * movable object' in text
    assert '  K kitchen        245 cells   9 objects' in text
    assert '  bedroom - kitchen: 2 cell pair(s) [11, 20]|[12, 20], [11, 21]|[12, 21]' in text
    assert 'objects (35):' in text
    assert any(line.split()[1:4] == ['banana', '[16,', '11]'] and 'kitchen' in line
               and line.endswith('movable') for line in lines)
    assert any('bed' in line.split() and line.endswith('key object of bedroom')
               for line in lines)
    assert 'free cells: 1342 (1324 walkable, 1324 reachable from spawn)' in text


def test_describe_sectionless_home(tmp_path):
    path = tmp_path / 'plain.yaml'
    path.write_text('layout: |\n  #####\n  #...#\n  #####\nspawn: [3, 1]\n'
                    'objects: [{name: cup, cell: [1, 1]}]\n')
    text = describe_home(load_home(path, KB), KB)
    assert "Home 'plain': 5 x 3 cells" in text
    assert '1 #*.R#' in text
    assert '  . (none)           3 cells' in text
    assert 'doors' not in text
    assert '[1, 1]    -            movable' in text
