"""The confirmation dialogue alone: when to ask, the question, and how answers are read."""

import math

from esni_commander import confirmation
from esni_commander.confirmation import (Answer, ask_again, CANCEL, classify_answer,
                                         ConfirmationPolicy, CORRECTION, HEARING, NO, PARSE,
                                         pure_answer, question, request, STATEMENT, UNCLEAR,
                                         YES)
from esni_core.knowledge import load_knowledge_base
from esni_language.normalise import as_transcript
from esni_language.parser import ContextualQuery, parse, ParseResult, Refusal, Statement
from hypothesis import given, HealthCheck, settings, strategies as st
import pytest


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


def query(kind, *args, confidence=1.0):
    return ParseResult('text', ContextualQuery(kind, args), confidence=confidence)


# --- the policy ---------------------------------------------------------------------------

def test_typed_and_sure_is_not_asked():
    policy = ConfirmationPolicy(min_speech_confidence=0.5, min_parse_confidence=0.85)
    assert policy.reason(query('Bring', 'apple', 'bedroom')) is None
    assert policy.reason(query('Bring', 'apple', 'bedroom'), 0.5) is None  # at the threshold
    assert policy.reason(query('Find', 'keys', confidence=0.85)) is None


def test_an_unsure_hearing_or_parse_is_asked():
    policy = ConfirmationPolicy(min_speech_confidence=0.5, min_parse_confidence=0.85)
    assert policy.reason(query('Bring', 'apple', 'bedroom'), 0.49) == HEARING
    assert policy.reason(query('Find', 'keys', confidence=0.84)) == PARSE
    assert policy.reason(query('Find', 'keys', confidence=0.2), 0.1) == HEARING
    assert policy.asks(query('Find', 'keys'), math.nan)  # a hearing that cannot say: unsure


def test_only_queries_are_asked():
    policy = ConfirmationPolicy(min_speech_confidence=1.0, min_parse_confidence=1.0)
    for outcome in (Statement('kitchen'), Refusal('no'), parse('stop').outcome):
        assert not policy.asks(ParseResult('text', outcome, confidence=0.0), 0.0)


def test_disabled_asks_nothing_and_trusts_every_yes():
    policy = ConfirmationPolicy(enabled=False)
    assert not policy.asks(query('Bring', 'apple', 'bedroom', confidence=0.0), 0.0)
    assert policy.trusts_yes(0.0)
    assert not ConfirmationPolicy(min_speech_confidence=0.5).trusts_yes(0.4)


@pytest.mark.parametrize('fields', [{'min_speech_confidence': 1.5},
                                    {'min_parse_confidence': -0.1}, {'timeout': 0.0},
                                    {'timeout': math.inf}, {'min_parse_confidence': math.nan}])
def test_a_policy_out_of_range_is_refused(fields):
    with pytest.raises(ValueError, match=next(iter(fields))):
        ConfirmationPolicy(**fields)


def test_the_default_does_not_ask_the_papers_commands():
    policy = ConfirmationPolicy()
    for text in ('I want a banana. I am at bedroom', 'Can you come to my bedroom to serve me?',
                 "Hey, where is my computer? I can't find it.",
                 'Hey, I want to take a shower. Can you swap my cloth and toothbrush?',
                 'There are guests in the balcony, can you carry some fruits to serve our '
                 'guests?'):
        result = parse(text)
        assert result.query is not None and not policy.asks(result), (text, result.confidence)


# --- the question -------------------------------------------------------------------------

@pytest.mark.parametrize('kind, args, said', [
    ('Bring', ('apple', 'bedroom'), 'bring the apple to the bedroom'),
    ('Bring', ('glasses', 'user'), 'bring me the glasses'),
    ('Bring', ('fruit', 'balcony'), 'bring some fruit to the balcony'),
    ('Bring', ('toy_car', 'bedroom_2'), 'bring the toy car to the second bedroom'),
    ('Bring', ('book', 'bedroom_next_to_bathroom'),
     'bring the book to the bedroom next to the bathroom'),
    ('Bring', ('cup', 'living_room'), 'bring the cup to the living room'),
    ('Navigate', ('user',), 'come to me'),
    ('Navigate', ('kitchen',), 'go to the kitchen'),
    ('Navigate', ('sofa',), 'go to the sofa'),
    ('Find', ('computer',), 'find the computer'),
    ('Find', ('fruit',), 'find some fruit'),
    ('Swap', ('cloth', 'toothbrush'), 'swap the cloth and the toothbrush'),
])
def test_the_request_is_said_as_people_say_it(kb, kind, args, said):
    assert request(ContextualQuery(kind, args), kb) == said


def test_the_question_and_the_shorter_one():
    said = 'bring the apple to the bedroom'
    assert question(said) == 'Did you say: bring the apple to the bedroom? Please say yes or no.'
    assert question(said, heard=False) == ('Do you mean: bring the apple to the bedroom? '
                                           'Please say yes or no.')
    assert ask_again(said) == 'Please say yes or no: bring the apple to the bedroom?'


