"""
From a typed or transcribed command to a contextual query, or a refusal saying why.

The pipeline (all pure Python, NLTK without downloaded data):

1. :func:`esni_language.normalise.normalise` (case, accents, hyphens, spaces);
2. words (``TreebankWordTokenizer``) of the whole command, typed sentence ends kept as ``.``;
   :mod:`esni_language.disfluency` takes out fillers and restarts ("um", "the, the apple");
3. sentence and clause ends found from the words (:mod:`esni_language.clauses`: a
   NaiveBayes classifier trained on the corpus with its punctuation removed), so that a
   transcript without punctuation reads like the typed text; then tags (a
   ``UnigramTagger`` trained on the corpus, backed off to closed-class patterns);
4. knowledge-base words (:class:`esni_language.lexicon.Lexicon`: phrases, plurals, typos);
   a room said by its rank or a neighbour ("the second bedroom", "the bedroom next to the
   bathroom") is one section mention, named by its reference (:func:`room_references`);
   so is a name the person gave a room ("Anna's room", :func:`given_references`), learnt
   from the current section map (``parse(text, rooms)``), never from a list of names;
5. location statements ("I am in the study") give the user's place;
6. the query class per sentence (:class:`esni_language.intent.IntentClassifier`);
7. negations and corrections take mentions back; the arguments are filled by the roles of
   the remaining mentions (``from the studio`` is a source, ``to the bedroom`` a
   destination) and checked against the knowledge base (movable objects only in Bring and
   Swap, two objects for Swap).

``parse(text, kb)`` never raises: it returns a :class:`ParseResult` holding a
:class:`ContextualQuery`, a :class:`Statement`, a :class:`Cancel` or a :class:`Refusal`.
"""

from collections import Counter
from dataclasses import dataclass, field, replace
import functools
import pathlib
from typing import Optional, Union
import unicodedata

from esni_core import room_names
from esni_core.knowledge import default_knowledge_base_path, KnowledgeBase, load_knowledge_base
from esni_core.room_names import Rooms
from esni_language import disfluency, tokens
from esni_language.clauses import BoundaryFinder
from esni_language.corpus import Corpus, load_corpus
from esni_language.intent import (clauses, corrected, features, IntentClassifier,
                                  MENTION_TAGS, negated, NONE, QUERY_KINDS)
from esni_language.lexicon import find_typos, Lexicon, Mention
from esni_language.normalise import normalise, ONES, ordinal_words

MAX_CHARACTERS = 2000  # longer input is refused before any work [characters]
MIN_CONFIDENCE = 0.5   # least probability of a query class for a sentence naming nothing
FURNITURE_ROOM = 0.8   # least section weight of furniture that tells the user's room
USER = 'user'          # the destination "wherever the user is", resolved at execution

# Refusal codes (Refusal.code), one per reason the parser gives up.
EMPTY = 'empty'                    # nothing but spaces and punctuation
NOT_UNDERSTOOD = 'not_understood'  # no word ESNI knows
OUTSIDE = 'outside'                # a request, but none of the four queries
UNKNOWN_WORD = 'unknown_word'      # an object or place name the knowledge base lacks
IMMOVABLE = 'immovable'            # Bring or Swap of furniture
SWAP_ONE = 'swap_one'              # Swap with fewer than two objects
MISSING = 'missing'                # a query without its object or place
AMBIGUOUS = 'ambiguous'            # two objects where the query takes one
TOO_LONG = 'too_long'              # over MAX_CHARACTERS
INTERNAL = 'internal'              # a bug: reported as a refusal, never raised
REFUSAL_CODES = (EMPTY, NOT_UNDERSTOOD, OUTSIDE, UNKNOWN_WORD, IMMOVABLE, SWAP_ONE, MISSING,
                 AMBIGUOUS, TOO_LONG, INTERNAL)

_SOURCE_WORDS = frozenset(('from', 'off', 'out'))
_TO_WORDS = frozenset(('to', 'into', 'onto', 'towards', 'toward'))
_STATEMENT_PREPOSITIONS = frozenset(('in', 'at', 'on', 'inside', 'by'))
# Word sequences that ask to drop the task, in any sentence without an object or place
# (matched on the words without clitics: ('that', 'all') is "that's all").
_CANCEL_PHRASES = (('never', 'mind'), ('forget', 'it'), ('forget', 'that'),
                   ('forget', 'about', 'it'), ('forget', 'about', 'that'), ('do', "n't", 'bother'),
                   ('do', "n't", 'do', 'that'), ('do', "n't", 'do', 'it'), ('leave', 'it'),
                   ('changed', 'my', 'mind'), ('change', 'of', 'plan'), ('no', 'need'),
                   ('scratch', 'that'), ('not', 'any', 'more'), ('not', 'anymore'),
                   ('do', "n't", 'worry'), ('does', "n't", 'matter'), ('no', 'matter'),
                   ('ignore', 'that'), ('ignore', 'it'), ('forget', 'what'), ('enough',),
                   ("n't", 'need', 'it'), ('any', 'more'), ('that', 'all'))
# "I've gone into the kitchen", "we're moving to the lounge": the user says where they go.
_HAVE = frozenset(("'ve", 'have'))
_MOVING = frozenset(('gone', 'going', 'come', 'coming', 'moved', 'moving', 'heading', 'headed',
                     'popped', 'popping', 'nipped', 'nipping', 'off', 'back', 'got'))
_MOVING_PREPOSITIONS = frozenset(('to', 'into', 'onto', 'through'))
# Words between "I am" and "in the X" that keep it a statement ("I'm out on the patio").
_STATEMENT_ADVERBS = frozenset(('out', 'over', 'up', 'down', 'here', 'just', 'now', 'still',
                                'off', 'back'))
# "I'll be in the bedroom", "I'll sit in the lounge": the user says where they will be.
_WILL = frozenset(("'ll", 'will', 'shall'))
_STAYING = frozenset(('be', 'sit', 'stay', 'wait', 'lie', 'rest'))
# Words after "I'm in the X" that keep it a statement ("I'm upstairs in the bedroom now"),
# and terms of endearment said to the robot ("I'm in the kitchen, love").
_STATEMENT_AFTER = frozenset(('now', 'again', 'already', 'still', 'today', 'tonight', 'love',
                              'dear', 'pet', 'darling', 'sweetheart', 'dearie'))
# What a user seeks, not has ("I'm in the kitchen looking for my keys"): Porter stems.
_SEEKING = frozenset(('look', 'search', 'hunt', 'want', 'need', 'miss', 'wait', 'tri',
                      'hope', 'wish', 'lose'))
