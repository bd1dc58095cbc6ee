"""
The person's corrections of the room map: rename, merge and split rooms.

Pure Python (numpy, scipy, PyYAML), no rclpy. Automatic segmentation is sometimes wrong, so
the person may say what a room is, join two rooms or cut one in two; the segmentation node
applies the corrections in force to every result it publishes (``apply_corrections``).

**They stick to the room, not to ids.** Section ids renumber as the map grows (``bedroom_2``
may become ``bedroom``), so each correction is anchored in the map frame, in metres: a
point inside each room it names (for a room named by its id, the cell farthest from its
edge, ``room_anchor``) and a split's line ends. Applied to a new segmentation, a point finds
its room again. A correction whose anchor lies in no room yet (not explored so far), or
that cannot be made on this map (a line that does not cut the room in two now), *waits*:
it is kept, not applied, and applies as soon as it can.

The corrections, applied in the order they were made, each to the map the earlier ones
left (so a rename after a merge names the merged room):

- **rename** to a section kind (``kitchen``, ``living room``, ``the bathroom``): the room's
  kind changes for everything (voting, navigation, the commander's words), its
  confidence becomes 1 (the person said so) and a name it was given is dropped (the
  person says what it is now). Rooms are numbered again by kind, largest first
  (``esni_core.room_names.number_rooms``), so ``bedroom``/``bedroom_2`` stay consistent.
- **rename** to anything else (``Anna's room``, ``the music room``): a *given name*
  (``esni_core.room_names.given_name``: 1 to 40 characters with a letter). The room keeps
  its kind and id; people hear the given name (``room_names.person_names``) and may say it.
  A name is one room's: given to another room, the first room loses it. A section id
  (``bedroom_2``) is refused: numbers follow the rooms' sizes.
- **merge** two rooms that share a border: the second joins the first, which keeps its
  kind, confidence and given name (else the second's given name).
- **split** a room along a line: the line's cells within the room, the line extended at
  both ends while it stays in the room (a line drawn most of the way across reaches the
  walls), cut it; the largest part (with the line's cells) keeps the room's kind, given
  name and confidence, the rest becomes a new room **of the same kind**, numbered by size
  (``bedroom_2``). Chosen over voting it again: the person drew the line because the
  segmentation's evidence got the room wrong, and naming the new part is one more rename.
  Each part must hold at least ``MIN_PART`` cells.

Saved as YAML (``save_corrections``: temp file and rename, so a crash leaves the old file
or the new one, never half of one); ``load_corrections`` raises ``CorrectionsFileError``
naming the file and the entry.
"""

from dataclasses import dataclass, field
import math
import os
import pathlib
import re
import tempfile
from typing import Optional, Sequence

from esni_core.codes import CorrectError
from esni_core.grid import Cell, in_bounds
from esni_core.room_names import (given_name, kind, number_rooms, person_names, Rooms,
                                  same_given_name)
from esni_segmentation.segmentation import NO_SECTION, Segmentation
import numpy as np
from scipy import ndimage
import yaml

RENAME, MERGE, SPLIT = 'rename', 'merge', 'split'
ACTIONS = (RENAME, MERGE, SPLIT)
# The anchors: rename (inside,), merge (into, joining), split (inside, line start, line end).
POINTS = {RENAME: 1, MERGE: 2, SPLIT: 3}
MIN_PART = 4           # fewest cells of each part of a split [cells]
MAX_CORRECTIONS = 100  # most corrections in force
FILE_VERSION = 1

Point = tuple[float, float]
_ID = re.compile(r'^(?P<kind>.+)_[0-9]+$')


class NotApplied(ValueError):
    """A correction that cannot be made on this map: why, and what is accepted."""

    def __init__(self, code: CorrectError, message: str):
        super().__init__(message)
        self.code = code


class CorrectionsFileError(ValueError):
    """A corrections file that cannot be read: the message names the file and the entry."""


