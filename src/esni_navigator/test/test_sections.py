"""Section of a cell, BFS section path, crossings and the flat searches."""

from esni_core.grid import bfs_distances
from esni_navigator.errors import ErrorCode, PlanningError
from esni_navigator.search import offset_bfs, spread_labels, walk_back
from esni_navigator.sections import (section_layers, section_of, section_path, SectionLayout,
                                     sections_along)
from helpers import adjacency_graph, ascii_grid
from hypothesis import given, settings, strategies as st
import networkx as nx
import numpy as np
import pytest


def paper_text_graph() -> nx.Graph:
    """
    Return a section graph that fits the paper's "Section Path Finding" remarks.

    Kitchen -> studio -> bedroom -> bathroom is its example section path, and the balcony
    touches the bedroom and the studio but not the living room.
    """
    graph = nx.Graph()
    graph.add_edges_from([('kitchen', 'studio'), ('studio', 'bedroom'),
                          ('bedroom', 'bathroom'), ('balcony', 'studio'),
                          ('balcony', 'bedroom'), ('kitchen', 'living_room')])
    return graph


def test_section_path_line():
    graph = nx.path_graph(['a', 'b', 'c', 'd'])
    assert section_path(graph, 'a', 'd') == ['a', 'b', 'c', 'd']
    assert section_path(graph, 'd', 'a') == ['d', 'c', 'b', 'a']
    assert section_path(graph, 'b', 'b') == ['b']


def test_section_path_takes_fewest_hops_not_first_inserted():
    graph = nx.Graph()
    graph.add_edges_from([('s', 'x1'), ('x1', 'x2'), ('x2', 'x3'), ('x3', 'g'), ('s', 'y'),
                          ('y', 'g')])
    assert section_path(graph, 's', 'g') == ['s', 'y', 'g']


def test_section_path_tie_break_is_by_name_whatever_the_insertion_order():
    for edges in ([('s', 'b'), ('s', 'a'), ('a', 'g'), ('b', 'g')],
                  [('b', 'g'), ('a', 'g'), ('s', 'a'), ('s', 'b')]):
        graph = nx.Graph()
        graph.add_edges_from(edges)
        assert section_path(graph, 's', 'g') == ['s', 'a', 'g']


def test_section_layers_hold_every_section_on_a_fewest_hops_path():
    graph = nx.Graph()
    graph.add_edges_from([('s', 'b'), ('s', 'a'), ('a', 'g'), ('b', 'g'), ('s', 'x'),
                          ('x', 'y'), ('y', 'g'), ('a', 'b')])
    assert section_layers(graph, 's', 'g') == [['s'], ['a', 'b'], ['g']]
    assert section_layers(graph, 's', 's') == [['s']]
    graph.add_node('lonely')
    assert section_layers(graph, 's', 'lonely') == []


def test_section_path_disconnected_is_none():
    graph = nx.Graph()
    graph.add_edges_from([('a', 'b'), ('c', 'd')])
    assert section_path(graph, 'a', 'd') is None


def test_section_path_unknown_section_names_it_and_the_known_ones():
    graph = nx.path_graph(['a', 'b'])
    with pytest.raises(PlanningError) as error:
        section_path(graph, 'a', 'attic')
    assert error.value.code == ErrorCode.UNKNOWN_TARGET
    assert "'attic'" in error.value.message and 'a, b' in error.value.message


def test_paper_section_paths():
    graph = paper_text_graph()
    # The paper's example, and "from the balcony to the living room the agent must bypass
    # the studio and kitchen".
    assert section_path(graph, 'kitchen', 'bathroom') == ['kitchen', 'studio', 'bedroom',
                                                          'bathroom']
    assert section_path(graph, 'balcony', 'living_room') == ['balcony', 'studio', 'kitchen',
                                                             'living_room']
    assert section_path(graph, 'bedroom', 'balcony') == ['bedroom', 'balcony']


@given(st.integers(0, 10_000), st.integers(2, 12), st.floats(0.1, 0.6))
@settings(max_examples=60, deadline=None)
def test_section_path_is_a_shortest_path(seed, nodes, density):
    graph = nx.gnp_random_graph(nodes, density, seed=seed)
    graph = nx.relabel_nodes(graph, {i: f'n{i}' for i in graph.nodes})
    path = section_path(graph, 'n0', f'n{nodes - 1}')
    if not nx.has_path(graph, 'n0', f'n{nodes - 1}'):
        assert path is None
        return
    assert len(path) - 1 == nx.shortest_path_length(graph, 'n0', f'n{nodes - 1}')
    assert all(graph.has_edge(a, b) for a, b in zip(path, path[1:]))
    # The lexicographically first of all fewest-hops paths; every one runs through the
    # layers.
    every = sorted(nx.all_shortest_paths(graph, 'n0', f'n{nodes - 1}'))
    assert path == every[0]
    layers = section_layers(graph, 'n0', f'n{nodes - 1}')
    assert layers == [sorted({p[k] for p in every}) for k in range(len(path))]


