"""
What a fully explored home looks like to the agent: its occupancy map and object memory.

The agent's view of a home, what exploration builds and segmentation and navigation take,
is an occupancy array (int8 ``[y, x]``: -1 unknown, 0 free, 100 occupied by a wall or
furniture) and the objects it remembers (``KnownObject``). ``occupancy_from_home`` and
``objects_from_home`` give that view once the robot has seen every cell of a home; the
evaluations, benchmarks and tests that skip exploration start from them.
"""

from dataclasses import dataclass
from typing import Any, Optional

from esni_core.grid import Cell
from esni_core.home import Home
from esni_core.knowledge import KnowledgeBase
import numpy as np

UNKNOWN = -1
FREE = 0
OCCUPIED = 100


@dataclass(frozen=True)
class KnownObject:
    """An object as the agent remembers it: the fields of ``esni_interfaces/Object``."""

    name: str
    cell: Cell
    movable: bool
    id: int = 0  # noqa: A003 (the field name of esni_interfaces/Object)
    category: str = ''
    last_seen_step: int = 0  # the sim step at which it was last seen [steps]; 0: not said
    gone: bool = False       # seen missing from ``cell`` since: negative evidence


def occupancy_from_home(home: Home, knowledge_base: KnowledgeBase) -> np.ndarray:
    """
    Return the occupancy a robot would have after seeing all of ``home`` (int8 -1/0/100).

    Walls and furniture (immovable objects) are 100, every other cell is free.
    """
    immovable = {name for name, info in knowledge_base.objects.items() if not info.movable}
    occupancy = np.zeros(home.shape, dtype=np.int8)
    occupancy[home.blocked(immovable)] = OCCUPIED
    return occupancy


def objects_from_home(home: Home, knowledge_base: KnowledgeBase) -> list[KnownObject]:
    """
    Return every object of ``home`` as remembered objects (movable from the kb).

    Ids are the home's, or 1..n in the home's order where it has none (as ``World`` does).
    """
    result = []
    for index, obj in enumerate(home.objects, start=1):
        info: Optional[Any] = knowledge_base.objects.get(obj.name)
        result.append(KnownObject(obj.name, tuple(obj.cell), bool(info.movable) if info else True,
                                  int(getattr(obj, 'id', 0)) or index,
                                  info.category if info else ''))
    return result


def full_view(home: Home, knowledge_base: KnowledgeBase) -> tuple[np.ndarray, list[KnownObject]]:
    """Return (occupancy, objects) of an agent that has seen all of ``home``."""
    return occupancy_from_home(home, knowledge_base), objects_from_home(home, knowledge_base)
