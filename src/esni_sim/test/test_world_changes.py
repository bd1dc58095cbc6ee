"""The World's changes made by people: doors that close and open, objects moved."""

from esni_core.codes import DropError, MoveError
from esni_core.home_io import load_home
from esni_core.homes import BUILTIN_HOMES
from esni_core.knowledge import load_knowledge_base
from esni_sim.world import World
import numpy as np
import pytest
from sim_test_homes import rooms_home
from test_world import brute_force_visible

KB = load_knowledge_base()
KITCHEN_BEDROOM = (3, 3)   # the bedroom|kitchen doorway of rooms_home
KITCHEN_LIVING = (5, 5)    # the kitchen|living_room doorway


def world_at(spawn=(3, 2)) -> World:
    return World(rooms_home(), KB, spawn=spawn)


def seen(world: World) -> set:
    return {tuple(c) for c in world.visible_cells().tolist()}


def test_the_world_knows_its_doors():
    world = world_at()
    assert [d.name for d in world.doors] == ['bedroom|kitchen', 'bedroom|living_room',
                                             'kitchen|living_room']
    assert world.closed_doors == set()
    assert world.door('kitchen|bedroom').name == 'bedroom|kitchen'  # either order
    assert world.door_at(KITCHEN_LIVING).name == 'kitchen|living_room'
    assert world.door_at((1, 1)) is None
    assert world.section_of((1, 1)) == 'bedroom' and world.section_of((0, 0)) == 'corridor'


def test_a_closed_door_is_a_wall_for_motion_sight_drops_and_the_truth():
    world = world_at()
    assert world.move('UP').success and world.robot == KITCHEN_BEDROOM
    assert (3, 5) in seen(world)
    assert world.move('DOWN').success
    result = world.set_door('bedroom|kitchen', True)
    assert result.success and result.message == ''
    change = result.change
    assert (change.kind, change.step, change.door.name) == ('closed', 2, 'bedroom|kitchen')
    assert change.object is None and not change.scripted
    assert change.text == 'the door between the bedroom and the kitchen closed'
    assert world.closed_doors == {'bedroom|kitchen'}
    moved = world.move('UP')
    assert not moved.success and moved.code is MoveError.WALL
    assert moved.message == 'cannot move UP from (3, 2): (3, 3) is in the door between the ' \
        'bedroom and the kitchen, which is closed'
    view = seen(world)
    assert KITCHEN_BEDROOM in view and (3, 4) not in view and (3, 5) not in view
    assert tuple(KITCHEN_BEDROOM) in {tuple(c) for c in world.observe().occupied_cells.tolist()}
    assert world.ground_truth().occupancy[3, 3] == 100 and not world.walkable[3, 3]
    assert world.step_count == 2  # the refused move is no step
    # Holding the banana (id 6) at (7, 2) it cannot be dropped into the closed doorway.
    world = world_at(spawn=(7, 2))
    assert world.pickup(6).success
    assert world.move('LEFT').success and world.move('LEFT').success and \
        world.move('LEFT').success and world.move('LEFT').success
    assert world.robot == (3, 2) and world.set_door('bedroom|kitchen', True).success
    dropped = world.drop((3, 3))
    assert not dropped.success and dropped.code is DropError.WALL
    assert 'which is closed' in dropped.message


def test_opening_the_door_again_restores_motion_and_sight():
    world = world_at()
    before = seen(world)
    assert world.set_door('bedroom|kitchen', True).success
    assert seen(world) != before
    result = world.set_door('bedroom|kitchen', False)
    assert result.success and result.change.kind == 'opened'
    assert result.change.text == 'the door between the bedroom and the kitchen opened'
    assert seen(world) == before and world.closed_doors == set()
    assert world.ground_truth().occupancy[3, 3] == 0
    assert world.move('UP').success


def test_set_door_refusals_and_notes():
    world = world_at(spawn=KITCHEN_BEDROOM)
    result = world.set_door('hall|kitchen', True)
    assert not result.success and result.change is None
    assert result.message == "cannot close door 'hall|kitchen': there is no such door; the " \
        'doors are bedroom|kitchen, bedroom|living_room, kitchen|living_room'
    result = world.set_door('bedroom|kitchen', True)
    assert not result.success
    assert result.message == 'cannot close the door between the bedroom and the kitchen: the ' \
        'robot stands in it at (3, 3)'
    result = world.set_door('bedroom|kitchen', False)
    assert result.success and result.change is None
    assert result.message == 'the door between the bedroom and the kitchen is already open'
    assert world.move_object(7, KITCHEN_LIVING).success  # the book into the open doorway
    result = world.set_door('kitchen|living_room', True)
    assert not result.success and result.message == 'cannot close the door between the ' \
        'kitchen and the living room: the book (id 7) lies in it at (5, 5)'
    assert world.move_object(7, (6, 6)).success
    assert world.set_door('kitchen|living_room', True).success
    again = world.set_door('kitchen|living_room', True)
    assert again.success and again.change is None and 'already closed' in again.message
    home = rooms_home()
    home.walls[3, 3] = home.walls[3, 7] = home.walls[5, 5] = True
    result = World(home, KB).set_door('bedroom|kitchen', True)
    assert not result.success and result.message.endswith('the doors are none: this home has '
                                                          'no doors')