# "I left it in the kitchen": where the thing is, not where it should go.
_LEFT = frozenset(('left', 'put', 'dropped', 'placed', 'forgot', 'had', 'saw', 'lost'))
# Object pronouns that refer back to a thing named in an earlier sentence.
_ANAPHORS = frozenset(('it', 'them', 'they', 'those', 'these', 'one'))
# Words for a thing not named ("bring me something from the fridge": which thing?).
_SOME_THING = frozenset(('something', 'anything', 'thing', 'things', 'stuff', 'one'))
_ARTICLES = frozenset(('a', 'an', 'the', 'some'))
# "the second bedroom": the rank of a room in its kind (the robot's words, and synonyms).
# Ordinals past the robot's words are normalised digits ("the 11th bedroom": eleventh).
ROOM_ORDINALS = {**{ordinal_words(rank): rank for rank in range(1, 21)},
                 **{word: rank for rank, word in enumerate(room_names.ORDINALS, start=1)},
                 'biggest': 1}
# "bedroom two", "bedroom number 2": the rank said after the room, as on a plan.
ROOM_NUMBERS = {ONES[rank]: rank for rank in range(1, 20)}
_NEXT_TO = (('next', 'to'), ('beside',), ('near',))  # "the bedroom next to the bathroom"


@dataclass(frozen=True)
class ContextualQuery:
    """
    A query of the paper: ``Bring[banana, bedroom]``, ``Navigate[bedroom]``, ...

    Bring takes (object or category, place), Navigate (place), Find (object or category),
    Swap (object, object); a place is a section name, ``user``, or an object to go to.
    """

    kind: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f'{self.kind}[{", ".join(self.args)}]'


@dataclass(frozen=True)
class Refusal:
    """The parser's refusal: a sentence for the user and a code for programs."""

    reason: str
    code: str = NOT_UNDERSTOOD

    def __str__(self) -> str:
        return self.reason


@dataclass(frozen=True)
class Statement:
    """The user only said where they are ("I am in the bedroom")."""

    location: str

    def __str__(self) -> str:
        return f'Statement[{self.location}]'


@dataclass(frozen=True)
class Cancel:
    """The user wants the current task stopped ("stop", "never mind")."""

    def __str__(self) -> str:
        return 'Cancel'


Outcome = Union[ContextualQuery, Refusal, Statement, Cancel]


@dataclass(frozen=True)
class ParseResult:
    """
    What :func:`parse` made of one command.

    ``user_location`` is the section the user said they are in, if they did (also when the
    outcome is a query or a refusal), so that a commander can remember it. ``confidence``
    is the intent classifier's probability of the query's kind (1 for other outcomes): the
    parser's own margin, which a commander may want to confirm below some level.
    """

    text: str
    outcome: Outcome
    user_location: Optional[str] = None
    confidence: float = 1.0

    @property
    def query(self) -> Optional[ContextualQuery]:
        """Return the contextual query, or None."""
        return self.outcome if isinstance(self.outcome, ContextualQuery) else None

    @property
    def refusal(self) -> Optional[Refusal]:
        """Return the refusal, or None."""
        return self.outcome if isinstance(self.outcome, Refusal) else None

    @property
    def is_statement(self) -> bool:
        """Return whether the command only stated the user's location."""
        return isinstance(self.outcome, Statement)

    @property
    def is_cancel(self) -> bool:
        """Return whether the command asks to cancel."""
        return isinstance(self.outcome, Cancel)

    @property
    def ok(self) -> bool:
        """Return whether the command was understood (anything but a refusal)."""
        return not isinstance(self.outcome, Refusal)

    @property
    def expect(self) -> str:
        """Return the outcome in the corpus notation (``Refusal[outside]`` for refusals)."""
        if isinstance(self.outcome, Refusal):
            return f'Refusal[{self.outcome.code}]'
        return str(self.outcome)

    def message(self) -> str:
        """Return a sentence for the user about this result."""
        if isinstance(self.outcome, Refusal):
            return self.outcome.reason
        if isinstance(self.outcome, Statement):
            return f'OK, you are in {room_names.said(self.outcome.location)}.'
        if isinstance(self.outcome, Cancel):
            return 'OK, cancelled.'
        return f'Understood: {self.outcome}.'


def spoken(name: str) -> str:
    """Return a knowledge base name as said (``living_room`` -> ``living room``)."""
    return name.replace('_', ' ')


@dataclass
class _Sentence:
    tagged: list[tuple[str, str]]
    mentions: list[Mention]
    statement: Optional[tuple[str, int, int]] = None  # (section, start, end) of "I am in X"
    unknown_statement: Optional[str] = None            # "I am in the garage": garage
    label: str = NONE
    probability: float = 0.0
    features: dict = field(default_factory=dict)
    heard: list[str] = field(default_factory=list)  # the words before typo correction

    denied: list[tuple[int, int]] = field(default_factory=list)  # "I'm not in X": (start, end)

    def in_statement(self, index: int) -> bool:
        return (self.statement is not None and self.statement[1] <= index < self.statement[2]
                or any(start <= index < end for start, end in self.denied))

    def request_mentions(self) -> list[Mention]:
        return [mention for mention in self.mentions if not self.in_statement(mention.start)]

    def words(self) -> list[str]:
        return [word for index, (word, _) in enumerate(self.tagged)
                if not self.in_statement(index)]


