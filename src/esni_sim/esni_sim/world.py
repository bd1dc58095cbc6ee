"""
The simulated world: the truth about a home, the robot in it and what the robot sees.

Pure Python (numpy), no rclpy. The World owns the home grid, the ground-truth sections, every
object with a stable id (1..n in the home's object order), the robot's cell and what it
holds.

Rules:

- The robot moves one cell UP (+y), DOWN, LEFT or RIGHT. Walls and furniture (immovable
  objects, one cell each) cannot be entered, nor can cells outside the map. A refused move
  changes nothing and is not counted as a step.
- Perception: every cell within Euclidean ``sensor_radius`` of the robot whose straight line
  (``esni_core.grid.line_of_sight``) passes no wall. Walls block sight, furniture does not;
  a seen wall is reported, what lies behind it is not. Objects on seen cells are reported.
- The robot holds at most one movable object. It picks up an object on its own cell or a
  4-neighbour. A held object travels with the robot: its cell is the robot's cell, and it
  is reported in every observation.
- It drops the held object on its own cell or a 4-neighbour that is in the map, not a wall,
  not furniture and holds no other object (one movable object per cell at drop time).

- Doors (``esni_sim.doors``) open and close (``set_door``); a closed door's cells are walls
  for motion (``MoveError.WALL``), drops and sight, and 100 in the ground truth's occupancy.
  ``reset`` opens every door. People move objects (``move_object``): never the held one,
  never furniture.

Refusals return ``success=False``, an error code saying why (``esni_core.codes``:
``MoveError``, ``PickupError``, ``DropError``; the codes of the Move, Pickup and Drop
services) and a message naming the cell or the object.
"""

from dataclasses import dataclass, replace
import math
from typing import Optional, Union

from esni_core.codes import DropError, MoveError, PickupError
from esni_core.grid import Cell, Direction, disc_offsets, in_bounds, line_cells
from esni_core.home import Home, PlacedObject
from esni_core.home_io import load_home_cached
from esni_core.knowledge import KnowledgeBase
from esni_sim.doors import Door, find_doors, room_said, section_name
import numpy as np

OBJECT_MODES = ('home', 'sampled')
CHANGE_KINDS = ('moved', 'closed', 'opened')
DOOR_VIEWS_KEPT = 8  # visibility tables kept for sets of closed doors (LRU)


@dataclass(frozen=True, slots=True)
class WorldObject:
    """An object of the world. Frozen: the world replaces it when the object moves."""

    id: int  # noqa: A003 (the field name of esni_interfaces/Object)
    name: str
    cell: Cell
    movable: bool
    category: str

    def label(self) -> str:
        """Return ``the banana (id 5)``, the way messages name an object."""
        return f'the {self.name} (id {self.id})'


@dataclass(slots=True)
class Observation:
    """What the robot sees from its cell. The arrays are the caller's own copies."""

    step: int
    robot: Cell
    shape: tuple[int, int]        # (height, width) of the grid [cells]
    free_cells: np.ndarray        # (N, 2) int32 x, y: seen cells the robot can walk on
    occupied_cells: np.ndarray    # (M, 2) int32 x, y: seen walls and furniture
    objects: list[WorldObject]    # objects on seen cells (nearest first), held one included


@dataclass(slots=True)
class MoveResult:
    """The outcome of a move: the robot's cell after it and what it sees from there."""

    success: bool
    message: str                  # why it was refused; '' on success
    cell: Cell
    observation: Observation
    code: MoveError = MoveError.NONE  # why it was refused


@dataclass(slots=True)
class ActionResult:
    """The outcome of a pickup or drop."""

    success: bool
    message: str                  # why it was refused; '' on success
    # the object held (pickup) or as it now lies (drop)
    object: Optional[WorldObject]  # noqa: A003 (the srv field name)
    code: Union[PickupError, DropError] = PickupError.NONE  # why it was refused


@dataclass(slots=True)
class GroundTruth:
    """The truth for viewers and evaluation; agents must never see it."""

    occupancy: np.ndarray         # int8 (height, width): 0 free, 100 wall or furniture
    sections: np.ndarray          # int16 (height, width): index into section_names or -1
    section_names: list[str]
    objects: list[WorldObject]    # every object where it is now, in id order
    robot: Cell
    held_id: int                  # 0 for none
    step: int
    resolution: float             # [m/cell]
    origin: tuple[float, float]   # [m]