def test_a_query_notation_never_reaches_the_question(kb):
    for text in ('bring the banana to the living room', 'swap my cloth and toothbrush',
                 'come here', 'where are my keys'):
        said = request(parse(text).query, kb)
        assert '[' not in said and '_' not in said and 'user' not in said, said


# --- the answers --------------------------------------------------------------------------

YESES = ['yes', 'Yes.', 'yeah', 'yep', 'yup', 'Yes please!', "That's right.", 'thats right',
         'correct', 'go ahead', 'sure', 'ok', 'okay', 'OK, go ahead.', 'yes, that is right',
         'yeah yeah', 'of course', 'right', 'exactly', 'please do', 'no problem',
         'yes thank you', 'Yes, thanks.', 'absolutely', 'you got it']
NOS = ['no', 'No.', 'nope', 'nah', 'no thanks', 'No, thank you.', 'wrong', "that's not it",
       'thats not it', "don't", 'do not', "No, that's wrong.", 'of course not', 'incorrect',
       "I didn't say that", 'not that one', 'no no', 'no you misheard me completely',
       "that's not what I said", 'not at all', 'not right', "no, please don't", 'no stop']
CANCELS = ['stop', 'never mind', 'Never mind.', 'cancel', 'forget it', 'leave it',
           'forget about it', "I've changed my mind"]
UNCLEARS = ['', '   ', 'what', 'hmm', 'please', 'yes no', 'no yes', 'maybe', 'I think so',
            'yes stop', 'qwzx plork', 'huh?', 'sing me a song', 'yes but', 'could be']
FILLERS = ['um {}', 'uh {}', 'er, {}', 'well {}', 'um uh {}', '{} um']


@pytest.mark.parametrize('text', YESES)
def test_yes(text):
    assert classify_answer(text, parse) == Answer(YES)
    assert classify_answer(as_transcript(text), parse) == Answer(YES)


@pytest.mark.parametrize('text', NOS)
def test_no(text):
    assert classify_answer(text, parse) == Answer(NO)
    assert classify_answer(as_transcript(text), parse) == Answer(NO)


@pytest.mark.parametrize('text', CANCELS)
def test_cancel_is_like_no(text):
    assert classify_answer(text, parse).kind == CANCEL
    assert classify_answer(as_transcript(text), parse).kind == CANCEL


@pytest.mark.parametrize('text', UNCLEARS)
def test_neither(text):
    assert classify_answer(text, parse) == Answer(UNCLEAR)


@pytest.mark.parametrize('template', FILLERS)
@pytest.mark.parametrize('word, kind', [('yes', YES), ('no', NO), ('yes please', YES),
                                        ("that's right", YES), ('nope', NO)])
def test_fillers_are_dropped(template, word, kind):
    assert classify_answer(template.format(word), parse).kind == kind


@pytest.mark.parametrize('text, expect', [
    ('no, bring me the banana', 'Bring[banana, user]'),
    ('no bring me the banana', 'Bring[banana, user]'),
    ('yes, bring me the apple', 'Bring[apple, user]'),
    ('go to the kitchen', 'Navigate[kitchen]'),
    ('um where is my computer', 'Find[computer]'),
    ('no take the book to the studio', 'Bring[book, studio]'),
])
def test_a_correction_is_its_own_query(text, expect):
    answer = classify_answer(text, parse)
    assert answer.kind == CORRECTION and answer.result.expect == expect


def test_a_statement_is_handled_as_one():
    answer = classify_answer('I am in the kitchen', parse)
    assert answer.kind == STATEMENT and answer.result.expect == 'Statement[kitchen]'


@pytest.mark.parametrize('text, kind', [('yes', YES), ('no', NO), ('stop', CANCEL),
                                        ('um yes please', YES), ('bring me a banana', None),
                                        ('yes no', None), ('please', None), ('', None)])
def test_pure_answers(text, kind):
    assert pure_answer(text) == kind


def test_longest_phrases_win():
    assert pure_answer('no problem') == YES
    assert pure_answer('of course not') == NO
    assert pure_answer('dont do it') == NO and pure_answer('do it') == YES


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(
    st.text(max_size=80),
    st.lists(st.sampled_from(['yes', 'no', 'um', 'please', 'not', 'right', 'bring', 'the',
                              'apple', 'stop', "don't", 'ok', 'wrong', 'maybe', 'correct',
                              'that', 'is', 'it', 'go', 'ahead', ',', '.', '?', 'kitchen',
                              'never', 'mind', 'sure', 'of', 'course', 'i', 'am', 'in']),
             max_size=8).map(' '.join)))
def test_no_answer_crashes_it_and_only_a_yes_is_a_yes(text):
    answer = classify_answer(text, parse)
    assert answer.kind in (YES, NO, CANCEL, CORRECTION, STATEMENT, UNCLEAR)
    words = confirmation.answer_words(text)
    if answer.kind == YES:
        # Nothing but yes phrases and politeness, and no no phrase among them.
        kinds = confirmation.phrase_kinds(words)
        assert kinds and set(kinds) == {YES}, (text, kinds)
    if answer.kind in (CORRECTION, STATEMENT):
        assert answer.result is not None and answer.result.ok
    else:
        assert answer.result is None
