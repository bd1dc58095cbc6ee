"""Small hand-made homes for the tests, from ASCII art (first line = top row)."""

from esni_core.home import Home, NO_SECTION, PlacedObject
from esni_core.knowledge import load_knowledge_base
from esni_sim.world import World
import numpy as np

KB = load_knowledge_base()

ROOMS = """
##################
#.......#........#
#.......#........#
#................#
#.......#........#
###.#####....#####
#.......#........#
#.......#........#
#...............R#
##################
"""

MAZE = """
###########
#R..#.....#
###.#.###.#
#...#...#.#
#.#####.#.#
#.....#...#
#####.###.#
#.........#
###########
"""

OPEN = """
#######
#.....#
#..R..#
#.....#
#######
"""


def home_from_ascii(text: str, objects=(), name: str = 'test') -> Home:
    """Return a Home: ``#`` wall, ``.`` free, ``R`` the spawn (free); objects (name, cell)."""
    rows = text.strip('\n').splitlines()
    height, width = len(rows), max(len(r) for r in rows)
    walls = np.zeros((height, width), dtype=bool)
    spawn = None
    for row, line in enumerate(rows):
        y = height - 1 - row
        for x, char in enumerate(line.ljust(width, '#')):
            walls[y, x] = char == '#'
            if char == 'R':
                spawn = (x, y)
    sections = np.full((height, width), NO_SECTION, dtype=np.int16)
    placed = [PlacedObject(n, c) for n, c in objects]
    return Home(name, walls, sections, [], placed, spawn)


def rooms_world(sensor_radius: float = 3.0) -> World:
    """Return a two-row, four-room world with a sofa, a bed and a banana."""
    home = home_from_ascii(ROOMS, [('banana', (3, 7)), ('sofa', (10, 2)), ('bed', (1, 1))],
                           name='rooms')
    return World(home, KB, sensor_radius)


def world_of(art: str, sensor_radius: float = 3.0, objects=()) -> World:
    """Return a World of an ASCII layout."""
    return World(home_from_ascii(art, objects), KB, sensor_radius)
