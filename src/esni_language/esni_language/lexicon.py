"""
Find the knowledge base's words in a command: multi-word phrases, plurals and typos.

Every object, place and category word comes from ``KnowledgeBase.vocabulary()``; this
module keeps no word list of its own. Typos are corrected with NLTK's ``edit_distance``
under a threshold that grows with the word's length (short words are never guessed).
"""

from collections import Counter
from dataclasses import dataclass
import functools
from typing import Iterable, Optional

from esni_core.knowledge import KnowledgeBase
from esni_language import tokens
from nltk.metrics.distance import edit_distance

KIND_TAGS = {'object': tokens.OBJECT, 'section': tokens.SECTION, 'category': tokens.CATEGORY}
# Typos are only guessed for words the tagger has never seen, and at most this many per
# command: a 10 kB paste of noise must not cost seconds.
MAX_CORRECTIONS = 40
# Words that may stand inside a phrase ("brush my teeth" is the phrase "brush teeth", "the
# thing for the telly" "thing for telly").
_INSIDE_PHRASES = frozenset(('my', 'your', 'our', 'his', 'her', 'their', 'me', 'us', 'the'))
# Endings of English inflections: a word with one is a word, no typo of a name without it.
_INFLECTIONS = ('ing', 'ed', 'er', 'est', 'ly')
# Subject pronouns: the word after one is a verb, never corrected into a knowledge-base name.
_SUBJECTS = frozenset(('i', 'you', 'we', 'they'))
_AUXILIARIES = frozenset(('do', 'does', 'did', "'ll", 'will', 'just', 'really', 'never'))


def _said_as_verb(tagged: list[tuple[str, str]], index: int) -> bool:
    """
    Return whether a one-word name is said as a verb: "water the plants", "phone my son".

    So it is at the start of a sentence or after a subject, "please" or "to", and a
    determiner follows it ("could you book a taxi", "remember to water the plants").
    """
    following = tagged[index + 1][1] if index + 1 < len(tagged) else ''
    previous = tagged[index - 1][0] if index > 0 else ''
    return following == tokens.DET and (index == 0 or previous in tokens.VERB_BEFORE)


def _after_subject(tagged: list[tuple[str, str]], index: int) -> bool:
    """Return whether a subject comes before ``index``, past auxiliaries ("I can't", "I'm")."""
    before = index - 1
    while before > 0 and (tagged[before][1] in (tokens.MODAL, tokens.NEG, tokens.BE)
                          or tagged[before][0] in _AUXILIARIES):
        before -= 1
    return tagged[before][0] in _SUBJECTS


def typo_threshold(word: str) -> int:
    """
    Return the largest edit distance accepted as a typo of a ``len(word)``-letter word.

    0 below 4 letters (``cap`` is not ``cup``), 1 for 4-6 letters (``banan``, ``bedrom``),
    2 for 7-9 (``tothbrsh``), 3 from 10 letters on. Two edits make a six-letter word into
    too many other words (``chance`` -> ``cancel``, ``throat`` -> ``throw``).
    """
    length = len(word)
    if length < 4:
        return 0
    if length < 7:
        return 1
    if length < 10:
        return 2
    return 3


def _letters(word: str) -> Counter:
    return Counter(word)


def within(word: str, target: str, limit: int, letters: Optional[Counter] = None) -> int:
    """
    Return the edit distance of two words if it is at most ``limit``, else ``limit + 1``.

    A cheap lower bound (half the letters the two do not share; each edit changes at most
    two) skips most pairs before NLTK's ``edit_distance`` (with transpositions) is run.
    """
    if abs(len(word) - len(target)) > limit:
        return limit + 1
    word_letters = _letters(word)
    target_letters = letters if letters is not None else _letters(target)
    unshared = sum(((word_letters - target_letters) + (target_letters - word_letters)).values())
    if (unshared + 1) // 2 > limit:
        return limit + 1
    return min(edit_distance(word, target, transpositions=True), limit + 1)


def find_typos(counts: dict[str, int], vocabulary: Iterable[str],
               names: Optional[Iterable[str]] = None) -> set[str]:
    """
    Return the words of a corpus that look like typos of other words.

    A word seen once is a typo when it is one edit from a name or from a word seen at least
    three times (``brng`` of ``bring``), starting with the same letter (``call`` is no typo
    of ``all``), other than an inflection of it (same Porter stem); vocabulary words and
    their plurals never are. The tagger must not learn typos as known words, or they would
    never be corrected.

    :param names: the vocabulary words that are a name on their own (``call`` is no typo of
        the ``cell`` of "cell phone"); all of ``vocabulary`` when None.
    """
    vocabulary = set(vocabulary)
    names = vocabulary if names is None else set(names)
    targets: dict[int, list[str]] = {}
    for word, count in counts.items():
        if word.isalpha() and (word in names or count >= 3):
            targets.setdefault(len(word), []).append(word)
    for word in names:
        if word.isalpha():
            targets.setdefault(len(word), []).append(word)
    typos = set()
    for word, count in counts.items():
        limit = min(1, typo_threshold(word))
        if count > 1 or limit == 0 or not word.isalpha() or word in vocabulary \
                or any(word.endswith(suffix) and word[:-len(suffix)] in vocabulary
                       for suffix in ('s', 'es')):
            continue
        if any(target != word and target[0] == word[0]
               and within(word, target, limit) <= limit
               and tokens.stem(word) != tokens.stem(target)
               for length in range(len(word) - limit, len(word) + limit + 1)
               for target in targets.get(length, ())):
            typos.add(word)
    return typos


