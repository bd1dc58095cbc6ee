"""
Text normalisation before tokenising: case, hyphens, spaces, control and non-ASCII text.

Pure and total: every string comes out as lower-case printable ASCII with single spaces,
so the tokeniser and the lexicon see one spelling of each word. ``as_transcript`` gives a
typed text the form a speech recogniser returns it in, for tests and benches.
"""

import re
import unicodedata

# Typographic characters people paste or dictation tools produce, mapped to ASCII first so
# that "can’t" still splits into "ca n't" and "living–room" into two words.
_TRANSLATE = str.maketrans({
    '\u2018': "'", '\u2019': "'", '\u201a': "'", '\u2032': "'", '`': "'",
    '\u201c': '"', '\u201d': '"', '\u201e': '"',
    '\u2010': '-', '\u2011': '-', '\u2012': '-', '\u2013': '-', '\u2014': '-',
    '\u2212': '-', '\u2026': '...',
})
_HYPHENS = re.compile(r'[-_/]+')
_SPACES = re.compile(r'\s+')
_NON_ASCII = re.compile(r'[^\x20-\x7e]')
# Punctuation a recogniser never returns: everything but letters, digits and the apostrophe
# inside a word ("i'm", "don't").
_PUNCTUATION = re.compile(r"[^a-z0-9' ]+|(?<![a-z])'|'(?![a-z])")


def normalise(text: str) -> str:
    """
    Return ``text`` in the form the tokeniser expects.

    Lower case; accents dropped (``café`` -> ``cafe``); other non-ASCII and control
    characters become spaces; hyphens, underscores and slashes join nothing
    (``living-room`` -> ``living room``); runs of white space become one space.

    :param text: anything the user typed or the recogniser produced (``None`` is empty).
    :returns: the normalised text, possibly empty.
    """
    if not text:
        return ''
    text = str(text).translate(_TRANSLATE)
    text = unicodedata.normalize('NFKD', text)
    text = ''.join(char for char in text if not unicodedata.combining(char))
    text = _NON_ASCII.sub(' ', text.lower())
    text = _HYPHENS.sub(' ', text)
    return _SPACES.sub(' ', text).strip()


def as_transcript(text: str) -> str:
    """
    Return ``text`` as a speech recogniser returns it: normalised, without punctuation.

    ``"Hey, I want to take a shower. Can you swap my cloth?"`` becomes ``"hey i want to take a
    shower can you swap my cloth"``; apostrophes inside words stay (``i'm``, ``don't``).
    """
    text = normalise(text).replace('-', ' ')
    return _SPACES.sub(' ', _PUNCTUATION.sub(' ', text)).strip()
