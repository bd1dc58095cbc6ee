"""
Seeded synthetic homes for tests and benchmarks: rooms with doors, labelled as sections.

A rectangle is split recursively (binary space partition) by one-cell walls until every
room is at most ``max_room`` cells on a side; each split wall gets one to ``max_doors``
doors where both sides are free, so every room is reachable. Each room is a section
(``room_0``, ``room_1``, …); a door cell takes the section of the room below or left of it.
Optional furniture is scattered on room cells that do not touch a door.
"""

from dataclasses import dataclass

import numpy as np

NO_SECTION = -1


@dataclass
class SyntheticHome:
    """A generated grid: walls, furniture, section labels and names."""

    walls: np.ndarray       # bool [y, x]
    furniture: np.ndarray   # bool [y, x]
    labels: np.ndarray      # int16 [y, x], -1 on walls
    names: list[str]

    @property
    def walkable(self) -> np.ndarray:
        """Return the cells the robot may enter."""
        return ~(self.walls | self.furniture)


def rooms_home(width: int, height: int, seed: int, max_room: int = 40, min_room: int = 4,
               max_doors: int = 2, furniture: float = 0.0) -> SyntheticHome:
    """
    Return a seeded rooms-with-doors home of ``width`` x ``height`` cells.

    :param max_room: rooms are split until no side is longer than this [cells].
    :param min_room: no room side is shorter than this [cells].
    :param furniture: fraction of room cells (away from doors) that hold furniture.
    :raises ValueError: if the grid is too small for one room.
    """
    if width < min_room + 2 or height < min_room + 2:
        raise ValueError(f'a {width}x{height} grid is too small for rooms of {min_room} cells')
    rng = np.random.default_rng(seed)
    walls = np.ones((height, width), dtype=bool)
    walls[1:-1, 1:-1] = False
    rooms: list[tuple[int, int, int, int]] = []   # x0, y0, x1, y1 inclusive
    lines: list[tuple[str, int, int, int]] = []   # axis, fixed, from, to (inclusive)
    stack = [(1, 1, width - 2, height - 2)]
    while stack:
        x0, y0, x1, y1 = stack.pop()
        w, h = x1 - x0 + 1, y1 - y0 + 1
        vertical = w >= h
        side = w if vertical else h
        if side <= max_room or side < 2 * min_room + 1:
            rooms.append((x0, y0, x1, y1))
            continue
        cut = int(rng.integers(min_room, side - min_room))  # wall offset from x0 / y0
        if vertical:
            wall_x = x0 + cut
            walls[y0:y1 + 1, wall_x] = True
            lines.append(('x', wall_x, y0, y1))
            stack += [(x0, y0, wall_x - 1, y1), (wall_x + 1, y0, x1, y1)]
        else:
            wall_y = y0 + cut
            walls[wall_y, x0:x1 + 1] = True
            lines.append(('y', wall_y, x0, x1))
            stack += [(x0, y0, x1, wall_y - 1), (x0, wall_y + 1, x1, y1)]
    doors = []
    for axis, fixed, low, high in lines:
        if axis == 'x':
            spots = [(fixed, y) for y in range(low, high + 1)
                     if not walls[y, fixed - 1] and not walls[y, fixed + 1]]
        else:
            spots = [(x, fixed) for x in range(low, high + 1)
                     if not walls[fixed - 1, x] and not walls[fixed + 1, x]]
        count = min(len(spots), int(rng.integers(1, max_doors + 1)))
        for index in sorted(rng.choice(len(spots), size=count, replace=False).tolist()):
            doors.append((axis, spots[index]))
    labels = np.full((height, width), NO_SECTION, dtype=np.int16)
    for index, (x0, y0, x1, y1) in enumerate(rooms):
        labels[y0:y1 + 1, x0:x1 + 1] = index
    near_door = np.zeros((height, width), dtype=bool)
    for axis, (x, y) in doors:
        walls[y, x] = False
        labels[y, x] = labels[y, x - 1] if axis == 'x' else labels[y - 1, x]
        near_door[max(y - 1, 0):y + 2, max(x - 1, 0):x + 2] = True
    placed = np.zeros((height, width), dtype=bool)
    if furniture > 0:
        candidates = ~walls & ~near_door
        placed = candidates & (rng.random((height, width)) < furniture)
    names = [f'room_{i}' for i in range(len(rooms))]
    return SyntheticHome(walls=walls, furniture=placed, labels=labels, names=names)
