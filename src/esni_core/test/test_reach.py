"""The one rule of where the robot stands to reach an object."""

from esni_core.grid import bfs_distances
from esni_core.reach import approach_cells, approach_distance
import numpy as np
import pytest

# 5 x 4 (y up): '#' blocked. The object cell (2, 1) is free; (4, 3) is in a corner.
ROWS = ['....#',
        '.#...',
        '.....',
        '.....']


def walkable():
    return np.array([[c == '.' for c in row] for row in reversed(ROWS)])


@pytest.mark.parametrize('cell, movable, expected', [
    ((2, 1), True, [(2, 1)]),                                  # stand on it
    ((2, 1), False, [(2, 2), (2, 0), (1, 1), (3, 1)]),         # furniture: its neighbours
    ((1, 2), True, [(1, 3), (1, 1), (0, 2), (2, 2)]),          # on a blocked cell
    ((0, 0), False, [(0, 1), (1, 0)]),                         # the map's edge
    ((4, 3), False, [(4, 2), (3, 3)]),
    ((9, 9), True, []),                                        # off the map
])
def test_approach_cells(cell, movable, expected):
    assert approach_cells(walkable(), cell, movable) == expected


def test_approach_cells_take_numpy_ints():
    cell = (np.int64(2), np.int64(1))
    assert approach_cells(walkable(), cell, True) == [(2, 1)]
    assert all(type(c[0]) is int for c in approach_cells(walkable(), cell, False))


def test_approach_distance_is_the_nearest_approach_cell():
    grid = walkable()
    distances = bfs_distances(grid, (0, 0))
    assert approach_distance(grid, distances, (2, 1), True) == 3       # its own cell
    assert approach_distance(grid, distances, (2, 1), False) == 2      # (2, 0)
    assert approach_distance(grid, distances, (1, 2), True) == 2       # (0, 2) or (1, 1)
    assert approach_distance(grid, distances, (9, 9), True) is None


def test_approach_distance_none_when_walled_in():
    grid = np.ones((3, 3), dtype=bool)
    grid[1, 0] = grid[0, 1] = grid[2, 1] = grid[1, 2] = False
    distances = bfs_distances(grid, (0, 0))
    assert approach_distance(grid, distances, (1, 1), False) is None
    assert approach_distance(grid, distances, (1, 1), True) is None  # (1, 1) unreachable
