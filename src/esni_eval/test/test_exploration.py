from esni_core.grid import Direction
from esni_core.homes import BUILTIN_HOMES
from esni_explorer.exploration import explore, stop_when_seen
from esni_explorer.memory import AgentMemory, FREE, OCCUPIED, UNKNOWN
from esni_explorer.strategies import make_strategy, STRATEGIES
from esni_sim.world import World
from grids import KB, rooms_world
import numpy as np
import pytest


def visible_union(world, trajectory):
    seen = np.zeros(world.shape, dtype=bool)
    for cell in set(trajectory):
        cells = world.visible_cells(cell)
        seen[cells[:, 1], cells[:, 0]] = True
    return seen


@pytest.mark.parametrize('name', STRATEGIES)
@pytest.mark.parametrize('home, steps', [('paper', 400), ('flat', 120), ('house', 300)])
def test_the_map_holds_only_cells_the_robot_could_see(home, steps, name):
    world = World.load(home, KB)
    result = explore(world, make_strategy(name, 2), steps)
    memory = result.memory
    known = memory.known()
    assert not (known & ~visible_union(world, result.trajectory)).any()
    truth = np.where(world.walkable, FREE, OCCUPIED)
    assert (memory.occupancy[known] == truth[known]).all()
    assert set(np.unique(memory.occupancy)) <= {UNKNOWN, FREE, OCCUPIED}
    assert (memory.visited() <= memory.walkable()).all()
    for obj in memory.objects.values():
        assert world.objects[obj.id].cell == obj.cell and known[obj.cell[1], obj.cell[0]]


def test_trajectory_is_a_walk_over_walkable_cells_and_counts_steps():
    world = rooms_world()
    result = explore(world, make_strategy('walking_value', 0), 75)
    assert result.steps == 75 == world.step_count and not result.complete
    assert len(result.trajectory) == 76 and result.trajectory[-1] == world.robot
    for a, b in zip(result.trajectory, result.trajectory[1:]):
        assert abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1
        assert world.walkable[b[1], b[0]]
    visits = np.zeros(world.shape, dtype=np.int32)
    for x, y in result.trajectory:
        visits[y, x] += 1
    assert (result.memory.visits == visits).all()  # walking values = times stood on a cell


def test_stop_when_seen_ends_as_soon_as_the_object_is_remembered():
    world = rooms_world()
    result = explore(world, make_strategy('nearest_unvisited', 0), 1000,
                     stop=stop_when_seen(['fruit']))  # a category: the banana
    assert result.target_seen and result.stopped and not result.complete
    shorter = explore(rooms_world(), make_strategy('nearest_unvisited', 0), result.steps - 1,
                      stop=stop_when_seen(['banana']))
    assert not shorter.target_seen
    assert stop_when_seen(['', ' ']) is None


def test_on_step_can_stop_and_sees_every_step():
    seen = []
    result = explore(rooms_world(), make_strategy('frontier', 0), 100,
                     on_step=lambda step, memory, move: seen.append(step) or step == 7)
    assert seen == list(range(8)) and result.steps == 7 and result.stopped


def test_memory_and_strategy_carry_over_between_runs():
    world = rooms_world()
    strategy = make_strategy('nearest_unvisited', 0)
    first = explore(world, strategy, 30)
    second = explore(world, strategy, 1000, memory=first.memory)
    assert second.memory is first.memory and second.complete
    whole = explore(rooms_world(), make_strategy('nearest_unvisited', 0), 1000)
    assert first.trajectory + second.trajectory[1:] == whole.trajectory


def test_refused_moves_are_learned_as_walls():
    world = World(rooms_world().home, KB, sensor_radius=0.5)
    world.move(Direction.UP)
    result = explore(world, make_strategy('walking_value', 0), 50)
    assert result.refused > 0 and result.messages and 'is a wall' in result.messages[0]
    assert result.steps == 50 and world.step_count == 51 - result.refused


def test_zero_steps_and_a_negative_budget():
    result = explore(rooms_world(), make_strategy('walking_value'), 0)
    assert result.steps == 0 and len(result.trajectory) == 1
    assert result.visited_fraction == pytest.approx(1 / result.memory.walkable().sum())
    with pytest.raises(ValueError, match='max_steps must be >= 0, got -1'):
        explore(rooms_world(), make_strategy('walking_value'), -1)


def test_memory_shape_comes_from_the_observation():
    world = World.load(BUILTIN_HOMES[0], KB)
    result = explore(world, make_strategy('frontier'), 1)
    assert isinstance(result.memory, AgentMemory) and result.memory.shape == world.shape
