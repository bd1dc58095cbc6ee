"""Boundary points and the section graph against brute-force definitions."""

from esni_core.grid import neighbours4
from esni_segmentation.graph import boundary_points, section_graph
import numpy as np
import pytest


def brute_force_boundary(labels):
    """Apply the paper's definition cell by cell: a in s_p with a 4-neighbour in s_q, p != q."""
    points = {}
    height, width = labels.shape
    for y in range(height):
        for x in range(width):
            a = int(labels[y, x])
            if a < 0:
                continue
            for i in (-1, 0, 1):
                for j in (-1, 0, 1):
                    if i + j not in (-1, 1):
                        continue
                    nx, ny = x + i, y + j
                    if 0 <= nx < width and 0 <= ny < height:
                        b = int(labels[ny, nx])
                        if b >= 0 and b != a:
                            points.setdefault((a, b), set()).add((x, y))
    return points


def random_labels(seed):
    rng = np.random.default_rng(seed)
    height, width = int(rng.integers(1, 12)), int(rng.integers(1, 12))
    sections = int(rng.integers(1, 5))
    # Blocky labels (like rooms) with holes (-1: walls, unknown, furniture).
    coarse = rng.integers(0, sections, size=(height // 3 + 1, width // 3 + 1))
    labels = np.kron(coarse, np.ones((3, 3), dtype=int))[:height, :width]
    noise = rng.random((height, width))
    labels = np.where(noise < 0.15, rng.integers(0, sections, size=(height, width)), labels)
    labels = np.where(noise > 0.8, -1, labels).astype(np.int16)
    return labels, sections


@pytest.mark.parametrize('seed', range(60))
def test_boundary_points_match_the_definition(seed):
    labels, _ = random_labels(seed)
    assert boundary_points(labels) == brute_force_boundary(labels)


@pytest.mark.parametrize('seed', range(30))
def test_graph_edges_exactly_where_sections_touch(seed):
    labels, sections = random_labels(seed)
    names = [f's{i}' for i in range(sections)] + ['never_used']
    graph = section_graph(labels, names)
    assert set(graph.nodes) == set(names)
    touching = set()
    height, width = labels.shape
    for y in range(height):
        for x in range(width):
            for nx, ny in neighbours4((x, y), labels.shape):
                a, b = int(labels[y, x]), int(labels[ny, nx])
                if a >= 0 and b >= 0 and a != b:
                    touching.add(frozenset((names[a], names[b])))
    assert {frozenset(edge) for edge in graph.edges} == touching
    expected = brute_force_boundary(labels)
    for u, v, data in graph.edges(data=True):
        a, b = names.index(u), names.index(v)
        assert set(data['boundary'][u]) == expected[(a, b)]
        assert set(data['boundary'][v]) == expected[(b, a)]
        assert data['boundary'][u] == sorted(data['boundary'][u], key=lambda c: (c[1], c[0]))


def test_sections_split_by_a_wall_or_unknown_are_not_adjacent():
    labels = np.array([[0, 0, -1, 1, 1],
                       [0, 0, -1, 1, 1],
                       [0, 2, 2, 2, 1]], dtype=np.int16)   # row 0 is the bottom
    graph = section_graph(labels, ['a', 'b', 'c'])
    assert {frozenset(e) for e in graph.edges} == {frozenset('ac'), frozenset('bc')}
    assert graph.edges['a', 'c']['boundary'] == {'a': [(1, 1), (0, 2)], 'c': [(1, 2)]}
    assert not graph.has_edge('a', 'b')


def test_empty_and_single_section_maps():
    assert boundary_points(np.full((3, 3), -1, dtype=np.int16)) == {}
    graph = section_graph(np.zeros((2, 2), dtype=np.int16), ['kitchen'])
    assert list(graph.nodes) == ['kitchen'] and graph.number_of_edges() == 0


def test_label_without_name_is_an_error():
    with pytest.raises(ValueError, match='label 1 has no name'):
        section_graph(np.array([[0, 1]], dtype=np.int16), ['kitchen'])


def test_the_section_graph_follows_a_door_that_closes_and_opens():
    """A closed door is occupied on the map: the two rooms lose their edge (open: they have it)."""
    from esni_core.agent_view import full_view
    from esni_core.home_io import load_home
    from esni_core.knowledge import load_knowledge_base
    from esni_segmentation.segmentation import segment
    kb = load_knowledge_base()
    home = load_home('paper', kb)
    occupancy, objects = full_view(home, kb)

    def graph_of(grid):
        result = segment('joint', grid, objects, kb, resolution=home.resolution)
        return section_graph(result.labels, list(result.names))

    assert graph_of(occupancy).has_edge('bathroom', 'bedroom')
    closed = occupancy.copy()
    closed[12, 6] = 100  # the bathroom's only door, (6, 12)
    shut = graph_of(closed)
    assert 'bathroom' in shut and not shut.has_edge('bathroom', 'bedroom')
