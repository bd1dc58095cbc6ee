"""The esni and astar planners: valid paths, optimality, waypoint choice, errors."""

from esni_core.grid import bfs_distances
from esni_core.synthetic import rooms_home
from esni_navigator.errors import ErrorCode, PlanningError
from esni_navigator.planners import (_cut_loops, manhattan_leg, path_problem, plan, plan_on,
                                     PLANNERS)
from esni_navigator.search import spread_labels
from esni_navigator.sections import SectionLayout
from helpers import adjacency_graph, ascii_grid, random_labelled_grid
from hypothesis import given, settings, strategies as st
import networkx as nx
import numpy as np
import pytest

# Two rooms joined by a door at the bottom (found first in boundary order, row-major from
# y = 0) and one at the top: from the top of A to the top of B the first-found door is a
# long detour.
TWO_DOORS = [
    '###########',
    '#AAAA.BBBB#',
    '#AAAA#BBBB#',
    '#AAAA#BBBB#',
    '#AAAA#BBBB#',
    '#AAAA.BBBB#',
    '###########',
]


def layout_of(walkable, labels, names):
    graph = adjacency_graph(spread_labels(labels, walkable), names, walkable)
    return SectionLayout(walkable, labels, names, graph)


def assert_valid(walkable, result, start, goal):
    problem = path_problem(walkable, result.path, start, goal)
    assert not problem, problem
    assert result.length == len(result.path) - 1


def test_esni_picks_the_door_that_makes_the_route_shortest():
    walkable, labels, names = ascii_grid(TWO_DOORS)
    layout = layout_of(walkable, labels, names)
    start, goal = (1, 5), (9, 5)
    shortest = plan_on('esni', walkable, layout, start, goal)
    first = plan_on('esni', walkable, layout, start, goal, choice='first')
    for result in (shortest, first):
        assert_valid(walkable, result, start, goal)
        assert result.section_path == ['a', 'b']
    # The lower door (row y = 1) is the first boundary point; the upper one is shorter.
    assert first.waypoints[0][1] == 1
    assert shortest.waypoints[0][1] == 5
    assert shortest.length == 8 < first.length
    assert shortest.length == bfs_distances(walkable, start)[goal[1], goal[0]]


def test_esni_plans_through_intermediate_sections_in_bfs_order():
    rows = ['##########',
            '#AAA#CCCC#',
            '#AAA.CCCC#',
            '#AAA#CCCC#',
            '##.####.##',
            '#BBBBBBBB#',
            '##########']
    walkable, labels, names = ascii_grid(rows)
    layout = layout_of(walkable, labels, names)
    result = plan_on('esni', walkable, layout, (1, 1), (8, 5))
    assert_valid(walkable, result, (1, 1), (8, 5))
    # b touches a (door (2, 2)) and c (door (7, 2)); a touches c (door (4, 4)).
    assert result.section_path == ['b', 'c']
    assert len(result.waypoints) == 2


def test_blocked_manhattan_leg_goes_round_furniture_inside_the_section():
    rows = ['#######',
            '#AAAAA#',
            '#AfffA#',
            '#AAfAA#',
            '#######']
    walkable, labels, names = ascii_grid(rows)
    layout = layout_of(walkable, labels, names)
    result = plan_on('esni', walkable, layout, (2, 1), (3, 3))
    assert_valid(walkable, result, (2, 1), (3, 3))
    assert result.length == bfs_distances(walkable, (2, 1))[3, 3] == 5


def test_section_split_in_two_searches_that_layer_on_the_whole_map():
    # Section a has two parts; the start part reaches b's door only through section c.
    rows = ['#######',
            '#AA#AB#',
            '#AA#A##',
            '#ACCA##',
            '#######']
    walkable, labels, names = ascii_grid(rows)
    layout = layout_of(walkable, labels, names)
    result = plan_on('esni', walkable, layout, (1, 3), (5, 3))
    assert_valid(walkable, result, (1, 3), (5, 3))
    assert result.section_path == ['a', 'b']
    assert any('whole known map' in note for note in result.notes)
    assert result.length == bfs_distances(walkable, (1, 3))[3, 5]


def test_goal_in_the_start_section_and_start_equals_goal():
    walkable, labels, names = ascii_grid(TWO_DOORS)
    layout = layout_of(walkable, labels, names)
    result = plan_on('esni', walkable, layout, (1, 1), (4, 5))
    assert result.section_path == ['a'] and result.waypoints == [] and result.length == 7
    same = plan_on('esni', walkable, layout, (2, 2), (2, 2))
    assert same.path == [(2, 2)] and same.length == 0
    assert plan_on('astar', walkable, None, (2, 2), (2, 2)).path == [(2, 2)]


def test_no_section_path_falls_back_to_astar_with_a_note():
    walkable, labels, names = ascii_grid(TWO_DOORS)
    layout = SectionLayout(walkable, labels, names, nx.Graph([('a', 'a')]))
    layout.graph.add_node('b')
    result = plan_on('esni', walkable, layout, (1, 1), (9, 1))
    assert_valid(walkable, result, (1, 1), (9, 1))
    assert result.planner == 'esni' and any('A*' in note for note in result.notes)


