"""The parser: the paper's examples, the held-out corpus, every refusal, and robustness."""

import json
import pathlib

from esni_core.knowledge import load_knowledge_base, parse_knowledge_base
from esni_core.room_names import person_names, resolve, Rooms
from esni_language import parser as language
from esni_language.corpus import load_corpus
from esni_language.normalise import as_transcript, ordinal_words
from esni_language.parser import (Cancel, ContextualQuery, parse, Parser, ParseResult,
                                  Refusal, Statement)
from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st
import numpy as np
import pytest

_ = -1  # no section
HELDOUT_FLOOR = 0.95  # share of held-out commands parsed exactly (query and arguments)
# The committed result of bench/language_bench.py --write, which ./esni report renders into
# README.md (126/126 held-out commands parsed exactly).
BENCH_RESULTS = pathlib.Path(__file__).resolve().parents[3] / 'bench' / 'results' / \
    'language.json'


@pytest.fixture(scope='module')
def parser():
    return Parser(load_knowledge_base(), load_corpus())


PAPER = [
    ('I want an banana. I am at bedroom', 'Bring[banana, bedroom]'),
    ('Can you come to my bedroom to serve me?', 'Navigate[bedroom]'),
    ("Hey, where is my computer? I can't find it.", 'Find[computer]'),
    ('Hey, I want to take a shower. Can you swap my cloth and toothbrush?',
     'Swap[cloth, toothbrush]'),
    ('There are guests in the balcony, can you carry some fruits to serve our guests?',
     'Bring[fruit, balcony]'),
]


# Typed texts whose transcript (as_transcript: no punctuation, lower case) may parse
# differently, because the punctuation is the only cue. Keep this list short.
# None is needed at present: every typed text below parses the same as its transcript.
PUNCTUATION_ONLY: set[str] = set()


def _forms(text: str) -> list[str]:
    """Return a typed text and, unless written down above, its transcript."""
    return [text] if text in PUNCTUATION_ONLY else [text, as_transcript(text)]


@pytest.mark.parametrize('text, expected', PAPER)
def test_the_papers_examples(parser, text, expected):
    for form in _forms(text):
        result = parser.parse(form)
        assert isinstance(result.query, ContextualQuery), (form, result)
        assert str(result.query) == expected, form


def test_the_paper_task_1_remembers_where_the_user_is(parser):
    assert parser.parse(PAPER[0][0]).user_location == 'bedroom'


def test_the_heldout_corpus(parser):
    heldout = parser.corpus.heldout
    wrong = [(example.text, example.expect, parser.parse(example.text).expect)
             for example in heldout]
    wrong = [item for item in wrong if item[1] != item[2]]
    heard = [(as_transcript(example.text), example.expect,
              parser.parse(as_transcript(example.text)).expect) for example in heldout
             if example.text not in PUNCTUATION_ONLY]
    assert not [item for item in heard if item[1] != item[2]], 'transcripts differ'
    accuracy = 1 - len(wrong) / len(heldout)
    assert accuracy >= HELDOUT_FLOOR, f'{accuracy:.1%} exact; wrong: {wrong}'
    claimed = json.loads(BENCH_RESULTS.read_text())['parser']['heldout']
    assert (len(heldout) - len(wrong), len(heldout)) == (claimed['exact'], claimed['total']), \
        f'differs from the committed bench result: rerun bench/language_bench.py --write, ' \
        f'then ./esni report; wrong: {wrong}'


