"""
The household: people who move things and close doors while the robot works.

Pure Python, no rclpy. ``Household(world, knowledge_base, config)`` changes a ``World``
after each of its steps (``after_step``, called after every successful move):

- **Script** lines (``at step S: move cup to bedroom``, ``at step S: move 4 to 12 7``,
  ``at step S: close door hall|kitchen``, ``at step S: open door hall|kitchen``) happen at
  their step. A line that cannot happen then (the robot stands in the doorway, holds the
  object, the cell is taken) is tried again after each following step, and given up after
  ``RETRY_STEPS`` with a note (``take_notes``). The script runs whenever it is given; it is
  checked up front, and every bad line is named with what was wrong and what is accepted.
- The **random** process (``enabled``) at each step: with probability ``move_rate`` a person
  moves one random movable object that the robot does not hold; the destination section is
  drawn by the knowledge-base weights of the object (``KnowledgeBase.object(name).sections``,
  by section kind), or uniformly over the home's sections (unlabelled space included, as
  ``corridor``) with probability ``anywhere``; the cell uniformly among the section's free
  cells (no object, not the robot's, not in a doorway). With probability ``door_rate`` a
  random door (of ``doors``; empty: all) toggles; a door the robot or an object stands in
  stays open. A door that closed by chance opens again with probability ``reopen_rate`` per
  step (people close a door for a while, then open it), so a closed door stays shut for
  ``1 / reopen_rate`` steps on average.
- Time goes on while the robot stands still: ``tick()`` is one household step without a
  move (the sim node calls it every ``changes.tick_period`` seconds in which the robot did
  not move; a bench calls it while the robot waits).

Seeded per step: the draws of step S depend only on ``seed`` and S (of tick T on ``seed`` and
T), so the same seed and the same steps give the same changes, whatever else ran.
``apply(text)`` makes one event now, in the script's words without ``at step S:`` (the
``esni/sim/change`` service).
"""

from dataclasses import dataclass, replace
import random
import re
from typing import Optional, Union

from esni_core.grid import Cell, in_bounds
from esni_core.home import NO_SECTION
from esni_core.knowledge import KnowledgeBase
from esni_core.room_names import kind as section_kind
from esni_sim.doors import CORRIDOR, room_said
from esni_sim.world import ChangeResult, World, WorldChange
import numpy as np

__all__ = ['ChangeConfig', 'Household', 'WorldChange', 'parse_event', 'parse_script_line',
           'EVENT_FORMS']

RETRY_STEPS = 100  # a scripted event refused at its step is retried this many steps [steps]
EVENT_FORMS = ('move <object name or id> to <section>', 'move <object> to <x> <y>',
               'close door <section>|<section>', 'open door <section>|<section>')
_ACCEPTED = '; '.join(f"'{form}'" for form in EVENT_FORMS)
_LINE = re.compile(r'^\s*at\s+step\s+(?P<step>\S+?)\s*:\s*(?P<event>.*)$', re.IGNORECASE)
_MOVE = re.compile(r'^move\s+(?P<object>.+?)\s+to\s+(?P<where>.+)$', re.IGNORECASE)
_DOOR = re.compile(r'^(?P<verb>close|open)\s+(?:the\s+)?door\s+(?P<door>.+)$', re.IGNORECASE)
_CELL = re.compile(r'^\(?\s*(?P<x>-?\d+)\s*[, ]\s*(?P<y>-?\d+)\s*\)?$')
_MASK = (1 << 64) - 1