class Parser:
    """A parser bound to one knowledge base and trained on one command corpus."""

    def __init__(self, knowledge_base: Optional[KnowledgeBase] = None,
                 corpus: Optional[Corpus] = None):
        self.knowledge_base = knowledge_base or load_knowledge_base()
        self.corpus = corpus or load_corpus()
        training = [example for example in self.corpus.train
                    if not (example.kind == 'Refusal'
                            and example.args[:1] in (('unknown_word',), ('not_understood',)))]
        sentences = [tokens.tokenize(sentence) for example in training
                     for sentence in tokens.split_sentences(normalise(example.text))]
        plain = Lexicon(self.knowledge_base)
        vocabulary = plain.phrase_words
        counts = Counter(word for sentence in sentences for word in sentence)
        typos = find_typos(counts, vocabulary,
                           {phrase[0] for phrase in plain.phrases if len(phrase) == 1})
        # The requests ESNI refuses are written in plain words: "sing me a song" has no
        # misspelt "sink".
        typos -= {word for example in training if example.kind == 'Refusal'
                  for word in tokens.tokenize(normalise(example.text))}
        # The corpus names things of the shipped knowledge base; with another one, those
        # names must stay unknown words ("I don't know what 'banana' is").
        shipped = self.knowledge_base
        if pathlib.Path(self.knowledge_base.source) != default_knowledge_base_path():
            shipped = load_knowledge_base()
        if set(shipped.vocabulary()) != set(self.knowledge_base.vocabulary()):
            foreign = Lexicon(shipped)
            typos |= {word for word in counts
                      if (foreign.singular(word) or word) in foreign.phrase_words - vocabulary}
        self.tagger = tokens.Tagger(sentences, unknown=typos)
        self.lexicon = Lexicon(self.knowledge_base, self.tagger.known_words)
        names = self.lexicon.phrase_words
        self.boundaries = BoundaryFinder(
            (self._stream(normalise(example.text)) for example in self.corpus.train),
            lambda word: word in names or self.lexicon.singular(word) in names,
            self.lexicon.phrases)
        labelled = []
        for example in self.corpus.train:
            label = example.kind if example.kind in QUERY_KINDS else (
                NONE if example.kind == 'Refusal' and example.args == ('outside',) else None)
            if label is None:
                continue
            sentences = self._analyse(normalise(example.text))
            # Of a several-sentence command, learn from the sentences that name an argument
            # ("Hey, I want to take a shower. Can you swap my cloth and toothbrush?" teaches
            # Swap from its second sentence only).
            naming = [sentence for sentence in sentences
                      if {m.name for m in sentence.request_mentions()} & set(example.args)]
            featureset: dict = {}
            for sentence in naming or sentences:
                featureset.update(sentence.features)
            labelled.append((featureset, label))
        self.classifier = IntentClassifier(labelled)

    # --- analysis -----------------------------------------------------------------------
    def _stream(self, text: str) -> list[str]:
        """Return the tokens of normalised text, ``.`` between typed sentences, cleaned."""
        stream: list[str] = []
        for raw in tokens.split_sentences(text):
            stream.extend(self.lexicon.split_compounds(tokens.tokenize(raw)) + ['.'])
        return disfluency.clean(stream)

    def _given(self, rooms: Optional[Rooms]) -> list[tuple[tuple[str, ...], str]]:
        """Return the words of each name given a room (article aside) and its reference."""
        said = []
        for name, given in (rooms.given.items() if rooms is not None else ()):
            words = self.lexicon.split_compounds(tokens.tokenize(normalise(given)))
            while words[:1] and words[0] in _ARTICLES:
                words = words[1:]
            ref = room_names.reference(room_names.kind(name), given=given)
            said.extend((variant, ref) for variant in _possessives(tuple(words)) if variant)
        return sorted(said, key=lambda entry: -len(entry[0]))

    def _analyse(self, text: str, rooms: Optional[Rooms] = None) -> list[_Sentence]:
        result = []
        given = self._given(rooms)
        for words in self.boundaries.split(self._stream(text)):
            tagged, mentions = room_references(words, *self.lexicon.match(self.tagger.tag(words)))
            tagged, mentions = given_references(words, tagged, mentions, given)
            sentence = _Sentence(tagged, mentions, heard=words)
            self._find_statement(sentence)
            skip = [index for index in range(len(tagged)) if sentence.in_statement(index)]
            sentence.features = features(tagged, mentions, skip)
            result.append(sentence)
        return result

    def _find_statement(self, sentence: _Sentence) -> None:
        """Find "I am (now) in the X" / "we're on the terrace" / "I'm off to bed"."""
        tagged = sentence.tagged
        starts = {mention.start: mention for mention in sentence.mentions}
        for index in range(len(tagged) - 2):
            if tagged[index][0] not in ('i', 'we'):
                continue
            position = index + 1
            if tagged[position][0] in _WILL and tagged[position + 1][0] in _STAYING:
                position += 2  # "I'll be in the bedroom", "I'll sit in the lounge"
            elif tagged[position][1] == tokens.BE or tagged[position][0] in _HAVE:
                position += 1
            else:
                continue
            denied = position < len(tagged) and tagged[position][1] == tokens.NEG
            position += denied  # "I'm not in the kitchen (, I'm in the lounge)"
            fillers = 0
            moving = False  # "I'm going to the kitchen", "I've gone into the lounge"
            while position < len(tagged) and fillers < 3 \
                    and tagged[position][0] not in _STATEMENT_PREPOSITIONS \
                    and not (moving and tagged[position][0] in _MOVING_PREPOSITIONS) \
                    and (tagged[position][1] in (tokens.KNOWN, tokens.USER, tokens.UNKNOWN,
                                                 tokens.DET)
                         or tagged[position][0] in _STATEMENT_ADVERBS):
                moving = moving or tagged[position][0] in _MOVING
                position += 1
                fillers += 1
            if position >= len(tagged) or not (
                    tagged[position][0] in _STATEMENT_PREPOSITIONS
                    or moving and tagged[position][0] in _MOVING_PREPOSITIONS):
                continue
            position += 1
            while position < len(tagged) and (tagged[position][1] == tokens.DET or moving and
                                              tagged[position][0] in _MOVING_PREPOSITIONS):
                position += 1  # "I've come through to the study"
            mention = starts.get(position)
            if mention is not None:
                section = mention.name if mention.kind == 'section' else None
                if mention.kind == 'object':
                    section = _room_of(self.knowledge_base.objects[mention.name])
                if section and denied:  # a denied place is no location, nor a request
                    sentence.denied.append((index, mention.end))
                elif section:
                    end = mention.end  # "I'm in the bedroom now": the adverb says no more
                    while end < len(tagged) and (tagged[end][0] in _STATEMENT_AFTER or
                                                 tagged[end][1] == tokens.PUNCT):
                        end += 1
                    while tagged[end - 1][1] == tokens.PUNCT:
                        end -= 1
                    sentence.statement = (section, index, end)
                    sentence.denied.extend(_doings(tagged, end))
                    return
            elif position < len(tagged) and tagged[position][1] == tokens.UNKNOWN \
                    and not denied:
                sentence.unknown_statement = tagged[position][0]

    # --- parsing ------------------------------------------------------------------------
    def parse(self, text: str, rooms: Optional[Rooms] = None) -> ParseResult:
        """
        Parse one command; never raises.

        :param text: what the user typed or said (any string, any length).
        :param rooms: the rooms of the current section map, whose given names
            (``Rooms.given``: "Anna's room") the user may say; None: none.
        :returns: a query, statement, cancel or refusal, with the user's stated location.
        """
        try:
            return self._parse(text, rooms)
        except Exception as error:  # noqa: B902 - a parser bug must not crash a node
            return ParseResult(str(text), Refusal(
                f'Sorry, something went wrong while reading that ({type(error).__name__}: '
                f'{error}).', INTERNAL))

    def _parse(self, text, rooms: Optional[Rooms]) -> ParseResult:
        text = '' if text is None else str(text)
        if len(text) > MAX_CHARACTERS:
            return ParseResult(text, Refusal(
                f'That command is too long ({len(text)} characters; at most '
                f'{MAX_CHARACTERS}). Please say it in a sentence or two.', TOO_LONG))
        clean = normalise(text)
        if not any(char.isalnum() for char in clean):
            return ParseResult(text, Refusal(_no_words(text), EMPTY))
        sentences = self._analyse(clean, rooms)
        statements = [s.statement[0] for s in sentences if s.statement]
        location = statements[-1] if statements else None

        def done(outcome: Outcome) -> ParseResult:
            return ParseResult(text, outcome, location)

        meaningful = (tokens.KNOWN, tokens.OBJECT, tokens.SECTION, tokens.CATEGORY,
                      tokens.USER, tokens.CANCEL)
        known = any(tag in meaningful for sentence in sentences for _, tag in sentence.tagged)
        unknown_place = next((s.unknown_statement for s in sentences if s.unknown_statement),
                             None)
        # "don't bother going to the kitchen": what a cancel's negation covers is dropped too
        request_mentions = [m for s in sentences for m in s.request_mentions()
                            if m not in negated(s.tagged, s.mentions)]
        if self._cancel_asked(sentences) and not request_mentions:
            return done(Cancel())
        if not known and unknown_place:
            return done(self._unknown(unknown_place, ('section',)))
        if not known:
            return done(Refusal(f'I did not understand any word of {_quote(clean)}.',
                                NOT_UNDERSTOOD))
        previous = None  # the label of the last request sentence
        for sentence in sentences:
            if self._is_request_like(sentence):
                sentence.label, sentence.probability = \
                    self.classifier.classify(sentence.features)
                named = Counter(m.name for m in sentence.request_mentions()
                                if m.kind != 'section')
                if sentence.label == 'Swap' and max(named.values(), default=0) < 2:
                    # Two things alone make no swap ("find the cup and the book", "where
                    # are my keys and my phone"): the words must ask for one as well, or
                    # each thing be said twice ("put the cup where the book is and ...").
                    words_only = {key: value for key, value in sentence.features.items()
                                  if key.startswith(('w:', 'v:'))}
                    label, probability = self.classifier.classify(words_only)
                    if label != 'Swap' and words_only:
                        sentence.label, sentence.probability = label, probability
                # Without an object, place or "me/here", a request must be a clear one:
                # "hey" or "please" alone asks for nothing.
                if sentence.probability < MIN_CONFIDENCE and not sentence.request_mentions() \
                        and tokens.USER not in {tag for _, tag in sentence.tagged}:
                    sentence.label = NONE
                if previous is not None and _only_a_correction(sentence):
                    sentence.label = previous  # "Bring me the apple. No, I meant the orange."
            if sentence.label in QUERY_KINDS:
                previous = sentence.label
        requests = [s for s in sentences if s.label in QUERY_KINDS]
        # "take the towel to the bathroom and then come back here": coming back after
        # another request is the end of that one's trip, not a request of its own
        back_trips = {id(s) for s in requests[1:] if _coming_back(s)}
        requests = [s for s in requests if id(s) not in back_trips]
        if not requests:
            if location:
                return done(Statement(location))
            if unknown_place:
                return done(self._unknown(unknown_place, ('section',)))
            # "¿me traes un plátano?": no command word at all, only words ESNI does not
            # know; saying which word is not known helps more than "I cannot do that".
            unknown = [word for s in sentences for word, tag in s.tagged
                       if tag == tokens.UNKNOWN and word.isalpha()]
            if unknown and not any(tag in (tokens.KNOWN, tokens.CANCEL) or tag in MENTION_TAGS
                                   for s in sentences for _, tag in s.tagged):
                return done(self._unknown(unknown[0], ('object', 'category')))
            return done(_outside(clean))
        main = next((s for s in reversed(requests)
                     if s.request_mentions() or _refers_back(s) or tokens.USER in
                     {tag for index, (_, tag) in enumerate(s.tagged)
                      if not s.in_statement(index)}), requests[-1])
        kind = main.label
        # "Where's my phone? Bring it here.": a request naming no thing but "it" takes the
        # things of the sentences before it, whatever those asked.
        back = _refers_back(main) and not any(
            m.kind in ('object', 'category') for m in main.request_mentions())
        taking_part = [s for s in sentences if id(s) not in back_trips
                       if s is main or (back and s.label in QUERY_KINDS)
                       or not (s.label in QUERY_KINDS and s.label != kind
                               and s.request_mentions())]
        if kind == 'Find' and self._then_brought(main):
            kind = 'Bring'  # "can you find the remote and bring it here"
        if kind == 'Navigate' and _carries(main):
            kind = 'Bring'  # "move the fridge into the lounge": a thing taken, not a trip
        if kind == 'Bring' and 'yourself' in main.words() and not any(
                m.kind in ('object', 'category') for m in main.request_mentions()):
            kind = 'Navigate'  # "get yourself to the bathroom": the robot is what goes
        if kind == 'Bring' and _only_a_trip(main):
            kind = 'Navigate'  # "would you pop through to the kitchen": nothing to carry
        if kind == 'Find' and _finding_me(main) and not any(
                m.kind in ('object', 'category')
                for s in taking_part for m in s.request_mentions()):
            kind = 'Navigate'  # "can you come and find me? I'm in the lounge": the user
        outcome = self._fill(kind, main, taking_part, location)
        confidence = main.probability if isinstance(outcome, ContextualQuery) else 1.0
        return ParseResult(text, outcome, location, confidence)

    def _then_brought(self, sentence: _Sentence) -> bool:
        """Return whether a request goes on "and bring it (to me)" after what it names."""
        mentions = sentence.request_mentions()
        if not mentions:
            return False
        tagged = sentence.tagged
        for index in range(mentions[0].end, len(tagged) - 1):
            if tagged[index][0] == 'and':
                tail = [pair for pair in tagged[index + 1:] if pair[0] != 'then']
                if any(word in _ANAPHORS for word, _ in tail):
                    label, _ = self.classifier.classify(features(tail, ()))
                    return label == 'Bring'
        return False

    def _is_request_like(self, sentence: _Sentence) -> bool:
        """Return whether a sentence says more than a location statement or a filler."""
        if not any(key.startswith(('w:', 'm:')) for key in sentence.features):
            return False
        if _where_a_thing_is(sentence, self.knowledge_base):
            return False
        if sentence.statement is None and not sentence.denied:
            return True
        tagged = sentence.tagged
        rest = []
        describing = False  # "I'm having my bath, so I'm in the bathroom": what the user does
        # "I'm in the bathroom, please don't come in": a clause telling not to asks nothing
        denying = {index for start, end in clauses(tagged) if _told_not_to(tagged[start:end])
                   for index in range(start, end)}
        for index, (word, tag) in enumerate(tagged):
            if word in ('i', 'we') or tag == tokens.PUNCT:
                describing = word in ('i', 'we') and index + 1 < len(tagged) \
                    and tagged[index + 1][1] == tokens.BE
            if index in denying:
                continue
            if not (sentence.in_statement(index) or describing
                    or tag in (tokens.PUNCT, tokens.UNKNOWN)):
                rest.append(tag)
        # "I'm in the kitchen now": one stray word after a statement asks for nothing
        return bool(sentence.request_mentions()) or tokens.USER in rest or \
            sum(tag == tokens.KNOWN for tag in rest) >= 2

    def _cancel_asked(self, sentences: list[_Sentence]) -> bool:
        for sentence in sentences:
            if any(tag == tokens.CANCEL for _, tag in sentence.tagged):
                return True
            for words in (sentence.words(), sentence.heard):
                said = ' ' + ' '.join(word for word in words if word.isalnum()
                                      or word == "n't") + ' '
                if any(' ' + ' '.join(phrase) + ' ' in said for phrase in _CANCEL_PHRASES):
                    return True
                if said.endswith(" do n't "):  # "no, please don't"
                    return True
        return False

    # --- arguments ----------------------------------------------------------------------
    def _fill(self, kind: str, main: _Sentence, taking_part: list[_Sentence],
              location: Optional[str]) -> Outcome:
        rejected = set()
        for number, sentence in enumerate(taking_part):
            rejected.update((number, mention)
                            for mention in negated(sentence.tagged, sentence.mentions))
        if _refers_back(main):
            # "Don't take the cup to the kitchen, take it to the lounge": "it" is the cup,
            # so the negation denied where it went, not the thing
            denied = [(number, m) for number, m in sorted(rejected, key=lambda item: (
                item[0], item[1].start)) if m.kind in ('object', 'category')]
            if denied and not any(m.kind in ('object', 'category')
                                  for number, s in enumerate(taking_part)
                                  for m in s.request_mentions()
                                  if (number, m) not in rejected):
                rejected.discard(denied[-1])
        rejected |= corrected([(s.tagged, s.request_mentions()) for s in taking_part])
        mentions = []  # (mention, role) in order
        unknown = []   # (word, after a preposition "to")
        listed = []    # unknown words said in a list with a thing: a thing ESNI lacks
        place_words = []  # words after "to" and a determiner ("to the moon") that name nothing
        user_said = False
        last_section = last_user = (-1, -1)  # (sentence, token) of the last of each
        for number, sentence in enumerate(taking_part):
            where_it_is = sentence.label == NONE and \
                _where_a_thing_is(sentence, self.knowledge_base)
            for mention in sentence.request_mentions():
                if sentence.label == NONE and mention.kind != 'section' or where_it_is:
                    continue  # "I want to take a shower.": no request, no object
                if (number, mention) not in rejected:
                    mentions.append((mention, _role(sentence.tagged, mention)))
                    if mention.kind == 'section' and mentions[-1][1] != 'source':
                        last_section = (number, mention.start)
            for index, (word, tag) in enumerate(sentence.tagged):
                if sentence.in_statement(index) or where_it_is:
                    continue
                if tag == tokens.UNKNOWN and word.isalpha():
                    # "sorry to bother you, ...": after a bare "to" in another sentence an
                    # unknown word is a verb; "they're next to my X" says where a thing is
                    destination = _after_to(sentence.tagged, index) \
                        and (sentence is main or sentence.tagged[index - 1][1] == tokens.DET) \
                        and not _located(sentence.tagged, index)
                    unknown.append((word, destination))
                    if _listed_with_a_thing(sentence.tagged, index):
                        listed.append(word)  # "my cardigan and my glasses"
                if tag == tokens.KNOWN and word.isalpha() and index > 0 and \
                        sentence.tagged[index - 1][1] == tokens.DET and \
                        _after_to(sentence.tagged, index):
                    place_words.append(sentence.heard[index])  # "moon", not "noon"
                if tag == tokens.USER or (sentence is main and tokens.stem(word) == 'come'):
                    user_said = True
                if tag == tokens.USER and (index == 0 or sentence.tagged[index - 1][0] != 'for'):
                    last_user = (number, index)  # "for me" is a favour, not a destination
        if rejected and not mentions and not unknown and not (kind == 'Navigate' and user_said) \
                and any(_told_not_to(s.tagged) for s in taking_part) \
                and not any(word in _SOME_THING for s in taking_part for word in s.words()):
            return Cancel()  # "don't go to the kitchen": all it named is taken back
        objects = self.knowledge_base.objects
        things = [(m, role) for m, role in mentions if m.kind in ('object', 'category')]
        sections = [m.name for m, role in mentions
                    if m.kind == 'section' and role != 'source']

        def movable(name: str) -> bool:
            if name in objects:
                return objects[name].movable
            return any(objects[n].movable for n in
                       self.knowledge_base.objects_in_category(name))

        def candidates(carried: bool) -> list[str]:
            names = []
            for mention, role in things:
                locator = role in ('source', 'at', 'to') and not movable(mention.name)
                if carried and locator:
                    continue
                if mention.name not in names:
                    names.append(mention.name)
            if not carried and len(names) > 1:
                names = [name for name in names
                         if movable(name) or not all(role in ('source', 'at', 'to')
                                                     for m, role in things if m.name == name)]
            return names

        if kind == 'Bring':
            names = candidates(carried=True)
            if not names and not unknown and not _refers_back(main) \
                    and any(role in ('source', 'at') for _, role in things) \
                    and not _SOME_THING & set(main.words()):
                # "help me get out of bed": nothing to carry, only furniture the user is at
                return _outside(normalise(' '.join(main.heard)))
            if not names:
                return self._missing_or_unknown(
                    unknown, ('object', 'category'), 'What should I bring? I did not catch '
                    'which object.')
            if len(names) > 1:
                return Refusal(f'I can bring one thing at a time: {_either(names)}?',
                               AMBIGUOUS)
            if listed:  # "bring me my cardigan and my glasses": not the glasses alone
                return self._unknown(listed[0], ('object', 'category'))
            if not movable(names[0]):
                return _immovable(names[0])
            place = sections[-1] if sections else None
            if last_user > last_section:
                place = None  # "go to the kitchen and fetch me an apple": to me, not there
            if place is None:
                to_unknown = [word for word, after_to in unknown if after_to]
                if to_unknown:
                    return self._unknown(to_unknown[0], ('section',))
                furniture = [m.name for m, role in things
                             if role == 'to' and not movable(m.name)]
                place = furniture[-1] if furniture else (location or USER)
            return ContextualQuery('Bring', (names[0], place))
        if kind == 'Navigate':
            if sections:
                return ContextualQuery('Navigate', (sections[-1],))
            targets = [m.name for m, role in things if role != 'source']
            if targets:
                return ContextualQuery('Navigate', (targets[-1],))
            to_unknown = [word for word, after_to in unknown if after_to]
            if to_unknown:  # "drive me to the shops": a place ESNI does not know
                return self._unknown(to_unknown[0], ('section',))
            if user_said or location:
                return ContextualQuery('Navigate', (location or USER,))
            # "go to the moon": a word after "to the" names the place, known word or not.
            if not unknown and place_words:
                return self._unknown(place_words[0], ('section',))
            return self._missing_or_unknown(
                unknown, ('section',), 'Where should I go? Name a room or a piece of '
                'furniture.')
        if kind == 'Find':
            names = candidates(carried=False)
            if not names:
                if sections:
                    return ContextualQuery('Navigate', (sections[-1],))
                return self._missing_or_unknown(
                    unknown, ('object', 'category'), 'What should I look for? I did not '
                    'catch which object.')
            if len(names) > 1:
                return Refusal(f'I can look for one thing at a time: {_either(names)}?',
                               AMBIGUOUS)
            if listed:
                return self._unknown(listed[0], ('object', 'category'))
            return ContextualQuery('Find', (names[0],))
        names = candidates(carried=True)  # Swap
        if len(names) < 2:
            if unknown:
                return self._unknown(unknown[0][0], ('object', 'category'))
            heard = f'I only understood {_the(names[0])}' if names else \
                'I did not catch any object'
            return Refusal(f'A swap needs two objects, and {heard}. Which two should I swap?',
                           SWAP_ONE)
        if len(names) > 2:
            return Refusal(f'I can swap exactly two objects, but I heard '
                           f'{len(names)}: {", ".join(spoken(n) for n in names)}.', AMBIGUOUS)
        for name in names:
            if not movable(name):
                return _immovable(name)
        return ContextualQuery('Swap', tuple(names))

    def _missing_or_unknown(self, unknown: list[tuple[str, bool]], kinds: tuple[str, ...],
                            missing: str) -> Refusal:
        if unknown:
            return self._unknown(unknown[0][0], kinds)
        return Refusal(missing, MISSING)

    def _unknown(self, word: str, kinds: tuple[str, ...]) -> Refusal:
        closest = self.lexicon.closest(word, kinds)
        if kinds == ('section',):
            return Refusal(f"I don't know a place called {word!r}. The closest places I know "
                           f'are {_listing(closest)}.', UNKNOWN_WORD)
        return Refusal(f"I don't know what {word!r} is. The closest things I know are "
                       f'{_listing(closest)}.', UNKNOWN_WORD)


