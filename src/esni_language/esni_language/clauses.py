"""
Where sentences and clauses end, found from the words rather than from the punctuation.

A speech recogniser returns no punctuation, yet the parser reads a command sentence by
sentence ("I want to take a shower" asks for nothing; "can you swap my cloth and
toothbrush" does) and takes back what a negation covers only up to the end of its clause
("don't bring the apple, bring the banana"). So a ``NaiveBayesClassifier`` (NLTK, no
downloaded data) decides, for each gap between two words, whether a sentence ends there, a
clause ends there, or neither. It learns from the training commands of the corpus with
their punctuation taken away: the punctuation that was there is the label. Its features
are words around the gap (stems; knowledge-base names only as ``NAME``, so that it
generalises over things and places) and their closed-class tags. ``and then`` always
starts a new sentence, a name followed by a determiner ("not the studio the balcony",
but not "water the plants" or "you phone my son") ends a clause, and no clause ends
after a subject, an article or "where" ("I don't know where I put my keys"): rules the
corpus is too small to learn.

Punctuation typed by the user is kept as well (a typed full stop is a boundary), but no
command needs it: the classifier finds the boundaries of the unpunctuated text.
"""

from typing import Callable, Iterable, Sequence

from esni_language import tokens
from esni_language.normalise import ONES
from nltk.classify import NaiveBayesClassifier

NONE = ''          # the sentence goes on
CLAUSE = ','       # a clause ends (a comma in typed text)
SENTENCE = '.'     # a sentence ends
_STRENGTH = {NONE: 0, CLAUSE: 1, SENTENCE: 2}
_SENTENCE_MARKS = frozenset(('.', '!', '?', ';'))
_CLAUSE_MARKS = frozenset((',', ':', '--', '...'))
_GREETINGS = frozenset(('hey', 'hi', 'hello', 'robot', 'please', 'ok', 'okay', 'so', 'well',
                        'oh', 'now'))
_NUMBERS = frozenset(ONES) | {'number'}
_QUESTIONS = frozenset(('where', 'what', 'when', 'how', 'who', 'why', 'which'))
# Words a command verb after them belongs to: "could you | bring" is no boundary, nor "go and
# fetch", "please take", "help me find", "I'll bring", "let me have".
_ATTACHING = frozenset(('i', 'we', 'you', 'they', 'to', 'and', 'then', 'or', 'please', 'me',
                        'us', 'not', "n't", 'just', 'also', "'ll", 'let', 'help', 'do',
                        'did', 'does', 'kindly', 'now', 'first'))
MIN_PROBABILITY = 0.9  # least probability of a boundary for the classifier to place one
# Words that never end a clause, since what follows them completes it: a subject ("I |
# meant the orange"), an auxiliary ("I've | run out", "where did | I put"), an article or
# possessive ("the | cup"), a word opening an indirect question ("I don't know where | I
# put my keys"), a negation ("I didn't | mean the book"), "just" ("I've just | sat down"),
# "to", "of", "for" and "with", and "then" ("and then | bring me a cup"). The classifier,
# trained on a small corpus, would sometimes split there.
_CONTINUED = frozenset(('i', 'we', 'you', 'they', 'he', 'she', "'ve", "'m", "'re", "'d",
                        "'ll", 'do', 'does', 'did', "n't", 'not', 'just', 'the', 'a', 'an',
                        'my', 'your', 'our', 'their', 'where', 'whether', 'if', 'to', 'of',
                        'for', 'with', 'into', 'onto', 'then'))


def is_word(token: str) -> bool:
    """Return whether a token is a word (not punctuation)."""
    return any(char.isalnum() for char in token)