@pytest.mark.parametrize('text, code, words', [
    ('', language.EMPTY, ['empty']),
    (' \t\n ', language.EMPTY, ['empty']),
    ('?! ... ,', language.EMPTY, ['empty']),
    ('asdf qwerty zxcv', language.NOT_UNDERSTOOD, ["'asdf qwerty zxcv'"]),
    ('tell me a joke', language.OUTSIDE, ["'tell me a joke'", 'bring', 'find', 'swap']),
    ('play cards', language.OUTSIDE, ["'play cards'"]),
    ('what is the weather like', language.OUTSIDE, ['cannot']),
    ('bring me the xylophone', language.UNKNOWN_WORD,
     ["'xylophone'", 'closest things I know are', 'phone']),
    ('go to the garage', language.UNKNOWN_WORD, ["'garage'", 'closest places I know are']),
    ('where is my umbrella', language.UNKNOWN_WORD, ["'umbrella'"]),
    ('bring the book to the attic', language.UNKNOWN_WORD, ["'attic'", 'place']),
    ('bring me the bed', language.IMMOVABLE, ["The bed can't be moved"]),
    ('take the sofa to the balcony', language.IMMOVABLE, ["The sofa can't be moved"]),
    ('swap the apple and the fridge', language.IMMOVABLE, ["The fridge can't be moved"]),
    ('bring me some furniture', language.IMMOVABLE, ["Furniture can't be moved"]),
    ('swap the apple', language.SWAP_ONE, ['two objects', 'the apple']),
    ('please swap them', language.SWAP_ONE, ['two objects', 'did not catch']),
    ('bring it to the kitchen', language.MISSING, ['What should I bring']),
    ('go there', language.MISSING, ['Where should I go']),
    ('bring me the apple and the banana', language.AMBIGUOUS,
     ['one thing at a time', 'the apple or the banana']),
    ('swap the book, the cup and the phone', language.AMBIGUOUS, ['exactly two', 'book']),
    ('bring me a banana ' * 200, language.TOO_LONG, ['too long', '3600 characters']),
])
def test_refusals_say_why(parser, text, code, words):
    result = parser.parse(text)
    assert isinstance(result.outcome, Refusal), result
    assert result.refusal.code == code, result
    assert not result.ok
    for word in words:
        assert word in result.refusal.reason, result.refusal.reason
    heard = as_transcript(text)
    if text not in PUNCTUATION_ONLY and len(text) <= language.MAX_CHARACTERS:
        assert parser.parse(heard).refusal.code == code, heard


@pytest.mark.parametrize('text, expected', [
    # politeness, filler, case, spaces, hyphens
    ('hey robot, could you possibly bring me my laptop', 'Bring[computer, user]'),
    ('BRING   ME   THE   CUP', 'Bring[cup, user]'),
    ('go to the living-room', 'Navigate[living_room]'),
    # synonyms from the knowledge base
    ('bring my pills to the lounge', 'Bring[medicine, living_room]'),
    ('go to the washroom', 'Navigate[bathroom]'),
    ('take the book to the terrace', 'Bring[book, balcony]'),
    # plurals and typos
    ('bring the apples here', 'Bring[apple, user]'),
    ('brng me a banan in the bedrom', 'Bring[banana, bedroom]'),
    # categories
    ('bring me some fruit', 'Bring[fruit, user]'),
    ('find something to read', 'Find[reading]'),
    # several sentences: a stated place fills the destination
    ('I am in the study. Could you bring me my computer?', 'Bring[computer, studio]'),
    ("I'm in the bathroom, come here", 'Navigate[bathroom]'),
    # negation and correction
    ('not the kitchen, go to the bedroom', 'Navigate[bedroom]'),
    ("don't bring the apple, bring the banana", 'Bring[banana, user]'),
    ('bring the banana, not the apple', 'Bring[banana, user]'),
    ('go to the kitchen, no, the bedroom', 'Navigate[bedroom]'),
    ('bring me the cup, actually the book', 'Bring[book, user]'),
    ("I can't find my glasses", 'Find[glasses]'),     # inability is not negation
    # source places
    ('bring the book from the studio to the bedroom', 'Bring[book, bedroom]'),
    ('fetch the phone from the bedroom', 'Bring[phone, user]'),
    ('get the remote off the sofa', 'Bring[remote, user]'),
    # me/here without a place: the user
    ('bring me a banana', 'Bring[banana, user]'),
    ('come here', 'Navigate[user]'),
    # a piece of furniture as a place
    ('go to the fridge', 'Navigate[fridge]'),
    ('where is the bathroom', 'Navigate[bathroom]'),
])
def test_what_people_really_say(parser, text, expected):
    for form in _forms(text):
        assert parser.parse(form).expect == expected, form


