"""
Sentences, words, tags and stems, with NLTK tools that need no downloaded data.

``nltk.word_tokenize`` and ``nltk.pos_tag`` need the punkt and perceptron data, which cannot
be fetched here, so ESNI uses NLTK's data-free pieces: a ``RegexpTokenizer`` for sentences,
the ``TreebankWordTokenizer`` for words (it splits ``can't`` into ``ca n't``), a
``UnigramTagger`` trained on the command corpus backed off to a ``RegexpTagger`` for the
closed word classes, and the Porter stemmer.
"""

import functools
import re
from typing import Iterable

from nltk.stem.porter import PorterStemmer
from nltk.tag import DefaultTagger, RegexpTagger, UnigramTagger
from nltk.tokenize import RegexpTokenizer, TreebankWordTokenizer

# Tags of ESNI's small tag set. The lexicon later re-tags vocabulary with OBJ, SEC or CAT.
DET = 'DT'         # the, a, my, some
PREP = 'IN'        # to, in, from, on
NEG = 'NEG'        # not, n't, never
NO = 'NO'          # "no, the bedroom"
USER = 'USER'      # me, here, us: the user as a destination
PRON = 'PRP'       # i, we, it, you
BE = 'BE'          # am, 'm, are, is
CONJ = 'CC'        # and, or, but, then
CORRECT = 'COR'    # actually, instead, rather, sorry, mean
MODAL = 'MD'       # can, ca, could, cannot
CANCEL = 'CANCEL'  # stop, cancel, abort, halt
PUNCT = 'PUNCT'
KNOWN = 'KNOWN'    # any other word seen in the training commands
UNKNOWN = 'UNK'    # a word ESNI has never seen: a typo or an unknown name
OBJECT = 'OBJ'
SECTION = 'SEC'
CATEGORY = 'CAT'

# Closed word classes. These are grammar, not names of things: every object and place word
# comes from the knowledge base.
CLOSED_CLASSES = [
    (r'^(the|a|an|some|my|our|your|his|her|their|this|that|these|those|any)$', DET),
    (r'^(to|into|in|at|from|on|onto|off|of|near|beside|by|under|inside|towards?|out|'
     r'next|over|up|down|through|around|behind|along|across|past)$', PREP),
    (r"^(not|n't|never)$", NEG),
    (r'^(no|nope)$', NO),
    (r'^(me|here|us)$', USER),
    (r'^(i|we|you|it|they|he|she|them|him|there|myself|yourself|ourselves|themselves)$', PRON),
    (r"^(am|'m|are|'re|is|'s|was|were|be)$", BE),
    (r'^(and|or|but|then|plus)$', CONJ),
    (r'^(actually|instead|rather|sorry|mean|meant|correction)$', CORRECT),
    (r'^(can|ca|could|cannot|would|will|wo|should|must|may)$', MODAL),
    (r'^(stop|cancel|abort|halt|nevermind|freeze)$', CANCEL),
    (r'^[^a-z0-9]+$', PUNCT),
]

# Words after which a one-word name followed by a determiner is a verb ("could you phone
# my son", "please water the plants", "remember to book a taxi").
VERB_BEFORE = frozenset(('i', 'you', 'we', 'they', 'please', 'to', "'ll"))

_SENTENCES = RegexpTokenizer(r'[^.!?;]+')
_PAUSE = re.compile(r'\.{2,}')
_WORDS = TreebankWordTokenizer()
_STEMMER = PorterStemmer()
# Contractions typed without the apostrophe ("dont", "im"), so negation still shows.
_CONTRACTIONS = re.compile(r'\b(do|does|did|is|are|was|were|could|would|should|have|has|had)nt\b')
_SPECIAL = {'cant': "can't", 'wont': "won't", 'im': "i'm", 'ive': "i've", 'whats': "what's",
            'wheres': "where's", 'thats': "that's"}


def split_sentences(text: str) -> list[str]:
    """
    Return the sentences of normalised ``text`` (split at ``.``, ``!``, ``?`` and ``;``).

    A run of dots is a pause, not an end: "bring me a ... banana" is one sentence.
    """
    text = _PAUSE.sub(' ', text)
    return [sentence.strip() for sentence in _SENTENCES.tokenize(text) if sentence.strip()]


def tokenize(sentence: str) -> list[str]:
    """Return the words of one normalised sentence (Treebank conventions: ``ca n't``)."""
    sentence = _CONTRACTIONS.sub(r"\1n't", sentence)
    sentence = ' '.join(_SPECIAL.get(word, word) for word in sentence.split(' '))
    return _WORDS.tokenize(sentence)


@functools.lru_cache(maxsize=16384)
def stem(word: str) -> str:
    """Return the Porter stem of ``word`` (``bringing`` -> ``bring``); memoised."""
    return _STEMMER.stem(word)


class Tagger:
    """
    Tag words with ESNI's tag set: closed classes, KNOWN corpus words, UNK otherwise.

    A ``UnigramTagger`` learns the words of the training commands (tagged by the closed-class
    patterns, KNOWN for the rest); unseen words back off to the patterns and then to UNK.
    """

    def __init__(self, training_sentences: Iterable[list[str]] = (),
                 unknown: Iterable[str] = ()):
        """Train on tokenised sentences; words in ``unknown`` (typos) stay UNK."""
        self._patterns = RegexpTagger(CLOSED_CLASSES, backoff=DefaultTagger(UNKNOWN))
        self._closed: dict[str, str] = {}  # word -> closed-class tag, memoised
        unknown = set(unknown)
        tagged = [[(word, tag if tag != UNKNOWN or word in unknown else KNOWN)
                   for word, tag in self._patterns.tag(sentence)]
                  for sentence in training_sentences if sentence]
        self._tagger = UnigramTagger(tagged, backoff=self._patterns) if tagged \
            else self._patterns
        self.known_words = frozenset(word for sentence in tagged for word, tag in sentence
                                     if tag != UNKNOWN)
        self._known_stems = frozenset(stem(word) for word in self.known_words
                                      if word.isalpha() and len(word) >= 4)
        self._unknown = unknown

    def tag(self, words: list[str]) -> list[tuple[str, str]]:
        """
        Return ``(word, tag)`` for each word.

        An unseen inflection of a command word is known too ("finding" of "find").
        """
        return [(word, KNOWN if tag in (None, UNKNOWN) and self._inflects(word) else
                 tag or UNKNOWN) for word, tag in self._tagger.tag(words)]

    def _inflects(self, word: str) -> bool:
        return word.isalpha() and len(word) > 4 and word not in self._unknown \
            and word[-1] in 'sgd' and stem(word) in self._known_stems

    def closed_class(self, word: str) -> str:
        """Return the closed-class tag of ``word``, or UNK."""
        tag = self._closed.get(word)
        if tag is None:
            tag = self._patterns.tag([word])[0][1] or UNKNOWN
            if len(self._closed) < 16384:  # a bound: a flood of new words must not grow it
                self._closed[word] = tag
        return tag