def marks_of(stream: Sequence[str]) -> tuple[list[str], list[str]]:
    """
    Split a token stream into its words and, per word, the typed mark before it.

    :param stream: tokens, with ``.`` between typed sentences and commas as typed.
    :returns: the words and ``marks[i]``, the strongest boundary typed between word
        ``i - 1`` and word ``i`` (``marks[0]`` is always NONE).
    """
    words: list[str] = []
    marks: list[str] = []
    pending = NONE
    for token in stream:
        if is_word(token):
            words.append(token)
            marks.append(pending if len(words) > 1 else NONE)
            pending = NONE
            continue
        mark = SENTENCE if token in _SENTENCE_MARKS else \
            CLAUSE if token in _CLAUSE_MARKS else NONE
        if _STRENGTH[mark] > _STRENGTH[pending]:
            pending = mark
    return words, marks


def sentences_of(words: Sequence[str], marks: Sequence[str]) -> list[list[str]]:
    """Return the sentences the marks make of the words; a clause end becomes a comma."""
    result: list[list[str]] = []
    for word, mark in zip(words, marks):
        if not result or mark == SENTENCE:
            result.append([])
        elif mark == CLAUSE:
            result[-1].append(',')
        result[-1].append(word)
    return result


def _opener(words: Sequence[str], start: int) -> str:
    """Return the first word of a sentence, after a greeting ("hey", "robot", "please")."""
    for word in words[start:start + 3]:
        if word not in _GREETINGS:
            return tokens.stem(word)
    return '<edge>'


