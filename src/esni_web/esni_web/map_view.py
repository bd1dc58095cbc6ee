"""
What the page draws, as JSON messages: a frame of the scene, and per page only what changed.

Pure Python (numpy, scipy), no rclpy. The node turns its ``SceneState`` into a
:class:`Frame` (copies, so the web thread never reads arrays the ROS thread writes) at most
``update_rate`` times a second; each page has a :class:`MapView` that remembers what it was
sent and answers a new frame with the messages that bring it up to date:

- ``grid``: the whole layer of cell codes when the page has none, or the geometry changed;
- ``grid_diff``: the indices and new codes of the cells that changed, when they are fewer
  than a quarter of the grid (a 200 x 200 map growing by one view sends a few hundred);
- ``rooms``: the sections (id, what a person calls it, colour, where to write the name) and
  the boundary points, when they changed;
- ``scene``: objects, robot and plan, when they changed (closed doors are cell codes);
- ``trajectory``: the cells the robot went through since the last message; after a
  ``grid`` (a page draws a new grid without the old trajectory) all of them again.

Cell codes, one byte per cell, row-major from the bottom row (``index = y * width + x``):
0 unknown, 1 free, 2 wall, 3 furniture, 4 closed door; plus ``16 + i`` for a free cell of
section ``i`` of the ``rooms`` message. Arrays travel base64-encoded.
"""

import base64
from dataclasses import dataclass
from typing import Any, Optional, Sequence

from esni_core import render
from esni_core.render import section_colour
from esni_core.room_names import person_names, Rooms
import numpy as np
from scipy import ndimage

Cell = tuple[int, int]

# The page's cell codes are the renderer's kinds of cell.
UNKNOWN, FREE, WALL = render.UNKNOWN_CELL, render.FREE_CELL, render.WALL_CELL
FURNITURE, CLOSED_DOOR = render.FURNITURE_CELL, render.CLOSED_DOOR_CELL
SECTION_BASE = render.SECTION_CELL
MAX_SECTIONS = 255 - SECTION_BASE
# A diff larger than this share of the grid is sent as the whole grid: it is smaller.
DIFF_SHARE = 0.25


@dataclass(frozen=True)
class Room:
    """A section as the page shows it."""

    index: int                # its index in the section map: cells of code 16 + index
    section: str              # the id on the topics (bedroom_2)
    name: str                 # what a person calls it (the second bedroom, Anna's room)
    colour: str               # '#rrggbb', the colour esni render gives it
    anchor: Cell              # where its name is written: its most interior cell


@dataclass
class Frame:
    """One moment of the scene, in cells of the map grid."""

    width: int
    height: int
    resolution: float                       # [m/cell]
    origin: tuple[float, float]             # [m], frame map, of cell (0, 0)'s corner
    codes: np.ndarray                       # uint8 [H, W], see the module docstring
    rooms: tuple[Room, ...] = ()
    boundary_points: tuple[Cell, ...] = ()
    objects: tuple[tuple[str, Cell, bool, str], ...] = ()  # (name, cell, movable, note)
    robot: Optional[Cell] = None
    plan: tuple[Cell, ...] = ()
    # The cells the robot went through: the node's own list, which only grows (a reset
    # starts a new list and a new generation), read up to ``trajectory_length``; so a frame
    # costs nothing however long the robot has driven.
    trajectory: Sequence[Cell] = ()
    trajectory_length: int = 0
    trajectory_generation: int = 0

    def geometry(self) -> dict:
        """Return the grid's geometry as the page needs it."""
        return {'width': self.width, 'height': self.height, 'resolution': self.resolution,
                'origin': list(self.origin)}


def cell_codes(occupancy: np.ndarray, labels: Optional[np.ndarray] = None,
               furniture: Sequence[Cell] = (), closed_doors: Sequence[Cell] = ()) -> np.ndarray:
    """
    Return the page's byte per cell of a map and its sections (module docstring).

    The kinds of ``esni_core.render.cell_kinds``, the renderer's own rule, in one byte.

    :param occupancy: int8 ``[H, W]``: -1 unknown, 0 free, 100 occupied.
    :param labels: int16 ``[H, W]`` section index (-1 none), or None; indices at or above
        ``MAX_SECTIONS`` are not coloured.
    :raises ValueError: if ``labels`` has another shape than ``occupancy``.
    """
    if labels is not None:
        labels = np.asarray(labels)
        labels = np.where(labels < MAX_SECTIONS, labels, -1)
    return render.cell_kinds(occupancy, labels, furniture, closed_doors).astype(np.uint8)


