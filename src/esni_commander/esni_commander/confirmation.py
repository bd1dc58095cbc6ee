"""
Ask instead of guessing: when the commander asks back, what it says, how it reads the answer.

Pure Python, no rclpy (issue 16, point 3). :class:`esni_commander.task_queue.Commander`
holds the question and its timeout; this module decides.

**When to ask** (:meth:`ConfirmationPolicy.reason`). Only a query (``Bring``, ``Navigate``,
``Find``, ``Swap``) moves the robot, so only a query is confirmed, and only when

- the hearing is unsure: the speech node's confidence in what the words mean
  (``esni_interfaces/Utterance.confidence``, 0 to 1) is below ``min_speech_confidence``;
  typed text is heard with confidence 1; or
- the parse is unsure: the intent classifier's probability of the query's kind
  (``ParseResult.confidence``) is below ``min_parse_confidence``.

Statements, cancels and refusals move nothing and are never confirmed.

**The question** says the request back in plain words, rooms and things named as people
name them (``room_names.said``: the second bedroom; ``spoken``: toy car), never a query
notation: ``Did you say: bring the apple to the bedroom? Please say yes or no.`` for what
was heard, ``Do you mean: …`` for typed text. The shorter ``Please say yes or no: bring
the apple to the bedroom?`` asks again after an answer that was neither.

**The answer** (:func:`classify_answer`) is read as a transcript: lower case, punctuation
and apostrophes ignored (``that's`` = ``thats``), fillers (``um``, ``uh``, ``er``) dropped.

- *yes*: the answer is made only of yes phrases (``yes``, ``yeah``, ``yep``, ``sure``,
  ``ok``, ``correct``, ``that's right``, ``go ahead``, ``please do``, ``no problem``…) and
  politeness (``please``, ``thank you``);
- *no*: only no phrases (``no``, ``nope``, ``no thanks``, ``wrong``, ``that's not it``,
  ``don't``, ``I didn't say that``…), or a no phrase first and no request after it;
- *cancel*: only cancel phrases (``stop``, ``never mind``, ``forget it``), or an answer the
  parser reads as a cancel (``no, please don't``): like no;
- *correction*: anything else the parser reads as a query (``no, bring me the banana``;
  also ``yes, bring me the apple``): it replaces the question and goes through the same
  policy, so it may be asked in turn;
- *statement*: the parser reads a statement (``I am in the kitchen``): handled as one, the
  question stays;
- *unclear*: anything else, a mix of yes and no included (``yes no``): asked again.

Yes phrases and no phrases are matched whole, longest first, so that ``no problem`` is a
yes and ``of course not`` a no, and a yes is never read out of a longer sentence: nothing
moves on a guess.
"""

from dataclasses import dataclass
import math
from typing import Callable, Optional

from esni_commander.replies import the
from esni_core import room_names
from esni_core.knowledge import KnowledgeBase
# The answer kinds and pure_answer are this module's as well (the queue and tests use them).
from esni_language.answers import (answer_words, CANCEL, kind_of, leading_kind, NO,  # noqa: F401
                                   phrase_kinds, pure_answer, YES)
from esni_language.hearing import CONFIRM_BELOW
from esni_language.parser import ContextualQuery, ParseResult, spoken
from esni_language.plans import place_type, TARGET_SECTION, TARGET_USER

# The default threshold of the parse's confidence, measured with bench/confirmation_bench.py
# on typed text (the corpus's held-out split and the parser's development sentences): it
# catches every wrong parse measured (the last one scores 0.85) for under three questions
# per 100 commands; a wrong action costs the people we serve more than a question
# (esni_commander/README.md has the table).
DEFAULT_MIN_PARSE_CONFIDENCE = 0.9
# Measured on the development speech set (esni_language.hearing, bench/speech_bench.py).
DEFAULT_MIN_SPEECH_CONFIDENCE = CONFIRM_BELOW
DEFAULT_TIMEOUT = 30.0  # [s]

# Why a query is asked about (ConfirmationPolicy.reason).
HEARING = 'hearing'
PARSE = 'parse'

# Answer kinds (Answer.kind): esni_language.answers's YES, NO and CANCEL, and
CORRECTION = 'correction'
STATEMENT = 'statement'
UNCLEAR = 'unclear'

NO_ANSWER = 'I did not hear an answer to my question, so I did nothing.'
DECLINED = 'OK, I will not do that.'
REPLACED = 'OK, I will not do that: I will take what you said next instead.'
CONFIRMED = 'OK.'
NOTHING_ASKED = 'I have not asked you anything, so there is nothing to say yes or no to. ' \
    'Please tell me what you would like me to do.'


