"""
Text normalisation before tokenising: case, hyphens, spaces, control and non-ASCII text.

Pure and total: every string comes out as lower-case printable ASCII with single spaces,
so the tokeniser and the lexicon see one spelling of each word.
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
