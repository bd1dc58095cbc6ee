"""
What to call a room when talking to a person, and which room a person's words mean.

Pure Python (numpy), no rclpy. Section ids on the topics are ``bedroom``, ``bedroom_2``, …:
rooms of one kind are numbered largest first by the segmentation (``numbered_name``). An
id means nothing to a person, so every sentence says a room by :func:`person_names`:

- ``the kitchen`` for the only room of its kind;
- of several rooms of one kind, ``the bedroom next to the bathroom`` when it is the only
  one of them that touches a room of that other kind (its neighbours tried largest first;
  ``next to a bathroom`` when the home has several bathrooms);
- else its place in the numbering: ``the largest bedroom``, ``the second bedroom``, …;
- but a room the person gave a name (``Anna's room``, ``the music room``: a correction of
  the segmentation, ``esni_segmentation.corrections``) by that name, as given.

The parser turns the same words back into a *reference* (:func:`reference`): ``bedroom``
(the kind: its first, largest room), ``bedroom_2`` (the second by the numbering) or
``bedroom_next_to_bathroom``, and a given name into ``bedroom=Anna's room`` (the kind, so
that the plan knows it is a room, and the name, which is looked up on the map when the
robot goes there, not when it is said). :func:`resolve` finds the ids a reference means on
a map, so "the second bedroom" and "the bedroom next to the bathroom" lead to the room the
robot calls so; :func:`said` says a reference when there is no map to name it from.
"""

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
import re
from typing import Optional

from esni_core.grid import boundary_pairs
from esni_core.knowledge import KnowledgeBase
import numpy as np

NO_SECTION = -1
NEXT_TO = '_next_to_'  # joins a kind and a neighbour kind in a reference
GIVEN = '='  # joins a kind and the name a person gave the room in a reference
MAX_GIVEN_NAME = 40  # longest name a person may give a room [characters]
# The words of a rank in the numbering; the first is said by its size.
ORDINALS = ('largest', 'second', 'third', 'fourth', 'fifth', 'sixth', 'seventh', 'eighth',
            'ninth', 'tenth')

_SUFFIX = re.compile(r'^(?P<kind>.+)_(?P<n>[0-9]+)$')


def kind(name: str) -> str:
    """Return the section kind of a section name: ``bedroom_2`` -> ``bedroom``."""
    match = _SUFFIX.match(name)
    return match.group('kind') if match else name


def number(name: str) -> int:
    """Return the number of a section name in its kind: ``bedroom`` 1, ``bedroom_2`` 2."""
    match = _SUFFIX.match(name)
    return int(match.group('n')) if match else 1


def numbered_name(section: str, index: int) -> str:
    """Return the name of the ``index``-th room (0-based) of one kind: bedroom, bedroom_2, …."""
    return section if index == 0 else f'{section}_{index + 1}'


def number_rooms(kinds: Sequence[int], sizes: Sequence[float],
                 sections: Sequence[str]) -> tuple[list[str], list[int]]:
    """
    Return the section ids of rooms, numbered largest first within a kind, and each room's.

    The one numbering rule of the segmentation methods (``bedroom``, ``bedroom_2``, …), which
    ``person_names`` reads back as "the largest bedroom", "the second bedroom".

    :param kinds: per room, an index into ``sections``, or negative for no section.
    :param sizes: per room, its size; ties go to the room that comes first.
    :returns: the ids, by section then number, and per room the index of its id (-1 for a
        room without a section).
    """
    by_kind: dict[int, list[tuple[float, int]]] = {}
    for room, (section, size) in enumerate(zip(kinds, sizes)):
        if section >= 0:
            by_kind.setdefault(int(section), []).append((-size, room))
    names: list[str] = []
    name_of = [-1] * len(kinds)
    for section in sorted(by_kind):
        for rank, (_, room) in enumerate(sorted(by_kind[section])):
            name_of[room] = len(names)
            names.append(numbered_name(sections[section], rank))
    return names, name_of


