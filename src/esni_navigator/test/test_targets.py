"""Goal resolution: sections (well inside or nearest), remembered objects, cells."""

from dataclasses import dataclass
import re

from esni_navigator.errors import ErrorCode, PlanningError
from esni_navigator.sections import SectionLayout
from esni_navigator.targets import resolve, resolve_cell, resolve_object, robot_distances
from esni_navigator.targets import section_goal_order
from helpers import ascii_grid
import numpy as np
import pytest

ROOMS = [
    '###########',
    '#AAAAA#BBB#',
    '#AAAAA.BBB#',
    '#AAAAA#BBB#',
    '#AAAAA#BBB#',
    '#AAAAA#BBB#',
    '###########',
]


@dataclass
class Obj:
    id: int  # noqa: A003
    name: str
    cell: tuple
    movable: bool


def rooms():
    walkable, labels, names = ascii_grid(ROOMS)
    return walkable, SectionLayout(walkable, labels, names)


def test_section_inside_is_the_deepest_cell_whatever_the_robot_cell():
    walkable, layout = rooms()
    for robot in [(1, 1), (5, 5), (9, 1)]:
        target = resolve('section', walkable, layout, robot=robot, name='a')
        assert target.cell == (3, 3) and target.kind == 'section' and target.name == 'a'
    # b is 3 wide: its middle column, nearest the centroid row.
    assert resolve('section', walkable, layout, robot=(1, 1), name='b').cell == (8, 3)


def test_section_nearest_is_the_first_cell_reached():
    walkable, layout = rooms()
    target = resolve('section', walkable, layout, robot=(1, 1), name='b',
                     section_goal='nearest')
    # The door (6, 4) is spread to a; b starts at (7, 4).
    assert target.cell == (7, 4)
    assert resolve('section', walkable, layout, robot=(8, 1), name='b',
                   section_goal='nearest').cell == (8, 1)


def test_section_goal_order_prefers_depth_then_centre():
    mask = np.zeros((5, 7), dtype=bool)
    mask[1:4, 1:6] = True  # 5 x 3 block: depth 2 along the middle row
    assert section_goal_order(mask)[0] == (3, 2)


def test_unknown_section_names_target_and_known_ones():
    walkable, layout = rooms()
    with pytest.raises(PlanningError) as error:
        resolve('section', walkable, layout, robot=(1, 1), name='attic')
    assert error.value.code == ErrorCode.UNKNOWN_TARGET
    assert "'attic'" in error.value.message and 'a, b' in error.value.message
    with pytest.raises(PlanningError) as error:
        resolve('section', walkable, None, robot=(1, 1), name='a')
    assert error.value.code == ErrorCode.NO_MAP


def test_numbered_sections_match_their_kind_nearest_first():
    walkable, labels, _ = ascii_grid(ROOMS)
    layout = SectionLayout(walkable, labels, ['bedroom_1', 'bedroom_2'])
    assert resolve('section', walkable, layout, robot=(9, 1), name='bedroom').name == \
        'bedroom_2'
    assert resolve('section', walkable, layout, robot=(1, 1), name='bedroom').name == \
        'bedroom_1'


def test_a_name_the_person_gave_a_section_finds_it():
    walkable, labels, _ = ascii_grid(ROOMS)
    layout = SectionLayout(walkable, labels, ['bedroom', 'bedroom_2'], None,
                           ['', "Anna's room"])
    target = resolve('section', walkable, layout, robot=(1, 1), name="anna's  ROOM")
    assert target.name == 'bedroom_2' and target.cell == (8, 3)
    with pytest.raises(PlanningError, match=re.escape('named by the person: "Anna\'s room" '
                                                      '(bedroom_2)')):
        resolve('section', walkable, layout, robot=(1, 1), name="Bob's room")


def test_unreachable_section():
    walkable, layout = rooms()
    walkable = walkable.copy()
    walkable[4, 6] = False  # close the door
    layout = SectionLayout(walkable, layout.labels, layout.names)
    with pytest.raises(PlanningError) as error:
        resolve('section', walkable, layout, robot=(1, 1), name='b')
    assert error.value.code == ErrorCode.UNREACHABLE and "'b'" in error.value.message


