"""
The frozen language evaluation sets (``data/language/``): blind text and blind speech.

Each file has its ``frozen`` date and a ``commands`` list of ``{text, expect}`` in the
corpus notation (``esni_language.corpus``). They were written before any tuning by someone
who had not read the parser; nothing may be tuned to them (``data/language/README.md``), so
a bench reports only counts on them, never the failing sentences.
"""

from dataclasses import dataclass
import datetime
import importlib.resources
import pathlib

from esni_language.corpus import Example, parse_expectation
from esni_language.normalise import as_transcript
import yaml

SETS = ('blind_text', 'blind_speech')
# Blind sentences that a development text came to equal after the freeze (as transcripts):
# tuned on, so left out of every blind figure. Each with how it happened.
TUNED_ON = {
    "i'm sitting in the lounge": "written independently into the parser's development "
                                 'sentences (esni_language/test/data), 2026-12-17',
    'fetch my handbag from the bedroom': "written independently into the parser's "
                                         'development sentences (sixth batch), 2026-12-17',
}


@dataclass(frozen=True)
class LanguageSet:
    """One frozen evaluation set, without the sentences tuned on since (``TUNED_ON``)."""

    name: str
    frozen: datetime.date
    examples: tuple[Example, ...]
    left_out: tuple[Example, ...] = ()


def language_set_path(name: str) -> pathlib.Path:
    """
    Return the file of the set ``name`` (one of ``SETS``).

    :raises ValueError: for another name.
    """
    if name not in SETS:
        raise ValueError(f'no language set {name!r}: use one of {", ".join(SETS)}')
    return pathlib.Path(str(importlib.resources.files('esni_eval') / 'data' / 'language'
                            / f'{name}.yaml'))


def load_language_set(name: str) -> LanguageSet:
    """
    Load the set ``name``.

    :raises ValueError: for an unknown name, a file without its frozen date, or an entry
        whose expectation is not in the corpus notation (naming the entry).
    """
    path = language_set_path(name)
    data = yaml.safe_load(path.read_text())
    frozen = data.get('frozen') if isinstance(data, dict) else None
    if not isinstance(frozen, datetime.date):
        raise ValueError(f'{path}: needs a `frozen: YYYY-MM-DD` date')
    examples = []
    for number, entry in enumerate(data.get('commands') or [], start=1):
        try:
            kind, args = parse_expectation(str(entry['expect']))
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(f'{path}: command #{number}: {error}') from None
        examples.append(Example(str(entry['text']), kind, args))
    kept = tuple(e for e in examples if as_transcript(e.text) not in TUNED_ON)
    left_out = tuple(e for e in examples if as_transcript(e.text) in TUNED_ON)
    return LanguageSet(name, frozen, kept, left_out)
