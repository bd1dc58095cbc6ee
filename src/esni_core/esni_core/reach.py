"""
Where the robot stands to reach an object: one rule for the commander and the navigator.

The robot reaches an object from the object's own cell when the object is **movable** and
that cell is walkable (it may stand on a banana), else from any walkable 4-neighbour of it
(furniture, or a movable object on a cell the map calls blocked), in Direction order.

The navigator drives to the reachable approach cell nearest to the robot
(``esni_navigator.targets``); the commander ranks remembered objects by the path distance
to that same cell (``esni_commander.execution``), so the object the commander calls nearest
is the one the navigator's path to is shortest.
"""

from typing import Optional

from esni_core.grid import Cell, in_bounds, neighbours4
import numpy as np


def approach_cells(walkable: np.ndarray, cell: Cell, movable: bool) -> list[Cell]:
    """
    Return the cells from which the robot reaches an object lying on ``cell``.

    :param walkable: bool ``[y, x]`` cells the robot may enter.
    :param movable: whether the object may be stood on (furniture may not).
    :returns: ``[cell]`` for a movable object on a walkable cell, else the walkable
        4-neighbours of ``cell`` in Direction order (up, down, left, right); may be empty.
    """
    cell = (int(cell[0]), int(cell[1]))
    if movable and in_bounds(cell, walkable.shape) and walkable[cell[1], cell[0]]:
        return [cell]
    return [near for near in neighbours4(cell, walkable.shape) if walkable[near[1], near[0]]]


def approach_distance(walkable: np.ndarray, distances: np.ndarray, cell: Cell,
                      movable: bool) -> Optional[int]:
    """
    Return the path steps from the robot to the nearest approach cell of an object.

    :param walkable: bool ``[y, x]`` cells the robot may enter.
    :param distances: ``bfs_distances`` from the robot over ``walkable`` (-1 unreachable).
    :returns: the steps [steps], or None when no approach cell is reachable.
    """
    reachable = [int(distances[y, x]) for x, y in approach_cells(walkable, cell, movable)
                 if distances[y, x] >= 0]
    return min(reachable) if reachable else None