def test_objects_by_name_nearest_by_path_and_by_id():
    walkable, layout = rooms()
    objects = [Obj(1, 'banana', (2, 1), True), Obj(2, 'banana', (8, 1), True),
               Obj(3, 'bed', (9, 5), False), Obj(4, 'sofa', (5, 5), False)]
    walkable = walkable.copy()
    walkable[5, 9] = walkable[5, 5] = False  # furniture occupies its cell
    distances = robot_distances(walkable, (7, 2))
    near = resolve_object(walkable, objects, 'banana', distances=distances)
    assert near.cell == (8, 1) and near.object_id == 2 and near.kind == 'object'
    assert resolve_object(walkable, objects, object_id=1, distances=distances).cell == (2, 1)
    # Furniture: the free 4-neighbour nearest to the robot (bed at (9, 5): (8, 5), not (9, 4)).
    bed = resolve_object(walkable, objects, 'bed', distances=robot_distances(walkable, (7, 5)))
    assert bed.cell == (8, 5)
    sofa = resolve('object', walkable, layout, objects, robot=(1, 1), name='sofa')
    assert sofa.cell in [(4, 5), (5, 4)]


def test_unknown_and_unreachable_objects():
    walkable, layout = rooms()
    objects = [Obj(1, 'banana', (2, 1), True), Obj(7, 'cup', (8, 1), True)]
    with pytest.raises(PlanningError) as error:
        resolve_object(walkable, objects, 'apple')
    assert error.value.code == ErrorCode.UNKNOWN_TARGET
    assert "'apple'" in error.value.message and 'banana, cup' in error.value.message
    with pytest.raises(PlanningError) as error:
        resolve_object(walkable, objects, object_id=9)
    assert error.value.code == ErrorCode.UNKNOWN_TARGET and 'cup #7' in error.value.message
    closed = walkable.copy()
    closed[4, 6] = False
    with pytest.raises(PlanningError) as error:
        resolve_object(closed, objects, 'cup', distances=robot_distances(closed, (1, 1)))
    assert error.value.code == ErrorCode.UNREACHABLE and '(8, 1)' in error.value.message


def test_cells():
    walkable, _ = rooms()
    assert resolve_cell(walkable, (2, 2)).cell == (2, 2)
    for cell, code in [((20, 2), ErrorCode.INVALID_GOAL), ((0, 0), ErrorCode.INVALID_GOAL),
                       ((6, 3), ErrorCode.INVALID_GOAL)]:
        with pytest.raises(PlanningError) as error:
            resolve_cell(walkable, cell)
        assert error.value.code == code and str(cell) in error.value.message
    closed = walkable.copy()
    closed[4, 6] = False
    with pytest.raises(PlanningError) as error:
        resolve('cell', closed, cell=(8, 2), robot=(1, 1))
    assert error.value.code == ErrorCode.UNREACHABLE and '(8, 2)' in error.value.message
    with pytest.raises(PlanningError) as error:
        resolve('room', walkable, cell=(8, 2))
    assert error.value.code == ErrorCode.INVALID_GOAL


@dataclass
class Remembered(Obj):
    gone: bool = False
    last_seen_step: int = 0


def test_by_name_the_nearest_object_that_is_not_gone_wins():
    walkable, _ = rooms()
    near = Remembered(1, 'cup', (2, 2), True, gone=True)
    far = Remembered(2, 'cup', (8, 4), True)
    target = resolve_object(walkable, [near, far], 'cup', distances=robot_distances(
        walkable, (1, 1)))
    assert target.object_id == 2 and target.object_cell == (8, 4)


def test_a_gone_object_is_object_gone_naming_where_it_was_last_seen():
    walkable, _ = rooms()
    cups = [Remembered(1, 'toy_car', (2, 2), True, gone=True, last_seen_step=5),
            Remembered(2, 'toy_car', (8, 4), True, gone=True, last_seen_step=9)]
    place = {(8, 4): 'in the kitchen'}.get
    with pytest.raises(PlanningError) as by_name:
        resolve_object(walkable, cups, 'toy_car', place=lambda cell: place(cell, ''))
    assert by_name.value.code == ErrorCode.OBJECT_GONE
    assert by_name.value.message == 'the toy car is not where I last saw it, in the kitchen'
    with pytest.raises(PlanningError) as by_id:
        resolve('object', walkable, objects=cups, object_id=1)
    assert by_id.value.code == ErrorCode.OBJECT_GONE
    assert by_id.value.message == 'the toy car is not where I last saw it, at (2, 2)'
