"""Doors found in a home's walls: what counts as one, its name, and that closing it cuts."""

from esni_core.home_io import load_home
from esni_core.homes import BUILTIN_HOMES, HOME_SETS
from esni_core.knowledge import load_knowledge_base
from esni_sim.doors import CORRIDOR, Door, find_doors, MAX_WIDTH
import numpy as np
import pytest
from scipy import ndimage
from sim_test_homes import ascii_home

KB = load_knowledge_base()


def names(rows: list[str]) -> list[str]:
    return [door.name for door in find_doors(ascii_home(rows))]


def test_a_doorway_in_a_wall_is_a_door_named_by_its_two_sections():
    home = ascii_home([
        '#########',
        '#KKK#LLL#',
        '#KKKLLLL#',
        '#KKKLLLL#',
        '#KKK#LLL#',
        '#########',
    ])
    doors = find_doors(home)
    assert len(doors) == 1
    door = doors[0]
    assert door == Door('kitchen|living_room', ((4, 2), (4, 3)), ('kitchen', 'living_room'),
                        (((3, 2), (3, 3)), ((5, 2), (5, 3))))
    assert door.said() == 'the door between the kitchen and the living room'
    assert home.section_at((4, 2)) == 'living_room'  # the opening's own label does not count


def test_doors_to_an_unlabelled_corridor_and_several_doors_between_two_rooms():
    assert names([
        '##.###.##.#',
        '#KKK#LLLLL#',
        '#KKK#LLLLL#',
        '#KKKLLLLLL#',
        '#KKK#LLLLL#',
        '##.###.##.#',
        '#.........#',
        '##.###.##.#',
    ]) == ['corridor|kitchen', 'corridor|living_room', 'corridor|living_room 2',
           'kitchen|living_room']


def test_open_plan_boundaries_and_wide_openings_are_no_doors():
    assert names([  # no wall between the two sections
        '#######',
        '#KKKKK#',
        '#KKKKK#',
        '#LLLLL#',
        '#LLLLL#',
        '#######',
    ]) == []
    wide = '#' + 'K' * (MAX_WIDTH + 3) + '#'
    wall = '##' + 'K' * (MAX_WIDTH + 1) + '##'
    assert names(['#' * len(wide), wide, wide, wall, wide.replace('K', 'L'),
                  wide.replace('K', 'L'), '#' * len(wide)]) == []
    assert names(['#' * len(wide), wide, wide, '##' + 'K' * MAX_WIDTH + '###',
                  wide.replace('K', 'L'), '#' * len(wide)]) == ['kitchen|living_room']


def test_an_opening_beside_a_pillar_is_no_door():
    assert names([  # the boundary is open on both sides of the pillar at (3, 2)
        '#######',
        '#KKKKK#',
        '#KKKKK#',
        '#KK#KK#',
        '#LLLLL#',
        '#LLLLL#',
        '#######',
    ]) == []


def test_a_narrow_room_or_corridor_is_no_door_but_its_doorways_are():
    assert names([  # a 2-wide corridor from the kitchen to the living room, 5 cells long
        '#####',
        '#KKK#',
        '#KKK#',
        '##.##',
        '#...#',
        '#...#',
        '#...#',
        '##.##',
        '#LLL#',
        '#LLL#',
        '#####',
    ]) == ['corridor|kitchen', 'corridor|living_room']
    assert names([  # a hallway whose label changes half way, no walls: no door
        '#####',
        '#KKK#',
        '##K##',
        '##K##',
        '##K##',
        '##L##',
        '##L##',
        '##L##',
        '#LLL#',
        '#####',
    ]) == []


def test_doorways_between_rooms_of_one_section_are_no_doors():
    assert names([
        '#########',
        '#BBB#BBB#',
        '#BBBBBBB#',
        '#BBB#BBB#',
        '#########',
    ]) == []


