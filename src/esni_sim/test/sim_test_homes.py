"""Hand-made homes for the esni_sim tests, built directly with numpy."""

from esni_core.home import Home, NO_SECTION, PlacedObject
import numpy as np

# Rows top (y = H-1) first, like ASCII homes: # wall, . free, letters are sections.
ROOMS = [
    '##########',
    '#KKKK#LLL#',
    '#KKKK#LLL#',
    '#KKKKKLLL#',
    '#KKKK#LLL#',
    '###.###.##',
    '#BBBBBBBB#',
    '#BBBBBBBB#',
    '##########',
]
LETTERS = {'K': 'kitchen', 'L': 'living_room', 'B': 'bedroom'}


def rooms_home() -> Home:
    """Return a 10x9 home of three rooms with furniture and movable objects."""
    height, width = len(ROOMS), len(ROOMS[0])
    walls = np.zeros((height, width), dtype=bool)
    sections = np.full((height, width), NO_SECTION, dtype=np.int16)
    names = list(LETTERS.values())
    for row, line in enumerate(ROOMS):
        y = height - 1 - row
        for x, char in enumerate(line):
            if char == '#':
                walls[y, x] = True
            elif char in LETTERS:
                sections[y, x] = names.index(LETTERS[char])
    objects = [
        PlacedObject('gas_cooker', (1, 7)),   # 1 furniture
        PlacedObject('sofa', (8, 7)),         # 2 furniture
        PlacedObject('bed', (1, 1)),          # 3 furniture
        PlacedObject('apple', (3, 6)),        # 4
        PlacedObject('banana', (4, 6)),       # 5
        PlacedObject('banana', (7, 2)),       # 6
        PlacedObject('book', (6, 6)),         # 7
        PlacedObject('cup', (2, 1)),          # 8
    ]
    return Home('rooms', walls, sections, names, objects, spawn=(8, 1))


def random_home(seed: int, width: int = 24, height: int = 20) -> Home:
    """Return a random walled home with scattered wall cells, furniture and objects."""
    rng = np.random.default_rng(seed)
    walls = rng.random((height, width)) < 0.18
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    free = [(int(x), int(y)) for y, x in zip(*np.nonzero(~walls))]
    order = rng.permutation(len(free))
    cells = [free[i] for i in order]
    spawn = cells[0]
    kinds = ['sofa', 'bed', 'desk', 'apple', 'banana', 'cup', 'book', 'banana', 'keys']
    objects = [PlacedObject(kind, cell) for kind, cell in zip(kinds, cells[1:])]
    sections = np.where(walls, NO_SECTION, 0).astype(np.int16)
    return Home(f'random{seed}', walls, sections, ['kitchen'], objects, spawn=spawn)


def ascii_home(rows: list[str], spawn=None, objects=(), name: str = 'test') -> Home:
    """
    Return a home from ASCII rows (top row first; # wall, . unlabelled, K L B S W Y sections).

    :param spawn: the robot's cell; None for the first free cell from the bottom left.
    :param objects: ``(name, (x, y))`` pairs.
    """
    from esni_core.home_io import parse_ascii_home
    if spawn is None:
        spawn = next((x, len(rows) - 1 - row) for row in range(len(rows) - 1, -1, -1)
                     for x, char in enumerate(rows[row]) if char != '#')
    text = f'name: {name}\nlayout: |\n' + ''.join(f'  {row}\n' for row in rows)
    text += f'spawn: [{spawn[0]}, {spawn[1]}]\n'
    if objects:
        text += 'objects:\n' + ''.join(f'  - {{name: {kind}, cell: [{cell[0]}, {cell[1]}]}}\n'
                                       for kind, cell in objects)
    return parse_ascii_home(text, source=f'{name}.yaml')