def rooms_of(labels: Optional[np.ndarray], section_names: Sequence[str],
             given_names: Optional[dict[str, str]] = None) -> tuple[Room, ...]:
    """
    Return the rooms of a section map, named as the robot names them to people.

    :param given_names: section id -> a name the person gave it ("Anna's room"), which
        wins over the generated one.
    """
    if labels is None or not len(section_names):
        return ()
    names = person_names(Rooms.from_labels(labels, list(section_names)))
    given_names = given_names or {}
    rooms = []
    for index, section in enumerate(section_names):
        mask = labels == index
        if not mask.any():
            continue
        # The cell farthest from the room's edge: inside even an L-shaped room.
        depth = ndimage.distance_transform_edt(np.pad(mask, 1))[1:-1, 1:-1]
        y, x = np.unravel_index(int(np.argmax(depth)), depth.shape)
        rooms.append(Room(index=index, section=section,
                          name=given_names.get(section) or names.get(section, section),
                          colour=_hex(section_colour(section)),
                          anchor=(int(x), int(y))))
    return tuple(rooms)


def _hex(rgb: Sequence[float]) -> str:
    return '#' + ''.join(f'{round(255 * c):02x}' for c in rgb)


def palette() -> dict[str, str]:
    """Return the colours of the page: esni render's, so the page and the PNG agree."""
    return {'unknown': _hex(render.UNKNOWN_COLOUR), 'free': _hex(render.FREE_COLOUR),
            'wall': _hex(render.WALL_COLOUR), 'furniture': _hex(render.FURNITURE_CELL_COLOUR),
            'closed_door': render.CLOSED_DOOR_COLOUR, 'robot': render.ROBOT_COLOUR,
            'plan': render.PLAN_COLOUR, 'trajectory': render.TRAJECTORY_COLOUR,
            'movable': render.MOVABLE_COLOUR, 'furniture_marker': render.FURNITURE_COLOUR,
            'boundary': render.BOUNDARY_COLOUR}


def _b64(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode('ascii')


class MapView:
    """What one page was sent, so that the next frame sends it only what changed."""

    def __init__(self):
        self._codes: Optional[np.ndarray] = None
        self._geometry: Optional[dict] = None
        self._rooms: Optional[dict] = None
        self._scene: Optional[dict] = None
        self._trajectory = (-1, 0)  # (generation, cells sent)

    def updates(self, frame: Frame) -> list[dict[str, Any]]:
        """Return the messages that bring the page from what it was sent to ``frame``."""
        messages = []
        geometry = frame.geometry()
        whole = self._codes is None or geometry != self._geometry
        if not whole:
            changed = np.flatnonzero(frame.codes.ravel() != self._codes.ravel())
            whole = len(changed) > DIFF_SHARE * frame.codes.size
        if whole:
            messages.append({'type': 'grid', **geometry, 'codes': _b64(frame.codes.ravel())})
            self._trajectory = (-1, 0)  # a page drops its trajectory with a new grid
        elif len(changed):
            messages.append({'type': 'grid_diff', 'indices': _b64(changed.astype('<u4')),
                             'codes': _b64(frame.codes.ravel()[changed])})
        self._codes, self._geometry = frame.codes, geometry
        rooms = {'type': 'rooms',
                 'rooms': [{'index': r.index, 'section': r.section, 'name': r.name,
                            'colour': r.colour,
                            'anchor': list(r.anchor)} for r in frame.rooms],
                 'boundary_points': [list(c) for c in frame.boundary_points]}
        if rooms != self._rooms:
            messages.append(rooms)
            self._rooms = rooms
        scene = {'type': 'scene',
                 'objects': [{'name': n, 'cell': list(c), 'movable': m, 'note': note}
                             for n, c, m, note in frame.objects],
                 'robot': list(frame.robot) if frame.robot is not None else None,
                 'plan': [list(c) for c in frame.plan]}
        if scene != self._scene:
            messages.append(scene)
            self._scene = scene
        messages += self._trajectory_update(frame)
        return messages

    def _trajectory_update(self, frame: Frame) -> list[dict]:
        generation, sent = self._trajectory
        if generation != frame.trajectory_generation or frame.trajectory_length < sent:
            sent = 0  # a new trajectory (a reset, a new page): the page starts over
        elif frame.trajectory_length == sent:
            return []
        self._trajectory = (frame.trajectory_generation, frame.trajectory_length)
        cells = frame.trajectory[sent:frame.trajectory_length]
        return [{'type': 'trajectory', 'start': sent, 'cells': [list(c) for c in cells]}]