@pytest.mark.parametrize('heard, expected', [
    # the two transcripts
    ('hey i want to take a shower can you swap my cloth and toothbrush',
     'Swap[cloth, toothbrush]'),
    ("don't bring the apple bring the banana to the studio", 'Bring[banana, studio]'),
    # fillers, restarts, politeness, chaining
    ('um bring me uh the apple', 'Bring[apple, user]'),
    ('er could you like get me my glasses', 'Bring[glasses, user]'),
    ('bring me the the apple', 'Bring[apple, user]'),
    ('go to the kit go to the kitchen', 'Navigate[kitchen]'),
    ('can you bring can you bring me the book', 'Bring[book, user]'),
    ('could you possibly bring me my laptop', 'Bring[computer, user]'),
    ('go to the kitchen and then bring me a cup', 'Bring[cup, user]'),
    ('i would like an orange', 'Bring[orange, user]'),
    ('no not the bathroom the kitchen', 'Navigate[kitchen]'),
    ('i am in the study could you bring me my computer', 'Bring[computer, studio]'),
])
def test_transcripts_as_they_come(parser, heard, expected):
    assert parser.parse(heard).expect == expected


@pytest.mark.parametrize('text, place', [
    ('I am in the bedroom', 'bedroom'),
    ('I am at bedroom', 'bedroom'),
    ("we're on the terrace", 'balcony'),
    ("I'm lying in bed", 'bedroom'),
])
def test_statements_give_the_users_location(parser, text, place):
    result = parser.parse(text)
    assert result.outcome == Statement(place) and result.is_statement and result.ok
    assert result.user_location == place


@pytest.mark.parametrize('text, expected', [
    ('go to the second bedroom', 'Navigate[bedroom_2]'),
    ('please come to the third bathroom', 'Navigate[bathroom_3]'),
    ('go to the largest bedroom', 'Navigate[bedroom]'),
    ('go to the bedroom next to the bathroom', 'Navigate[bedroom_next_to_bathroom]'),
    ('take the cup to the bedroom beside a bathroom', 'Bring[cup, bedroom_next_to_bathroom]'),
    ('bring the apple to the second bedroom', 'Bring[apple, bedroom_2]'),
    ('move next to the bed', 'Navigate[bed]'),  # no room on either side: as before
    # numbers typed as digits, said as words, or after the room as on a plan
    ('go to the 2nd bedroom', 'Navigate[bedroom_2]'),
    ('take the cup to the 3rd bathroom', 'Bring[cup, bathroom_3]'),
    ('go to bedroom 2', 'Navigate[bedroom_2]'),
    ('go to bedroom number two', 'Navigate[bedroom_2]'),
    ('bring my glasses to bathroom two', 'Bring[glasses, bathroom_2]'),
    ('go to the first bedroom', 'Navigate[bedroom]'),
])
def test_rooms_said_as_the_robot_says_them(parser, text, expected):
    assert parser.parse(text).expect == expected
    assert parser.parse(as_transcript(text)).expect == expected


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(rank=st.integers(min_value=2, max_value=20), said=st.sampled_from(['{n}th', '{w}']))
def test_a_rank_in_digits_or_in_words_is_one_room(parser, rank, said):
    text = 'take the book to the ' + said.format(n=rank, w=ordinal_words(rank)) + ' bedroom'
    assert parser.parse(text).expect == f'Bring[book, bedroom_{rank}]'
    assert parser.parse(as_transcript(text)).expect == f'Bring[book, bedroom_{rank}]'


def test_the_robots_names_lead_back_to_its_rooms(parser):
    # Two bedrooms apart by their neighbours, two bathrooms alike: every name the robot
    # says, said back in a command, is the room it names.
    labels = np.array([[0, 0, 1, 1, _, 3, 3, 2, 2, _, 4, 4, 5, 5]], dtype=np.int16)
    rooms = Rooms.from_labels(labels, ['bedroom', 'bathroom', 'bedroom_2', 'kitchen',
                                       'bathroom_2', 'studio'])
    names = person_names(rooms)
    assert names['bedroom_2'] == 'the bedroom next to the kitchen'
    assert names['bathroom_2'] == 'the bathroom next to the studio'
    for section, said in names.items():
        query = parser.parse(f'please go to {said}').query
        assert resolve(query.args[0], rooms) == [section], (said, query)