def test_reset_opens_every_door():
    world = world_at()
    for door in world.doors:
        assert world.set_door(door.name, True).success
    assert len(world.closed_doors) == 3
    world.reset()
    assert world.closed_doors == set() and world.walkable[3, 3]
    assert world.ground_truth().occupancy[5, 5] == 0


def test_move_object_moves_it_and_says_where_from_and_to():
    world = world_at()
    result = world.move_object(8, (4, 1))  # the cup, within the bedroom
    assert result.success and result.change.text == 'the cup (id 8) was moved within the bedroom'
    result = world.move_object(4, (2, 2))  # the apple, from the kitchen
    assert result.success, result.message
    change = result.change
    assert (change.kind, change.from_cell, change.to_cell) == ('moved', (3, 6), (2, 2))
    assert change.object.cell == (2, 2) and change.object.name == 'apple'
    assert change.text == 'the apple (id 4) was moved from the kitchen to the bedroom'
    assert world.objects[4].cell == (2, 2) and world.objects_at((3, 6)) == []
    assert 4 in [o.id for o in world.observe().objects]  # in view of the robot at (3, 2)
    assert world.pickup('apple').success


@pytest.mark.parametrize('object_id, cell, words', [
    (99, (2, 2), 'no object with that id; ids are 1..8'),
    (2, (2, 2), 'the sofa (id 2): it is furniture'),
    (4, (0, 0), 'it is a wall'),
    (4, (20, 2), 'outside the 10x9 map'),
    (4, (1, 1), 'occupied by the bed (id 3)'),
    (4, (4, 6), 'it already holds the banana (id 5)'),
    (4, (3, 2), "it is the robot's cell"),
    (4, (3, 3), 'the door between the bedroom and the kitchen, which is closed'),
    ('x', (3, 3), 'give an object id and a cell'),
])
def test_move_object_refusals(object_id, cell, words):
    world = world_at()
    assert world.set_door('bedroom|kitchen', True).success
    before = world.objects
    result = world.move_object(object_id, cell)
    assert not result.success and result.change is None
    assert words in result.message, result.message
    assert world.objects == before


def test_move_object_never_moves_the_held_object():
    world = world_at(spawn=(7, 2))
    assert world.pickup(6).success
    result = world.move_object(6, (2, 2))
    assert not result.success and result.message == 'cannot move the banana (id 6): the robot ' \
        'holds it'
    assert world.move_object(4, (4, 6)).success is False  # the other banana holds that cell
    same = world.move_object(4, (3, 6))
    assert same.success and same.change is None and 'already at (3, 6)' in same.message


@pytest.mark.parametrize('name', BUILTIN_HOMES)
def test_sight_with_every_door_closed_matches_brute_force(name):
    home = load_home(name, KB)
    world = World(home, KB, sensor_radius=3.0)
    for door in world.doors:
        assert world.set_door(door.name, True).success
    solid = home.walls.copy()
    for door in world.doors:
        for x, y in door.cells:
            solid[y, x] = True
    cells = {cell for door in world.doors for side in door.sides for cell in side}
    cells |= {(x + dx, y + dy) for x, y in cells for dx in (-2, 0, 2) for dy in (-2, 0, 2)}
    for robot in sorted(cells):
        if not (0 <= robot[0] < home.width and 0 <= robot[1] < home.height) \
                or solid[robot[1], robot[0]]:
            continue
        x0, y0 = max(robot[0] - 3, 0), max(robot[1] - 3, 0)
        window = solid[y0:robot[1] + 4, x0:robot[0] + 4]
        expected = {(x + x0, y + y0) for x, y in
                    brute_force_visible(window, (robot[0] - x0, robot[1] - y0), 3.0)}
        assert {tuple(c) for c in world.visible_cells(robot).tolist()} == expected, robot
    truth = world.ground_truth().occupancy
    assert (truth[solid] == 100).all()
    assert np.array_equal(world.walkable, ~solid & world.walkable)