@dataclass(frozen=True, slots=True)
class WorldChange:
    """A change people made to the world: an object moved, a door closed or opened."""

    step: int                      # the world's step when it happened [steps]
    kind: str                      # 'moved', 'closed' or 'opened'
    object: Optional[WorldObject]  # noqa: A003 ('moved': the object as it lies now)
    from_cell: Optional[Cell]      # 'moved': where it lay before
    to_cell: Optional[Cell]        # 'moved': where it lies now
    door: Optional[Door]           # 'closed' / 'opened': the door
    scripted: bool                 # from a script or the change service, not the household
    text: str                      # for people: 'the door between the hall and the kitchen closed'


@dataclass(frozen=True, slots=True)
class ChangeResult:
    """The outcome of ``set_door`` or ``move_object``."""

    success: bool
    message: str                   # why it was refused, or a note ('already closed'); '' else
    change: Optional[WorldChange]  # what changed; None when refused or nothing changed


class _Visibility:
    """
    Visible cells per robot cell for fixed walls and radius, computed once, looked up.

    Bresenham lines are translation invariant, so the cells strictly between the robot and
    each disc offset are the same relative offsets everywhere: one shifted-wall test per
    (offset, intermediate cell) over the whole grid gives visibility from every cell at once.
    """

    def __init__(self, walls: np.ndarray, walkable: np.ndarray, radius: float,
                 visible: Optional[np.ndarray] = None):
        self.shape = walls.shape
        self.radius = radius
        self._walls = walls
        self._walkable = walkable
        self._cache: dict[Cell, tuple[np.ndarray, np.ndarray, int]] = {}
        offsets = disc_offsets(radius)
        self.offsets = np.array(offsets, dtype=np.int32).reshape(-1, 2)
        self._visible = visible if visible is not None else self._compute(walls, offsets)

    @staticmethod
    def _compute(walls: np.ndarray, offsets: list[Cell]) -> np.ndarray:
        """Return bool (height, width, K): offset k is seen from the cell at [y, x]."""
        height, width = walls.shape
        radius = max((max(abs(dx), abs(dy)) for dx, dy in offsets), default=0)
        pad = radius + 1
        padded_walls = np.pad(walls, pad, constant_values=False)
        padded_inside = np.pad(np.ones(walls.shape, dtype=bool), pad, constant_values=False)

        def shifted(array: np.ndarray, dx: int, dy: int) -> np.ndarray:
            return array[pad + dy:pad + dy + height, pad + dx:pad + dx + width]

        visible = np.empty((height, width, len(offsets)), dtype=bool)
        for k, (dx, dy) in enumerate(offsets):
            seen = shifted(padded_inside, dx, dy).copy()
            for mx, my in line_cells((0, 0), (dx, dy))[1:-1]:
                seen &= ~shifted(padded_walls, mx, my)
            visible[:, :, k] = seen
        return visible

    def for_world(self, walls: np.ndarray, walkable: np.ndarray) -> '_Visibility':
        """Return a table for new walls and furniture, reusing what still holds."""
        if walls.shape != self.shape or not np.array_equal(walls, self._walls):
            return _Visibility(walls, walkable, self.radius)
        if np.array_equal(walkable, self._walkable):
            return self
        # Same walls, other furniture (sampled objects): sight holds, the split does not.
        return _Visibility(walls, walkable, self.radius, self._visible)

    def patched(self, walls: np.ndarray, walkable: np.ndarray,
                blocks: list[tuple[Cell, ...]]) -> '_Visibility':
        """
        Return the table for new ``walls`` that differ from these only in ``blocks`` of cells.

        Only robot cells near a block can see differently: the table is copied and the window
        around each block recomputed from the new walls (a door that closed or opened).
        """
        visible = self._visible.copy()
        height, width = walls.shape
        offsets = [tuple(o) for o in self.offsets.tolist()]
        reach = int(math.ceil(self.radius))
        windows = []
        for cells in blocks:
            xs, ys = [c[0] for c in cells], [c[1] for c in cells]
            # Robot cells within reach of the block, and every cell they can see.
            rx0, rx1 = max(min(xs) - reach, 0), min(max(xs) + reach, width - 1)
            ry0, ry1 = max(min(ys) - reach, 0), min(max(ys) + reach, height - 1)
            wx0, wx1 = max(rx0 - reach, 0), min(rx1 + reach, width - 1)
            wy0, wy1 = max(ry0 - reach, 0), min(ry1 + reach, height - 1)
            window = self._compute(walls[wy0:wy1 + 1, wx0:wx1 + 1], offsets)
            visible[ry0:ry1 + 1, rx0:rx1 + 1] = window[ry0 - wy0:ry1 - wy0 + 1,
                                                       rx0 - wx0:rx1 - wx0 + 1]
            windows.append((rx0, rx1, ry0, ry1))
        table = _Visibility(walls, walkable, self.radius, visible)
        # What a robot cell outside every window sees is unchanged: keep its lookups.
        kept = self._cache
        for x0, x1, y0, y1 in windows:
            kept = {cell: entry for cell, entry in kept.items()
                    if not (x0 <= cell[0] <= x1 and y0 <= cell[1] <= y1)}
        table._cache = dict(kept)
        return table

    def lookup(self, cell: Cell) -> tuple[np.ndarray, np.ndarray, int]:
        """
        Return ``(free_cells, occupied_cells, mask)`` seen from ``cell`` (shared, read-only).

        ``mask`` has bit ``y * width + x`` set for every seen cell: one AND with the mask of
        cells holding objects finds the objects in view.
        """
        entry = self._cache.get(cell)
        if entry is None:
            x, y = cell
            seen = self.offsets[self._visible[y, x]] + np.array([x, y], dtype=np.int32)
            walkable = self._walkable[seen[:, 1], seen[:, 0]]
            flat = seen[:, 1].astype(np.intp) * self.shape[1] + seen[:, 0]
            free, occupied = seen[walkable], seen[~walkable]
            free.setflags(write=False)
            occupied.setflags(write=False)
            mask = 0
            for index in flat.tolist():
                mask |= 1 << index
            entry = (free, occupied, mask)
            self._cache[cell] = entry
        return entry


