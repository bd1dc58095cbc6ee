"""
The knowledge base: sections, objects, the words for them and priors on rooms, in one file.

The simulator places objects by it, segmentation votes and names rooms with it and the
parser takes its vocabulary from it; nothing else in ESNI keeps a word list or a prior.
"""

from dataclasses import dataclass
import importlib.resources
import math
import pathlib
import re
from typing import Optional, Union

import yaml

NAME_PATTERN = re.compile(r'^[a-z][a-z0-9_]*$')


@dataclass(frozen=True)
class SectionInfo:
    """A kind of room: its name, its ground-truth letter and other words for it."""

    name: str
    letter: str
    synonyms: tuple[str, ...]


@dataclass(frozen=True)
class ObjectInfo:
    """What the robot knows of an object kind before seeing one."""

    name: str
    sections: dict[str, float]  # section -> weight, summing to 1
    key: bool                   # decides its section outright (toilet, bed, gas cooker)
    movable: bool
    category: str               # '' for none
    synonyms: tuple[str, ...]

    @property
    def key_section(self) -> Optional[str]:
        """Return the section a key object decides, or None for other objects."""
        return next(iter(self.sections)) if self.key else None


@dataclass(frozen=True)
class RoomPrior:
    """What a room of one kind (or space with no section) usually is, before its objects."""

    area_m2: float                 # median floor area
    area_spread: float             # standard deviation of ln(area)
    count: tuple[float, ...] = ()  # P(a home has n rooms of this kind), n = 0, 1, ...
    hub: float = 0.0               # log-odds when it is the room most others open onto
    narrow: float = 0.0            # log-odds when it is narrow (see RoomPriors.narrow_m)


@dataclass(frozen=True)
class RoomPriors:
    """The priors of the joint room naming (``esni_core.room_types``), with their units."""

    sections: dict[str, RoomPrior]  # section -> prior; sections without one get no size prior
    no_section: Optional[RoomPrior]  # corridors, halls, storage: space with no section
    narrow_m: float = 0.8           # a room whose widest inscribed circle has a smaller radius
    corridor_ratio: float = 3.0     # or whose area exceeds this many squares of its width
    object_floor: float = 0.05      # P(an object in a room its weights do not name)
    key_floor: float = 0.002        # the same for a key object (it decides its room)
    movable: float = 0.5            # a movable object's evidence counts this much
    empty_room: float = 4.0         # log-odds against a section for a room with no object
    object_in_no_section: float = 0.05  # P(an object stands in a corridor or hall)
    split: float = 2.0              # log-odds against an open-plan room (two sections, no wall)
    open_boundary: float = 0.5      # and per metre of the line between its two parts
    keep: float = 1.5               # log-odds for the name a room had in the last map


class KnowledgeBase:
    """Sections, objects and categories, with lookups by name and by word."""

    def __init__(self, sections: list[SectionInfo], objects: list[ObjectInfo],
                 categories: dict[str, tuple[str, ...]], source: str = '<memory>',
                 room_priors: Optional[RoomPriors] = None):
        self.source = source
        self.sections = {section.name: section for section in sections}
        self.objects = {obj.name: obj for obj in objects}
        self.categories = dict(categories)
        # Without priors every room kind is equally likely at any size (a neutral prior).
        self.room_priors = room_priors or RoomPriors({}, None)

    @property
    def section_names(self) -> list[str]:
        """Return the section names in file order (the voting bins)."""
        return list(self.sections)

    def section_by_letter(self, letter: str) -> Optional[str]:
        """Return the section whose ground-truth letter is ``letter``, or None."""
        for section in self.sections.values():
            if section.letter == letter:
                return section.name
        return None

    def object(self, name: str) -> ObjectInfo:  # noqa: A003
        """
        Return the object kind ``name``.

        :raises KeyError: naming the object and the file.
        """
        try:
            return self.objects[name]
        except KeyError:
            raise KeyError(f'unknown object {name!r}: not in the knowledge base '
                           f'{self.source}') from None

    def objects_in_category(self, category: str) -> list[str]:
        """Return the object names of ``category`` (e.g. fruit), in file order."""
        return [obj.name for obj in self.objects.values() if obj.category == category]

    def matches(self, name: str, category: str, target: str) -> bool:
        """
        Return whether an object ``name`` of ``category`` is what ``target`` asks for.

        ``target`` is an object name or a category: the object itself, its own category, or a
        category the knowledge base puts it in ("fruit": any apple, banana or orange).
        """
        if name == target or (category and category == target):
            return True
        return target in self.categories and name in self.objects_in_category(target)

    def key_objects(self) -> dict[str, str]:
        """Return ``{key object name: the section it decides}``."""
        return {obj.name: obj.key_section for obj in self.objects.values() if obj.key}

    def movable_objects(self) -> list[str]:
        """Return the names of objects the robot can carry."""
        return [obj.name for obj in self.objects.values() if obj.movable]

    def vocabulary(self) -> dict[str, tuple[str, str]]:
        """
        Return every word or phrase (lower case) -> ``(kind, name)``.

        ``kind`` is ``section``, ``object`` or ``category``; names map to themselves and
        underscores are also said as spaces (``living room``).
        """
        words: dict[str, tuple[str, str]] = {}
        for kind, entries in (('section', self.sections.values()),
                              ('object', self.objects.values())):
            for entry in entries:
                for word in (entry.name, entry.name.replace('_', ' '), *entry.synonyms):
                    words[word.lower()] = (kind, entry.name)
        for category, synonyms in self.categories.items():
            for word in (category, *synonyms):
                words.setdefault(word.lower(), ('category', category))
        return words


