"""The memory in a home that changes: objects that move or vanish, doors that close, seen_step."""

from types import SimpleNamespace

from esni_core.grid import Direction
from esni_explorer.exploration import stop_when_seen
from esni_explorer.memory import AgentMemory, FREE, OCCUPIED, RememberedObject
from grids import world_of
import numpy as np

CORRIDOR = '#########\n#R......#\n#########'
TWO_ROOMS = """
#########
#...#...#
#R..#...#
#########
"""


def view(world, step: int, objects=None, stamp_ns: int = 0, occupied=(), free=None):
    """Return the world's observation at another step, with other objects or cells."""
    observation = world.observe()
    free_cells = observation.free_cells if free is None else np.array(free).reshape(-1, 2)
    occupied_cells = observation.occupied_cells
    if occupied:
        blocked = {tuple(c) for c in occupied}
        free_cells = np.array([c for c in free_cells.tolist() if tuple(c) not in blocked]
                              ).reshape(-1, 2)
        occupied_cells = np.concatenate([occupied_cells, np.array(occupied).reshape(-1, 2)])
    return SimpleNamespace(step=step, robot=observation.robot, shape=observation.shape,
                           free_cells=free_cells, occupied_cells=occupied_cells,
                           objects=observation.objects if objects is None else objects,
                           stamp_ns=stamp_ns)


def moved(obj, cell):
    return SimpleNamespace(id=obj.id, name=obj.name, cell=cell, movable=obj.movable,
                           category=obj.category)


def test_an_object_seen_is_remembered_with_its_step_and_stamp():
    world = world_of(CORRIDOR, objects=[('banana', (3, 1))])
    memory = AgentMemory(world.shape)
    memory.update(view(world, 4, stamp_ns=7_000_000_123))
    assert memory.objects[1] == RememberedObject(1, 'banana', (3, 1), True, 'fruit', 4,
                                                 7_000_000_123, False)
    # A refreshed sighting is kept but is no change (it happens at nearly every step).
    assert not memory.update(view(world, 4, stamp_ns=8_000_000_000))
    assert memory.objects[1].last_seen_ns == 8_000_000_000
    assert memory.update(view(world, 5)) is False and memory.objects[1].last_seen_step == 5
    assert memory.objects[1].last_seen_ns == 0  # an observation without a stamp says 0


def test_an_object_seen_elsewhere_moves_there():
    world = world_of(CORRIDOR, objects=[('banana', (3, 1))])
    memory = AgentMemory(world.shape)
    memory.update(view(world, 0))
    banana = world.objects[1]
    assert memory.update(view(world, 1, objects=[moved(banana, (4, 1))]))
    assert memory.objects[1].cell == (4, 1) and not memory.objects[1].gone
    assert memory.objects[1].last_seen_step == 1


def test_a_movable_object_missing_from_its_seen_cell_is_gone_not_deleted():
    world = world_of(CORRIDOR, objects=[('banana', (3, 1))])
    memory = AgentMemory(world.shape)
    memory.update(view(world, 2, stamp_ns=5))
    assert memory.update(view(world, 3, objects=[]))  # gone is a change
    banana = memory.objects[1]
    assert banana.gone and banana.cell == (3, 1)
    assert (banana.last_seen_step, banana.last_seen_ns) == (2, 5)  # the last sighting kept
    assert not memory.update(view(world, 4, objects=[]))  # still gone: nothing new
    assert memory.objects_named(['banana']) == [memory.objects[1]]
    assert memory.objects_named(['banana'], include_gone=False) == []
    assert not stop_when_seen(['fruit'])(memory)  # gone: the robot does not know where it is


def test_gone_is_cleared_when_the_object_is_seen_again_there_or_elsewhere():
    world = world_of(CORRIDOR, objects=[('banana', (3, 1))])
    memory = AgentMemory(world.shape)
    memory.update(view(world, 0))
    banana = world.objects[1]
    memory.update(view(world, 1, objects=[]))
    assert memory.update(view(world, 2))
    assert not memory.objects[1].gone and memory.objects[1].last_seen_step == 2
    memory.update(view(world, 3, objects=[]))
    assert memory.update(view(world, 4, objects=[moved(banana, (2, 1))]))
    assert memory.objects[1] == RememberedObject(1, 'banana', (2, 1), True, 'fruit', 4, 0,
                                                 False)
    assert stop_when_seen(['banana'])(memory)


def test_furniture_is_never_gone():
    world = world_of('######\n#R.+.#\n######', objects=[('sofa', (3, 1))])
    memory = AgentMemory(world.shape)
    memory.update(view(world, 0))
    # Even an observation that shows its cell free without it (a sofa cannot go).
    memory.update(view(world, 1, objects=[], free=[(1, 1), (2, 1), (3, 1), (4, 1)]))
    assert not memory.objects[1].gone


def test_an_object_hidden_behind_a_wall_is_not_gone():
    world = world_of(TWO_ROOMS, objects=[('banana', (6, 2))])
    memory = AgentMemory(world.shape)
    seen_from_there = SimpleNamespace(id=1, name='banana', cell=(6, 2), movable=True,
                                      category='fruit')
    memory.update(view(world, 0, objects=[seen_from_there], free=[(1, 2), (6, 2)]))
    assert not world.observe().objects, 'the banana must be out of sight from the spawn'
    memory.update(world.move(Direction.RIGHT).observation)
    assert memory.known()[2, 4] and not memory.known()[2, 5]
    assert not memory.objects[1].gone  # its cell is not in view: no evidence


def test_the_held_object_is_never_gone():
    world = world_of(CORRIDOR, objects=[('banana', (2, 1))])
    memory = AgentMemory(world.shape)
    world.move(Direction.RIGHT)
    assert world.pickup('banana').success
    memory.update(world.move(Direction.RIGHT).observation)
    memory.update(world.move(Direction.RIGHT).observation)
    assert not memory.objects[1].gone and memory.objects[1].cell == world.robot


def test_seen_step_records_when_each_cell_was_last_seen():
    world = world_of(CORRIDOR)
    memory = AgentMemory(world.shape)
    assert memory.seen_step.dtype == np.int32 and (memory.seen_step == -1).all()
    memory.update(world.observe())
    first = memory.known().copy()
    assert (memory.seen_step[first] == 0).all() and (memory.seen_step[~first] == -1).all()
    for _ in range(4):
        memory.update(world.move(Direction.RIGHT).observation)
    seen_now = world.visible_cells()
    assert (memory.seen_step[seen_now[:, 1], seen_now[:, 0]] == 4).all()
    assert memory.seen_step[1, 1] == 3  # last seen from (4, 1); 4 cells from (5, 1)
    assert memory.seen_step.max() == 4


def test_map_cells_update_both_ways_a_closed_door_and_back():
    world = world_of(CORRIDOR)
    memory = AgentMemory(world.shape)
    memory.update(view(world, 0))
    assert memory.occupancy[1, 3] == FREE
    assert memory.update(view(world, 1, occupied=[(3, 1)]))  # the door closes
    assert memory.occupancy[1, 3] == OCCUPIED and memory.seen_step[1, 3] == 1
    version = memory.map_version
    assert memory.update(view(world, 2))  # and opens again
    assert memory.occupancy[1, 3] == FREE and memory.map_version != version
    assert memory.mark_blocked((2, 1)) and memory.occupancy[1, 2] == OCCUPIED
    assert memory.update(view(world, 3)) and memory.occupancy[1, 2] == FREE
