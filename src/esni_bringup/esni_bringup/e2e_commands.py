"""
Commands generated from a home's truth and judged by the simulator's truth, not by replies.

The pure parts of ``bench/real_homes_bench.py`` (no rclpy): the bench starts the graph on a
home, explores it, says these commands and calls :func:`judge` with the ``User.truth()``
(``esni_bringup.reliability``) from before and after each one.

**Generation** (:func:`generate_commands`) uses the true home only: its room kinds (the
section kinds that have cells; ``bedroom_2`` is a ``bedroom``) and the names of its
movable objects, so no command asks for a room or an object the home lacks. The kinds
Bring, Navigate and Find take turns in a seeded order, each said in a user's words from
``TEMPLATES``. A Bring never takes an object to a room where one of that name already lies,
and each object name is brought at most once per home (so an earlier Bring cannot make a
later one right by itself); a Navigate never goes to the room the robot should already be
in after the previous commands.

**The rule** (:func:`judge`), per kind, on the truth after the command:

- ``Bring[X, R]`` is right when an object named X that was not in a room of kind R before
  the command lies on a cell of kind R after it, and the robot does not hold it;
- ``Navigate[R]`` is right when the robot stands on a cell of kind R (in the room, not only
  next to it: a robot in the doorway has not come to the room);
- ``Find[X]`` is right when the robot ends on or next to (4-neighbour) an object named X,
  or the command SUCCEEDED and the first room its reply names (the commander says ``I found
  the book in the kitchen: I am next to it.``) is the kind of a cell where an X lies: either
  way the user learns where X is. A reply naming the wrong room next to the right object is
  right, with a note.

Cells with no true section (corridors, halls, unlabelled space) belong to no room.
"""

from dataclasses import dataclass
import math
import pathlib
import random
import re
from typing import Optional, Sequence

from esni_bringup.reliability import true_section
from esni_core.codes import TaskState
from esni_core.home import Home, NO_SECTION
from esni_core.homes import home_set, HOME_SETS
from esni_core.knowledge import KnowledgeBase
from esni_core.room_names import kind
from esni_language.parser import spoken
import numpy as np

BRING, NAVIGATE, FIND = 'Bring', 'Navigate', 'Find'
TEMPLATES = {
    BRING: ('bring the {object} to the {room}', 'please take the {object} to the {room}',
            'can you carry my {object} to the {room}?', 'put the {object} in the {room}'),
    NAVIGATE: ('please come to the {room}', 'go to the {room}', 'can you come to my {room}?',
               'could you go to the {room}?'),
    FIND: ('where is my {object}', 'where is the {object}?', 'can you find my {object}?',
           "I can't find my {object}, where is it?"),
}
TARGET = 0.95  # the fraction of commands that must be truly right [1]


@dataclass(frozen=True)
class Command:
    """A generated command: its words and the query it must parse to."""

    text: str
    query: str       # BRING, NAVIGATE or FIND
    obj: str = ''    # the object (Bring, Find), a knowledge-base name
    room: str = ''   # the room kind (Bring, Navigate)

    @property
    def expected(self) -> str:
        """Return the query in the parser's notation (``Bring[cup, bedroom]``)."""
        return f'{self.query}[{", ".join(arg for arg in (self.obj, self.room) if arg)}]'


@dataclass(frozen=True)
class Verdict:
    """The judgement of one command: right or not, what the truth was, and a remark."""

    right: bool
    truth: str       # where the robot and the objects concerned really are
    note: str = ''   # a flaw that does not make the command wrong


def room_kinds(home: Home) -> list[str]:
    """Return the true room kinds of a home: the section kinds that have cells, sorted."""
    labels = np.unique(home.sections)
    return sorted({kind(home.section_names[label]) for label in labels if label != NO_SECTION})


def generate_commands(home: Home, knowledge_base: KnowledgeBase, count: int,
                      seed: int) -> list[Command]:
    """
    Return ``count`` commands for ``home`` (module docstring), the same for the same seed.

    The order is seeded by ``seed`` and the home's name, so a home gets the same commands
    whatever other homes run with it.

    :raises ValueError: if the home has no room kind, or fewer rooms and objects than any
        command needs.
    """
    kinds = room_kinds(home)
    if not kinds:
        raise ValueError(f'home {home.name!r} has no section: no room to name')
    movable = set(knowledge_base.movable_objects())
    lies: dict[str, set[str]] = {}  # object name -> the room kinds where one lies
    for obj in home.objects:
        if obj.name in movable:
            lies.setdefault(obj.name, set()).add(kind(home.section_at(obj.cell)))
    rng = random.Random(f'{seed}:{home.name}')
    order = [BRING, NAVIGATE, FIND] * math.ceil(count / 3)
    order = order[:count]
    rng.shuffle(order)
    here = kind(home.section_at(home.spawn))  # where the robot should be; '' unknown
    brought: set[str] = set()
    commands = []
    for wanted in order:
        for query in [wanted] + [q for q in (BRING, NAVIGATE, FIND) if q != wanted]:
            if query == BRING:
                pairs = [(name, room) for name in sorted(lies) if name not in brought
                         for room in kinds if room not in lies[name]]
                if not pairs:
                    continue
                obj, room = rng.choice(pairs)
                brought.add(obj)
            elif query == NAVIGATE:
                rooms = [room for room in kinds if room != here]
                if not rooms:
                    continue
                obj, room = '', rng.choice(rooms)
            else:
                if not lies:
                    continue
                obj, room = rng.choice(sorted(lies)), ''
            here = room  # after a find: unknown (next to whichever one it found)
            text = rng.choice(TEMPLATES[query]).format(object=spoken(obj), room=spoken(room))
            commands.append(Command(text, query, obj, room))
            break
        else:
            raise ValueError(f'home {home.name!r} has too few rooms and movable objects for '
                             f'a command ({len(kinds)} room kinds, {len(lies)} movable '
                             'object names)')
    return commands


