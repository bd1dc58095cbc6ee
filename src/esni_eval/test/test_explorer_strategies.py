import json
import pathlib

from esni_core.grid import step
from esni_core.homes import BUILTIN_HOMES
from esni_eval.exploration_experiment import reachable_cells
from esni_explorer.exploration import explore
from esni_explorer.memory import AgentMemory
from esni_explorer.strategies import make_strategy, STRATEGIES
from esni_sim.world import World
from grids import KB, MAZE, OPEN, rooms_world, world_of
import numpy as np
import pytest

BENCH_RESULTS = pathlib.Path(__file__).resolve().parents[3] / 'bench' / 'results' / \
    'explorer.json'


def bench_steps(home: str, strategy: str) -> list:
    """Return the steps to 100 % visited per seed in the committed explorer bench result."""
    rows = json.loads(BENCH_RESULTS.read_text())['results']
    return next(row for row in rows if (row['home'], row['strategy']) == (home, strategy))[
        'steps_to_100_visited_each']


HAND_MADE = {'rooms': lambda: rooms_world(), 'maze': lambda: world_of(MAZE),
             'open': lambda: world_of(OPEN)}


def walking_value_run(world, seed, max_steps):
    """Drive walking_value by hand, checking every move against the paper's rule."""
    strategy = make_strategy('walking_value', seed)
    memory = AgentMemory(world.shape)
    memory.update(world.observe())
    cells = [world.robot]
    for _ in range(max_steps):
        robot = world.robot
        # The robot knows its 4 neighbours (radius >= 1): its legal moves are the true ones.
        legal = {d: step(robot, d) for d, _ in strategy.legal_moves(memory, robot)}
        true_legal = {d: c for d, c in ((d, step(robot, d)) for d in legal)
                      if world.walkable[c[1], c[0]]}
        assert legal == true_legal
        values_before = memory.visits.copy()
        direction = strategy.next_move(memory, robot)
        if direction is None:
            break
        assert direction in legal
        lowest = min(values_before[c[1], c[0]] for c in legal.values())
        target = legal[direction]
        assert values_before[target[1], target[0]] == lowest, 'not the lowest walking value'
        result = world.move(direction)
        assert result.success
        memory.update(result.observation)
        assert memory.visits[target[1], target[0]] == values_before[target[1], target[0]] + 1
        cells.append(world.robot)
    return cells, memory


@pytest.mark.parametrize('name', sorted(HAND_MADE))
def test_walking_value_follows_the_papers_rule_step_by_step(name):
    world = HAND_MADE[name]()
    reachable = reachable_cells(world)
    cells, memory = walking_value_run(world, seed=3, max_steps=40 * int(reachable.sum()))
    # It stops exactly when every reachable walkable cell has been visited.
    assert (memory.visited() == reachable).all()
    assert len(set(cells)) == reachable.sum()
    assert cells[-1] not in cells[:-1]  # the last move reached the last unvisited cell


def test_walking_value_breaks_ties_at_random_with_the_seed():
    runs = {}
    for seed in (0, 1, 2, 0):
        world = world_of(OPEN)
        runs.setdefault(seed, []).append(explore(world, make_strategy('walking_value', seed),
                                                 30).trajectory)
    assert runs[0][0] == runs[0][1]
    assert runs[0][0] != runs[1][0] or runs[0][0] != runs[2][0]


@pytest.mark.parametrize('name', STRATEGIES)
@pytest.mark.parametrize('home', sorted(HAND_MADE))
def test_every_strategy_completes_hand_made_homes(name, home):
    world = HAND_MADE[home]()
    reachable = reachable_cells(world)
    result = explore(world, make_strategy(name, 0), 40 * int(reachable.sum()))
    assert result.complete
    memory = result.memory
    assert (memory.walkable() == reachable).all()  # every reachable cell seen, no other
    if name != 'frontier':
        assert (memory.visited() == reachable).all()


@pytest.mark.parametrize('name', STRATEGIES)
def test_strategies_work_blind_by_bumping_into_walls(name):
    # Radius 0.5: the robot sees only its own cell, learns walls from refused moves.
    world = world_of(MAZE, sensor_radius=0.5)
    reachable = reachable_cells(world)
    result = explore(world, make_strategy(name, 1), 100 * int(reachable.sum()))
    assert result.complete and result.refused > 0
    assert (result.memory.visited() == reachable).all()


@pytest.mark.parametrize('home', BUILTIN_HOMES)
def test_nearest_unvisited_visits_every_reachable_cell_of_the_built_in_homes(home):
    world = World.load(home, KB)
    reachable = reachable_cells(world)
    n = int(reachable.sum())
    result = explore(world, make_strategy('nearest_unvisited', 0), 3 * n)
    assert result.complete
    assert (result.memory.visited() == reachable).all()
    assert result.visited_fraction == 1.0
    # The target (bench/explorer_bench.py measures 20 seeds): at most 1.10 x N; and
    # exactly seed 0's steps in the committed bench result (test_bench_figures.py: all seeds).
    assert result.steps <= 1.10 * n
    assert result.steps == bench_steps(home, 'nearest_unvisited')[0]


@pytest.mark.parametrize('home', BUILTIN_HOMES)
def test_frontier_sees_every_reachable_cell_of_the_built_in_homes(home):
    world = World.load(home, KB)
    reachable = reachable_cells(world)
    result = explore(world, make_strategy('frontier', 0), 3 * int(reachable.sum()))
    assert result.complete
    assert (result.memory.walkable() == reachable).all()
    assert result.steps < reachable.sum()


def test_unknown_strategy_names_the_known_ones():
    with pytest.raises(ValueError, match="unknown strategy 'spiral': use one of walking_value, "
                       'nearest_unvisited, frontier'):
        make_strategy('spiral')


def test_strategies_do_not_depend_on_the_step_budget():
    # The experiment's premise: a run of K steps is the prefix of any longer run.
    for name in STRATEGIES:
        long = explore(rooms_world(), make_strategy(name, 5), 500).trajectory
        for k in (0, 1, 7, 60):
            assert explore(rooms_world(), make_strategy(name, 5), k).trajectory == long[:k + 1]


def test_no_move_when_enclosed():
    world = world_of('###\n#R#\n###')
    for name in STRATEGIES:
        result = explore(world, make_strategy(name), 10)
        assert result.steps == 0 and result.complete
    assert np.count_nonzero(result.memory.visited()) == 1
