"""The navigator's working map follows /map both ways: blocked cells and closed openings."""

from esni_ros.conversions import grid_to_occupancy
import numpy as np


def test_a_blocked_cell_is_cleared_when_the_map_shows_it_free_again(node):
    free = np.zeros((3, 4), dtype=np.int8)
    node._on_map(grid_to_occupancy(free, 0.25))
    node._blocked.update({(1, 1), (2, 1)})  # two refused moves: a door that closed
    node._on_map(grid_to_occupancy(free, 0.25))
    assert node._blocked == {(1, 1), (2, 1)}  # the map never saw it shut: still blocked
    shut = free.copy()
    shut[1, 1] = shut[1, 2] = 100
    node._on_map(grid_to_occupancy(shut, 0.25))  # the explorer saw the door closed
    assert node._blocked == {(1, 1), (2, 1)}
    opened = shut.copy()
    opened[1, 1] = 0
    node._on_map(grid_to_occupancy(opened, 0.25))  # half of it opened again
    assert node._blocked == {(2, 1)}
    assert node._ever_free.all()
    node._on_map(grid_to_occupancy(np.zeros((5, 5), dtype=np.int8), 0.25))  # another home
    assert not node._blocked and node._ever_free.shape == (5, 5)
