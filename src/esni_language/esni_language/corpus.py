"""The command corpus (``data/commands.yaml``): training and held-out commands, templates."""

from dataclasses import dataclass
import importlib.resources
import pathlib
import re
from typing import Optional, Union

import yaml

# libyaml's loader when present: the pure-Python one takes a second for the corpus.
_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)
EXPECT_PATTERN = re.compile(r'^(?P<kind>[A-Za-z]+)(\[(?P<args>[^\]]*)\])?$')
KINDS = ('Bring', 'Navigate', 'Find', 'Swap', 'Statement', 'Cancel', 'Refusal')
# The paper's five example commands (its figure of query classes), as the paper writes them.
PAPER_COMMANDS = [
    'I want a banana. I am at bedroom',
    'Can you come to my bedroom to serve me?',
    "Hey, where is my computer? I can't find it.",
    'Hey, I want to take a shower. Can you swap my cloth and toothbrush?',
    'There are guests in the balcony, can you carry some fruits to serve our guests?',
]


@dataclass(frozen=True)
class Example:
    """One command of the corpus and the result the parser must give for it."""

    text: str
    kind: str                 # Bring, Navigate, Find, Swap, Statement, Cancel or Refusal
    args: tuple[str, ...]     # query arguments, the statement's place, or the refusal code

    @property
    def expect(self) -> str:
        """Return the expectation in the corpus notation, e.g. ``Bring[banana, user]``."""
        return f'{self.kind}[{", ".join(self.args)}]' if self.args else self.kind


@dataclass(frozen=True)
class Corpus:
    """The training and held-out commands and the speech templates."""

    train: tuple[Example, ...]
    heldout: tuple[Example, ...]
    templates: tuple[str, ...]
    source: str = '<memory>'


def default_corpus_path() -> pathlib.Path:
    """Return the path of the corpus shipped with esni_language."""
    return pathlib.Path(str(importlib.resources.files('esni_language') / 'data'
                            / 'commands.yaml'))


def parse_expectation(expect: str) -> tuple[str, tuple[str, ...]]:
    """
    Split ``Bring[banana, user]`` into ``('Bring', ('banana', 'user'))``.

    :raises ValueError: if ``expect`` is not in the corpus notation.
    """
    match = EXPECT_PATTERN.match(str(expect).strip())
    if not match or match.group('kind') not in KINDS:
        raise ValueError(f'bad expectation {expect!r}: use e.g. Bring[banana, user], Cancel '
                         f'or Refusal[outside] (kinds: {", ".join(KINDS)})')
    args = tuple(arg.strip() for arg in (match.group('args') or '').split(',') if arg.strip())
    return match.group('kind'), args


def load_corpus(path: Union[str, pathlib.Path, None] = None) -> Corpus:
    """
    Load the command corpus (the shipped one by default).

    :raises ValueError: naming the file and the entry that is wrong.
    """
    path = pathlib.Path(path) if path else default_corpus_path()
    try:
        data = yaml.load(path.read_text(), Loader=_LOADER)
    except (OSError, yaml.YAMLError) as error:
        raise ValueError(f'cannot read command corpus {path}: {error}') from None
    if not isinstance(data, dict):
        raise ValueError(f'command corpus {path}: expected a mapping with train and heldout')

    def examples(part: str) -> tuple[Example, ...]:
        result = []
        for index, entry in enumerate(data.get(part) or []):
            if not isinstance(entry, dict) or 'expect' not in entry:
                raise ValueError(f'command corpus {path}: {part}[{index}] needs text and expect')
            try:
                kind, args = parse_expectation(entry['expect'])
            except ValueError as error:
                raise ValueError(f'command corpus {path}: {part}[{index}]: {error}') from None
            result.append(Example(str(entry.get('text') or ''), kind, args))
        return tuple(result)

    templates: Optional[list] = data.get('templates') or []
    return Corpus(examples('train'), examples('heldout'), tuple(str(t) for t in templates),
                  str(path))
