"""The commander's sentences, from plain values (the executor tests check them in context)."""

from esni_commander import replies
from esni_core.agent_view import KnownObject
from esni_core.knowledge import load_knowledge_base
from esni_language import parser
from esni_language.parser import ContextualQuery
from esni_language.plans import make_plan
import pytest


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


def test_names_are_said_as_the_parser_says_them():
    assert replies.spoken is parser.spoken
    assert replies.the('living_room') == 'the living room'
    assert replies.you_in('the second bedroom') == 'you in the second bedroom'  # rooms: said
    assert replies.where_was('cloth') == 'where the cloth was'


@pytest.mark.parametrize('name, said', [('apple', 'an apple'), ('computer', 'a computer'),
                                        ('fruit', 'any fruit')])
def test_indefinite(kb, name, said):
    assert replies.indefinite(name, kb) == said


@pytest.mark.parametrize('section, cell, said', [
    ('the living room', (3, 4), 'in the living room'), (None, (3, 4), 'at (3, 4)'),
    (None, None, 'where I am')])
def test_place(section, cell, said):
    assert replies.place(section, cell) == said


@pytest.mark.parametrize('message, said', [('blocked.', 'blocked'), ('  ', 'no reason given')])
def test_clause(message, said):
    assert replies.clause(message) == said


def test_not_found(kb):
    assert replies.not_found('apple', kb) == 'I could not find an apple: I have not seen one.'
    assert replies.not_found('fruit', kb, stopped_after=40) == (
        'I could not find any fruit: I have not seen one, and I stopped exploring after 40 '
        'steps.')
    assert replies.not_found('apple', kb, explore_error='no explorer').endswith(
        ', and I could not explore: no explorer.')


def test_failed_says_what_became_of_the_held_object():
    step = replies.could_not('go to the kitchen', 'navigate(kitchen)', 'blocked')
    assert step == 'I could not go to the kitchen (navigate(kitchen)): blocked.'
    assert replies.failed(step) == step
    assert replies.failed(step, 'toy_car', 'in the hall') == \
        f'{step} I put the toy car down in the hall.'
    assert replies.failed(step, 'toy_car', drop_refused=True) == \
        f'{step} I am still holding the toy car.'
    assert replies.failed(step, 'toy_car', reason='no free cell') == \
        f'{step} I could not put the toy car down (no free cell): I am still holding it.'


def test_canceled():
    assert replies.canceled('in the kitchen') == 'I stopped in the kitchen.'
    assert replies.canceled('', 'apple', 'at (1, 2)') == \
        'I stopped and put the apple down at (1, 2).'
    assert replies.canceled('', 'apple', reason='refused') == \
        'I stopped, but I could not put the apple down (refused): I am still holding it.'


def test_succeeded_by_query(kb):
    bring = make_plan('bring', ContextualQuery('Bring', ('fruit', 'user')), kb)
    apple = KnownObject('apple', (1, 2), True, 7)
    assert replies.succeeded(bring, {'fruit': apple}, 'the bedroom', str, str) == \
        'I brought the apple to you in the bedroom.'
    find = make_plan('find', ContextualQuery('Find', ('apple',)), kb)
    assert replies.succeeded(find, {'apple': apple}, '', lambda cell: f'at {cell}', str) == \
        'I found the apple at (1, 2): I am next to it.'
    go = make_plan('go', ContextualQuery('Navigate', ('bedroom_2',)), kb)
    rooms = {'bedroom_2': 'the bedroom next to the bathroom'}
    assert replies.succeeded(go, {}, '', str, rooms.get) == \
        'I am in the bedroom next to the bathroom.'
    assert replies.with_notes(['I put down the cup.'], 'Done.') == 'I put down the cup. Done.'


def test_a_room_in_doubt_is_a_question_never_an_id():
    assert replies.unknown_room('living room', ('the large room next to the kitchen', 'a sofa',
                                                'the second bedroom'), ['the kitchen']) == (
        "I don't know a living room here. The large room next to the kitchen has a sofa; is "
        'that it? If so, say "the second bedroom".')
    assert replies.unknown_room('attic', None, ['the kitchen', 'the largest bedroom',
                                                'the second bedroom']) == (
        "I don't know an attic here, and nothing I have seen looks like one. I know the "
        'kitchen, the largest bedroom and the second bedroom.')
    assert replies.unsure_room('the living room', 'the large room next to the kitchen',
                               0.3) == (
        'I am not sure which room is the living room; I think it is the large room next to '
        'the kitchen, but I am only 30 % sure, so I will not go there on a guess.')
    assert replies.which_room('bedroom next to the bathroom', ['the largest bedroom',
                                                               'the second bedroom']) == (
        'Which bedroom next to the bathroom do you mean: the largest bedroom or the second '
        'bedroom?')
