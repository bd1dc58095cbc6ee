"""The fully explored view of a home: occupancy and remembered objects, as World sees them."""

from esni_core.agent_view import (FREE, KnownObject, objects_from_home, occupancy_from_home,
                                  OCCUPIED)
from esni_core.home import Home, PlacedObject
from esni_core.home_io import load_home
from esni_core.knowledge import load_knowledge_base
import numpy as np

KB = load_knowledge_base()


def test_walls_and_furniture_are_occupied_everything_else_free():
    home = load_home('paper', KB)
    occupancy = occupancy_from_home(home, KB)
    assert occupancy.dtype == np.int8 and occupancy.shape == home.shape
    assert set(np.unique(occupancy).tolist()) == {FREE, OCCUPIED}
    assert (occupancy[home.walls] == OCCUPIED).all()
    for obj in home.objects:
        x, y = obj.cell
        assert occupancy[y, x] == (FREE if KB.object(obj.name).movable else OCCUPIED)


def test_objects_are_numbered_like_world_with_kb_movability_and_category():
    home = load_home('paper', KB)
    objects = objects_from_home(home, KB)
    assert [o.id for o in objects] == list(range(1, len(home.objects) + 1))
    for known, placed in zip(objects, home.objects):
        info = KB.object(placed.name)
        assert known == KnownObject(placed.name, tuple(placed.cell), info.movable, known.id,
                                    info.category)


def test_ids_the_home_carries_are_kept_and_unknown_names_are_movable():
    walls = np.zeros((2, 3), dtype=bool)
    home = Home('tiny', walls, np.full((2, 3), -1, dtype=np.int16), [],
                [PlacedObject('apple', (0, 0), 9), PlacedObject('no_such_thing', (1, 1))],
                (2, 0))
    apple, other = objects_from_home(home, KB)
    assert apple.id == 9 and other.id == 2
    assert other.movable and other.category == ''
