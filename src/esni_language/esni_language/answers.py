"""
Yes, no and cancel as people answer a question, typed or heard (pure Python, no rclpy).

Shared by the commander, which reads the answer to its question
(:mod:`esni_commander.confirmation`), and by the hearing (:mod:`esni_language.hearing`),
which must not take a heard "yes" for a lower n-best hypothesis that the parser reads as a
request. An answer is read as a transcript: lower case, punctuation and apostrophes ignored
(``that's`` = ``thats``), fillers dropped. Phrases are matched whole, longest first, so
that ``no problem`` is a yes and ``of course not`` a no.
"""

import re
from typing import Optional

from esni_language import disfluency

YES = 'yes'
NO = 'no'
CANCEL = 'cancel'

# Hesitations, and the words people open an answer with ("oh yes", "well no").
FILLERS = disfluency.FILLERS | frozenset(('eh', 'ehm', 'ah', 'oh', 'mmm', 'well'))
POLITE = frozenset(('please', 'thanks', 'thank you', 'thank you very much', 'thanks a lot',
                    'dear', 'love', 'robot', 'then', 'now'))
YES_PHRASES = frozenset((
    'yes', 'yeah', 'yea', 'yep', 'yup', 'ya', 'yah', 'aye', 'sure', 'ok', 'okay', 'okey',
    'alright', 'all right', 'right', 'correct', 'exactly', 'indeed', 'absolutely',
    'certainly', 'definitely', 'affirmative', 'of course', 'go ahead', 'go on', 'do it',
    'please do', 'do that', 'you got it', 'thats right', 'that is right', 'thats correct',
    'that is correct', 'thats it', 'that is it', 'thats what i said', 'that is what i said',
    'thats what i want', 'i did', 'sounds good', 'fine', 'perfect', 'no problem',
    'no worries', 'why not', 'yes i did', 'you heard right', 'you are right', 'youre right',
))
NO_PHRASES = frozenset((
    'no', 'nope', 'nah', 'naw', 'no thanks', 'not really', 'wrong', 'thats wrong',
    'that is wrong', 'incorrect', 'not correct', 'thats not right', 'that is not right',
    'thats not correct', 'that is not correct', 'not right', 'thats not it',
    'that is not it', 'not that', 'not that one', 'dont', 'do not', 'dont do it',
    'dont do that', 'do not do that', 'please dont', 'negative', 'no way', 'of course not',
    'certainly not', 'definitely not', 'absolutely not', 'i did not', 'i didnt',
    'i didnt say that', 'i did not say that', 'thats not what i said',
    'that is not what i said', 'you misheard', 'you misheard me', 'not at all',
    'i dont think so', 'no its not', 'no it is not', 'no it isnt', 'nothing', 'wrong one',
    'you got it wrong', 'thats not what i want', 'not what i said',
))
CANCEL_PHRASES = frozenset(('stop', 'cancel', 'cancel that', 'never mind', 'nevermind',
                            'forget it', 'forget that', 'forget about it', 'leave it'))
_PHRASES = {**dict.fromkeys(POLITE),
            **{phrase: YES for phrase in YES_PHRASES},
            **{phrase: NO for phrase in NO_PHRASES},
            **{phrase: CANCEL for phrase in CANCEL_PHRASES}}
_LONGEST = max(len(phrase.split()) for phrase in _PHRASES)
_APOSTROPHES = re.compile(r"['\u2018\u2019`]")
_WORD = re.compile(r'[a-z]+')


def answer_words(text: str) -> list[str]:
    """Return an answer's words as a transcript has them, without apostrophes and fillers."""
    text = _APOSTROPHES.sub('', str(text or '').lower())
    return [word for word in _WORD.findall(text) if word not in FILLERS]


def _scan(words: list[str]) -> tuple[list[str], bool]:
    """
    Read ``words`` as answer phrases, longest first, up to the first word of none.

    :returns: the kinds read (YES, NO, CANCEL; politeness has none) and whether every word
        was read.
    """
    kinds: list[str] = []
    index = 0
    while index < len(words):
        for length in range(min(_LONGEST, len(words) - index), 0, -1):
            phrase = ' '.join(words[index:index + length])
            if phrase in _PHRASES:
                if _PHRASES[phrase] is not None:
                    kinds.append(_PHRASES[phrase])
                index += length
                break
        else:
            return kinds, False
    return kinds, True


def phrase_kinds(words: list[str]) -> Optional[list[str]]:
    """
    Return the kinds (YES, NO, CANCEL) of the phrases ``words`` is made of.

    :returns: None when some words belong to no phrase (the answer says more than yes or
        no); politeness counts as no kind.
    """
    kinds, complete = _scan(words)
    return kinds if complete else None


def leading_kind(words: list[str]) -> Optional[str]:
    """Return the kind of the first answer phrase ``words`` begins with (politeness skipped)."""
    kinds, _ = _scan(words)
    return kinds[0] if kinds else None


def pure_answer(text: str) -> Optional[str]:
    """Return YES, NO or CANCEL when ``text`` is nothing but that answer, else None."""
    kinds = phrase_kinds(answer_words(text))
    return kind_of(kinds) if kinds is not None else None


def kind_of(kinds: list[str]) -> Optional[str]:
    """Return the answer of these phrase kinds; None for none, or a mix of yes and no."""
    if not kinds or (YES in kinds and set(kinds) != {YES}):  # "yes no", "no yes", "yes stop"
        return None
    return kinds[0] if len(set(kinds)) == 1 else NO  # "no stop": no
