"""
Which of the four contextual queries a sentence asks for, and which words it takes back.

A ``NaiveBayesClassifier`` (NLTK) trained on the training part of the command corpus picks
the query class (``Bring``, ``Navigate``, ``Find``, ``Swap``, or ``none`` for requests
outside them) from stemmed words and the kinds of knowledge-base words present, never from
the object or place names themselves. Rules then handle negation (``not the kitchen``,
``don't bring the apple``) and corrections (``the kitchen, no, the bedroom``).
"""

from typing import Iterable, Sequence

from esni_language import tokens
from esni_language.lexicon import Mention
from nltk.classify import NaiveBayesClassifier

QUERY_KINDS = ('Bring', 'Navigate', 'Find', 'Swap')
NONE = 'none'
MENTION_TAGS = frozenset((tokens.OBJECT, tokens.SECTION, tokens.CATEGORY))
# "have" around a negation says the user lacks a thing ("I haven't got", "I don't have").
_HAVE = frozenset(('have', "'ve", 'has', 'had', 'got'))
# Verbs after a negation that take nothing back: the user does not know or see where a
# thing is ("I don't know where I put my keys", "I don't see my phone"), does not mind
# having it ("I wouldn't mind an orange") or wants it not forgotten ("don't forget my
# tablets"); nor does "not too much trouble".
_UNKNOWING = frozenset(('know', 'remember', 'recall', 'sure', 'see', 'mind', 'too', 'forget'))
# Words that open an indirect question: the verb in it says what happened to the thing, not
# what is asked ("I don't know where I put my keys" asks to find them, "put" or not).
_QUESTION = frozenset(('where', 'whether'))
# Words for what a negation denies that end its scope ("don't bring it | bring the cup").
_NEGATED_THING = frozenset(('anything', 'nothing', 'it', 'them'))
# Command words that are never the verb of a request.
_NO_VERBS = frozenset(('with', 'for', 'please', 'kindly', 'just', 'again', 'also', 'too'))
# Kinds that a correction replaces with one another ("the cup, actually some fruit").
_GROUPS = {'object': 'thing', 'category': 'thing', 'section': 'place'}


BIGRAMS = True


def features(tagged: Sequence[tuple[str, str]], mentions: Iterable[Mention],
             skip: Iterable[int] = ()) -> dict[str, bool]:
    """
    Return the classifier features of one sentence (or several, concatenated).

    Words become their Porter stems (``w:bring``); knowledge-base words only say their kind
    (``m:object``), so that the classifier generalises over names; unknown words (typos
    that could not be corrected, names ESNI does not know) say nothing, nor do the words
    between ``where``/``whether`` and the next name ("where I put my keys"). Adjacent pairs
    give bigrams (``b:come_to``).

    :param skip: token indices to leave out (a location statement, already understood).
    """
    skip = set(skip)
    mentions = list(mentions)
    result: dict[str, bool] = {}
    sequence = []
    by_start = {mention.start: mention for mention in mentions}
    index = 0
    asking = False  # inside an indirect question, before its thing or place
    verb = ''  # the last command word before the first name: the request's verb
    named = False  # a name has been seen
    while index < len(tagged):
        if index in skip:
            index += 1
            continue
        if index in by_start:
            mention = by_start[index]
            sequence.append(f'<{mention.kind}>')
            result[f'm:{mention.kind}'] = True
            index = mention.end
            asking = False
            named = True
            continue
        word, tag = tagged[index]
        index += 1
        if tag == tokens.PUNCT:
            asking = False
        if tag in (tokens.PUNCT, tokens.UNKNOWN) or asking:
            continue
        asking = word in _QUESTION
        stemmed = tokens.stem(word)
        result[f'w:{stemmed}'] = True
        if tag != tokens.DET:
            sequence.append(stemmed)
        if tag == tokens.KNOWN and word not in _NO_VERBS and not named \
                and not _modifier(tagged, index - 1):
            verb = stemmed
    if verb:
        result[f'v:{verb}'] = True
    for first, second in zip(sequence, sequence[1:]) if BIGRAMS else ():
        result[f'b:{first}_{second}'] = True
    things = {mention.name for mention in mentions if mention.kind != 'section'}
    if len(things) >= 2:
        result['things:2+'] = True
    elif things:
        result['things:1'] = True  # few Swaps name one thing ("any chance of a banana")
    return result


def _modifier(tagged: Sequence[tuple[str, str]], index: int) -> bool:
    """Return whether a word between an article and a noun is no verb ("my walking frame")."""
    following = tagged[index + 1][1] if index + 1 < len(tagged) else ''
    return index > 0 and tagged[index - 1][1] == tokens.DET \
        and following in (tokens.UNKNOWN, *MENTION_TAGS)