def test_a_room_by_rank_in_a_statement(parser):
    result = parser.parse('I am in the second bedroom')
    assert result.outcome == Statement('bedroom_2')
    assert result.message() == 'OK, you are in the second bedroom.'


def test_a_stated_location_comes_with_queries_and_refusals(parser):
    assert parser.parse('I am in the kitchen, bring me the phone').user_location == 'kitchen'
    refused = parser.parse('I am in the kitchen. Bring me the xylophone')
    assert refused.refusal and refused.user_location == 'kitchen'
    assert parser.parse('bring me the phone').user_location is None


def test_an_unknown_stated_place_is_refused(parser):
    result = parser.parse('I am in the garage')
    assert result.refusal.code == language.UNKNOWN_WORD and 'garage' in result.refusal.reason


@pytest.mark.parametrize('text', ['stop', 'Cancel!', 'never mind', 'forget it', 'stop that'])
def test_cancel(parser, text):
    result = parser.parse(text)
    assert result.outcome == Cancel() and result.is_cancel and result.ok


def test_a_new_command_after_stop_is_the_command(parser):
    assert parser.parse('stop, bring me the apple instead').expect == 'Bring[apple, user]'


def test_module_level_parse_caches_one_parser_per_knowledge_base():
    assert str(parse('go to the kitchen').query) == 'Navigate[kitchen]'
    kb = parse_knowledge_base({
        'sections': {'kitchen': {'letter': 'K'},
                     'cellar': {'letter': 'C', 'synonyms': ['basement']}},
        'objects': {'wine': {'sections': {'cellar': 1.0}, 'movable': True}}})
    assert str(parse('bring the wine to the basement', kb).query) == 'Bring[wine, cellar]'
    assert parse('bring me a banana', kb).refusal.code == language.UNKNOWN_WORD
    assert language._parser_for(kb) is language._parser_for(kb)


def test_result_notation_and_messages(parser):
    result = parser.parse('bring me a banana')
    assert result.expect == 'Bring[banana, user]'
    assert result.message() == 'Understood: Bring[banana, user].'
    assert parser.parse('I am in the living room').message() == \
        'OK, you are in the living room.'
    assert parser.parse('tell me a joke').expect == 'Refusal[outside]'


def _is_valid(result: ParseResult) -> bool:
    if not isinstance(result, ParseResult):
        return False
    outcome = result.outcome
    if isinstance(outcome, Refusal):
        return outcome.code in language.REFUSAL_CODES and outcome.code != language.INTERNAL \
            and bool(outcome.reason)
    if isinstance(outcome, ContextualQuery):
        return outcome.kind in ('Bring', 'Navigate', 'Find', 'Swap') and all(outcome.args)
    return isinstance(outcome, (Statement, Cancel))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(max_size=300))
def test_never_raises_on_arbitrary_text(parser, text):
    assert _is_valid(parser.parse(text))


_WORDS = sorted(load_knowledge_base().vocabulary()) + [
    'bring', 'go', 'to', 'the', 'not', "don't", 'no', ',', '.', '?', 'i', 'am', 'in', 'me',
    'here', 'swap', 'and', 'from', 'where', 'is', 'find', 'actually', 'stop', 'never', 'mind',
    'bananna', 'xylophone', 'instead', 'of', 'come', 'we', "'re", 'at']


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(_WORDS), max_size=25).map(' '.join))
def test_never_raises_on_word_salad(parser, text):
    assert _is_valid(parser.parse(text))


@pytest.mark.parametrize('text', [
    'bring me a banana ' * 600,                      # 10 kB
    'x' * 10240,
    '\x00\x01\x02 bring \x1b[31m me \x7f the banana',
    '\u00bfme traes un pl\u00e1tano? \u4f60\u597d \U0001f34c',
    '.' * 1000,
    'a' * 1999,
])
def test_hard_inputs(parser, text):
    assert _is_valid(parser.parse(text))


def test_control_characters_do_not_hide_the_command(parser):
    assert parser.parse('\x00bring\tme\x07 the\r\nbanana\x1b').expect == 'Bring[banana, user]'