def test_errors_carry_the_action_codes_and_name_the_cell():
    walkable, labels, names = ascii_grid(TWO_DOORS)
    graph = adjacency_graph(labels, names, walkable)
    cases = [
        (('dijkstra', (1, 1), (2, 2)), ErrorCode.UNKNOWN_PLANNER, 'dijkstra'),
        (('esni', (1, 1), (20, 2)), ErrorCode.INVALID_GOAL, '(20, 2)'),
        (('esni', (1, 1), (5, 3)), ErrorCode.INVALID_GOAL, '(5, 3)'),
        (('astar', (0, 0), (2, 2)), ErrorCode.UNREACHABLE, '(0, 0)'),
    ]
    for (planner, start, goal), code, text in cases:
        with pytest.raises(PlanningError) as error:
            plan(planner, walkable, labels, names, graph, start, goal)
        assert error.value.code == code and text in error.value.message
    with pytest.raises(PlanningError) as error:
        plan('esni', walkable, None, None, None, (1, 1), (2, 2))
    assert error.value.code == ErrorCode.NO_MAP
    closed = walkable.copy()
    closed[1, 5] = closed[5, 5] = False  # shut both doors
    for planner in PLANNERS:
        with pytest.raises(PlanningError) as error:
            plan(planner, closed, labels, names, graph, (1, 1), (9, 1))
        assert error.value.code == ErrorCode.UNREACHABLE and '(9, 1)' in error.value.message


def test_manhattan_leg_and_cut_loops():
    walkable = np.ones((3, 3), dtype=bool)
    assert manhattan_leg(walkable, (0, 0), (2, 1)) == [(0, 0), (1, 0), (2, 0), (2, 1)]
    walkable[0, 1] = False
    assert manhattan_leg(walkable, (0, 0), (2, 1)) == [(0, 0), (0, 1), (1, 1), (2, 1)]
    walkable[1, 0] = False
    assert manhattan_leg(walkable, (0, 0), (2, 1)) is None
    assert _cut_loops([(0, 0), (1, 0), (1, 1), (0, 1), (0, 0), (0, -1)]) == [(0, 0), (0, -1)]
    assert _cut_loops([(0, 0), (1, 0), (2, 0), (1, 0), (1, 1)]) == [(0, 0), (1, 0), (1, 1)]


def check_all_planners(walkable, layout, start, goal):
    optimum = bfs_distances(walkable, start)[goal[1], goal[0]]
    if optimum < 0:
        for planner in PLANNERS:
            with pytest.raises(PlanningError) as error:
                plan_on(planner, walkable, layout, start, goal)
            assert error.value.code == ErrorCode.UNREACHABLE
        return
    results = {planner: plan_on(planner, walkable, layout, start, goal)
               for planner in PLANNERS}
    results['first'] = plan_on('esni', walkable, layout, start, goal, choice='first')
    for result in results.values():
        assert_valid(walkable, result, start, goal)
    assert results['astar'].length == optimum
    assert results['esni'].length >= optimum
    for name in ('esni', 'first'):
        if not results[name].notes:
            assert results[name].length <= results[name].route_length
    if not results['esni'].notes and not results['first'].notes:
        # The waypoint choice: the route through the chosen boundary points is never longer
        # than through the first-found ones (cutting loops may shorten either afterwards).
        assert results['esni'].route_length <= results['first'].route_length


@given(st.integers(0, 100_000), st.integers(0, 3))
@settings(max_examples=40, deadline=None)
def test_random_rooms_every_path_valid_astar_optimal_esni_beats_first(seed, furniture):
    home = rooms_home(36, 28, seed, max_room=12, furniture=furniture * 0.04)
    walkable = home.walkable
    layout = layout_of(walkable, home.labels, home.names)
    free = np.argwhere(walkable)
    rng = np.random.default_rng(seed)
    for _ in range(4):
        (sy, sx), (gy, gx) = free[rng.choice(len(free), size=2)]
        check_all_planners(walkable, layout, (int(sx), int(sy)), (int(gx), int(gy)))


@given(st.integers(0, 100_000), st.floats(0.0, 0.45), st.integers(1, 7))
@settings(max_examples=60, deadline=None)
def test_random_grids_with_ragged_sections_every_path_valid(seed, wall_fraction, sections):
    walkable, labels, names = random_labelled_grid(seed, 14, 11, wall_fraction, sections)
    if walkable.sum() < 2:
        return
    layout = layout_of(walkable, labels, names)
    free = np.argwhere(walkable)
    rng = np.random.default_rng(seed)
    for _ in range(4):
        (sy, sx), (gy, gx) = free[rng.choice(len(free), size=2)]
        check_all_planners(walkable, layout, (int(sx), int(sy)), (int(gx), int(gy)))