@dataclass(frozen=True)
class MapFrame:
    """Where the grid lies in the map frame: cell size [m] and origin of cell (0, 0) [m]."""

    resolution: float
    origin: Point = (0.0, 0.0)

    def cell(self, point: Point) -> Cell:
        """Return the cell a point [m] lies in."""
        return (int(np.floor((point[0] - self.origin[0]) / self.resolution)),
                int(np.floor((point[1] - self.origin[1]) / self.resolution)))

    def point(self, cell: Cell) -> Point:
        """Return the centre of a cell [m]."""
        return (self.origin[0] + (cell[0] + 0.5) * self.resolution,
                self.origin[1] + (cell[1] + 0.5) * self.resolution)


@dataclass(frozen=True)
class Correction:
    """One correction, anchored in the map frame (module docstring)."""

    action: str                # rename, merge or split
    points: tuple[Point, ...]  # [m]: rename (inside,), merge (into, joining), split (inside,
    #                            line start, line end)
    name: str = ''             # rename: a section kind or a given name
    was: str = ''              # what the robot called the room(s) when it was made

    def __post_init__(self):
        """Check the action and the number of points."""
        if self.action not in ACTIONS:
            raise ValueError(f'unknown correction {self.action!r}: use one of '
                             f'{", ".join(ACTIONS)}')
        if len(self.points) != POINTS[self.action]:
            raise ValueError(f'a {self.action} takes {POINTS[self.action]} points, got '
                             f'{len(self.points)}')
        if self.action == RENAME and not self.name.strip():
            raise ValueError('a rename needs a name')

    def sentence(self, sections: Sequence[str], waiting: Optional[NotApplied] = None) -> str:
        """
        Return the correction as a plain sentence, and why it waits if it does.

        :param sections: the section kinds, to tell a rename to a kind from a given name.
        """
        where = [_said_point(point) for point in self.points]
        was = self.was or 'the room'
        if self.action == RENAME:
            section = _as_kind(self.name, sections)
            what = f'is {_kind_said(section)}' if section else f'is called "{self.name}"'
            text = f'{_capital(was)}, at {where[0]}, {what}.'
        elif self.action == MERGE:
            text = f'{_capital(was)}, at {where[0]} and {where[1]}, are one room.'
        else:
            text = (f'{_capital(was)}, at {where[0]}, is two rooms, cut along the line from '
                    f'{where[1]} to {where[2]}.')
        if waiting is not None:
            text = f'{text[:-1]} (waiting: {waiting}).'
        return text


@dataclass
class Applied:
    """A segmentation with the corrections applied, and which of them wait (and why)."""

    segmentation: Segmentation
    waiting: list[Optional[NotApplied]] = field(default_factory=list)  # per correction

    @property
    def applied(self) -> int:
        """Return how many corrections were applied."""
        return sum(reason is None for reason in self.waiting)


def apply_corrections(segmentation: Segmentation, corrections: Sequence[Correction],
                      frame: MapFrame, sections: Sequence[str]) -> Applied:
    """
    Return ``segmentation`` with ``corrections`` applied in order (module docstring).

    :param frame: the grid's place in the map frame, to find the anchors' cells.
    :param sections: the section kinds in knowledge-base order (the order of ``names``).
    """
    rooms = _Working.of(segmentation)
    waiting: list[Optional[NotApplied]] = []
    for correction in corrections:
        try:
            _APPLY[correction.action](rooms, correction, frame, sections)
        except NotApplied as reason:
            waiting.append(reason)
        else:
            waiting.append(None)
    return Applied(rooms.segmentation(segmentation.method, sections), waiting)