def room_references(heard: list[str], tagged: list[tuple[str, str]], mentions: list[Mention]
                    ) -> tuple[list[tuple[str, str]], list[Mention]]:
    """
    Make one section mention of "the second bedroom", "bedroom two", "the bedroom next to".

    "The bedroom next to the bathroom" names it by a neighbour.

    The robot tells rooms of one kind apart so (``esni_core.room_names``); the mention's
    name becomes the reference of those words (``bedroom_2``, ``bedroom_next_to_bathroom``),
    which the commander resolves on its map. Ordinals and "next to" are read from the
    words as heard, before typo correction (which could make ``second`` a ``send``).

    :returns: the sentence re-tagged (the words of a reference tagged as its section) and
        the mentions with each reference as one.
    """
    tagged, merged = list(tagged), []
    index = 0
    while index < len(mentions):
        mention = mentions[index]
        index += 1
        if mention.kind != 'section':
            merged.append(mention)
            continue
        start, end, rank, neighbour = mention.start, mention.end, 1, ''
        before = heard[start - 1] if start > 0 else ''
        if before in ROOM_ORDINALS:
            start, rank = start - 1, ROOM_ORDINALS[before]
        else:
            after = heard[end:end + 2]
            if after[:1] == ['number']:
                after = after[1:]
            if after and after[0] in ROOM_NUMBERS:
                end += 1 + (heard[end] == 'number')
                rank = ROOM_NUMBERS[after[0]]
        following = mentions[index] if index < len(mentions) else None
        if rank == 1 and following is not None and following.kind == 'section':
            between = tuple(heard[i] for i in range(end, following.start)
                            if tagged[i][1] != tokens.DET)
            if between in _NEXT_TO:
                end, neighbour = following.end, following.name
                index += 1
        if (start, end) == (mention.start, mention.end):
            merged.append(mention)
            continue
        for position in range(start, end):
            tagged[position] = (heard[position], tokens.SECTION)
        merged.append(replace(mention, name=room_names.reference(mention.name, rank, neighbour),
                              start=start, end=end, words=' '.join(heard[start:end])))
    return tagged, merged


