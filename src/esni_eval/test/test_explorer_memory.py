from esni_core.grid import Direction
from esni_explorer.memory import AgentMemory, FREE, OCCUPIED, RememberedObject, UNKNOWN
from grids import rooms_world, world_of
import numpy as np
import pytest


def truth(world):
    return np.where(world.walkable, FREE, OCCUPIED)


def test_first_observation_fills_seen_cells_and_counts_the_start_as_visited():
    world = rooms_world()
    memory = AgentMemory(world.shape)
    assert (memory.occupancy == UNKNOWN).all()
    assert memory.update(world.observe())
    seen = world.visible_cells()
    known = memory.known()
    assert known.sum() == len(seen)
    assert known[seen[:, 1], seen[:, 0]].all()
    assert (memory.occupancy[known] == truth(world)[known]).all()
    assert memory.visits.sum() == 1 and memory.visits[world.robot[1], world.robot[0]] == 1
    assert memory.occupancy.dtype == np.int8 and memory.visits.dtype == np.int32


def test_visits_count_steps_not_repeated_or_refused_observations():
    world = world_of('#####\n#R..#\n#####')
    memory = AgentMemory(world.shape)
    memory.update(world.observe())
    assert not memory.update(world.observe())  # the same observation again: nothing new
    memory.update(world.move(Direction.RIGHT).observation)
    refused = world.move(Direction.UP)
    assert not refused.success
    memory.update(refused.observation)
    memory.update(world.move(Direction.LEFT).observation)
    memory.update(world.move(Direction.RIGHT).observation)
    assert memory.visits[1, 1] == 2 and memory.visits[1, 2] == 2 and memory.visits[1, 3] == 0


def test_objects_are_remembered_where_last_seen():
    world = world_of('#######\n#R.*..#\n#######', objects=[('banana', (3, 1))])
    memory = AgentMemory(world.shape)
    memory.update(world.observe())
    assert memory.objects == {1: RememberedObject(1, 'banana', (3, 1), True, 'fruit')}
    world.move(Direction.RIGHT)
    assert world.pickup('banana').success
    assert memory.update(world.move(Direction.RIGHT).observation)
    assert memory.objects[1].cell == (3, 1)
    assert memory.update(world.move(Direction.RIGHT).observation)
    assert memory.objects[1].cell == (4, 1)
    assert [o.name for o in memory.objects_named(['fruit'])] == ['banana']
    assert memory.objects_named(['apple']) == []


def test_furniture_is_occupied_and_known_as_an_object():
    world = world_of('######\n#R.+.#\n######', objects=[('sofa', (3, 1))])
    memory = AgentMemory(world.shape)
    memory.update(world.observe())
    assert memory.occupancy[1, 3] == OCCUPIED
    assert memory.objects[1].name == 'sofa' and not memory.objects[1].movable


def test_a_lower_step_means_a_reset_and_clears_the_memory():
    world = rooms_world()
    memory = AgentMemory(world.shape)
    memory.update(world.observe())
    for direction in (Direction.LEFT, Direction.LEFT, Direction.UP):
        memory.update(world.move(direction).observation)
    before = memory.known().sum()
    world.reset()
    assert memory.update(world.observe())
    assert memory.resets == 1
    assert memory.visits.sum() == 1 and memory.known().sum() < before


class Stamped:
    """An observation of the pure World with the sim node's ``world_began`` stamp [ns]."""

    def __init__(self, observation, world_began: int):
        self._observation = observation
        self.world_began = world_began

    def __getattr__(self, name):
        return getattr(self._observation, name)


def test_an_observation_of_another_world_clears_the_memory_even_at_a_later_step():
    world = rooms_world()
    memory = AgentMemory(world.shape)
    memory.update(Stamped(world.observe(), 1))
    memory.update(Stamped(world.move(Direction.LEFT).observation, 1))
    world.reset()
    for direction in (Direction.LEFT, Direction.LEFT):
        world.move(direction)
    assert world.step_count >= memory.last_step  # the steps alone would not show a reset
    assert memory.update(Stamped(world.observe(), 2))
    assert memory.resets == 1 and memory.world_began == 2
    assert memory.visits.sum() == 1


def test_an_older_step_of_the_same_world_is_ignored_not_a_reset():
    world = rooms_world()
    memory = AgentMemory(world.shape)
    first = Stamped(world.observe(), 1)
    memory.update(first)
    memory.update(Stamped(world.move(Direction.LEFT).observation, 1))
    known, visits = memory.known().sum(), memory.visits.sum()
    assert not memory.update(first)
    assert memory.resets == 0 and memory.last_step == 1
    assert (memory.known().sum(), memory.visits.sum()) == (known, visits)


def test_two_memories_that_saw_the_same_never_share_a_map_version():
    # The explorer skips publishing and saving when the version has not changed: a new
    # memory (another world) whose first view matched the old one's would never be published
    # (a soak saw the navigator keep the previous home's map for seconds).
    versions = []
    for _ in range(3):
        world = rooms_world()
        memory = AgentMemory(world.shape)
        memory.update(world.observe())
        versions.append(memory.map_version)
    assert len(set(versions)) == 3


def test_fractions_and_frontier():
    memory = AgentMemory((3, 4))

    class Obs:
        step, robot, shape = 0, (0, 0), (3, 4)
        free_cells = np.array([[0, 0], [1, 0], [0, 1]])
        occupied_cells = np.array([[2, 0]])
        objects = []

    memory.update(Obs)
    assert memory.frontier_cells() == [(1, 0), (0, 1)]
    assert memory.visited_fraction() == pytest.approx(1 / 3)
    assert memory.seen_fraction() == pytest.approx(4 / 12)
    true_walkable = np.ones((3, 4), dtype=bool)
    assert memory.visited_fraction(true_walkable) == pytest.approx(1 / 12)
    assert memory.seen_fraction(true_walkable) == pytest.approx(3 / 12)
    assert memory.mark_blocked((1, 1)) and not memory.mark_blocked((1, 1))
    assert not memory.mark_blocked((9, 9))
    assert memory.frontier_cells() == [(0, 1)]  # (1, 0) has no unknown neighbour left
    assert memory.walkable().sum() == 3


def test_shape_mismatch_is_a_value_error():
    world = rooms_world()
    with pytest.raises(ValueError, match='observation of a 18x10 grid given to a memory of 4x3'):
        AgentMemory((3, 4)).update(world.observe())
    with pytest.raises(ValueError, match='must be'):
        AgentMemory((0, 4))