def default_knowledge_base_path() -> pathlib.Path:
    """Return the path of the knowledge base shipped with esni_core."""
    return pathlib.Path(str(importlib.resources.files('esni_core') / 'data'
                            / 'knowledge_base.yaml'))


def load_knowledge_base(path: Union[str, pathlib.Path, None] = None) -> KnowledgeBase:
    """
    Load and validate a knowledge base YAML file (the shipped one by default).

    :raises ValueError: naming the file, the entry and what is wrong with it.
    """
    path = pathlib.Path(path) if path else default_knowledge_base_path()
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as error:
        raise ValueError(f'cannot read knowledge base {path}: {error.strerror}') from None
    except yaml.YAMLError as error:
        raise ValueError(f'knowledge base {path} is not valid YAML: {error}') from None
    return parse_knowledge_base(data, str(path))


def parse_knowledge_base(data: object, source: str = '<memory>') -> KnowledgeBase:
    """
    Build a KnowledgeBase from already-loaded YAML data.

    :raises ValueError: naming ``source``, the entry and what is wrong with it.
    """
    def fail(message: str) -> None:
        raise ValueError(f'knowledge base {source}: {message}')

    if not isinstance(data, dict) or not isinstance(data.get('sections'), dict) \
            or not isinstance(data.get('objects'), dict):
        fail('expected a mapping with `sections` and `objects` mappings')
    sections = []
    letters = set()
    for name, entry in data['sections'].items():
        entry = entry or {}
        if not isinstance(entry, dict):
            fail(f'section {name!r}: expected a mapping with `letter` and `synonyms`')
        if not NAME_PATTERN.match(str(name)):
            fail(f'section {name!r}: names are lower snake_case')
        letter = str(entry.get('letter', ''))
        if len(letter) != 1 or not letter.isupper() or letter in letters:
            fail(f'section {name}: letter {letter!r} must be one unused capital letter')
        letters.add(letter)
        sections.append(SectionInfo(name, letter, _words(entry.get('synonyms'), fail, name)))
    section_names = {section.name for section in sections}
    categories = {}
    for name, entry in (data.get('categories') or {}).items():
        if entry is not None and not isinstance(entry, dict):
            fail(f'category {name!r}: expected a mapping with `synonyms`')
        categories[str(name)] = _words((entry or {}).get('synonyms'), fail, name)
    objects = []
    for name, entry in data['objects'].items():
        if not NAME_PATTERN.match(str(name)) or not isinstance(entry, dict):
            fail(f'object {name!r}: expected a lower snake_case name with a mapping')
        weights = entry.get('sections')
        if not isinstance(weights, dict) or not weights:
            fail(f'object {name}: `sections` must map section names to weights')
        for section, weight in weights.items():
            if section not in section_names:
                fail(f'object {name}: unknown section {section!r} '
                     f'(known: {", ".join(sorted(section_names))})')
            if (not isinstance(weight, (int, float)) or isinstance(weight, bool)
                    or not 0 < weight <= 1):
                fail(f'object {name}: weight {weight!r} for {section} must be in (0, 1]')
        if not math.isclose(sum(weights.values()), 1.0, abs_tol=1e-6):
            fail(f'object {name}: section weights sum to {sum(weights.values()):g}, not 1')
        key = bool(entry.get('key', False))
        if key and len(weights) != 1:
            fail(f'object {name}: a key object decides exactly one section')
        category = str(entry.get('category') or '')
        if category and category not in categories:
            categories[category] = ()
        objects.append(ObjectInfo(str(name), {str(s): float(w) for s, w in weights.items()},
                                  key, bool(entry.get('movable', False)), category,
                                  _words(entry.get('synonyms'), fail, name)))
    room_priors = _room_priors(data.get('rooms'), section_names, fail)
    knowledge_base = KnowledgeBase(sections, objects, categories, source, room_priors)
    _check_words_unique(knowledge_base, fail)
    return knowledge_base