def section_sizes(labels: np.ndarray, count: int) -> list[int]:
    """Return the cells labelled 0 .. ``count - 1`` in a label array [cells]."""
    labels = np.asarray(labels)
    return np.bincount(labels[labels >= 0].ravel(), minlength=count)[:count].tolist()


def checked_confidence(confidence: Optional[Sequence[float]], names: Sequence[str]
                       ) -> list[float]:
    """
    Return the confidences of ``names`` as floats; empty when not known (None or empty).

    :raises ValueError: if they are given but not parallel to ``names``.
    """
    values = [float(value) for value in confidence or ()]
    if values and len(values) != len(names):
        raise ValueError(f'{len(values)} confidences for {len(names)} section names')
    return values


def checked_given_names(given_names: Optional[Sequence[str]], names: Sequence[str]
                        ) -> list[str]:
    """
    Return the given names of ``names`` ('' for none); empty when no room has one.

    :raises ValueError: if they are given but not parallel to ``names``.
    """
    values = [str(value) for value in given_names or ()]
    if values and len(values) != len(names):
        raise ValueError(f'{len(values)} given names for {len(names)} section names')
    return values if any(values) else []


def given_name(text: str) -> str:
    """
    Return a name a person gives a room, tidied (spaces): ``"  Anna's   room"`` -> ``Anna's room``.

    :raises ValueError: for an empty name, one over ``MAX_GIVEN_NAME`` characters, one
        without a letter or with control characters, saying what is accepted.
    """
    tidy = ' '.join(str(text).replace('\u2019', "'").split())
    accepted = f'a name of 1 to {MAX_GIVEN_NAME} characters with a letter, e.g. "Anna\'s room"'
    if not tidy:
        raise ValueError(f'the name is empty: give {accepted}')
    if len(tidy) > MAX_GIVEN_NAME:
        raise ValueError(f'the name {tidy[:MAX_GIVEN_NAME]!r}... is {len(tidy)} characters '
                         f'long: give {accepted}')
    if not any(char.isalpha() for char in tidy) or \
            any(not char.isprintable() or char == GIVEN for char in tidy):
        raise ValueError(f'the name {tidy!r} cannot be said: give {accepted} and without '
                         f'{GIVEN!r} or control characters')
    return tidy


def same_given_name(a: str, b: str) -> bool:
    """Return whether two given names are the same name (case, spaces, apostrophes aside)."""
    def key(text: str) -> str:
        return ' '.join(text.replace('\u2019', "'").casefold().split())
    return key(a) == key(b)


@dataclass(frozen=True)
class Rooms:
    """The sections of one section map, as much as naming and choosing a room needs."""

    names: tuple[str, ...]                     # section ids, in label order
    sizes: Mapping[str, int]                   # id -> cells [cells]
    neighbours: Mapping[str, frozenset[str]]   # id -> the ids it touches
    # id -> how sure the segmentation is of it [1]; empty when the method does not say
    confidence: Mapping[str, float] = field(default_factory=dict)
    # id -> the name a person gave it ("Anna's room"); rooms without one are left out
    given: Mapping[str, str] = field(default_factory=dict)

    @classmethod
    def from_labels(cls, labels: np.ndarray, names: Sequence[str],
                    confidence: Optional[Sequence[float]] = None,
                    given_names: Optional[Sequence[str]] = None) -> 'Rooms':
        """
        Return the rooms of a label array (``labels[y, x]`` indexes ``names``, -1 none).

        :param confidence: parallel to ``names``; None or empty when not known.
        :param given_names: parallel to ``names`` ('' for a room without one); None or empty
            when no room has one.
        :raises ValueError: if ``confidence`` or ``given_names`` is given but not parallel
            to ``names``.
        """
        names = tuple(names)
        values = checked_confidence(confidence, names)
        given = checked_given_names(given_names, names)
        neighbours: dict[str, set[str]] = {name: set() for name in names}
        pairs = boundary_pairs(labels, NO_SECTION)
        for a, b in np.unique(pairs[:, :2], axis=0).tolist() if pairs.size else ():
            if a < len(names) and b < len(names):
                neighbours[names[a]].add(names[b])
        return cls(names, dict(zip(names, section_sizes(labels, len(names)))),
                   {name: frozenset(near) for name, near in neighbours.items()},
                   dict(zip(names, values)),
                   {name: text for name, text in zip(names, given) if text})

    def of_kind(self, section_kind: str) -> list[str]:
        """Return the ids of one kind, in their numbering (largest first)."""
        return sorted((name for name in self.names if kind(name) == section_kind), key=number)