def make_correction(segmentation: Segmentation, frame: MapFrame, action: str, *,
                    points: Sequence[Point] = (), rooms: Sequence[str] = (), name: str = '',
                    line: Optional[tuple[Point, Point]] = None) -> Correction:
    """
    Return the correction a request asks for, anchored on the (corrected) ``segmentation``.

    Rooms come EITHER as points [m] OR as names (a section id or a given name, any case);
    a split without either cuts the room under the line's middle.

    :raises NotApplied: INVALID_REQUEST for the wrong number of rooms or both kinds of
        them, UNKNOWN_ROOM, BAD_NAME (empty, too long, an id), BAD_LINE (no line).
    """
    if action not in ACTIONS:
        raise NotApplied(CorrectError.INVALID_REQUEST, f'unknown correction {action!r}: use '
                         f'one of {", ".join(ACTIONS)}')
    wanted = {RENAME: 1, MERGE: 2, SPLIT: 1}[action]
    if points and rooms:
        raise NotApplied(CorrectError.INVALID_REQUEST, 'give the rooms either as points or as '
                         'names, not both')
    given = list(points) + (list(line) if line is not None else [])
    if not all(math.isfinite(value) for point in given for value in point):
        raise NotApplied(CorrectError.OFF_MAP, 'a point must be two finite numbers [m], '
                         f'got {[tuple(point) for point in given]}')
    count = len(points) or len(rooms)
    if count != wanted and not (action == SPLIT and count == 0):
        raise NotApplied(CorrectError.INVALID_REQUEST, f'a {action} takes {wanted} room'
                         f'{"s" if wanted > 1 else ""}, got {count}' +
                         (' (or none: the room under the line)' if action == SPLIT else ''))
    if action == RENAME:
        name = _checked_name(name)
    if action == SPLIT:
        if line is None:
            raise NotApplied(CorrectError.BAD_LINE, 'a split needs a line: its two ends in '
                             'the map frame [m]')
        if frame.cell(line[0]) == frame.cell(line[1]):
            raise NotApplied(CorrectError.BAD_LINE, f'the line from {_said_point(line[0])} to '
                             f'{_said_point(line[1])} is shorter than a cell: draw it across '
                             'the room, from wall to wall')
    anchors = [room_anchor(segmentation, frame, room) for room in rooms] or \
        [(float(x), float(y)) for x, y, *_ in points]
    if action == SPLIT and not anchors:
        anchors = [((line[0][0] + line[1][0]) / 2, (line[0][1] + line[1][1]) / 2)]
    said = person_names(_rooms_of(segmentation))
    was = []
    for anchor in anchors:
        index = _room_at(_Working.of(segmentation), frame, anchor)
        was.append(said[segmentation.names[index]])
    ends = tuple((float(x), float(y)) for x, y, *_ in line) if action == SPLIT else ()
    return Correction(action, tuple(anchors) + ends, name if action == RENAME else '',
                      ' and '.join(was))


def room_anchor(segmentation: Segmentation, frame: MapFrame, room: str) -> Point:
    """
    Return the point [m] that stands for a room named by its id or given name (any case).

    The room's cell farthest from its edge (ties: lowest ``(y, x)``): the cell a growing
    map is least likely to give to another room.

    :raises NotApplied: UNKNOWN_ROOM naming the rooms there are.
    """
    index = _room_index(segmentation, room)
    mask = np.pad(segmentation.labels == index, 1)
    depth = ndimage.distance_transform_edt(mask)[1:-1, 1:-1]
    y, x = np.unravel_index(int(np.argmax(depth)), depth.shape)
    return frame.point((int(x), int(y)))


def describe_rooms(segmentation: Segmentation) -> list[str]:
    """Return one line per room: its id, what people call it and its size [cells]."""
    said = person_names(_rooms_of(segmentation))
    sizes = segmentation.sizes()
    return [f'{name}: {said[name]} ({sizes[name]} cells)' for name in segmentation.names]


# --- applying ---------------------------------------------------------------------------

@dataclass
class _Working:
    """A segmentation being corrected: room index per cell and each room's attributes."""

    labels: np.ndarray                  # int32 [y, x], room index or NO_SECTION
    kinds: list[str]
    given: list[str]
    confidence: Optional[list[float]]   # None when the method does not say

    @classmethod
    def of(cls, segmentation: Segmentation) -> '_Working':
        names = segmentation.names
        given = list(segmentation.given_names or [''] * len(names))
        confidence = list(segmentation.confidence) if segmentation.confidence else None
        return cls(segmentation.labels.astype(np.int32), [kind(name) for name in names],
                   given, confidence)

    def segmentation(self, method: str, sections: Sequence[str]) -> Segmentation:
        """Return the rooms as a Segmentation, numbered by kind, largest first."""
        order = list(dict.fromkeys([*sections, *self.kinds]))
        sizes = np.bincount(self.labels[self.labels >= 0].ravel(),
                            minlength=len(self.kinds))[:len(self.kinds)]
        kinds = [order.index(k) if size else -1 for k, size in zip(self.kinds, sizes)]
        names, name_of = number_rooms(kinds, sizes.tolist(), order)
        remap = np.full(len(self.kinds) + 1, NO_SECTION, dtype=np.int16)
        remap[:len(self.kinds)] = name_of
        labels = remap[np.where(self.labels >= 0, self.labels, len(self.kinds))]
        given, confidence = [''] * len(names), [0.0] * len(names)
        for room, index in enumerate(name_of):
            if index >= 0:
                given[index] = self.given[room]
                if self.confidence is not None:
                    confidence[index] = self.confidence[room]
        return Segmentation(labels.astype(np.int16), names, method,
                            confidence if self.confidence is not None else None,
                            given if any(given) else None)