@dataclass(frozen=True)
class ChangeConfig:
    """
    How the home changes (the sim node's ``changes.*`` parameters).

    :raises ValueError: for a rate outside [0, 1], naming it.
    """

    enabled: bool = False     # the random household; the script runs whenever it is given
    seed: int = 0
    move_rate: float = 0.002  # P(a person moves one object) per step
    door_rate: float = 0.001  # P(a random door toggles) per step
    reopen_rate: float = 0.0  # P(a door that closed by chance opens again) per step
    anywhere: float = 0.1     # P(the destination section is uniform, not by the weights)
    doors: tuple[str, ...] = ()   # the doors that may change at random; empty: all
    script: tuple[str, ...] = ()  # 'at step S: <event>' lines

    def __post_init__(self):
        for name in ('move_rate', 'door_rate', 'reopen_rate', 'anywhere'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not 0.0 <= float(value) <= 1.0:
                raise ValueError(f'changes {name} {value!r} is not accepted: give a '
                                 'probability in [0, 1]')
        object.__setattr__(self, 'doors', tuple(str(d) for d in self.doors))
        object.__setattr__(self, 'script', tuple(str(line) for line in self.script))


@dataclass(frozen=True)
class Event:
    """One parsed event: a move (of an object to a section or a cell) or a door change."""

    text: str
    kind: str                              # 'move', 'close' or 'open'
    object: Union[int, str, None] = None   # noqa: A003 (an id, or a knowledge-base name)
    section: Optional[str] = None          # 'move' to a section
    cell: Optional[Cell] = None            # 'move' to a cell
    door: Optional[str] = None             # the door's name


@dataclass
class _Due:
    step: int
    event: Event
    line: str
    first_refusal: str = ''


def parse_event(text: str, world: World, knowledge_base: KnowledgeBase) -> Event:
    """
    Parse one event (``move cup to bedroom``, ``close door hall|kitchen``) against a world.

    :raises ValueError: naming the text, what was wrong and the accepted forms.
    """
    words = ' '.join(str(text).split())
    if not words:
        raise ValueError(f'empty event: give one of {_ACCEPTED}')
    door_match = _DOOR.match(words)
    if door_match:
        door = world.door(door_match.group('door'))
        if door is None:
            known = ', '.join(d.name for d in world.doors) or 'none: this home has no doors'
            raise ValueError(f'{words!r}: no door {door_match.group("door")!r}; the doors are '
                             f'{known}')
        verb = door_match.group('verb').lower()
        return Event(words, verb, door=door.name)
    move_match = _MOVE.match(words)
    if not move_match:
        raise ValueError(f'{words!r} is not an event: give one of {_ACCEPTED}')
    target = _object_ref(words, move_match.group('object'), world, knowledge_base)
    where = move_match.group('where').strip()
    cell_match = _CELL.match(where)
    if cell_match:
        cell = (int(cell_match.group('x')), int(cell_match.group('y')))
        height, width = world.shape
        if not in_bounds(cell, world.shape):
            raise ValueError(f'{words!r}: cell ({cell[0]}, {cell[1]}) is outside the '
                             f'{width}x{height} map')
        if world.home.walls[cell[1], cell[0]]:
            raise ValueError(f'{words!r}: cell ({cell[0]}, {cell[1]}) is a wall')
        furniture = [o for o in world.objects_at(cell) if not o.movable]
        if furniture:
            raise ValueError(f'{words!r}: cell ({cell[0]}, {cell[1]}) is occupied by '
                             f'{furniture[0].label()}')
        return Event(words, 'move', target, cell=cell)
    section = _section_ref(where, world, knowledge_base)
    if section is None:
        raise ValueError(f'{words!r}: {where!r} is neither a cell "x y" nor a room of this '
                         f'home ({", ".join(_home_sections(world))})')
    return Event(words, 'move', target, section=section)


def _object_ref(words: str, ref: str, world: World, knowledge_base: KnowledgeBase):
    ref = ref.strip()
    movable = [o for o in world.objects.values() if o.movable]
    if re.fullmatch(r'-?\d+', ref):
        object_id = int(ref)
        objects = world.objects
        if object_id not in objects:
            raise ValueError(f'{words!r}: no object with id {object_id}; ids are '
                             f'1..{len(objects)}')
        if not objects[object_id].movable:
            raise ValueError(f'{words!r}: {objects[object_id].label()} is furniture; people '
                             f'move only movable objects')
        return object_id
    name = ref.lower()
    if name.startswith('the '):
        name = name[4:]
    vocabulary = knowledge_base.vocabulary()
    entry = vocabulary.get(name) or vocabulary.get(name.replace('_', ' '))
    resolved = entry[1] if entry is not None and entry[0] == 'object' else name
    if not any(o.name == resolved for o in movable):
        names = ', '.join(sorted({o.name for o in movable})) or 'none'
        raise ValueError(f'{words!r}: no movable object {ref!r} in this home; give an id or one '
                         f'of {names}')
    return resolved


def _home_sections(world: World) -> list[str]:
    """Return the true sections with free cells, ``corridor`` for unlabelled space."""
    labels = np.asarray(world.home.sections)[~world.home.walls]
    present = sorted({int(v) for v in np.unique(labels)})
    return sorted(CORRIDOR if v == NO_SECTION else world.home.section_names[v] for v in present)


def _section_ref(where: str, world: World, knowledge_base: KnowledgeBase) -> Optional[str]:
    name = where.strip().lower()
    if name.startswith('the '):
        name = name[4:]
    sections = _home_sections(world)
    for candidate in (name, name.replace(' ', '_')):
        if candidate in sections:
            return candidate
    entry = knowledge_base.vocabulary().get(name)
    if entry is not None and entry[0] == 'section' and entry[1] in sections:
        return entry[1]
    if name in ('hall', 'hallway', 'corridor') and CORRIDOR in sections:
        return CORRIDOR
    return None


def parse_script_line(line: str, world: World, knowledge_base: KnowledgeBase
                      ) -> tuple[int, Event]:
    """
    Parse ``at step S: <event>``; return ``(S, event)``.

    :raises ValueError: saying what was wrong and what is accepted (without the line number).
    """
    match = _LINE.match(str(line))
    if not match:
        raise ValueError("it does not start with 'at step S:' (e.g. 'at step 40: close door "
                         "bedroom|kitchen')")
    step_text = match.group('step')
    if not re.fullmatch(r'\d+', step_text) or int(step_text) < 1:
        raise ValueError(f'step {step_text!r} is not accepted: give a whole number >= 1 (the '
                         'count of successful moves)')
    return int(step_text), parse_event(match.group('event'), world, knowledge_base)


def _units(seed: int, step: int) -> tuple[float, float]:
    """Return two uniform numbers in [0, 1) that depend only on seed and step (splitmix64)."""
    z = (seed * 0x9E3779B97F4A7C15 + step * 0xD1B54A32D192ED03 + 0x94D049BB133111EB) & _MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    z ^= z >> 31
    return (z >> 32) / 4294967296.0, (z & 0xFFFFFFFF) / 4294967296.0


class Household:
    """
    The people of a home: scripted and random changes to a World, seeded per step.

    :raises ValueError: for a bad script line or door name, naming every one.
    """

    def __init__(self, world: World, knowledge_base: KnowledgeBase,
                 config: Optional[ChangeConfig] = None):
        self.world = world
        self.knowledge_base = knowledge_base
        self.config = config or ChangeConfig()
        errors = []
        for name in self.config.doors:
            if world.door(name) is None:
                known = ', '.join(d.name for d in world.doors) or 'none: this home has no doors'
                errors.append(f'changes doors: no door {name!r}; the doors are {known}')
        script: list[_Due] = []
        for number, line in enumerate(self.config.script, start=1):
            try:
                step, event = parse_script_line(line, world, knowledge_base)
            except ValueError as error:
                errors.append(f'changes script line {number} {line!r}: {error}')
                continue
            script.append(_Due(step, event, line))
        if errors:
            raise ValueError('; '.join(errors))
        self._script = sorted(script, key=lambda due: due.step)  # stable: line order kept
        names = self.config.doors or tuple(d.name for d in world.doors)
        self._random_doors = sorted({world.door(name).name for name in names})
        self.restart()

    def restart(self) -> None:
        """Start the script again (after the world's reset)."""
        self._next = 0              # the first script line not yet due
        self._pending: list[_Due] = []
        self._last_step = self.world.step_count
        self._resets = self.world.resets
        self._notes: list[str] = []
        self._movable = sorted(o.id for o in self.world.objects.values() if o.movable)
        self._cells = self._section_cells()
        self._ticks = 0                   # tick() calls since the start (idle steps)
        self._by_chance: set[str] = set()  # doors the random process closed, still shut

    def _section_cells(self) -> dict[str, list[Cell]]:
        """Return section -> the cells objects may be put on: free, not furniture, no door."""
        world = self.world
        allowed = world.walkable.copy()
        for door in world.doors:
            for x, y in door.cells:
                allowed[y, x] = False
        for obj in world.objects.values():
            if not obj.movable:
                allowed[obj.cell[1], obj.cell[0]] = False
        cells: dict[str, list[Cell]] = {}
        labels = np.asarray(world.home.sections)
        for y, x in zip(*np.nonzero(allowed)):
            label = int(labels[y, x])
            name = CORRIDOR if label == NO_SECTION else world.home.section_names[label]
            cells.setdefault(name, []).append((int(x), int(y)))
        return cells

    # --- the steps ------------------------------------------------------------------------

    def after_step(self) -> list[WorldChange]:
        """
        Apply what happens after the world's current step: script lines due, then chance.

        Call after every successful move. Each step is handled once; after a reset of the
        world the script starts again.
        """
        if self.world.resets != self._resets:
            self.restart()
            self._last_step = 0
        step = self.world.step_count
        if step <= self._last_step:
            return []
        self._last_step = step
        changes: list[WorldChange] = []
        due = self._pending
        self._pending = []
        while self._next < len(self._script) and self._script[self._next].step <= step:
            due.append(self._script[self._next])
            self._next += 1
        for entry in due:
            result = self._apply(entry.event, random.Random(f'{self.config.seed}:{step}:'
                                                            f'{entry.line}'))
            if result.success:
                if result.change is not None:
                    changes.append(replace(result.change, scripted=True))
                elif result.message:
                    self._notes.append(f'step {step}: {entry.line!r}: {result.message}')
            elif step - entry.step >= RETRY_STEPS:
                self._notes.append(f'step {step}: {entry.line!r} given up after '
                                   f'{RETRY_STEPS} steps: {result.message}')
            else:
                if not entry.first_refusal:
                    entry.first_refusal = result.message
                    self._notes.append(f'step {step}: {entry.line!r} waits: {result.message}')
                self._pending.append(entry)
        if self.config.enabled:
            changes.extend(self._random(step))
        return changes

    def tick(self) -> list[WorldChange]:
        """Let one household step pass while the robot stands still (the random process)."""
        if self.world.resets != self._resets:
            self.restart()  # a new world: its script starts again at its step 0
            self._last_step = 0
        if not self.config.enabled:
            return []
        self._ticks += 1
        return self._random(-self._ticks)  # keys of their own: never a step's

    def _random(self, step: int) -> list[WorldChange]:
        seed = self.config.seed
        changes = []
        move_draw, door_draw = _units(seed, step)
        moves = move_draw < self.config.move_rate
        doors = door_draw < self.config.door_rate and self._random_doors
        self._by_chance &= self.world.closed_doors  # opened meanwhile by a script or service
        if self._by_chance and self.config.reopen_rate > 0:
            reopen = random.Random(f'household:reopen:{seed}:{step}')
            for name in sorted(self._by_chance):
                if reopen.random() < self.config.reopen_rate:
                    result = self.world.set_door(name, False)
                    if result.change is not None:
                        changes.append(result.change)
                        self._by_chance.discard(name)
        if not (moves or doors):
            return changes
        rng = random.Random(f'household:{seed}:{step}')
        if moves:
            held = self.world.held
            candidates = [i for i in self._movable if held is None or i != held.id]
            if candidates:
                obj = self.world.objects[rng.choice(candidates)]
                section = self._destination(obj.name, rng)
                cell = self._free_cell(section, rng)
                if cell is not None:
                    result = self.world.move_object(obj.id, cell)
                    if result.change is not None:
                        changes.append(result.change)
        if doors:
            name = rng.choice(self._random_doors)
            result = self.world.set_door(name, name not in self.world.closed_doors)
            if result.change is not None:
                changes.append(result.change)
                if result.change.kind == 'closed':
                    self._by_chance.add(name)
                else:
                    self._by_chance.discard(name)
            elif not result.success:
                self._notes.append(f'step {step}: {result.message}')
        return changes

    def _destination(self, name: str, rng: random.Random) -> str:
        """Return a section for an object: by its weights, or uniform with ``anywhere``."""
        sections = sorted(self._cells)
        weights = [self.knowledge_base.object(name).sections.get(section_kind(s), 0.0)
                   for s in sections]
        uniform = rng.random() < self.config.anywhere
        if uniform or sum(weights) <= 0:
            return rng.choice(sections)
        return rng.choices(sections, weights)[0]

    def _free_cell(self, section: str, rng: random.Random) -> Optional[Cell]:
        """Return a uniform cell of ``section`` with no object, not the robot's; None if none."""
        world = self.world
        taken = {o.cell for o in world.objects.values()}
        taken.add(world.robot)
        free = [cell for cell in self._cells.get(section, ()) if cell not in taken]
        return rng.choice(free) if free else None

    # --- events ---------------------------------------------------------------------------

    def _apply(self, event: Event, rng: random.Random) -> ChangeResult:
        world = self.world
        if event.kind in ('close', 'open'):
            return world.set_door(event.door, event.kind == 'close')
        if isinstance(event.object, int):
            object_id = event.object
        else:
            held = world.held
            named = [o.id for o in world.objects.values() if o.name == event.object]
            ids = [i for i in named if held is None or i != held.id]
            if not ids:
                why = 'the robot holds it' if named else 'there is none in this home now'
                return ChangeResult(False, f'cannot move the {event.object}: {why}', None)
            object_id = min(ids)
        if event.cell is not None:
            return world.move_object(object_id, event.cell)
        cell = self._free_cell(event.section, rng)
        if cell is None:
            return ChangeResult(False, f'cannot move {world.objects[object_id].label()} to '
                                f'{room_said(event.section)}: it has no free cell', None)
        return world.move_object(object_id, cell)

    def apply_result(self, event_text: str) -> ChangeResult:
        """
        Make one event now (``move cup to bedroom``); return the result, a refusal or a note.

        :raises ValueError: for text that is no event of this home (the message says why).
        """
        event = parse_event(event_text, self.world, self.knowledge_base)
        rng = random.Random(f'{self.config.seed}:{self.world.step_count}:apply:{event.text}')
        result = self._apply(event, rng)
        if result.change is not None:
            result = replace(result, change=replace(result.change, scripted=True))
        return result

    def apply(self, event_text: str) -> Optional[WorldChange]:
        """
        Make one event now; return the change, or None when the world already was so.

        :raises ValueError: naming what is wrong (bad text, or the world refused it).
        """
        result = self.apply_result(event_text)
        if not result.success:
            raise ValueError(result.message)
        return result.change

    def take_notes(self) -> list[str]:
        """Return and forget the notes: script lines that wait, were given up or did nothing."""
        notes, self._notes = self._notes, []
        return notes