def _room_priors(data: object, section_names: set[str], fail) -> Optional[RoomPriors]:
    """Parse the optional ``rooms`` mapping (see the shipped file for its meaning)."""
    if data is None:
        return None
    if not isinstance(data, dict) or not isinstance(data.get('sections'), dict) \
            or not isinstance(data.get('no_section'), dict):
        fail('rooms: expected a mapping with `sections` and `no_section` mappings')
    sections = {}
    for name, entry in data['sections'].items():
        if name not in section_names:
            fail(f'rooms: unknown section {name!r} (known: {", ".join(sorted(section_names))})')
        sections[str(name)] = _room_prior(entry, f'rooms.sections.{name}', fail)
    no_section = _room_prior(data['no_section'], 'rooms.no_section', fail)
    scalars = {}
    for field in RoomPriors.__dataclass_fields__:   # in declaration order: one first error
        if field in data and field not in ('sections', 'no_section'):
            scalars[field] = _number(data[field], f'rooms.{field}', fail, minimum=0.0)
    for field in ('object_floor', 'key_floor', 'movable', 'object_in_no_section'):
        if field in scalars and not 0 < scalars[field] <= 1:
            fail(f'rooms.{field}: {scalars[field]:g} must be in (0, 1]')
    unknown = sorted(set(data) - set(RoomPriors.__dataclass_fields__))
    if unknown:
        fail(f'rooms: unknown key {", ".join(unknown)} (known: '
             f'{", ".join(RoomPriors.__dataclass_fields__)})')
    return RoomPriors(sections, no_section, **scalars)


def _room_prior(entry: object, owner: str, fail) -> RoomPrior:
    if not isinstance(entry, dict):
        fail(f'{owner}: expected a mapping with `area_m2` and `area_spread`')
    unknown = sorted(set(entry) - set(RoomPrior.__dataclass_fields__))
    if unknown:
        fail(f'{owner}: unknown key {", ".join(unknown)} (known: '
             f'{", ".join(RoomPrior.__dataclass_fields__)})')
    count = entry.get('count', [])
    if not isinstance(count, list) or not all(
            isinstance(p, (int, float)) and not isinstance(p, bool) and 0 <= p <= 1
            for p in count):
        fail(f'{owner}.count: expected a list of probabilities in [0, 1], got {count!r}')
    if count and not math.isclose(sum(count), 1.0, abs_tol=1e-6):
        fail(f'{owner}.count: the probabilities sum to {sum(count):g}, not 1')
    return RoomPrior(_number(entry.get('area_m2'), f'{owner}.area_m2', fail, minimum=1e-6),
                     _number(entry.get('area_spread'), f'{owner}.area_spread', fail,
                             minimum=1e-6),
                     tuple(float(p) for p in count),
                     _number(entry.get('hub', 0.0), f'{owner}.hub', fail),
                     _number(entry.get('narrow', 0.0), f'{owner}.narrow', fail))


def _number(value: object, owner: str, fail, minimum: Optional[float] = None) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        fail(f'{owner}: expected a number, got {value!r}')
    if minimum is not None and value < minimum:
        fail(f'{owner}: {value!r} must be at least {minimum:g}')
    return float(value)


def _words(value, fail, owner) -> tuple[str, ...]:
    if value is None:
        return ()
    if not isinstance(value, list) or not all(isinstance(word, str) for word in value):
        fail(f'{owner}: synonyms must be a list of strings')
    return tuple(word.strip().lower() for word in value if word.strip())


def _check_words_unique(knowledge_base: KnowledgeBase, fail) -> None:
    seen: dict[str, str] = {}
    entries = [(s.name, s.synonyms) for s in knowledge_base.sections.values()]
    entries += [(o.name, o.synonyms) for o in knowledge_base.objects.values()]
    for owner, synonyms in entries:
        for word in {owner, owner.replace('_', ' '), *synonyms}:
            if seen.setdefault(word, owner) != owner:
                fail(f'the word {word!r} names both {seen[word]} and {owner}')
