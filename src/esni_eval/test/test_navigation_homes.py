"""The planners on the built-in homes: valid paths, A* optimal, and the paper's example."""

from esni_core.grid import bfs_distances
from esni_core.home_io import load_home
from esni_core.homes import BUILTIN_HOMES
from esni_core.knowledge import load_knowledge_base
from esni_eval.navigation_evaluation import evaluate_pairs, EVALUATED, known_home, sample_pairs
from esni_navigator.planners import path_problem, plan_on
from esni_navigator.targets import resolve
import numpy as np
import pytest

KB = load_knowledge_base()
_KNOWN = {}


def known(name, sections='ground_truth'):
    if (name, sections) not in _KNOWN:
        _KNOWN[name, sections] = known_home(load_home(name, KB), KB, sections)
    return _KNOWN[name, sections]


@pytest.mark.parametrize('home', BUILTIN_HOMES)
def test_astar_is_optimal_and_every_path_valid_on_sampled_pairs(home):
    data = known(home)
    free = np.argwhere(data.walkable)
    rng = np.random.default_rng(7)
    for _ in range(60):
        (sy, sx), (gy, gx) = free[rng.choice(len(free), size=2)]
        start, goal = (int(sx), int(sy)), (int(gx), int(gy))
        optimum = int(bfs_distances(data.walkable, start)[goal[1], goal[0]])
        assert optimum >= 0  # the built-in homes are connected
        for planner, choice in (('astar', 'shortest'), ('esni', 'shortest'),
                                ('esni', 'first')):
            result = plan_on(planner, data.walkable, data.layout, start, goal, choice)
            assert not path_problem(data.walkable, result.path, start, goal)
            assert result.length >= optimum
            if planner == 'astar':
                assert result.length == optimum


@pytest.mark.parametrize('home,sections', [('paper', 'ground_truth'), ('flat', 'ground_truth'),
                                           ('house', 'ground_truth'), ('paper', 'rooms'),
                                           ('paper', 'voting')])
def test_every_reachable_target_is_reached(home, sections):
    data = known(home, sections)
    report = evaluate_pairs(data, sample_pairs(data, 60, seed=3), EVALUATED)
    assert report['reachable'] == 60
    for planner, summary in report['planners'].items():
        assert summary['success_rate'] == 1.0, (planner, summary['failures'])
        assert summary['length_ratio_mean'] >= 1.0
    assert report['planners']['astar']['length_ratio_max'] == 1.0


def test_the_papers_example_bedroom_kitchen_studio_balcony():
    # "There are guests in the balcony, can you carry some fruits": from the bedroom to the
    # apple in the kitchen, then on to the balcony. The paper's trajectory: current cell ->
    # b1 (bedroom/kitchen) -> apple -> b2 (kitchen/studio) -> b3 (studio/balcony).
    data = known('paper')
    robot = (5, 20)
    assert data.layout.section_of(robot) == 'bedroom'
    apple = resolve('object', data.walkable, data.layout, data.objects, robot, name='apple')
    first = plan_on('esni', data.walkable, data.layout, robot, apple.cell)
    assert first.section_path == ['bedroom', 'kitchen']
    balcony = resolve('section', data.walkable, data.layout, data.objects, apple.cell,
                      name='balcony', section_goal='nearest')
    second = plan_on('esni', data.walkable, data.layout, apple.cell, balcony.cell)
    assert second.section_path == ['kitchen', 'studio', 'balcony']
    route = first.section_path + second.section_path[1:]
    assert route == ['bedroom', 'kitchen', 'studio', 'balcony']
    # Waypoints are boundary points of the right pairs of sections, in order.
    pairs = [('bedroom', 'kitchen'), ('kitchen', 'studio'), ('studio', 'balcony')]
    waypoints = first.waypoints + second.waypoints
    for (a, b), (p, q) in zip(pairs, zip(waypoints[::2], waypoints[1::2])):
        assert data.layout.section_of(p) == a and data.layout.section_of(q) == b
        assert abs(p[0] - q[0]) + abs(p[1] - q[1]) == 1
    for result, start, goal in ((first, robot, apple.cell), (second, apple.cell, balcony.cell)):
        assert not path_problem(data.walkable, result.path, start, goal)
        assert result.length == bfs_distances(data.walkable, start)[goal[1], goal[0]]
    # With the default (well-inside) balcony goal the two fewest-hops section paths tie
    # (37 moves each): the name order decides, through the bedroom.
    inside = resolve('section', data.walkable, data.layout, data.objects, apple.cell,
                     name='balcony')
    tie = plan_on('esni', data.walkable, data.layout, apple.cell, inside.cell)
    assert tie.section_path in (['kitchen', 'bedroom', 'balcony'],
                                ['kitchen', 'studio', 'balcony'])
    assert tie.length == bfs_distances(data.walkable, apple.cell)[inside.cell[1],
                                                                  inside.cell[0]]
