"""
Text normalisation before tokenising: case, hyphens, spaces, control and non-ASCII text.

Pure and total: every string comes out as lower-case printable ASCII with single spaces,
so the tokeniser and the lexicon see one spelling of each word, and a number one spelling
whether typed ("the 2nd bedroom") or heard ("the second bedroom"). ``as_transcript`` gives a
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
# A number typed as digits, with an ordinal suffix or not ("2", "2nd", "21st"), not part of
# a word ("mp3", "b2" stay); "1,000" is one number, "2.5" two and a point.
_NUMBER = re.compile(r'(?<![a-z0-9])([0-9]+)(st|nd|rd|th)?(?![a-z0-9])')
_THOUSANDS = re.compile(r'(?<=[0-9]),(?=[0-9]{3}(?![0-9]))')
_DECIMAL = re.compile(r'(?<![a-z0-9])([0-9]+)\.([0-9]+)(?![a-z0-9])')
LARGEST_SAID = 9999  # larger numbers stay digits: no one says them to a robot
ONES = ('zero', 'one', 'two', 'three', 'four', 'five', 'six', 'seven', 'eight', 'nine', 'ten',
        'eleven', 'twelve', 'thirteen', 'fourteen', 'fifteen', 'sixteen', 'seventeen',
        'eighteen', 'nineteen')
TENS = ('', '', 'twenty', 'thirty', 'forty', 'fifty', 'sixty', 'seventy', 'eighty', 'ninety')
# The ordinal of a number's last word ("twenty one" -> "twenty first").
_ORDINAL_WORDS = {'one': 'first', 'two': 'second', 'three': 'third', 'five': 'fifth',
                  'eight': 'eighth', 'nine': 'ninth', 'twelve': 'twelfth'}


def number_words(number: int) -> str:
    """
    Return a number from 0 to LARGEST_SAID in words, as a recogniser writes it.

    ``21`` -> ``twenty one``, ``105`` -> ``one hundred and five``, ``2000`` -> ``two
    thousand``; no hyphens, as normalised text has none.

    :raises ValueError: for a number outside 0 to LARGEST_SAID.
    """
    if not 0 <= number <= LARGEST_SAID:
        raise ValueError(f'{number} is outside 0..{LARGEST_SAID}')
    if number < 20:
        return ONES[number]
    if number < 100:
        tens, ones = divmod(number, 10)
        return TENS[tens] + (f' {ONES[ones]}' if ones else '')
    for size, name in ((1000, 'thousand'), (100, 'hundred')):
        if number >= size:
            head, rest = divmod(number, size)
            said = f'{number_words(head)} {name}'
            if rest:
                said += f' and {number_words(rest)}' if rest < 100 else f' {number_words(rest)}'
            return said
    raise AssertionError('unreachable')


def ordinal_words(number: int) -> str:
    """Return the ordinal of a number in words: ``2`` -> ``second``, ``21`` -> ``twenty first``."""
    said = number_words(number).split(' ')
    last = said[-1]
    if last in _ORDINAL_WORDS:
        said[-1] = _ORDINAL_WORDS[last]
    elif last.endswith('y'):
        said[-1] = last[:-1] + 'ieth'
    else:
        said[-1] = last + 'th'
    return ' '.join(said)


def _said(match: re.Match) -> str:
    number = int(match.group(1))
    if number > LARGEST_SAID:
        return match.group(0)
    return ordinal_words(number) if match.group(2) else number_words(number)


def _point(match: re.Match) -> str:
    return f'{match.group(1)} point {" ".join(match.group(2))}'


def numbers_as_words(text: str) -> str:
    """
    Return lower-case text with its numbers in words, as a recogniser writes them.

    ``the 2nd bedroom`` -> ``the second bedroom``, ``bring 3 apples`` -> ``bring three
    apples``, ``1,000`` -> ``one thousand``, ``2.5`` -> ``two point five``. Digits inside a
    word (``mp3``) and numbers above LARGEST_SAID stay as they are.
    """
    text = _DECIMAL.sub(_point, _THOUSANDS.sub('', text))
    return _NUMBER.sub(_said, text)


def normalise(text: str) -> str:
    """
    Return ``text`` in the form the tokeniser expects.

    Lower case; accents dropped (``café`` -> ``cafe``); other non-ASCII and control
    characters become spaces; hyphens, underscores and slashes join nothing
    (``living-room`` -> ``living room``); numbers typed as digits become the words a
    recogniser writes (``2`` -> ``two``, ``2nd`` -> ``second``), up to LARGEST_SAID; runs of
    white space become one space.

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
    text = numbers_as_words(text)
    return _SPACES.sub(' ', text).strip()


def as_transcript(text: str) -> str:
    """
    Return ``text`` as a speech recogniser returns it: normalised, without punctuation.

    ``"Hey, I want to take a shower. Can you swap my cloth?"`` becomes ``"hey i want to take a
    shower can you swap my cloth"``; apostrophes inside words stay (``i'm``, ``don't``).
    """
    text = normalise(text).replace('-', ' ')
    # punctuation gone, digits it held apart ("1.2.3", "10:30") are words of their own
    text = numbers_as_words(_PUNCTUATION.sub(' ', text))
    return _SPACES.sub(' ', text).strip()
