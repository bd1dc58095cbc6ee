"""
The knowledge base: sections, objects and the words for them, loaded from one YAML file.

The simulator places objects by it, segmentation votes with it and the parser takes its
vocabulary from it; nothing else in ESNI keeps a word list.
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


class KnowledgeBase:
    """Sections, objects and categories, with lookups by name and by word."""

    def __init__(self, sections: list[SectionInfo], objects: list[ObjectInfo],
                 categories: dict[str, tuple[str, ...]], source: str = '<memory>'):
        self.source = source
        self.sections = {section.name: section for section in sections}
        self.objects = {obj.name: obj for obj in objects}
        self.categories = dict(categories)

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
    knowledge_base = KnowledgeBase(sections, objects, categories, source)
    _check_words_unique(knowledge_base, fail)
    return knowledge_base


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
