"""
Exploration on awkward homes, pure (World, no rclpy): islands, huge budgets, big maps.

A home with a region the robot cannot reach is accepted by the loader (esni_core); here
every strategy must still finish (``complete``) after visiting or seeing all it can reach,
with a step budget of 2**32-1 that must not make it hang, and never remember an object it
could not have seen. A 150x150 open home is explored to the end by the default strategy.
"""

from esni_core.grid import bfs_distances
from esni_core.knowledge import load_knowledge_base
from esni_explorer.exploration import explore
from esni_explorer.strategies import make_strategy, STRATEGIES
from esni_sim.world import World
from grids import home_from_ascii
import numpy as np
import pytest

KB = load_knowledge_base()
HUGE = 2 ** 32 - 1

# The right half is walled off: its cells and the banana on them cannot be reached, and a
# radius-3 sensor cannot see through the double wall.
ISLAND = """
##############
#.....##.....#
#.....##.....#
#.....##.....#
#R....##.....#
##############
"""


@pytest.mark.parametrize('name', STRATEGIES)
def test_an_unreachable_region_ends_the_exploration_without_it(name):
    world = World(home_from_ascii(ISLAND, [('banana', (10, 2)), ('apple', (3, 3))]), KB, 3.0)
    reachable = bfs_distances(world.walkable, world.robot) >= 0
    outcome = explore(world, make_strategy(name, 0), HUGE)
    assert outcome.complete, (name, outcome.steps)
    assert outcome.steps < 20 * int(reachable.sum()), outcome.steps
    memory = outcome.memory
    assert (memory.occupancy[~reachable & ~world.home.walls] == -1).all(), 'saw the island'
    names = {o.name for o in memory.objects.values()}
    assert 'apple' in names and 'banana' not in names
    if name != 'frontier':  # frontier only needs to see every reachable cell
        assert (memory.visits[reachable] > 0).all()


def test_a_robot_walled_in_on_its_cell_finishes_at_once():
    world = World(home_from_ascii('###\n#R#\n###'), KB, 3.0)
    for name in STRATEGIES:
        outcome = explore(world, make_strategy(name, 0), HUGE)
        assert outcome.complete and outcome.steps == 0, name


def test_a_big_open_home_is_explored_to_the_end():
    size = 150
    art = '\n'.join(['#' * size] + ['#' + '.' * (size - 2) + '#'] * (size - 3)
                    + ['#R' + '.' * (size - 3) + '#', '#' * size])
    world = World(home_from_ascii(art), KB, 3.0)
    outcome = explore(world, make_strategy('frontier', 0), HUGE)
    assert outcome.complete
    assert int((outcome.memory.occupancy == 0).sum()) == int(np.sum(world.walkable))
    assert world.step_count == outcome.steps
    print(f'{size}x{size}: {outcome.steps} steps')
