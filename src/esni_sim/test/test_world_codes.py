"""Every refusal of the pure World carries the error code of its reason (esni_core.codes)."""

from esni_core.codes import DropError, MoveError, PickupError
from esni_core.home import Home, PlacedObject
from esni_core.knowledge import load_knowledge_base
from esni_sim.world import World
import numpy as np
import pytest
from sim_test_homes import rooms_home

KB = load_knowledge_base()


def open_home(shape=(3, 4), objects=(), spawn=(3, 2)) -> Home:
    walls = np.zeros(shape, dtype=bool)
    return Home('open', walls, np.zeros(shape, dtype=np.int16), ['kitchen'], list(objects),
                spawn)


@pytest.mark.parametrize('spawn, direction, code', [
    ((8, 1), 'RIGHT', MoveError.WALL),
    ((8, 1), 'DOWN', MoveError.WALL),
    ((8, 6), 'UP', MoveError.FURNITURE),      # the sofa (id 2)
    ((8, 1), 'sideways', MoveError.INVALID_DIRECTION),
    ((8, 1), 7, MoveError.INVALID_DIRECTION),
])
def test_move_refusal_codes(spawn, direction, code):
    world = World(rooms_home(), KB, spawn=spawn)
    result = world.move(direction)
    assert not result.success and result.code is code, result.message
    assert world.robot == spawn and world.step_count == 0


def test_move_outside_the_map_and_success_codes():
    world = World(open_home(), KB)
    assert world.move('UP').code is MoveError.OUT_OF_MAP
    assert world.move('RIGHT').code is MoveError.OUT_OF_MAP
    result = world.move('LEFT')
    assert result.success and result.code is MoveError.NONE


@pytest.mark.parametrize('spawn, target, code', [
    ((3, 5), 'bed', PickupError.IMMOVABLE),
    ((3, 5), 1, PickupError.IMMOVABLE),            # the gas cooker
    ((3, 5), 'book', PickupError.NOT_ADJACENT),
    ((3, 5), 99, PickupError.NOT_FOUND),
    ((3, 5), 0, PickupError.NOT_FOUND),
    ((3, 5), 'piano', PickupError.NOT_FOUND),
    ((3, 5), '', PickupError.INVALID_REQUEST),
    ((3, 5), 3.5, PickupError.INVALID_REQUEST),
])
def test_pickup_refusal_codes(spawn, target, code):
    world = World(rooms_home(), KB, spawn=spawn)
    result = world.pickup(target)
    assert not result.success and result.code is code, result.message
    assert world.held is None


def test_pickup_codes_while_holding():
    world = World(rooms_home(), KB, spawn=(3, 5))
    result = world.pickup('apple')
    assert result.success and result.code is PickupError.NONE
    result = world.pickup(4)
    assert not result.success and result.code is PickupError.ALREADY_HELD
    assert result.object.id == 4
    world.move('UP')
    world.move('RIGHT')  # (4, 6) has the banana (id 5)
    result = world.pickup('banana')
    assert not result.success and result.code is PickupError.HANDS_FULL


def test_drop_refusal_codes():
    world = World(rooms_home(), KB, spawn=(3, 5))
    assert world.drop().code is DropError.EMPTY_HANDS
    world.pickup('apple')
    world.move('UP')
    world.move('UP')  # (3, 7), under the top wall
    assert world.drop((3, 8)).code is DropError.WALL
    assert world.drop((5, 5)).code is DropError.NOT_ADJACENT
    assert world.drop('x').code is DropError.INVALID_REQUEST
    world.move('LEFT')  # (2, 7), the gas cooker at (1, 7) on the left
    assert world.drop((1, 7)).code is DropError.FURNITURE
    world.move('RIGHT')
    world.move('RIGHT')
    world.move('DOWN')  # (4, 6) holds the banana (id 5)
    assert world.drop().code is DropError.CELL_TAKEN
    assert world.held.id == 4
    result = world.drop((4, 7))
    assert result.success and result.code is DropError.NONE


def test_drop_outside_the_map_code():
    world = World(open_home((2, 2), [PlacedObject('cup', (0, 0))], (0, 0)), KB)
    assert world.pickup('cup').success
    result = world.drop((-1, 0))
    assert not result.success and result.code is DropError.OUT_OF_MAP
    assert world.drop((1, 0)).success