def _fmt(cell: Cell) -> str:
    return f'({int(cell[0])}, {int(cell[1])})'


class World:
    """
    The true world of one home: motion, perception, pickup and drop.

    :param home: the home (objects get ids 1..n in its object order).
    :param knowledge_base: tells which objects are movable and their category.
    :param sensor_radius: Euclidean sensing radius [cells], > 0.
    :param spawn: the robot's start cell; None for the home's spawn.
    :param objects: ``home`` or ``sampled``: how ``reset`` places objects.
    :param seed: seed for sampled objects on ``reset``.
    :param source: the home's name or file, reloaded by ``reset``; '' when built in memory.
    :raises ValueError: on a bad radius, spawn, object or objects mode, naming the value.
    """

    def __init__(self, home: Home, knowledge_base: KnowledgeBase, sensor_radius: float = 3.0,
                 spawn: Optional[Cell] = None, *, objects: str = 'home', seed: int = 0,
                 source: str = ''):
        if objects not in OBJECT_MODES:
            raise ValueError(f'objects {objects!r} is not accepted; use one of '
                             f'{", ".join(OBJECT_MODES)}')
        try:
            radius = float(sensor_radius)
        except (TypeError, ValueError):
            raise ValueError(f'sensor_radius {sensor_radius!r} is not a number') from None
        if not np.isfinite(radius) or radius <= 0:
            raise ValueError(f'sensor_radius {sensor_radius!r} must be a number of cells > 0')
        self.knowledge_base = knowledge_base
        self._vocabulary = knowledge_base.vocabulary()
        self.sensor_radius = radius
        self.objects_mode = objects
        self.seed = int(seed)
        self.source = source
        self._spawn_override = None if spawn is None else (int(spawn[0]), int(spawn[1]))
        self._visibility: Optional[_Visibility] = None
        self._open_visibility: Optional[_Visibility] = None  # every door open
        self._base_home = home  # what reset() restores or resamples when there is no source
        self.resets = 0  # successful resets so far: a household restarts its script on one
        self._setup(home)

    @classmethod
    def load(cls, home: str = 'paper', knowledge_base: Optional[KnowledgeBase] = None,
             seed: int = 0, sensor_radius: float = 3.0, objects: str = 'home',
             spawn: Optional[Cell] = None) -> 'World':
        """
        Load a built-in home by name or a home file, and build its world.

        :raises ValueError: for an unknown home, a malformed file or a bad parameter.
        """
        from esni_core.knowledge import load_knowledge_base
        if objects not in OBJECT_MODES:
            raise ValueError(f'objects {objects!r} is not accepted; use one of '
                             f'{", ".join(OBJECT_MODES)}')
        kb = knowledge_base if knowledge_base is not None else load_knowledge_base()
        loaded = load_home_cached(home, kb, int(seed), objects)
        return cls(loaded, kb, sensor_radius, spawn, objects=objects, seed=seed, source=home)

    # --- set-up ---------------------------------------------------------------------------

    def _setup(self, home: Home) -> None:
        shape = home.walls.shape
        walls = np.array(home.walls, dtype=bool)  # own copy: compared on reset
        walls.setflags(write=False)
        objects: dict[int, WorldObject] = {}
        furniture: dict[Cell, WorldObject] = {}
        for index, placed in enumerate(home.objects, start=1):
            cell = (int(placed.cell[0]), int(placed.cell[1]))
            try:
                info = self.knowledge_base.object(placed.name)
            except KeyError as error:
                raise ValueError(f'home {home.name}: object {index} {placed.name!r} at '
                                 f'{_fmt(cell)}: {error.args[0]}') from None
            if not in_bounds(cell, shape):
                raise ValueError(f'home {home.name}: the {placed.name} (id {index}) at '
                                 f'{_fmt(cell)} is outside the {shape[1]}x{shape[0]} map')
            if walls[cell[1], cell[0]]:
                raise ValueError(f'home {home.name}: the {placed.name} (id {index}) at '
                                 f'{_fmt(cell)} is on a wall')
            obj = WorldObject(index, placed.name, cell, bool(info.movable), info.category)
            if not obj.movable:
                if cell in furniture:
                    raise ValueError(f'home {home.name}: {obj.label()} and '
                                     f'{furniture[cell].label()} share {_fmt(cell)}')
                furniture[cell] = obj
            objects[index] = obj
        for obj in objects.values():
            if obj.movable and obj.cell in furniture:
                raise ValueError(f'home {home.name}: {obj.label()} at {_fmt(obj.cell)} lies on '
                                 f'{furniture[obj.cell].label()}')
        walkable = ~walls
        for cell in furniture:
            walkable[cell[1], cell[0]] = False
        walkable.setflags(write=False)
        spawn = self._spawn_override or (int(home.spawn[0]), int(home.spawn[1]))
        self._check_spawn(spawn, shape, walls, furniture, home.name)

        self.home = home
        self._width = shape[1]
        self._walls = walls
        self._walkable = walkable
        self._furniture = furniture
        self._objects = objects
        self._ids_by_name: dict[str, list[int]] = {}
        for obj in objects.values():
            self._ids_by_name.setdefault(obj.name, []).append(obj.id)
        self._at: dict[Cell, list[int]] = {}  # cell -> ids of the objects lying there
        self._object_mask = 0  # bit y * width + x set where an object lies
        for obj in objects.values():
            self._place(obj.id, obj.cell)
        self._robot = spawn
        self._held: Optional[int] = None
        self._step = 0
        previous = self._open_visibility
        if previous is None:
            self._open_visibility = _Visibility(walls, walkable, self.sensor_radius)
        else:
            self._open_visibility = previous.for_world(walls, walkable)
        if self._open_visibility is not previous:
            self._door_views: dict[frozenset, _Visibility] = {}
        self._visibility = self._open_visibility
        self._furniture_mask = ~walls & ~walkable
        if previous is None or not (np.array_equal(walls, previous._walls)
                                    and np.array_equal(home.sections, self._door_sections)):
            self._doors = find_doors(home)
            self._door_sections = np.array(home.sections)
        self._door_by_name = {door.name: door for door in self._doors}
        self._door_at = {cell: door for door in self._doors for cell in door.cells}
        self._closed: set[str] = set()  # reset opens every door

    @staticmethod
    def _check_spawn(spawn: Cell, shape: tuple[int, int], walls: np.ndarray,
                     furniture: dict[Cell, WorldObject], name: str) -> None:
        if not in_bounds(spawn, shape):
            raise ValueError(f'spawn {_fmt(spawn)} is outside the {shape[1]}x{shape[0]} map of '
                             f'home {name}')
        if walls[spawn[1], spawn[0]]:
            raise ValueError(f'spawn {_fmt(spawn)} is a wall in home {name}')
        if spawn in furniture:
            raise ValueError(f'spawn {_fmt(spawn)} is occupied by {furniture[spawn].label()} in '
                             f'home {name}')

    def _place(self, object_id: int, cell: Cell) -> None:
        ids = self._at.get(cell)
        if ids is None:
            self._at[cell] = [object_id]
            self._object_mask |= 1 << (cell[1] * self._width + cell[0])
        else:
            ids.append(object_id)

    def _unplace(self, object_id: int, cell: Cell) -> None:
        ids = self._at[cell]
        ids.remove(object_id)
        if not ids:
            del self._at[cell]
            self._object_mask &= ~(1 << (cell[1] * self._width + cell[0]))

    # --- state ----------------------------------------------------------------------------

    @property
    def robot(self) -> Cell:
        """Return the robot's cell."""
        return self._robot

    @property
    def step_count(self) -> int:
        """Return the number of successful moves since the last reset [steps]."""
        return self._step

    @property
    def held(self) -> Optional[WorldObject]:
        """Return the held object (lying on the robot's cell), or None."""
        return self._objects[self._held] if self._held is not None else None

    @property
    def objects(self) -> dict[int, WorldObject]:
        """Return a new dict id -> object of every object, held one included."""
        return dict(self._objects)

    @property
    def walkable(self) -> np.ndarray:
        """Return the read-only bool (height, width) mask: not wall, closed door, furniture."""
        return self._walkable

    @property
    def doors(self) -> list[Door]:
        """Return the doors of the home, sorted by name (found by ``find_doors``)."""
        return list(self._doors)

    @property
    def closed_doors(self) -> set[str]:
        """Return a new set of the names of the doors closed now."""
        return set(self._closed)

    def door(self, name: str) -> Optional[Door]:
        """Return the door named ``name`` (``kitchen|hall``, either order), or None."""
        name = ' '.join(name.split())
        if name in self._door_by_name:
            return self._door_by_name[name]
        pair, _, number = name.partition(' ')
        first, _, second = pair.partition('|')
        swapped = f'{second}|{first}' + (f' {number}' if number else '')
        return self._door_by_name.get(swapped)

    def door_at(self, cell: Cell) -> Optional[Door]:
        """Return the door whose opening holds ``cell``, or None."""
        return self._door_at.get((int(cell[0]), int(cell[1])))

    def section_of(self, cell: Cell) -> str:
        """Return the true section of ``cell``: its name, ``corridor`` where unlabelled."""
        x, y = int(cell[0]), int(cell[1])
        return section_name(self.home, int(self.home.sections[y, x]))

    @property
    def shape(self) -> tuple[int, int]:
        """Return ``(height, width)`` in cells."""
        return self._walls.shape

    def objects_at(self, cell: Cell) -> list[WorldObject]:
        """Return the objects lying on ``cell`` (furniture, movables, the held one)."""
        return [self._objects[i] for i in self._at.get((int(cell[0]), int(cell[1])), ())]

    # --- motion and perception ------------------------------------------------------------

    def move(self, direction: Union[Direction, str, int]) -> MoveResult:
        """
        Move the robot one cell; refuse walls, furniture and the map's edge.

        :param direction: a Direction, its name (``'UP'``) or value (0-3).
        """
        if not isinstance(direction, Direction):
            try:
                direction = Direction.parse(direction)
            except ValueError as error:
                return MoveResult(False, f'cannot move: {error}', self._robot, self.observe(),
                                  MoveError.INVALID_DIRECTION)
        x, y = self._robot
        dx, dy = direction.delta
        target = (x + dx, y + dy)
        height, width = self._walls.shape
        if not (0 <= target[0] < width and 0 <= target[1] < height):
            reason, code = f'is outside the {width}x{height} map', MoveError.OUT_OF_MAP
        elif self._walkable[target[1], target[0]]:
            self._robot = target
            if self._held is not None:
                self._unplace(self._held, (x, y))
                self._place(self._held, target)
                self._objects[self._held] = replace(self._objects[self._held], cell=target)
            self._step += 1
            return MoveResult(True, '', target, self.observe())
        elif self._walls[target[1], target[0]]:
            reason, code = 'is a wall', MoveError.WALL
        elif target in self._furniture:
            reason = f'is occupied by {self._furniture[target].label()}'
            code = MoveError.FURNITURE
        else:
            reason = f'is in {self._door_at[target].said()}, which is closed'
            code = MoveError.WALL
        return MoveResult(False, f'cannot move {direction.name} from {_fmt(self._robot)}: '
                          f'{_fmt(target)} {reason}', self._robot, self.observe(), code)

    def observe(self) -> Observation:
        """Return what the robot sees from its cell (a lookup: walls never change)."""
        free, occupied, mask = self._visibility.lookup(self._robot)
        hits = mask & self._object_mask
        objects = []
        if hits:
            width = self._width
            rx, ry = self._robot
            cells = []
            while hits:
                low = hits & -hits
                index = low.bit_length() - 1
                hits ^= low
                x, y = index % width, index // width
                cells.append(((x - rx) ** 2 + (y - ry) ** 2, x - rx, y - ry, (x, y)))
            cells.sort()  # nearest first, in the order of disc_offsets
            for *_, cell in cells:
                objects.extend(self._objects[i] for i in sorted(self._at[cell]))
        return Observation(self._step, self._robot, self._walls.shape, free.copy(),
                           occupied.copy(), objects)

    def visible_cells(self, cell: Optional[Cell] = None) -> np.ndarray:
        """Return the (K, 2) x, y cells seen from ``cell`` (default: the robot's), a copy."""
        cell = self._robot if cell is None else (int(cell[0]), int(cell[1]))
        free, occupied, _ = self._visibility.lookup(cell)
        return np.concatenate([free, occupied])

    # --- pickup and drop ------------------------------------------------------------------

    def _adjacent_cells(self) -> list[Cell]:
        x, y = self._robot
        return [(x, y), (x, y + 1), (x, y - 1), (x - 1, y), (x + 1, y)]

    def _adjacent_objects(self) -> list[WorldObject]:
        found = []
        for cell in self._adjacent_cells():
            found.extend(self._objects[i] for i in sorted(self._at.get(cell, ()))
                         if i != self._held)
        return found

    def _resolve_name(self, name: str) -> str:
        word = name.strip().lower()
        if word in self.knowledge_base.objects:
            return word
        entry = self._vocabulary.get(word) or self._vocabulary.get(word.replace('_', ' '))
        if entry is not None and entry[0] == 'object':
            return entry[1]
        return word

    def _describe_adjacent(self) -> str:
        adjacent = self._adjacent_objects()
        if not adjacent:
            return f'nothing is on or next to the robot at {_fmt(self._robot)}'
        listed = ', '.join(f'{o.name} (id {o.id}) at {_fmt(o.cell)}' for o in adjacent)
        return f'on or next to the robot at {_fmt(self._robot)}: {listed}'

    def pickup(self, name_or_id: Union[str, int]) -> ActionResult:
        """
        Pick up an object on the robot's cell or a 4-neighbour, by id or by name.

        By name, the adjacent one of that name is taken (own cell first, then UP, DOWN, LEFT,
        RIGHT; movable before immovable); knowledge-base synonyms are understood.
        """
        if isinstance(name_or_id, (int, np.integer)) and not isinstance(name_or_id, bool):
            object_id = int(name_or_id)
            if object_id not in self._objects:
                return ActionResult(False, f'no object with id {object_id}: ids are '
                                    f'1..{len(self._objects)}', None, PickupError.NOT_FOUND)
            target = self._objects[object_id]
        elif isinstance(name_or_id, str):
            if not name_or_id.strip():
                return ActionResult(False, 'cannot pick up: give an object id or name', None,
                                    PickupError.INVALID_REQUEST)
            name = self._resolve_name(name_or_id)
            ids = self._ids_by_name.get(name, [])
            if not ids:
                return ActionResult(False, f'no object named {name_or_id!r} in this world; '
                                    f'{self._describe_adjacent()}', None, PickupError.NOT_FOUND)
            adjacent = [o for o in self._adjacent_objects() if o.name == name]
            others = [self._objects[i] for i in ids if i != self._held]
            if adjacent:
                target = next((o for o in adjacent if o.movable), adjacent[0])
            elif not others:
                target = self._objects[self._held]  # the only one of that name is held
            else:
                target = min(others, key=lambda o: (abs(o.cell[0] - self._robot[0])
                                                    + abs(o.cell[1] - self._robot[1]), o.id))
        else:
            return ActionResult(False, f'cannot pick up {name_or_id!r}: give an object id '
                                f'(int) or name (str)', None, PickupError.INVALID_REQUEST)
        if self._held is not None:
            held = self._objects[self._held]
            if held.id == target.id:
                return ActionResult(False, f'already holding {held.label()}', held,
                                    PickupError.ALREADY_HELD)
            return ActionResult(False, f'cannot pick up {target.label()}: already holding '
                                f'{held.label()}; drop it first', None, PickupError.HANDS_FULL)
        if not target.movable:
            return ActionResult(False, f'{target.label()} cannot be moved', None,
                                PickupError.IMMOVABLE)
        if target.cell not in self._adjacent_cells():
            return ActionResult(False, f'{target.label()} at {_fmt(target.cell)} is not on or '
                                f'next to the robot at {_fmt(self._robot)}', None,
                                PickupError.NOT_ADJACENT)
        self._unplace(target.id, target.cell)
        held = replace(target, cell=self._robot)
        self._objects[target.id] = held
        self._place(target.id, self._robot)
        self._held = target.id
        return ActionResult(True, '', held)

    def drop(self, cell: Optional[Cell] = None) -> ActionResult:
        """
        Put the held object on the robot's cell (default) or a free 4-neighbour.

        Refused with empty hands, outside the map, onto a wall, furniture or a cell that
        already holds another object, and onto a cell that is not the robot's or a
        4-neighbour.
        """
        if self._held is None:
            return ActionResult(False, 'cannot drop: not holding anything', None,
                                DropError.EMPTY_HANDS)
        held = self._objects[self._held]
        if cell is None:
            target = self._robot
        else:
            try:
                target = (int(cell[0]), int(cell[1]))
            except (TypeError, ValueError, IndexError):
                return ActionResult(False, f'cannot drop {held.label()}: {cell!r} is not a '
                                    f'cell (x, y)', None, DropError.INVALID_REQUEST)
        where = f'cannot drop {held.label()} on {_fmt(target)}'
        height, width = self._walls.shape
        if target not in self._adjacent_cells():
            return ActionResult(False, f"{where}: it is not the robot's cell "
                                f'{_fmt(self._robot)} or one of its 4-neighbours', None,
                                DropError.NOT_ADJACENT)
        if not in_bounds(target, self._walls.shape):
            return ActionResult(False, f'{where}: it is outside the {width}x{height} map', None,
                                DropError.OUT_OF_MAP)
        if self._walls[target[1], target[0]]:
            return ActionResult(False, f'{where}: it is a wall', None, DropError.WALL)
        if target in self._furniture:
            return ActionResult(False, f'{where}: it is occupied by '
                                f'{self._furniture[target].label()}', None, DropError.FURNITURE)
        if not self._walkable[target[1], target[0]]:
            return ActionResult(False, f'{where}: it is in {self._door_at[target].said()}, '
                                'which is closed', None, DropError.WALL)
        others = [i for i in self._at.get(target, ()) if i != self._held]
        if others:
            return ActionResult(False, f'{where}: it already holds '
                                f'{self._objects[min(others)].label()}', None,
                                DropError.CELL_TAKEN)
        self._unplace(held.id, held.cell)
        dropped = replace(held, cell=target)
        self._objects[held.id] = dropped
        self._place(held.id, target)
        self._held = None
        return ActionResult(True, '', dropped, DropError.NONE)

    # --- changes people make: doors and objects ------------------------------------------

    def set_door(self, name: str, closed: bool) -> ChangeResult:
        """
        Close or open a door; a closed door is a wall for motion, drops and sight.

        Refused for an unknown door (the message lists the home's doors) and, to close it,
        while the robot or any object stands in its opening. A door already in that state is
        no error: success with a note and no change.
        """
        door = self.door(str(name))
        verb = 'close' if closed else 'open'
        if door is None:
            known = ', '.join(self._door_by_name) or 'none: this home has no doors'
            return ChangeResult(False, f'cannot {verb} door {name!r}: there is no such door; '
                                f'the doors are {known}', None)
        if (door.name in self._closed) == bool(closed):
            state = 'closed' if closed else 'open'
            return ChangeResult(True, f'{door.said()} is already {state}', None)
        if closed:
            if self._robot in door.cells:
                return ChangeResult(False, f'cannot close {door.said()}: the robot stands in it '
                                    f'at {_fmt(self._robot)}', None)
            for cell in door.cells:
                if cell in self._at:
                    obj = self._objects[min(self._at[cell])]
                    return ChangeResult(False, f'cannot close {door.said()}: {obj.label()} '
                                        f'lies in it at {_fmt(cell)}', None)
            self._closed.add(door.name)
        else:
            self._closed.discard(door.name)
        self._doors_changed(door)
        kind = 'closed' if closed else 'opened'
        return ChangeResult(True, '', WorldChange(self._step, kind, None, None, None, door, False,
                                                  f'{door.said()} {kind}'))

    def _doors_changed(self, door: Door) -> None:
        """Rebuild the masks and the visibility table for the set of closed doors."""
        key = frozenset(self._closed)
        closed_cells = [door.cells for door in self._doors if door.name in key]
        solid = self._walls.copy()
        for cells in closed_cells:
            for x, y in cells:
                solid[y, x] = True
        walkable = ~solid & ~self._furniture_mask
        walkable.setflags(write=False)
        self._walkable = walkable
        if not key:
            self._visibility = self._open_visibility
            return
        view = self._door_views.pop(key, None)
        if view is None:
            solid.setflags(write=False)
            view = self._visibility.patched(solid, walkable, [door.cells])
        self._door_views[key] = view  # most recently used last
        while len(self._door_views) > DOOR_VIEWS_KEPT:
            del self._door_views[next(iter(self._door_views))]
        self._visibility = view

    def move_object(self, object_id: int, cell: Cell) -> ChangeResult:
        """
        Move an object as a person would: pick it up anywhere, put it on ``cell``.

        Refused for an unknown id, furniture, the held object, and a cell outside the map, on
        a wall, a closed door or furniture, holding another object, or the robot's cell
        (people do not put things under the robot; the held object lies there). An open
        doorway is allowed (the door then cannot close until it is moved away).
        """
        try:
            object_id = int(object_id)
            target = (int(cell[0]), int(cell[1]))
        except (TypeError, ValueError, IndexError):
            return ChangeResult(False, f'cannot move object {object_id!r} to {cell!r}: give an '
                                'object id and a cell (x, y)', None)
        if object_id not in self._objects:
            return ChangeResult(False, f'cannot move object {object_id}: no object with that '
                                f'id; ids are 1..{len(self._objects)}', None)
        obj = self._objects[object_id]
        where = f'cannot move {obj.label()} to {_fmt(target)}'
        if not obj.movable:
            return ChangeResult(False, f'cannot move {obj.label()}: it is furniture', None)
        if object_id == self._held:
            return ChangeResult(False, f'cannot move {obj.label()}: the robot holds it', None)
        height, width = self._walls.shape
        if not in_bounds(target, self._walls.shape):
            return ChangeResult(False, f'{where}: it is outside the {width}x{height} map', None)
        if target == obj.cell:
            return ChangeResult(True, f'{obj.label()} is already at {_fmt(target)}', None)
        if self._walls[target[1], target[0]]:
            return ChangeResult(False, f'{where}: it is a wall', None)
        if target in self._furniture:
            return ChangeResult(False, f'{where}: it is occupied by '
                                f'{self._furniture[target].label()}', None)
        if not self._walkable[target[1], target[0]]:
            return ChangeResult(False, f'{where}: it is in {self._door_at[target].said()}, '
                                'which is closed', None)
        if target == self._robot:
            return ChangeResult(False, f"{where}: it is the robot's cell", None)
        if target in self._at:
            other = self._objects[min(self._at[target])]
            return ChangeResult(False, f'{where}: it already holds {other.label()}', None)
        origin = obj.cell
        self._unplace(object_id, origin)
        moved = replace(obj, cell=target)
        self._objects[object_id] = moved
        self._place(object_id, target)
        before, after = self.section_of(origin), self.section_of(target)
        if before == after:
            text = f'{moved.label()} was moved within {room_said(before)}'
        else:
            text = f'{moved.label()} was moved from {room_said(before)} to {room_said(after)}'
        return ChangeResult(True, '', WorldChange(self._step, 'moved', moved, origin, target, None,
                                                  False, text))

    # --- reset and truth ------------------------------------------------------------------

    def reset(self, home: Union[Home, str, None] = None, seed: Optional[int] = None) -> None:
        """
        Start again: robot at spawn, nothing held, step 0, objects placed anew, doors open.

        :param home: a Home, a built-in name or a file; None keeps the current home. The
            ``spawn`` override is kept only when the home is kept.
        :param seed: seed for sampled objects; None keeps the current one.
        :raises ValueError: for an unknown home or a malformed file (the world is unchanged).
        """
        seed = self.seed if seed is None else int(seed)
        source, base, spawn_override = self.source, self._base_home, self._spawn_override
        if home is not None:
            spawn_override = None
            if isinstance(home, Home):
                source, base = '', home
            else:
                source = str(home)
        if source:
            new_home = self._load(source, seed)
        elif self.objects_mode == 'sampled':
            new_home = self._sampled(base, seed)
        else:
            new_home = base
        previous = self._spawn_override
        self._spawn_override = spawn_override
        try:
            self._setup(new_home)  # validates before it changes anything
        except ValueError:
            self._spawn_override = previous
            raise
        self.resets += 1
        self.seed, self.source, self._base_home = seed, source, base

    def _load(self, source: str, seed: int) -> Home:
        return load_home_cached(source, self.knowledge_base, seed, self.objects_mode)

    def _sampled(self, home: Home, seed: int) -> Home:
        from esni_core.placement import sample_objects
        placed = sample_objects(home, self.knowledge_base, seed)
        return replace(home, objects=[PlacedObject(o.name, o.cell) for o in placed])

    def ground_truth(self) -> GroundTruth:
        """Return the truth: occupancy (closed doors 100), sections, objects, robot, step."""
        occupancy = np.where(self._walkable, 0, 100).astype(np.int8)
        return GroundTruth(occupancy, np.array(self.home.sections, dtype=np.int16),
                           list(self.home.section_names),
                           [self._objects[i] for i in sorted(self._objects)], self._robot,
                           self._held or 0, self._step, float(self.home.resolution),
                           (float(self.home.origin[0]), float(self.home.origin[1])))