def given_references(heard: list[str], tagged: list[tuple[str, str]], mentions: list[Mention],
                     given: list[tuple[tuple[str, ...], str]]
                     ) -> tuple[list[tuple[str, str]], list[Mention]]:
    """
    Make one section mention of each name given a room ("Anna's room", "the music room").

    The words of the name, as heard (before typo correction), win over any mention they
    overlap: "the blue bathroom" is that room, not a bathroom.

    :param given: per name, its words (longest names first) and its reference
        (``room_names.reference(kind, given=...)``).
    :returns: the sentence re-tagged (the name's words as a section) and the mentions.
    """
    tagged, mentions = list(tagged), list(mentions)
    taken = [False] * len(heard)
    for words, ref in given:
        size = len(words)
        for start in range(len(heard) - size + 1):
            if tuple(heard[start:start + size]) != words or any(taken[start:start + size]):
                continue
            end = start + size
            mentions = [m for m in mentions if m.end <= start or m.start >= end]
            mentions.append(Mention('section', ref, start, end, ' '.join(heard[start:end])))
            for position in range(start, end):
                tagged[position] = (heard[position], tokens.SECTION)
                taken[position] = True
    return tagged, sorted(mentions, key=lambda m: m.start)


def _possessives(words: tuple[str, ...]) -> set[tuple[str, ...]]:
    """Return a name's words and those said without the apostrophe: anna 's, anna s, annas."""
    variants = {words}
    for index, word in enumerate(words):
        if word == "'s" and index > 0:
            head, tail = words[:index - 1], words[index + 1:]
            variants |= {head + (words[index - 1], 's') + tail,
                         head + (words[index - 1] + 's',) + tail}
    return variants