@dataclass(frozen=True)
class Mention:
    """A knowledge-base word found in a sentence: tokens ``[start, end)``."""

    kind: str       # object, section or category
    name: str       # the knowledge base name (living_room, gas_cooker, fruit)
    start: int
    end: int
    words: str      # what was said, e.g. "bedrom" or "tooth brushes"
    corrected: bool = False  # a typo or plural was mapped to the name

    @property
    def tag(self) -> str:
        """Return the tag for this mention's kind (OBJ, SEC or CAT)."""
        return KIND_TAGS[self.kind]


class Lexicon:
    """The knowledge base vocabulary as token phrases, with plural and typo matching."""

    def __init__(self, knowledge_base: KnowledgeBase, known_words: Iterable[str] = ()):
        self.knowledge_base = knowledge_base
        self.phrases: dict[tuple[str, ...], tuple[str, str]] = {}
        for word, entry in knowledge_base.vocabulary().items():
            phrase = tuple(tokens.tokenize(word))
            if phrase:
                self.phrases.setdefault(phrase, entry)
        self.max_length = max((len(phrase) for phrase in self.phrases), default=1)
        self.phrase_words = frozenset(word for phrase in self.phrases for word in phrase)
        self.known_words = frozenset(known_words) | self.phrase_words
        # Targets for typo correction, grouped by length for a cheap pre-filter.
        self._targets: dict[int, list[tuple[str, Counter]]] = {}
        for word in sorted(self.known_words):
            if word.isalpha() and len(word) >= 3:
                self._targets.setdefault(len(word), []).append((word, _letters(word)))

    def singular(self, word: str) -> Optional[str]:
        """Return the vocabulary word ``word`` is a plural of, or None."""
        if word in self.phrase_words:
            return word
        for suffix, replacement in (('ies', 'y'), ('ves', 'f'), ('es', ''), ('s', '')):
            if word.endswith(suffix) and len(word) > len(suffix) + 2:
                candidate = word[:-len(suffix)] + replacement
                if candidate in self.phrase_words:
                    return candidate
        return None

    @functools.lru_cache(maxsize=4096)
    def correct(self, word: str) -> Optional[str]:
        """
        Return the known word closest to ``word`` within the typo threshold, or None.

        The first letters must agree: people seldom mistype the first letter, and a word
        that differs there is most often another word (``make``, not ``take``); so must an
        inflection's ending (``closer`` is no ``closet``). Ties prefer a
        whole knowledge-base word (``towl`` -> ``towel``, not the ``bowl`` of "toilet bowl"),
        then any knowledge-base word.
        """
        limit = typo_threshold(word)
        if limit == 0 or not word.isalpha():
            return None
        suffix = next((ending for ending in _INFLECTIONS if word.endswith(ending)), '')
        best = None
        for length in range(len(word) - limit, len(word) + limit + 1):
            for target, letters in self._targets.get(length, ()):
                distance = within(word, target, limit, letters)
                # only words that start alike ("change" is not "orange", "make" no "take",
                # "able" no "table"): people seldom mistype the first letter
                if distance <= limit and target[0] == word[0] \
                        and target.endswith(suffix):
                    key = (distance, (target,) not in self.phrases,
                           target not in self.phrase_words, target)
                    if best is None or key < best:
                        best = key
        return best[-1] if best else None

    def split_compounds(self, words: list[str]) -> list[str]:
        """
        Split run-together vocabulary phrases (``livingroom`` -> ``living room``).

        Only a word that is not a vocabulary word itself is split, and only into two words
        that form a vocabulary phrase.
        """
        result = []
        for word in words:
            if word in self.phrase_words or len(word) < 6 \
                    or not word.isalpha():
                result.append(word)
                continue
            for cut in range(3, len(word) - 2):
                head, tail = word[:cut], word[cut:]
                if (head, tail) in self.phrases or (head, self.singular(tail)) in self.phrases:
                    result.extend((head, tail))
                    break
            else:
                result.append(word)
        return result

    def canonical(self, tagged: list[tuple[str, str]]) -> tuple[list[str], list[bool]]:
        """
        Return the words with plurals singularised and unknown words typo-corrected.

        :returns: the canonical words and, per word, whether it was changed.
        """
        words, changed = [], []
        budget = MAX_CORRECTIONS
        for word, tag in tagged:
            canonical = word
            if word not in self.phrase_words:
                canonical = self.singular(word) or word
                if canonical == word and tag == tokens.UNKNOWN and budget > 0:
                    budget -= 1
                    canonical = self.correct(word) or word
            words.append(canonical)
            changed.append(canonical != word)
        return words, changed

    def match(self, tagged: list[tuple[str, str]]) -> tuple[list[tuple[str, str]], list[Mention]]:
        """
        Find the vocabulary phrases in a tagged sentence, longest first.

        :returns: the sentence re-tagged (canonical words; OBJ/SEC/CAT on mentions) and the
            mentions in order.
        """
        words, changed = self.canonical(tagged)
        for index in range(1, len(words)):
            # "could you wander", "I can't bend down": a word after a subject (and its
            # auxiliaries) is a verb, not a misspelt name
            if changed[index] and tagged[index][1] == tokens.UNKNOWN \
                    and _after_subject(tagged, index) and words[index] in self.phrase_words:
                words[index], changed[index] = tagged[index][0], False
        retagged = [(word, tag) for word, (_, tag) in zip(words, tagged)]
        for index, was_changed in enumerate(changed):
            if was_changed and retagged[index][1] == tokens.UNKNOWN \
                    and words[index] not in self.phrase_words:
                retagged[index] = (words[index], tokens.KNOWN)  # a corrected command word
        mentions = []
        index = 0
        while index < len(words):
            for length in range(min(self.max_length + 1, len(words) - index), 0, -1):
                entry = self._phrase_at(words[index:index + length])
                if entry is not None and length == 1 and _said_as_verb(tagged, index):
                    entry = None
                if entry is not None:
                    kind, name = entry
                    surface = ' '.join(word for word, _ in tagged[index:index + length])
                    mention = Mention(kind, name, index, index + length, surface,
                                      any(changed[index:index + length]))
                    mentions.append(mention)
                    for position in range(index, index + length):
                        retagged[position] = (words[position], mention.tag)
                    index += length
                    break
            else:
                if changed[index] and retagged[index][1] == tokens.UNKNOWN:
                    retagged[index] = tagged[index]  # a guess that named nothing: undo it
                index += 1
        return retagged, mentions

    def _phrase_at(self, words: list[str]) -> Optional[tuple[str, str]]:
        """
        Return the (kind, name) of a phrase said as ``words``, or None.

        The words are the phrase itself, or the phrase with one possessive or "me" inside
        it: "brush my teeth" says the phrase "brush teeth", "keep me warm" "keep warm".
        """
        entry = self.phrases.get(tuple(words))
        if entry is not None or len(words) < 3:
            return entry
        for inner in range(1, len(words) - 1):
            if words[inner] in _INSIDE_PHRASES:
                entry = self.phrases.get(tuple(words[:inner] + words[inner + 1:]))
                if entry is not None:
                    return entry
        return None

    def closest(self, word: str, kinds: Iterable[str], count: int = 3) -> list[str]:
        """
        Return up to ``count`` knowledge base names whose words are closest to ``word``.

        :param kinds: which kinds to consider (object, section, category).
        :returns: names in the spoken form (``living room``), closest first.
        """
        return list(self._closest(word, tuple(sorted(set(kinds))), count))

    @functools.lru_cache(maxsize=1024)
    def _closest(self, word: str, kinds: tuple[str, ...], count: int) -> tuple[str, ...]:
        # Candidates in the order of a cheap lower bound of their normalised distance; the
        # exact (slow) distance only while the bound can still beat the count-th best.
        letters = _letters(word)
        candidates = []
        for phrase, (kind, name) in self.phrases.items():
            if kind in kinds:
                said = ' '.join(phrase)
                other = _letters(said)
                unshared = sum(((letters - other) + (other - letters)).values())
                bound = max(abs(len(word) - len(said)), (unshared + 1) // 2)
                longest = max(len(word), len(said))
                candidates.append((bound / longest, said, name, longest))
        candidates.sort()
        best: dict[str, float] = {}
        for bound, said, name, longest in candidates:
            ranked = sorted(best.values())
            if len(ranked) >= count and bound > ranked[count - 1]:
                break
            score = edit_distance(word, said) / longest
            if score < best.get(name, 2.0):
                best[name] = score
        ranked_names = sorted(best, key=lambda name: (best[name], name))[:count]
        return tuple(name.replace('_', ' ') for name in ranked_names)