def test_a_door_through_a_thick_wall_is_the_whole_tunnel():
    home = ascii_home([
        '########',
        '#KKKKKK#',
        '#KKKKKK#',
        '###KK###',
        '###KK###',
        '#LLLLLL#',
        '#LLLLLL#',
        '########',
    ])
    [door] = find_doors(home)
    assert door.cells == ((3, 3), (3, 4), (4, 3), (4, 4))
    assert door.sides == (((3, 5), (4, 5)), ((3, 2), (4, 2)))
    assert door.sections == ('kitchen', 'living_room')


def test_a_few_cells_of_one_label_in_the_other_room_do_not_name_the_door():
    assert names([  # the corridor above the door has kitchen labels just outside it
        '########',
        '#......#',
        '#......#',
        '#......#',
        '#.KKKK.#',
        '###KK###',
        '#KKKKKK#',
        '#KKKKKK#',
        '########',
    ]) == ['corridor|kitchen']


def _labels(home) -> np.ndarray:
    return np.asarray(home.sections)


def _section(home, cell) -> str:
    return home.section_at(cell) or CORRIDOR


@pytest.mark.parametrize('name', BUILTIN_HOMES)
def test_closing_every_door_of_a_builtin_home_leaves_rooms_and_each_door_joins_its_two(name):
    home = load_home(name, KB)
    doors = find_doors(home)
    assert len(doors) >= 3, [door.name for door in doors]
    closed = ~home.walls
    for door in doors:
        for x, y in door.cells:
            closed[y, x] = False
    components, count = ndimage.label(closed)
    # Every region left is one room: a single section.
    labels = _labels(home)
    for index in range(1, count + 1):
        assert len(np.unique(labels[components == index])) == 1, (name, index)
    for door in doors:
        first, second = (components[side[0][1], side[0][0]] for side in door.sides)
        assert first != second, f'{door.name}: its sides meet without it'
        assert _section(home, door.sides[0][0]) == door.sections[0], door
        assert _section(home, door.sides[1][0]) == door.sections[1], door
        # Opening only this door joins exactly its two rooms, nothing else.
        opened = closed.copy()
        for x, y in door.cells:
            opened[y, x] = True
        joined, joined_count = ndimage.label(opened)
        assert joined_count == count - 1, door.name
        assert joined[door.sides[0][0][1], door.sides[0][0][0]] == \
            joined[door.sides[1][0][1], door.sides[1][0][0]]


def test_the_builtin_doors():
    assert [d.name for d in find_doors(load_home('paper', KB))] == [
        'balcony|bedroom', 'balcony|studio', 'bathroom|bedroom', 'bedroom|kitchen',
        'kitchen|living_room', 'kitchen|studio']
    assert [d.name for d in find_doors(load_home('house', KB))] == [
        'balcony|bedroom', 'bathroom|corridor', 'bedroom|corridor', 'bedroom|corridor 2',
        'corridor|kitchen', 'corridor|living_room', 'corridor|studio', 'kitchen|living_room']


@pytest.mark.parametrize('name', HOME_SETS['real'])
def test_real_homes_have_narrow_doors_whose_closing_cuts_the_passage(name):
    home = load_home(name, KB)
    doors = find_doors(home)
    assert len(doors) >= 2, [door.name for door in doors]
    for door in doors:
        xs = {x for x, _ in door.cells}
        ys = {y for _, y in door.cells}
        assert min(len(xs), len(ys)) <= 3 and max(len(xs), len(ys)) <= MAX_WIDTH, door
        free = ~home.walls
        for x, y in door.cells:
            assert free[y, x]
            free[y, x] = False
        # Locally (within 3 cells of the door) its two sides no longer meet.
        x0, x1 = min(xs) - 3, max(xs) + 3
        y0, y1 = min(ys) - 3, max(ys) + 3
        window = free[max(y0, 0):y1 + 1, max(x0, 0):x1 + 1]
        components, _ = ndimage.label(window)
        a, b = (components[side[0][1] - max(y0, 0), side[0][0] - max(x0, 0)]
                for side in door.sides)
        assert a != b, door.name
        assert door.sections[0] != door.sections[1]