def _role(tagged: list[tuple[str, str]], mention: Mention) -> str:
    """
    Return how a mention is attached: source, to, at or plain.

    ``from``/``off``/``out of`` and "<thing> is in" mark a source; ``to``/``into`` a
    destination; other prepositions where something is or should be.
    """
    index = mention.start - 1
    while index >= 0 and tagged[index][1] == tokens.DET:
        index -= 1
    word = tagged[index][0] if index >= 0 else ''
    if word == 'of' and index > 0 and tagged[index - 1][0] == 'out':
        return 'source'
    if word in _SOURCE_WORDS:
        return 'source'
    if word in _TO_WORDS:
        return 'to'
    if index >= 0 and tagged[index][1] == tokens.PREP and word != 'of':
        # "my phone is in the bedroom": where a thing is, not where it should go
        before = index - 2
        while before >= 0 and tagged[before][1] == tokens.DET:
            before -= 1
        if index >= 2 and tagged[index - 1][1] == tokens.BE and before >= 0 \
                and (tagged[before][1] in (tokens.OBJECT, tokens.CATEGORY)
                     or tagged[before][0] in ('it', 'they', 'those', 'these')):
            return 'source'
        if _left_there(tagged, index):
            return 'source'
        return 'at'
    return 'plain'


def _room_of(thing) -> Optional[str]:
    """
    Return the room that a piece of furniture tells, for "I'm on the sofa", or None.

    A key object's section (a bed), else the section of an immovable object that stands
    there with a weight of at least FURNITURE_ROOM (a sofa: the living room); a movable
    thing or one found in several rooms tells none.
    """
    if thing.key_section:
        return thing.key_section
    if thing.movable or not thing.sections:
        return None
    section, weight = max(thing.sections.items(), key=lambda item: item[1])
    return section if weight >= FURNITURE_ROOM else None