def _spoken(name: str) -> str:
    return name.replace('_', ' ')


def ordinal(rank: int) -> str:
    """Return the word of a rank in the numbering: 1 ``largest``, 2 ``second``, 11 ``11th``."""
    if rank <= len(ORDINALS):
        return ORDINALS[rank - 1]
    suffix = 'th' if 10 <= rank % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(rank % 10, 'th')
    return f'{rank}{suffix}'


def reference(section_kind: str, rank: int = 1, neighbour: str = '', given: str = '') -> str:
    """
    Return the reference of "the <rank> <kind>" or "the <kind> next to the <neighbour>".

    :param given: a name a person gave the room (of kind ``section_kind``): ``bedroom=Anna's
        room``.
    """
    if given:
        return f'{section_kind}{GIVEN}{given}'
    if neighbour:
        return f'{section_kind}{NEXT_TO}{neighbour}'
    return numbered_name(section_kind, rank - 1)


def reference_kind(ref: str) -> str:
    """Return the section kind a reference (or an id) names: ``bedroom_next_to_x`` bedroom."""
    return kind(ref.partition(GIVEN)[0].partition(NEXT_TO)[0])


def reference_given(ref: str) -> str:
    """Return the given name a reference names (``bedroom=Anna's room``), or ''."""
    return ref.partition(GIVEN)[2]


def phrase(ref: str) -> str:
    """
    Return a reference in words, without article: ``second bedroom``, ``living room``.

    A given name is said as given (``Anna's room``): it brings its own article, if any.
    """
    if reference_given(ref):
        return reference_given(ref)
    head, _, neighbour = ref.partition(NEXT_TO)
    said = _spoken(kind(head))
    if neighbour:
        return f'{said} next to the {_spoken(neighbour)}'
    rank = number(head)
    return said if rank == 1 else f'{ordinal(rank)} {said}'


def said(ref: str) -> str:
    """Return a reference (or an id) as a person says it without a map: ``the second bedroom``."""
    return reference_given(ref) or f'the {phrase(ref)}'


def resolve(ref: str, rooms: Rooms) -> list[str]:
    """
    Return the ids a reference means on ``rooms`` (none, one, or several to choose from).

    ``bedroom`` is the kind's first room, ``bedroom_2`` its second in the numbering,
    ``bedroom_next_to_bathroom`` every bedroom that touches a bathroom, ``bedroom=Anna's
    room`` the room called so now (whatever its kind and number have become).
    """
    given = reference_given(ref)
    if given:
        return [name for name in rooms.names if same_given_name(rooms.given.get(name, ''), given)]
    head, _, neighbour = ref.partition(NEXT_TO)
    candidates = rooms.of_kind(kind(head))
    if neighbour:
        return [name for name in candidates
                if any(kind(near) == neighbour for near in rooms.neighbours.get(name, ()))]
    rank = number(head)
    return candidates[rank - 1:rank]


def person_names(rooms: Rooms) -> dict[str, str]:
    """Return, per id, what a person calls the room (module docstring); never an id."""
    names = _kind_names(rooms)
    names.update((name, text) for name, text in rooms.given.items() if name in names)
    return names