class BoundaryFinder:
    """A NaiveBayes classifier of the gaps between words: sentence end, clause end, none."""

    def __init__(self, streams: Iterable[Sequence[str]],
                 is_name: Callable[[str], bool] = lambda word: False,
                 phrases: Iterable[Sequence[str]] = ()):
        """
        Learn from typed token streams (their punctuation gives the labels).

        :param streams: the token streams of the training commands.
        :param is_name: whether a word is (part of) a knowledge-base name.
        :param phrases: the knowledge base's multi-word names: no boundary is found inside
            one ("the room where i | cook" is not split).
        """
        self._phrases = frozenset(tuple(phrase) for phrase in phrases if len(phrase) > 1)
        self._longest = max((len(phrase) for phrase in self._phrases), default=0)
        self._patterns = tokens.Tagger()
        # "to" and "for" are in names ("next to", "something to read") but stay grammar here
        self._is_name = lambda word: is_name(word) and \
            self._patterns.closed_class(word) == tokens.UNKNOWN
        labelled = []
        opening: dict[str, list[int]] = {}  # word -> [times it opens a sentence, times seen]
        for stream in streams:
            words, marks = marks_of(stream)
            opener = 0
            for index, word in enumerate(words):
                counts = opening.setdefault(word, [0, 0])
                counts[1] += 1
                counts[0] += index == 0 or marks[index] == SENTENCE
            for index in range(1, len(words)):
                labelled.append((self.features(words, index, _opener(words, opener)),
                                 marks[index] or 'none'))
                if marks[index] == SENTENCE:
                    opener = index
        self._classifier = NaiveBayesClassifier.train(labelled) if labelled else None
        # Command verbs that mostly open a sentence in the corpus (bring, go, take, fetch):
        # said after a word they cannot attach to, a new sentence begins ("I'm not feeling
        # well | bring me my pills", "where's my phone | bring it here"), even where the
        # classifier has no evidence of one.
        self._openers = frozenset(
            word for word, (opens, seen) in opening.items()
            if seen >= 3 and opens * 2 >= seen and word not in _GREETINGS
            and word not in _QUESTIONS and self._patterns.closed_class(word) == tokens.UNKNOWN
            and not self._is_name(word))
        # The values each feature took in training: an unseen one (a word the corpus never
        # has) is no evidence, yet NLTK's smoothing would make it favour the rare labels,
        # putting boundaries around every unknown word ("I didn't | ask | for the remote").
        self._seen: dict[str, set] = {}
        for featureset, _ in labelled:
            for name, value in featureset.items():
                self._seen.setdefault(name, set()).add(value)

    def features(self, words: Sequence[str], index: int, opener: str = '<edge>'
                 ) -> dict[str, object]:
        """
        Return the features of the gap before ``words[index]``.

        :param opener: the first word of the sentence the gap is in: "I want to take a
            shower | can you ..." ends a sentence, "there are guests in the balcony, can you
            ..." a clause.
        """
        def at(position: int) -> tuple[str, str]:
            if 0 <= position < len(words):
                word = words[position]
                if self._is_name(word):
                    return 'NAME', 'NAME'
                return tokens.stem(word), self._patterns.closed_class(word)
            return '<edge>', '<edge>'

        (before, before_tag), (after, after_tag) = at(index - 1), at(index)
        (before2, before2_tag), (after2, after2_tag) = at(index - 2), at(index + 1)
        return {'before': before, 'after': after, 'before2': before2, 'after2': after2,
                'pair': f'{before}_{after}', 'tags': f'{before_tag}_{after_tag}',
                'after_tags': f'{after_tag}_{after2_tag}', 'before_tag': before_tag,
                'after_tag': after_tag, 'before2_tag': before2_tag, 'opener': opener,
                'from_start': min(index, 3), 'to_end': min(len(words) - index, 3)}

    def predict(self, words: Sequence[str]) -> list[str]:
        """Return the boundary before each word, from the words alone, left to right."""
        marks = [NONE] * len(words)
        inside = self._inside_phrases(words)
        opener = at_start = 0
        for index in range(1, len(words)):
            if index in inside:
                continue
            if words[index].startswith("'") or words[index] == "n't":
                continue  # "ca n't", "i 'm": one word to the speaker
            if words[index - 1] in _CONTINUED or words[index] in _NUMBERS:
                continue  # "bedroom | two": a number is said with what it counts or ranks
            if self._patterns.closed_class(words[index]) == tokens.PREP:
                continue  # "the bedroom next to the bathroom": a preposition attaches
            if words[index] == 'then' and words[index - 1] == 'and':
                marks[index - 1] = SENTENCE  # "go to the kitchen and then bring me a cup"
                opener = at_start = index - 1
                continue
            if index > 1 and self._is_name(words[index - 1]) \
                    and words[index - 2] not in tokens.VERB_BEFORE \
                    and not self._is_name(words[index]) \
                    and self._patterns.closed_class(words[index]) == tokens.DET:
                marks[index] = CLAUSE  # "not the bathroom | the kitchen": no word between
                continue
            if words[index] in self._openers and words[index - 1] not in _ATTACHING \
                    and words[index - 1] not in self._openers \
                    and self._patterns.closed_class(words[index - 1]) != tokens.MODAL:
                marks[index] = SENTENCE
                opener = at_start = index
                continue
            if self._classifier is None or index == at_start + 1 and index > 1:
                continue
            distribution = self._classifier.prob_classify(
                {name: value for name, value in
                 self.features(words, index, _opener(words, opener)).items()
                 if value in self._seen.get(name, ())})
            if distribution.prob('none') < 1 - MIN_PROBABILITY:
                marks[index] = max((SENTENCE, CLAUSE), key=distribution.prob)
                if marks[index] == SENTENCE:
                    opener = index
        return marks

    def _inside_phrases(self, words: Sequence[str]) -> set[int]:
        """Return the gaps (indices of the word after) inside a multi-word name."""
        inside: set[int] = set()
        for start in range(len(words) - 1):
            for length in range(2, min(self._longest, len(words) - start) + 1):
                if tuple(words[start:start + length]) in self._phrases:
                    inside.update(range(start + 1, start + length))
        return inside

    def split(self, stream: Sequence[str]) -> list[list[str]]:
        """
        Return the sentences of a token stream, typed boundaries and found ones together.

        :param stream: tokens, with ``.`` between typed sentences and commas as typed.
        :returns: the sentences, each a list of words with ``,`` at clause ends.
        """
        words, typed = marks_of(stream)
        found = self.predict(words)
        marks = [mark or guess for mark, guess in zip(typed, found)]
        for index in range(1, len(words) - 1):
            if words[index] == 'and' and words[index + 1] == 'then':
                marks[index] = SENTENCE  # "..., please, and then come back": typed or not
        return sentences_of(words, marks)