def _rename(rooms: _Working, correction: Correction, frame: MapFrame,
            sections: Sequence[str]) -> None:
    room = _room_at(rooms, frame, correction.points[0])
    section = _as_kind(correction.name, sections)
    if section:
        rooms.kinds[room], rooms.given[room] = section, ''
        if rooms.confidence is not None:
            rooms.confidence[room] = 1.0
        return
    name = _checked_name(correction.name)
    rooms.given = ['' if same_given_name(other, name) else other for other in rooms.given]
    rooms.given[room] = name


def _merge(rooms: _Working, correction: Correction, frame: MapFrame,
           sections: Sequence[str]) -> None:
    into, joining = (_room_at(rooms, frame, point) for point in correction.points)
    if into == joining:
        raise NotApplied(CorrectError.SAME_ROOM, f'both points are in one room '
                         f'({_said_point(correction.points[0])} and '
                         f'{_said_point(correction.points[1])}): give two rooms to merge')
    if not _touching(rooms.labels, into, joining):
        raise NotApplied(CorrectError.NOT_TOUCHING, 'the two rooms share no border: only '
                         'rooms next to each other can be merged')
    rooms.labels[rooms.labels == joining] = into
    rooms.given[into] = rooms.given[into] or rooms.given[joining]
    rooms.given[joining] = ''


def _split(rooms: _Working, correction: Correction, frame: MapFrame,
           sections: Sequence[str]) -> None:
    room = _room_at(rooms, frame, correction.points[0])
    start, end = correction.points[1:]
    for point in (start, end):
        _on_map(rooms.labels.shape, frame, point)
    mask = rooms.labels == room
    cut = _cut_cells(mask, frame, start, end)
    parts, count = ndimage.label(mask & ~cut)  # 4-connected: the robot's moves
    sizes = np.bincount(parts.ravel(), minlength=count + 1)[1:]
    line = f'the line from {_said_point(start)} to {_said_point(end)}'
    if count < 2:
        raise NotApplied(CorrectError.BAD_LINE, f'{line} does not cut the room in two: draw '
                         'it across the room, from wall to wall')
    keep = int(np.argmax(sizes)) + 1
    rest = mask & (parts != keep) & (parts > 0)
    if int(rest.sum()) < MIN_PART:
        raise NotApplied(CorrectError.BAD_LINE, f'{line} cuts off only {int(rest.sum())} '
                         f'cells (at least {MIN_PART} make a room): draw it across the room')
    rooms.labels[rest] = len(rooms.kinds)
    rooms.kinds.append(rooms.kinds[room])
    rooms.given.append('')
    if rooms.confidence is not None:
        rooms.confidence.append(rooms.confidence[room])


_APPLY = {RENAME: _rename, MERGE: _merge, SPLIT: _split}