def named_room(reply: str, kinds: Sequence[str]) -> str:
    """Return the first of ``kinds`` (``living_room``) that ``reply`` names, '' for none."""
    found = [(match.start(), name) for name in kinds for match in
             re.finditer(rf'\b{re.escape(spoken(name))}\b', reply.lower())]
    return min(found)[1] if found else ''


def _place(truth: dict, cell: tuple[int, int]) -> str:
    """Return where ``cell`` truly is: its room, else the nearest room (straight line)."""
    room = kind(true_section(truth, cell))
    if room:
        return f'in the {spoken(room)} at {cell}'
    rooms = np.argwhere(truth['labels'] >= 0)  # (y, x) rows
    if not len(rooms):
        return f'at {cell}, in no room'
    distances = np.hypot(rooms[:, 1] - cell[0], rooms[:, 0] - cell[1])
    y, x = rooms[int(np.argmin(distances))]
    nearest = kind(true_section(truth, (int(x), int(y))))
    away = round(float(distances.min()))
    return f'at {cell}, in no room (the nearest is the {spoken(nearest)}, {away} ' \
        f'cell{"" if away == 1 else "s"} away)'


def _near(a: tuple[int, int], b: tuple[int, int]) -> bool:
    return abs(a[0] - b[0]) + abs(a[1] - b[1]) <= 1


def judge(command: Command, before: dict, after: dict, state: Optional[TaskState],
          reply: str, kinds: Sequence[str]) -> Verdict:
    """
    Judge one command by the truth (the rule of the module docstring).

    :param before: ``User.truth()`` just before the command was said.
    :param after: ``User.truth()`` after its final status (or its timeout).
    :param state: its final state, None if it never ended.
    :param kinds: every room kind a reply may name (the knowledge base's sections).
    """
    robot = after['robot']
    where = f'the robot is {_place(after, robot)}'
    if command.query == NAVIGATE:
        return Verdict(kind(true_section(after, robot)) == command.room, where)
    objects = {object_id: cell for object_id, (name, cell, _) in after['objects'].items()
               if name == command.obj}
    said = '; '.join(f'{spoken(command.obj)} {object_id} '
                     f'{"held" if object_id == after["held"] else _place(after, cell)}'
                     for object_id, cell in sorted(objects.items()))
    truth = f'{said or f"no {spoken(command.obj)}"}; {where}'
    if command.query == BRING:
        moved = [object_id for object_id, cell in objects.items()
                 if object_id != after['held'] and object_id in before['objects']
                 and kind(true_section(after, cell)) == command.room
                 and kind(true_section(before, before['objects'][object_id][1])) != command.room]
        return Verdict(bool(moved), truth)
    rooms = {kind(true_section(after, cell)) for cell in objects.values()} - {''}
    room = named_room(reply, kinds) if state == TaskState.SUCCEEDED else ''
    truth += f'; the reply names the {spoken(room)}' if room else ''
    if any(_near(robot, cell) for cell in objects.values()):
        note = '' if not room or room in rooms else \
            f'next to the {spoken(command.obj)}, but the reply names the {spoken(room)}'
        return Verdict(True, truth, note)
    return Verdict(bool(room) and room in rooms, truth)


@dataclass
class Tally:
    """The counts of a set of judged commands; right + false + honest + other = commands."""

    commands: int = 0
    right: int = 0            # truly right
    succeeded: int = 0        # reported SUCCEEDED
    false_successes: int = 0  # reported SUCCEEDED but truly wrong
    honest_failures: int = 0  # truly wrong, FAILED or REFUSED with a reason
    other: int = 0            # truly wrong otherwise: no final status, canceled, no reason

    def add(self, state: Optional[TaskState], reply: str, right: bool) -> None:
        """Count one command by its final state, reply and verdict."""
        self.commands += 1
        self.right += right
        self.succeeded += state == TaskState.SUCCEEDED
        if right:
            return
        if state == TaskState.SUCCEEDED:
            self.false_successes += 1
        elif state in (TaskState.FAILED, TaskState.REFUSED) and reply.strip():
            self.honest_failures += 1
        else:
            self.other += 1

    def __iadd__(self, other: 'Tally') -> 'Tally':
        for name in vars(self):
            setattr(self, name, getattr(self, name) + getattr(other, name))
        return self


def resolve_homes(items: Sequence[str]) -> list[str]:
    """
    Return the homes of ``--homes`` items, in order, each once.

    An item is a set name (``HOME_SETS``), a directory of ``*.yaml`` homes, or one home (a
    shipped name such as ``real/he_65e9511c`` or a home file), which is loaded later.
    """
    homes: list[str] = []
    for item in items:
        if item in HOME_SETS or pathlib.Path(item).is_dir():
            homes += home_set(item)
        else:
            homes.append(item)
    return list(dict.fromkeys(homes))
