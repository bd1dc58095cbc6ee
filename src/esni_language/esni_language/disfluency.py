"""
Take the hesitations out of a spoken command before it is parsed.

People hesitate ("bring me, um, the apple"), repeat ("bring me the, the apple") and start
again ("go to the kit- go to the kitchen"). A speech recogniser writes all of it down, and
a repeated or broken-off phrase would otherwise count twice (two objects where the user
meant one). This step works on the tokens of the whole command, typed or heard alike:
punctuation tokens are skipped when words are compared, so that a comma neither hides nor
makes a restart.
"""

from typing import Sequence

# Sounds that only fill a pause; never a command word.
FILLERS = frozenset(('um', 'umm', 'uh', 'uhh', 'uhm', 'er', 'erm', 'err', 'hmm', 'hm', 'mm',
                     'ah', 'eh'))
# "like" is a verb or a comparison after these words ("I would like", "something like"),
# and a filler elsewhere ("bring me like the apple").
_LIKE_KEEPS = frozenset(('i', 'we', 'you', 'they', 'he', 'she', 'would', "'d", 'do', "n't",
                         'really', 'also', 'just', 'thing', 'things', 'something', 'anything',
                         'look', 'looks', 'feel', 'feels', 'sound', 'sounds', 'is', 'more'))
_MAX_RESTART = 6  # longest phrase said again [words]
# Asides that tell the robot nothing to do ("just to let you know, I'm on the balcony", "I'm
# in the bathroom if you need me"): their "you" and "me" are no request. Not when "to"
# follows ("if you want me to fetch it" asks).
ASIDES = (('let', 'you', 'know'), ('letting', 'you', 'know'), ('so', 'you', 'know'),
          ('if', 'you', 'need', 'me'),
          ('if', 'you', 'want', 'me'), ('in', 'case', 'you', 'need', 'me'),
          ('when', 'you', 'need', 'me'), ('if', 'you', 'are', 'looking', 'for', 'me'),
          ('if', 'you', "'re", 'looking', 'for', 'me'))
_LONGEST_ASIDE = max(len(phrase) for phrase in ASIDES)
# Terms of endearment said to the robot after a greeting or at the end ("hello love, ...",
# "oh dear, ...", "..., pet"): no command word ("I'd love a cuppa" keeps its verb).
ENDEARMENTS = frozenset(('love', 'dear', 'pet', 'darling', 'sweetheart', 'dearie', 'duck'))
_GREETING_WORDS = frozenset(('hello', 'hi', 'hey', 'oh', 'morning', 'ok', 'okay', 'right',
                             'thanks', 'well', 'now', 'yes', 'no'))


def _is_word(token: str) -> bool:
    return any(char.isalnum() for char in token)


def is_filler(tokens: Sequence[str], index: int) -> bool:
    """Return whether ``tokens[index]`` only fills a pause ("um", or "like" as a filler)."""
    word = tokens[index]
    if word in FILLERS:
        return True
    if word != 'like':
        return False
    before = next((t for t in reversed(tokens[:index]) if _is_word(t)), '')
    after = next((t for t in tokens[index + 1:] if _is_word(t)), '')
    return bool(after) and before not in _LIKE_KEEPS


def drop_fillers(tokens: Sequence[str]) -> list[str]:
    """Return ``tokens`` without fillers."""
    return [token for index, token in enumerate(tokens) if not is_filler(tokens, index)]


def drop_restarts(tokens: Sequence[str]) -> list[str]:
    """
    Return ``tokens`` with each abandoned start removed, keeping the repair.

    A restart is a phrase said again right after itself ("the the apple", "can you bring
    can you bring me"), possibly with a broken-off word in between when the phrase is at
    least two words long ("go to the kit go to the kitchen": ``kit`` begins ``kitchen``).
    The first saying, and the punctuation in it, goes.
    """
    tokens = list(tokens)
    changed = True
    while changed:
        changed = False
        words = [index for index, token in enumerate(tokens) if _is_word(token)]
        said = [tokens[index] for index in words]
        for start in range(len(said)):
            cut = _restart_at(said, start)
            if cut is not None:
                end = words[cut]
                tokens = tokens[:words[start]] + tokens[end:]
                changed = True
                break
    return tokens


def _restart_at(said: list[str], start: int) -> 'int | None':
    """Return where the repair of a restart beginning at ``start`` begins, or None."""
    for length in range(min(_MAX_RESTART, (len(said) - start) // 2), 0, -1):
        phrase = said[start:start + length]
        after = start + length
        if said[after:after + length] == phrase:
            return after
        if length >= 2 and said[after + 1:after + 1 + length] == phrase:
            broken, following = said[after], said[after + 1 + length:after + 2 + length]
            if following and len(broken) >= 2 and following[0].startswith(broken) \
                    and following[0] != broken:
                return after + 1
    return None


def drop_asides(tokens: Sequence[str]) -> list[str]:
    """Return ``tokens`` without the asides that ask for nothing (:data:`ASIDES`)."""
    tokens = list(tokens)
    index = 0
    while index < len(tokens):
        aside = next((phrase for phrase in ASIDES
                      if tuple(tokens[index:index + len(phrase)]) == phrase
                      and tokens[index + len(phrase):index + len(phrase) + 1] != ['to']), None)
        if aside:
            del tokens[index:index + len(aside)]
            index = max(0, index - _LONGEST_ASIDE)  # the words around it may make another
        else:
            index += 1
    return tokens


def drop_endearments(tokens: Sequence[str]) -> list[str]:
    """Return ``tokens`` without terms of endearment after a greeting or at the end."""
    words = [index for index, token in enumerate(tokens) if _is_word(token)]
    drop = {index for place, index in enumerate(words) if tokens[index] in ENDEARMENTS
            and (place == len(words) - 1 and place > 0
                 or place > 0 and tokens[words[place - 1]] in _GREETING_WORDS)}
    return [token for index, token in enumerate(tokens) if index not in drop]


def clean(tokens: Sequence[str]) -> list[str]:
    """Return the tokens of a command without fillers, asides and abandoned starts."""
    tokens = drop_fillers(tokens)
    while True:  # taking out a restart may leave an aside, and the other way round
        cleaned = drop_endearments(drop_asides(drop_restarts(tokens)))
        if cleaned == tokens:
            return cleaned
        tokens = cleaned