def _cut_cells(mask: np.ndarray, frame: MapFrame, start: Point, end: Point) -> np.ndarray:
    """Return the room's cells on the line, extended both ways while it stays in the room."""
    height, width = mask.shape
    a = np.array(start, dtype=float)
    b = np.array(end, dtype=float)
    length = float(np.hypot(*(b - a))) / frame.resolution  # [cells]
    reach = (height + width) / max(length, 1e-9)            # beyond the map either way
    steps = int(np.ceil((1 + 2 * reach) * length * 4)) + 2   # a quarter cell apart
    cells, ts = [], []
    for t in np.linspace(-reach, 1 + reach, steps):
        cell = frame.cell(tuple(a + t * (b - a)))
        if in_bounds(cell, mask.shape) and (not cells or cells[-1] != cell):
            cells.append(cell)
            ts.append(t)
    cut = np.zeros(mask.shape, dtype=bool)
    inside = [i for i, t in enumerate(ts) if 0.0 <= t <= 1.0]
    if not inside:
        return cut
    first, last = inside[0], inside[-1]
    while first > 0 and mask[cells[first - 1][1], cells[first - 1][0]]:
        first -= 1
    while last + 1 < len(cells) and mask[cells[last + 1][1], cells[last + 1][0]]:
        last += 1
    for x, y in cells[first:last + 1]:
        cut[y, x] = True
    return cut & mask


def _touching(labels: np.ndarray, a: int, b: int) -> bool:
    """Return whether a cell of room ``a`` has a 4-neighbour of room ``b``."""
    horizontal = (labels[:, :-1] == a) & (labels[:, 1:] == b) | \
        (labels[:, :-1] == b) & (labels[:, 1:] == a)
    vertical = (labels[:-1, :] == a) & (labels[1:, :] == b) | \
        (labels[:-1, :] == b) & (labels[1:, :] == a)
    return bool(horizontal.any() or vertical.any())


def _on_map(shape: tuple[int, int], frame: MapFrame, point: Point) -> Cell:
    cell = frame.cell(point)
    if not in_bounds(cell, shape):
        low_x, low_y = frame.origin
        high_x = low_x + shape[1] * frame.resolution
        high_y = low_y + shape[0] * frame.resolution
        raise NotApplied(CorrectError.OFF_MAP, f'the point {_said_point(point)} is off the map '
                         f'(x {low_x:g} to {high_x:g} m, y {low_y:g} to {high_y:g} m)')
    return cell


def _room_at(rooms: _Working, frame: MapFrame, point: Point) -> int:
    """
    Return the room a point lies in; on furniture or a doorstep, the room most around it.

    :raises NotApplied: OFF_MAP, or NO_ROOM_THERE for a point with no room within a cell.
    """
    x, y = _on_map(rooms.labels.shape, frame, point)
    label = int(rooms.labels[y, x])
    if label >= 0:
        return label
    around = rooms.labels[max(y - 1, 0):y + 2, max(x - 1, 0):x + 2]
    around = around[around >= 0]
    if around.size:
        return int(np.bincount(around).argmax())
    raise NotApplied(CorrectError.NO_ROOM_THERE, f'the point {_said_point(point)} (cell '
                     f'{x}, {y}) is in no room: a wall, furniture, a corridor or a place not '
                     'explored yet; give a point inside a room')


def _room_index(segmentation: Segmentation, room: str) -> int:
    for index, name in enumerate(segmentation.names):
        given = (segmentation.given_names or [''] * len(segmentation.names))[index]
        if name == room.strip().lower().replace(' ', '_') or \
                (given and same_given_name(given, room)):
            return index
    named = [f'{name} ("{given}")' if given else name for name, given in
             zip(segmentation.names, segmentation.given_names or [''] * len(segmentation.names))]
    raise NotApplied(CorrectError.UNKNOWN_ROOM, f'there is no room {room!r} on the map (rooms: '
                     f'{", ".join(named) or "none yet"})')


def _rooms_of(segmentation: Segmentation) -> Rooms:
    return Rooms.from_labels(segmentation.labels, segmentation.names, segmentation.confidence,
                             segmentation.given_names)


def _words(name: str) -> str:
    words = name.strip().lower().replace('-', ' ').replace('_', ' ').split()
    if words[:1] in (['the'], ['a'], ['an']):
        words = words[1:]
    return '_'.join(words)


def _as_kind(name: str, sections: Sequence[str]) -> str:
    """Return the section kind a new name says (``the living room``), or '' for a name."""
    words = _words(name)
    return words if words in sections else ''


