"""
The home model: walls, ground-truth sections, objects and the robot's spawn cell.

A Home is plain data. Files are read and written by ``esni_core.home_io``; built-in homes
are found by ``esni_core.homes``. Arrays are indexed ``[y, x]``, row 0 at the bottom.
"""

from dataclasses import dataclass, field

from esni_core.grid import Cell, in_bounds
import numpy as np

NO_SECTION = -1


@dataclass
class PlacedObject:
    """An object of a home: a knowledge-base name on a cell, with an id once placed."""

    name: str
    cell: Cell
    id: int = 0  # noqa: A003; 0 until the world assigns stable ids (1, 2, …)


@dataclass
class Home:
    """
    A grid home.

    ``walls`` is True for walls. Furniture is not in ``walls``: an immovable object occupies
    its cell (see ``blocked``). ``sections`` holds the ground-truth section index per cell
    (into ``section_names``) or NO_SECTION where none is given.
    """

    name: str
    walls: np.ndarray                 # bool (height, width)
    sections: np.ndarray              # int16 (height, width), NO_SECTION where unlabelled
    section_names: list[str]
    objects: list[PlacedObject]
    spawn: Cell
    resolution: float = 0.25          # [m/cell]
    origin: tuple[float, float] = (0.0, 0.0)  # world position of cell (0, 0)'s corner [m]
    metadata: dict = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, int]:
        """Return ``(height, width)`` in cells."""
        return self.walls.shape

    @property
    def width(self) -> int:
        """Return the number of columns."""
        return self.walls.shape[1]

    @property
    def height(self) -> int:
        """Return the number of rows."""
        return self.walls.shape[0]

    def furniture_mask(self, immovable: set[str]) -> np.ndarray:
        """Return a bool mask of the cells occupied by objects named in ``immovable``."""
        mask = np.zeros(self.shape, dtype=bool)
        for obj in self.objects:
            if obj.name in immovable:
                mask[obj.cell[1], obj.cell[0]] = True
        return mask

    def blocked(self, immovable: set[str]) -> np.ndarray:
        """Return the cells the robot cannot enter: walls and furniture."""
        return self.walls | self.furniture_mask(immovable)

    def section_at(self, cell: Cell) -> str:
        """Return the ground-truth section name of ``cell``, or '' if it has none."""
        if not in_bounds(cell, self.shape):
            return ''
        index = int(self.sections[cell[1], cell[0]])
        return self.section_names[index] if index != NO_SECTION else ''

    def section_mask(self, name: str) -> np.ndarray:
        """Return the bool mask of the ground-truth section ``name``."""
        if name not in self.section_names:
            return np.zeros(self.shape, dtype=bool)
        return self.sections == self.section_names.index(name)

    def cell_to_world(self, cell: Cell) -> tuple[float, float]:
        """Return the world point of a cell centre, in metres in frame ``map``."""
        return (self.origin[0] + (cell[0] + 0.5) * self.resolution,
                self.origin[1] + (cell[1] + 0.5) * self.resolution)