def _carries(sentence: _Sentence) -> bool:
    """
    Return whether a sentence takes a thing somewhere, not the robot.

    A thing is named as the object of the verb, then a place it goes to: "move the fridge
    into the lounge" asks to carry the fridge (and is refused), not to go to the lounge.
    """
    roles = [(mention.kind, _role(sentence.tagged, mention))
             for mention in sentence.request_mentions()]
    return any(kind in ('object', 'category') and role == 'plain'
               and any(later == 'to' for _, later in roles[position + 1:])
               for position, (kind, role) in enumerate(roles))


def _left_there(tagged: list[tuple[str, str]], preposition: int) -> bool:
    """Return whether "I left it / my phone" comes before a preposition: where it is."""
    before = preposition - 1
    if before >= 0 and tagged[before][0] in _ANAPHORS:
        before -= 1
    elif before >= 0 and tagged[before][1] in (tokens.OBJECT, tokens.CATEGORY):
        while before >= 0 and tagged[before][1] in (tokens.OBJECT, tokens.CATEGORY, tokens.DET):
            before -= 1
    else:
        return False
    if before < 1 or tagged[before][0] not in _LEFT:
        return False
    subject = before - 1 - (tagged[before - 1][0] in _HAVE)  # "I've left it"
    return subject >= 0 and tagged[subject][0] in ('i', 'we')


def _where_a_thing_is(sentence: _Sentence, knowledge_base: KnowledgeBase) -> bool:
    """
    Return whether a sentence only says where the thing is ("they're in the kitchen").

    An anaphor and a form of *be* open it, and its only names are places it is in, rooms
    or furniture: "I need my meds. They're in the kitchen." and "Bring me my glasses.
    They're on the desk in the study." ask for the thing, to the user.
    """
    words = [(word, tag) for word, tag in sentence.tagged if tag != tokens.PUNCT]
    left = len(words) >= 3 and words[0][0] in ('i', 'we') and any(
        word in _ANAPHORS for word, _ in words[1:4]) and any(
        word in _LEFT for word, _ in words[1:3])  # "I left it in the kitchen"
    if len(words) < 3 or not left and (words[0][0] not in _ANAPHORS
                                       or words[1][1] != tokens.BE):
        return False
    objects = knowledge_base.objects
    mentions = sentence.request_mentions()
    if not mentions:  # "they're next to my crossword": a place ESNI does not know
        return words[2][1] == tokens.PREP and any(tag == tokens.UNKNOWN for _, tag in words)
    return all(
        (mention.kind == 'section'
         or mention.kind == 'object' and not objects[mention.name].movable)
        and _role(sentence.tagged, mention) in ('source', 'at') for mention in mentions) \
        and not any(tag in (tokens.USER, tokens.CANCEL) for _, tag in words)


def _doings(tagged: list[tuple[str, str]], statement_end: int) -> list[tuple[int, int]]:
    """
    Return the spans where a user who says where they are says what they are doing.

    "We're in the lounge watching telly", "I'm reading my book, so I'm in the study": the
    things of an "-ing" phrase right after the place, or after "I'm" in a clause of the
    same sentence, are the user's, not asked for, unless the user is seeking them ("I'm
    in the kitchen looking for my keys").
    """
    starts = [statement_end] + [index + 2 for index in range(len(tagged) - 2)
                                if tagged[index][0] in ('i', 'we')
                                and tagged[index + 1][1] == tokens.BE]
    spans = []
    for start in starts:
        while start < len(tagged) and tagged[start][1] == tokens.PUNCT:
            start += 1  # a found clause end around the "-ing" word is no end of the doing
        word = tagged[start][0] if start < len(tagged) else ''
        stem = tokens.stem(word)
        if not word.endswith('ing') or stem == word or stem in _SEEKING:
            continue  # "bring" and "thing" are no "-ing" form
        end = start + 1
        while end < len(tagged) and tagged[end][1] == tokens.PUNCT:
            end += 1
        while end < len(tagged) and tagged[end][1] != tokens.PUNCT \
                and tagged[end][0] not in ('i', 'we', 'and', 'so', 'but', 'then'):
            end += 1
        spans.append((start, end))
    return spans


def _listed_with_a_thing(tagged: list[tuple[str, str]], index: int) -> bool:
    """Return whether a word after an article is joined by and/or to a thing's name."""
    things = (tokens.OBJECT, tokens.CATEGORY)
    if index == 0 or tagged[index - 1][1] != tokens.DET:
        return False  # "bring me my glasses and hurry": a verb, no thing
    after = index + 1
    if after < len(tagged) and tagged[after][0] in ('and', 'or'):
        after += 1
        while after < len(tagged) and tagged[after][1] == tokens.DET:
            after += 1
        if after < len(tagged) and tagged[after][1] in things:
            return True
    before = index - 1
    while before >= 0 and tagged[before][1] == tokens.DET:
        before -= 1
    return before >= 1 and tagged[before][0] in ('and', 'or') \
        and tagged[before - 1][1] in things