@dataclass(frozen=True)
class ConfirmationPolicy:
    """
    When the commander asks back before it acts.

    :param enabled: ask at all; False acts on every query as understood.
    :param min_speech_confidence: least hearing confidence to act without asking [1].
    :param min_parse_confidence: least parse confidence to act without asking [1].
    :param timeout: how long a question waits for its answer [s].
    :raises ValueError: for a confidence outside 0..1 or a timeout that is not positive.
    """

    enabled: bool = True
    min_speech_confidence: float = DEFAULT_MIN_SPEECH_CONFIDENCE
    min_parse_confidence: float = DEFAULT_MIN_PARSE_CONFIDENCE
    timeout: float = DEFAULT_TIMEOUT

    def __post_init__(self):
        for name in ('min_speech_confidence', 'min_parse_confidence'):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f'{name} {value!r} must be between 0 and 1')
        if not self.timeout > 0.0 or math.isinf(self.timeout):
            raise ValueError(f'timeout {self.timeout!r} must be a positive number of seconds')

    def reason(self, result: ParseResult, hearing_confidence: float = 1.0) -> Optional[str]:
        """
        Return why ``result`` must be confirmed first (HEARING or PARSE), or None.

        :param hearing_confidence: how sure the hearing is, 0 to 1 (1 for typed text; NaN
            counts as 0).
        """
        if not self.enabled or result.query is None:
            return None
        if not hearing_confidence >= self.min_speech_confidence:  # NaN included
            return HEARING
        if not result.confidence >= self.min_parse_confidence:
            return PARSE
        return None

    def asks(self, result: ParseResult, hearing_confidence: float = 1.0) -> bool:
        """Return whether ``result`` must be confirmed before anything moves."""
        return self.reason(result, hearing_confidence) is not None

    def trusts_yes(self, hearing_confidence: float) -> bool:
        """Return whether a yes heard with this confidence is taken (else asked again)."""
        return not self.enabled or hearing_confidence >= self.min_speech_confidence


# --- the question -------------------------------------------------------------------------

def _thing(name: str, knowledge_base: KnowledgeBase) -> str:
    return f'some {spoken(name)}' if name in knowledge_base.categories else the(name)


def _place(place: str, knowledge_base: KnowledgeBase) -> str:
    kind = place_type(place, knowledge_base)
    if kind == TARGET_USER:
        return 'me'
    if kind == TARGET_SECTION:
        return room_names.said(place)
    return the(place)


def request(query: ContextualQuery, knowledge_base: KnowledgeBase) -> str:
    """
    Return the request in the user's words: ``bring me the apple``, ``go to the bedroom``.

    Rooms as a person says them without a map (``the second bedroom``), things as said
    (``the toy car``, ``some fruit`` for a category), the user as ``me``.
    """
    args = query.args
    if query.kind == 'Bring' and len(args) == 2:
        thing, place = _thing(args[0], knowledge_base), _place(args[1], knowledge_base)
        return f'bring me {thing}' if place == 'me' else f'bring {thing} to {place}'
    if query.kind == 'Navigate' and len(args) == 1:
        place = _place(args[0], knowledge_base)
        return 'come to me' if place == 'me' else f'go to {place}'
    if query.kind == 'Find' and len(args) == 1:
        return f'find {_thing(args[0], knowledge_base)}'
    if query.kind == 'Swap' and len(args) == 2:
        return f'swap {the(args[0])} and {the(args[1])}'
    return f'{query.kind.lower()} {" and ".join(spoken(arg) for arg in args)}'.strip()


def question(said: str, heard: bool = True) -> str:
    """
    Return the question about a request (``said``: :func:`request`).

    :param heard: the command was spoken (``Did you say: …``), else typed (``Do you mean``).
    """
    opening = 'Did you say' if heard else 'Do you mean'
    return f'{opening}: {said}? Please say yes or no.'


def ask_again(said: str) -> str:
    """Return the shorter question after an answer that was neither yes nor no."""
    return f'Please say yes or no: {said}?'


# --- the answer ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Answer:
    """
    What an answer to a question means.

    :param kind: YES, NO, CANCEL, CORRECTION, STATEMENT or UNCLEAR.
    :param result: the parse the commander goes on with: the correction's query, the
        statement; None for the others.
    """

    kind: str
    result: Optional[ParseResult] = None


def classify_answer(text: str, parse: Callable[[str], ParseResult]) -> Answer:
    """
    Return what ``text`` says to a pending question (module docstring); never raises.

    :param parse: text -> ParseResult (``Parser.parse``), for corrections and statements.
    """
    words = answer_words(text)
    kinds = phrase_kinds(words)
    if kinds is not None:  # nothing but answer phrases (or nothing at all)
        kind = kind_of(kinds)
        return Answer(kind if kind is not None else UNCLEAR)
    result = parse('' if text is None else str(text))
    if result.query is not None:
        return Answer(CORRECTION, result)
    if result.is_cancel:
        return Answer(CANCEL)
    if result.is_statement:
        return Answer(STATEMENT, result)
    if leading_kind(words) in (NO, CANCEL):
        return Answer(NO)  # "no, you misheard me completely": no, and nothing else asked
    return Answer(UNCLEAR)