def _checked_name(name: str) -> str:
    """
    Return a new name tidied: a kind word as it is, else a checked given name.

    :raises NotApplied: BAD_NAME for an empty or too long name, or a section id.
    """
    words = _words(name) if name.strip() else ''
    if _ID.match(words):
        raise NotApplied(CorrectError.BAD_NAME, f'{name.strip()!r} is a room id (numbers '
                         "follow the rooms' sizes): rename to a kind such as "
                         f'{_ID.match(words).group("kind")} or to a name such as '
                         '"Anna\'s room"')
    try:
        return given_name(name)
    except ValueError as error:
        raise NotApplied(CorrectError.BAD_NAME, f'{error}, or a kind such as kitchen') \
            from None


def _kind_said(section: str) -> str:
    spoken = section.replace('_', ' ')
    return f'{"an" if spoken[:1] in "aeiou" else "a"} {spoken}'


def _said_point(point: Point) -> str:
    return f'({point[0]:.2f}, {point[1]:.2f}) m'


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]


# --- the file ---------------------------------------------------------------------------

def save_corrections(path: os.PathLike, corrections: Sequence[Correction]) -> None:
    """
    Write the corrections to a YAML file atomically (a temp file beside it, then a rename).

    :raises OSError: if the directory cannot be written.
    """
    path = pathlib.Path(path)
    data = {'version': FILE_VERSION, 'corrections': [
        {'action': c.action, 'points': [[float(x), float(y)] for x, y in c.points],
         **({'name': c.name} if c.name else {}), **({'was': c.was} if c.was else {})}
        for c in corrections]}
    text = ('# The room map corrections of ESNI (esni_segmentation.corrections), applied in '
            'order.\n' + yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temp = tempfile.mkstemp(prefix=f'.{path.name}.', dir=path.parent)
    try:
        with os.fdopen(handle, 'w', encoding='utf-8') as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temp, path)
    except BaseException:
        pathlib.Path(temp).unlink(missing_ok=True)
        raise


def load_corrections(path: os.PathLike) -> list[Correction]:
    """
    Return the corrections of a file written by ``save_corrections``; none if it is missing.

    :raises CorrectionsFileError: naming the file, the entry and what is wrong.
    """
    path = pathlib.Path(path)
    if not path.exists():
        return []
    try:
        data = yaml.safe_load(path.read_text(encoding='utf-8'))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as error:
        raise CorrectionsFileError(f'{path}: cannot read it: {error}') from None
    if data is None:
        return []
    if not isinstance(data, dict) or not isinstance(data.get('corrections', []), list):
        raise CorrectionsFileError(f'{path}: expected a mapping with a list "corrections", '
                                   f'got {type(data).__name__}')
    if data.get('version', FILE_VERSION) != FILE_VERSION:
        raise CorrectionsFileError(f'{path}: version {data.get("version")!r} is not '
                                   f'{FILE_VERSION}')
    return [_entry(path, index, entry) for index, entry in
            enumerate(data.get('corrections') or [])]


def _entry(path: pathlib.Path, index: int, entry) -> Correction:
    where = f'{path}: corrections[{index}]'
    if not isinstance(entry, dict):
        raise CorrectionsFileError(f'{where}: expected a mapping, got {entry!r}')
    unknown = sorted(set(entry) - {'action', 'points', 'name', 'was'})
    if unknown:
        raise CorrectionsFileError(f'{where}: unknown key {", ".join(map(str, unknown))} '
                                   '(accepted: action, points, name, was)')
    points = entry.get('points')
    if not isinstance(points, list) or not all(
            isinstance(p, list) and len(p) == 2 and
            all(isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)
                for v in p) for p in points):
        raise CorrectionsFileError(f'{where}: points must be a list of [x, y] in metres, got '
                                   f'{points!r}')
    try:
        return Correction(str(entry.get('action')), tuple((float(x), float(y))
                                                          for x, y in points),
                          str(entry.get('name', '')), str(entry.get('was', '')))
    except ValueError as error:
        raise CorrectionsFileError(f'{where}: {error}') from None


def put_aside(path: os.PathLike) -> pathlib.Path:
    """Rename a bad corrections file to ``<name>.bad`` (``.bad.2``, … if taken); return it."""
    path = pathlib.Path(path)
    aside = path.with_name(f'{path.name}.bad')
    number = 2
    while aside.exists():
        aside = path.with_name(f'{path.name}.bad.{number}')
        number += 1
    os.replace(path, aside)
    return aside