def _finding_me(sentence: _Sentence) -> bool:
    """Return whether a request asks to find the user ("come and find me")."""
    words = sentence.words()
    return any(tokens.stem(word) == 'find' and after == 'me'
               for word, after in zip(words, words[1:])) \
        and not any(tag == tokens.UNKNOWN for _, tag in sentence.tagged)


def _only_a_trip(sentence: _Sentence) -> bool:
    """Return whether a request names only a place to go to and no thing at all."""
    mentions = sentence.request_mentions()
    words = sentence.words()
    said = [(word, tag) for index, (word, tag) in enumerate(sentence.tagged)
            if not sentence.in_statement(index)]
    users = [word for word, tag in said if tag == tokens.USER]
    if any(tag == tokens.UNKNOWN for _, tag in said) \
            or any(word in _SOME_THING or word in _ANAPHORS for word in words):
        return False
    if not mentions:  # "get over here": only "here", no "me" to carry something to
        return bool(users) and all(word == 'here' for word in users)
    return all(m.kind == 'section' for m in mentions) and not users \
        and _role(sentence.tagged, mentions[-1]) == 'to'


def _told_not_to(tagged: list[tuple[str, str]]) -> bool:
    """Return whether a sentence tells the robot not to do something ("don't go ...")."""
    return any(tag == tokens.NEG and index > 0 and tagged[index - 1][0] == 'do'
               and index + 1 < len(tagged) and tagged[index + 1][1] == tokens.KNOWN
               for index, (_, tag) in enumerate(tagged))


def _coming_back(sentence: _Sentence) -> bool:
    """Return whether a sentence only asks the robot to come back (to the user)."""
    return sentence.label == 'Navigate' and 'back' in sentence.words() \
        and not sentence.request_mentions() \
        and not any(tag in (tokens.NO, tokens.CORRECT) for _, tag in sentence.tagged)


def _refers_back(sentence: _Sentence) -> bool:
    """Return whether a sentence has an object pronoun ("bring it here", "get them")."""
    return any(word in _ANAPHORS and tag in (tokens.PRON, tokens.DET, tokens.KNOWN)
               for index, (word, tag) in enumerate(sentence.tagged)
               if not sentence.in_statement(index))


def _only_a_correction(sentence: _Sentence) -> bool:
    """
    Return whether a sentence only corrects the last one ("No, sorry, I meant the orange").

    A correction marker (``no``, ``actually``, ``sorry``, ``I mean``) comes before its
    first mention, and besides it there is at most one other word ("wait") and no
    preposition or verb that would make it a request of its own ("no, go to the studio").
    """
    mentions = sentence.request_mentions()
    if not mentions:
        return False
    first = min(m.start for m in mentions)
    covered = {i for m in mentions for i in range(m.start, m.end)}
    markers = [i for i, (_, tag) in enumerate(sentence.tagged[:first])
               if tag in (tokens.NO, tokens.CORRECT)]
    if not markers:
        return False
    others = [word for index, (word, tag) in enumerate(sentence.tagged)
              if index not in covered and tag not in (
                  tokens.NO, tokens.CORRECT, tokens.DET, tokens.PRON, tokens.PUNCT, tokens.UNKNOWN,
                  tokens.NEG, tokens.CONJ)]
    return len(others) <= 1


def _located(tagged: list[tuple[str, str]], index: int) -> bool:
    """Return whether word ``index`` ends "<it/they/a thing> is next to (the) X"."""
    index -= 1
    while index >= 0 and tagged[index][1] in (tokens.DET, tokens.PREP):
        index -= 1
    return index >= 1 and tagged[index][1] == tokens.BE \
        and (tagged[index - 1][0] in _ANAPHORS
             or tagged[index - 1][1] in (tokens.OBJECT, tokens.CATEGORY))


def _after_to(tagged: list[tuple[str, str]], index: int) -> bool:
    index -= 1
    while index >= 0 and tagged[index][1] == tokens.DET:
        index -= 1
    return index >= 0 and tagged[index][0] in _TO_WORDS


def _no_words(text: str) -> str:
    """Return why a text with no English word in it is refused, saying what was heard."""
    foreign = [char for char in text if char.isprintable() and not char.isascii()
               and not char.isspace()]
    if foreign:
        return (f'I only understand English words, and I heard none in {_quote(text)}. '
                'Try: "bring me a banana".')
    controls = sum(1 for char in text if unicodedata.category(char) == 'Cc'
                   and not char.isspace())
    if controls:
        return (f'I heard only control characters ({controls}), no words. Try: "bring me '
                'a banana".')
    return 'I did not hear any words: the command is empty.'


def _outside(clean: str) -> Refusal:
    return Refusal(f'Sorry, I cannot do that ({_quote(clean)}): I can bring you things, find '
                   'them, swap two of them, or go to a place.', OUTSIDE)


def _immovable(name: str) -> Refusal:
    said = spoken(name)
    subject = f'the {said}' if name != 'furniture' and name != 'appliance' else said
    return Refusal(f"{subject[0].upper()}{subject[1:]} can't be moved: I can only carry "
                   'small things.', IMMOVABLE)


def _the(name: str) -> str:
    return f'the {spoken(name)}'


def _either(names: list[str]) -> str:
    said = [_the(name) for name in names]
    return ', '.join(said[:-1]) + ' or ' + said[-1]


def _listing(names: list[str]) -> str:
    if not names:
        return 'none'
    return ', '.join(names[:-1]) + ' and ' + names[-1] if len(names) > 1 else names[0]


def _quote(text: str, limit: int = 60) -> str:
    return repr(text if len(text) <= limit else text[:limit - 3] + '...')


@functools.lru_cache(maxsize=8)
def _parser_for(knowledge_base: Optional[KnowledgeBase]) -> Parser:
    return Parser(knowledge_base)


def parse(text: str, kb: Optional[KnowledgeBase] = None,
          rooms: Optional[Rooms] = None) -> ParseResult:
    """
    Parse one command with the shipped corpus; never raises.

    The parser for ``kb`` (the shipped knowledge base when None) is built once and cached.

    :param rooms: the rooms of the current section map, for the names given them.
    """
    try:
        parser = _parser_for(kb)
    except ValueError as error:  # an invalid corpus or knowledge base file
        return ParseResult(str(text), Refusal(f'The parser cannot start: {error}', INTERNAL))
    return parser.parse(text, rooms)