class IntentClassifier:
    """
    NaiveBayes over :func:`features`, trained on labelled feature sets.

    The classes are balanced by repeating the examples of the smaller ones: NLTK's
    expected-likelihood estimate gives a feature never seen with a label a probability
    that shrinks with that label's example count, so an unbalanced corpus would pull every
    unusual sentence towards the smallest class (Swap).
    """

    def __init__(self, labelled: list[tuple[dict[str, bool], str]], balance: bool = True):
        if not labelled:
            raise ValueError('the intent classifier needs at least one training command')
        if balance:
            by_label: dict[str, list] = {}
            for item in labelled:
                by_label.setdefault(item[1], []).append(item)
            largest = max(len(items) for items in by_label.values())
            labelled = [items[index % len(items)] for items in by_label.values()
                        for index in range(largest)]
        self._classifier = NaiveBayesClassifier.train(labelled)

    def classify(self, featureset: dict[str, bool]) -> tuple[str, float]:
        """Return the most probable label and its probability."""
        distribution = self._classifier.prob_classify(featureset)
        label = distribution.max()
        return label, distribution.prob(label)

    def labels(self) -> list[str]:
        """Return the labels the classifier knows."""
        return list(self._classifier.labels())


def clauses(tagged: Sequence[tuple[str, str]]) -> list[tuple[int, int]]:
    """Return the token spans of a sentence's clauses, split at commas and ``but``."""
    spans, start = [], 0
    for index, (word, tag) in enumerate(tagged):
        if word in (',', ':', '--', '...') or (tag == tokens.CONJ and word == 'but'):
            if index > start:
                spans.append((start, index))
            start = index + 1
    if start < len(tagged):
        spans.append((start, len(tagged)))
    return spans


def negated(tagged: Sequence[tuple[str, str]], mentions: Iterable[Mention]) -> set[Mention]:
    """
    Return the mentions a negation takes back, in one sentence.

    A ``not``/``n't``/``never`` (or ``instead of``, ``rather than``) rejects the mentions that
    follow it in its clause: ``bring the banana, not the apple``, ``don't bring the apple``,
    ``I don't want the orange``. Inability is not negation: ``I can't find my keys`` asks
    to find them; nor is not having (``I haven't got my glasses``, ``I don't have my
    pills``), not knowing (``I don't know where I put my keys``), not minding (``I
    wouldn't mind an orange``), a polite condition (``if it's not too much trouble``) or a
    suggestion (``why don't you wait in the study``). A
    pronoun after the negation is what it denies, and ends it (``don't bring anything, just
    find my phone``).
    """
    mentions = list(mentions)
    rejected = set()
    for start, end in clauses(tagged):
        for index in range(start, end):
            word, tag = tagged[index]
            following = tagged[index + 1][0] if index + 1 < len(tagged) else ''
            if tag == tokens.NEG:
                previous = tagged[index - 1] if index > start else ('', '')
                if previous[1] == tokens.MODAL \
                        and previous[0] not in ('would', 'should', 'must'):
                    continue  # can't / cannot / couldn't: the user cannot, not "do not"
                if previous[0] in _HAVE or following in _HAVE:
                    continue  # "I haven't got my glasses": the user lacks them
                if (following in _UNKNOWING and (word, following) != ('never', 'mind')) \
                        or any(tagged[before][0] in ('if', 'why')
                               for before in range(start, index)):
                    continue  # "I don't know where", "if it's not too much trouble", and
                    # "why don't you go to the study": a suggestion, no negation
            elif not ((word == 'instead' and following == 'of')
                      or (word == 'rather' and following == 'than')):
                continue
            # "don't bring anything, just find my phone": the negated thing ends the scope
            scope = next((after for after in range(index + 1, end)
                          if tagged[after][0] in _NEGATED_THING), end)
            rejected.update(mention for mention in mentions
                            if index < mention.start < scope)
    return rejected


def corrected(sequence: Sequence[tuple[Sequence[tuple[str, str]], Sequence[Mention]]]
              ) -> set[tuple[int, Mention]]:
    """
    Return the mentions a later correction replaces, over consecutive sentences.

    A correction marker (``actually``, ``I mean``, ``sorry``, ``rather``, ``instead``, or a
    ``no`` opening a clause) followed by a mention of one group (things or places) takes
    back the earlier mentions of that group: ``go to the kitchen, no, the bedroom``.

    :param sequence: ``(tagged, mentions)`` per sentence, in order.
    :returns: ``(sentence index, mention)`` pairs to reject.
    """
    positions = []  # (sentence, token, mention or None for a marker)
    for number, (tagged, mentions) in enumerate(sequence):
        starts = {start for start, _ in clauses(tagged)}
        for index, (word, tag) in enumerate(tagged):
            following = tagged[index + 1][0] if index + 1 < len(tagged) else ''
            marker = tag == tokens.CORRECT and following not in ('of', 'than')
            marker = marker or (tag == tokens.NO and (index in starts or following == ','))
            if marker:
                positions.append((number, index, None))
        positions.extend((number, mention.start, mention) for mention in mentions)
    positions.sort(key=lambda item: (item[0], item[1]))
    rejected = set()
    for place, (number, _, mention) in enumerate(positions):
        if mention is None:
            continue
        markers = [at for at in range(place + 1, len(positions)) if positions[at][2] is None]
        if not markers:
            continue
        later = {_GROUPS[item[2].kind] for item in positions[markers[0] + 1:]
                 if item[2] is not None}
        if _GROUPS[mention.kind] in later:
            rejected.add((number, mention))
    return rejected