def _kind_names(rooms: Rooms) -> dict[str, str]:
    """Return, per id, the room said by its kind, rank or a neighbour (no given names)."""
    kinds = {section_kind: rooms.of_kind(section_kind)
             for section_kind in dict.fromkeys(kind(name) for name in rooms.names)}
    names = {}
    for section_kind, ids in kinds.items():
        if len(ids) == 1:
            names[ids[0]] = f'the {_spoken(section_kind)}'
            continue
        for rank, name in enumerate(ids, start=1):
            neighbour = _telling_neighbour(name, ids, rooms)
            if neighbour:
                article = 'the' if len(kinds[neighbour]) == 1 else 'a'
                names[name] = f'the {_spoken(section_kind)} next to {article} ' \
                    f'{_spoken(neighbour)}'
            else:
                names[name] = f'the {ordinal(rank)} {_spoken(section_kind)}'
    return names


def _telling_neighbour(name: str, siblings: Sequence[str], rooms: Rooms) -> str:
    """Return a kind that ``name`` touches and none of its ``siblings`` do, or ''."""
    own = kind(name)
    near = sorted(rooms.neighbours.get(name, ()), key=lambda n: (-rooms.sizes.get(n, 0), n))
    for neighbour in dict.fromkeys(kind(n) for n in near if kind(n) != own):
        if not any(kind(other) == neighbour for sibling in siblings if sibling != name
                   for other in rooms.neighbours.get(sibling, ())):
            return neighbour
    return ''


def describe(name: str, rooms: Rooms) -> str:
    """
    Return a room by its size and a neighbour, for a room whose kind is in doubt.

    ``the large room next to the kitchen``: largest of all, large (at least the median
    size) or small; next to its largest neighbour, said by :func:`person_names`.
    """
    sizes = sorted(rooms.sizes.values())
    size = rooms.sizes.get(name, 0)
    if len(sizes) < 2:
        size_word = ''
    elif size >= sizes[-1]:
        size_word = 'largest '
    else:
        size_word = 'large ' if size >= sizes[(len(sizes) - 1) // 2] else 'small '
    near = sorted(rooms.neighbours.get(name, ()), key=lambda n: (-rooms.sizes.get(n, 0), n))
    beside = f' next to {person_names(rooms)[near[0]]}' if near else ''
    return f'the {size_word}room{beside}'


@dataclass(frozen=True)
class Guess:
    """The room that most looks like a kind the map lacks, and the object that says so."""

    name: str        # the section id
    evidence: float  # summed knowledge-base weights of its objects for the kind [1]
    telling: str     # its object with the largest weight for the kind


def likeliest_room(section_kind: str, rooms: Rooms, contents: Mapping[str, Sequence[str]],
                   knowledge_base: KnowledgeBase) -> Optional[Guess]:
    """
    Return the room most likely to be a ``section_kind`` after all, or None if none looks so.

    A room's evidence is the sum of the knowledge-base weights for ``section_kind`` of the
    objects remembered in it, times how unsure the segmentation is of the room's own kind
    (``1 - confidence``, when known): a room surely a kitchen is not the living room.
    Ties go to the larger room, then the lower id.

    :param contents: id -> names of the objects remembered in it.
    """
    best: Optional[tuple[tuple, Guess]] = None
    for name in rooms.names:
        known = [obj for obj in contents.get(name, ()) if obj in knowledge_base.objects]
        weights = {obj: knowledge_base.objects[obj].sections.get(section_kind, 0.0)
                   for obj in known}
        evidence = sum(weights[obj] for obj in known) * (1.0 - rooms.confidence.get(name, 0.0))
        if evidence <= 0.0:
            continue
        telling = min(weights, key=lambda obj: (-weights[obj], obj))
        key = (-evidence, -rooms.sizes.get(name, 0), name)
        if best is None or key < best[0]:
            best = (key, Guess(name, evidence, telling))
    return best[1] if best is not None else None