ROOMS = [
    '#########',
    '#AAA#BBB#',
    '#AfA.BBB#',
    '#AAA#BfB#',
    '#########',
]


def test_section_of_labelled_unlabelled_and_furniture():
    walkable, labels, names = ascii_grid(ROOMS)
    walls = np.zeros_like(walkable)
    for r, row in enumerate(ROOMS):
        for x, char in enumerate(row):
            walls[len(ROOMS) - 1 - r, x] = char == '#'
    assert section_of(labels, names, (1, 3)) == 'a'
    assert section_of(labels, names, (2, 2), walls) == 'a'  # furniture inside a
    assert section_of(labels, names, (6, 1), walls) == 'b'  # furniture inside b
    assert section_of(labels, names, (4, 2), walls) == 'a'  # door: up, down are walls; left
    assert section_of(labels, names, (0, 0), walls) == ''   # a corner wall, walled in
    assert section_of(labels, names, (99, 0)) == ''


def test_section_of_does_not_look_through_walls():
    rows = ['#####',
            'Af#BB',
            '#####']
    walkable, labels, names = ascii_grid(rows)
    walls = np.array([[c == '#' for c in row] for row in reversed(rows)])
    # Nearest labelled cells: a at distance 1 on the left, b at 2 behind the wall.
    assert section_of(labels, names, (1, 1), walls) == 'a'
    walls[1, 0] = True  # wall off a: the search may not go through (2, 1) either
    assert section_of(labels, names, (1, 1), walls) == ''


def test_spread_labels_fills_unlabelled_walkable_cells_from_the_nearest():
    walkable, labels, names = ascii_grid(['A...B'])
    filled = spread_labels(labels, walkable)
    assert filled[0].tolist() == [0, 0, 0, 1, 1]
    assert labels[0].tolist() == [0, -1, -1, -1, 1]  # input untouched


def test_layout_crossings_from_graph_boundary_and_from_labels():
    walkable, labels, names = ascii_grid(ROOMS)
    layout = SectionLayout(walkable, labels, names, adjacency_graph(
        spread_labels(labels, walkable), names, walkable))
    # The door (4, 2) is spread to a (its left neighbour is found first in BFS order).
    assert layout.section_of((4, 2)) == 'a'
    assert layout.crossings('a', 'b') == [((4, 2), (5, 2))]
    assert layout.crossings('b', 'a') == [((5, 2), (4, 2))]
    bare = SectionLayout(walkable, labels, names, nx.Graph([('a', 'b')]))
    assert bare.crossings('a', 'b') == [((4, 2), (5, 2))]


def test_sections_along():
    walkable, labels, names = ascii_grid(ROOMS)
    layout = SectionLayout(walkable, labels, names)
    assert sections_along([(1, 2), (2, 3), (3, 2), (4, 2), (5, 2)], layout) == ['a', 'b']
    assert sections_along([(1, 2)], None) == []


@given(st.integers(0, 10_000), st.integers(1, 4))
@settings(max_examples=40, deadline=None)
def test_offset_bfs_is_min_over_sources_of_cost_plus_distance(seed, count):
    rng = np.random.default_rng(seed)
    mask = rng.random((9, 11)) < 0.7
    free = [(int(x), int(y)) for y, x in np.argwhere(mask)]
    sources = [(int(rng.integers(0, 6)), free[int(i)])
               for i in rng.choice(len(free), size=min(count, len(free)), replace=False)]
    dist = np.array(offset_bfs(mask, sources)).reshape(mask.shape)
    expected = np.full(mask.shape, -1)
    for cost, cell in sources:
        d = bfs_distances(mask, cell)
        better = (d >= 0) & ((expected < 0) | (d + cost < expected))
        expected[better] = d[better] + cost
    assert (dist == expected).all()
    width = mask.shape[1]
    costs = {cell[1] * width + cell[0]: cost for cost, cell in sources}
    for y, x in np.argwhere(dist >= 0)[:10]:
        path = walk_back(dist.ravel().tolist(), width, costs, int(y * width + x))
        cells = [(i % width, i // width) for i in path]
        assert costs[path[0]] + len(cells) - 1 == dist[y, x]
        assert all(abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1 for a, b in zip(cells, cells[1:]))
        assert all(mask[c[1], c[0]] for c in cells)
