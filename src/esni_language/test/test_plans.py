"""Task plans for each query, the message constants they mirror, and the conversions."""

from esni_core.knowledge import load_knowledge_base
from esni_interfaces.msg import BasicTask as BasicTaskMsg
from esni_interfaces.srv import ParseCommand
from esni_language import plans
from esni_language.conversions import (fill_parse_response, from_task_plan_msg,
                                       result_to_plan, to_task_plan_msg)
from esni_language.parser import ContextualQuery, Parser
from esni_language.plans import BasicTask, make_plan, plan_steps, TaskPlan
import pytest

KB = load_knowledge_base()


def texts(kind, *args):
    return [step.text for step in plan_steps(ContextualQuery(kind, args), KB)]


def test_bring_is_the_papers_sequence():
    assert texts('Bring', 'banana', 'bedroom') == [
        'find(banana)', 'navigate(banana)', 'pickup(banana)', 'navigate(bedroom)',
        'drop(banana)']
    steps = plan_steps(ContextualQuery('Bring', ('banana', 'bedroom')), KB)
    assert [step.action for step in steps] == [plans.FIND, plans.NAVIGATE, plans.PICKUP,
                                               plans.NAVIGATE, plans.DROP]
    assert steps[3].target_type == plans.TARGET_SECTION
    assert all(step.target_type == plans.TARGET_OBJECT for step in steps[:3] + steps[4:])


def test_navigate_and_find_are_one_step():
    assert texts('Navigate', 'bedroom') == ['navigate(bedroom)']
    assert texts('Find', 'computer') == ['navigate(computer)']
    assert plan_steps(ContextualQuery('Find', ('computer',)), KB)[0].target_type == \
        plans.TARGET_OBJECT


def test_swap_returns_to_the_first_objects_origin():
    assert texts('Swap', 'cloth', 'toothbrush') == [
        'find(cloth)', 'navigate(cloth)', 'pickup(cloth)', 'find(toothbrush)',
        'navigate(toothbrush)', 'drop(cloth)', 'pickup(toothbrush)', 'navigate(cloth origin)',
        'drop(toothbrush)']
    origin = plan_steps(ContextualQuery('Swap', ('cloth', 'toothbrush')), KB)[7]
    assert (origin.action, origin.target_type, origin.target) == \
        (plans.NAVIGATE, plans.TARGET_ORIGIN, 'cloth')


@pytest.mark.parametrize('place, target_type, text', [
    ('user', plans.TARGET_USER, 'navigate(user)'),
    ('living_room', plans.TARGET_SECTION, 'navigate(living room)'),
    ('bedroom_2', plans.TARGET_SECTION, 'navigate(second bedroom)'),  # a room reference
    ('bedroom_next_to_bathroom', plans.TARGET_SECTION,
     'navigate(bedroom next to the bathroom)'),
    ('sofa', plans.TARGET_OBJECT, 'navigate(sofa)'),
])
def test_places_are_sections_the_user_or_objects(place, target_type, text):
    step = plan_steps(ContextualQuery('Navigate', (place,)))[0]  # shipped knowledge base
    assert (step.target_type, step.text) == (target_type, text)
    assert plan_steps(ContextualQuery('Bring', ('cup', place)), KB)[3].target_type == \
        target_type


def test_categories_are_objects_resolved_at_execution():
    step = plan_steps(ContextualQuery('Bring', ('fruit', 'balcony')), KB)[0]
    assert (step.target_type, step.target, step.text) == \
        (plans.TARGET_OBJECT, 'fruit', 'find(fruit)')


@pytest.mark.parametrize('query, words', [
    (ContextualQuery('Fly', ('moon',)), 'unknown query'),
    (ContextualQuery('Swap', ('apple',)), 'Swap takes 2'),
    (ContextualQuery('Find', ()), 'Find takes 1'),
])
def test_bad_queries_raise(query, words):
    with pytest.raises(ValueError, match=words):
        plan_steps(query, KB)


def test_constants_mirror_the_basic_task_message():
    for name in ('FIND', 'NAVIGATE', 'PICKUP', 'DROP', 'TARGET_OBJECT', 'TARGET_SECTION',
                 'TARGET_USER', 'TARGET_ORIGIN'):
        assert getattr(plans, name) == getattr(BasicTaskMsg, name), name


def test_plan_round_trips_through_the_message():
    plan = make_plan('swap my cloth and toothbrush',
                     ContextualQuery('Swap', ('cloth', 'toothbrush')), KB)
    msg = to_task_plan_msg(plan)
    assert msg.query == 'Swap' and list(msg.args) == ['cloth', 'toothbrush']
    assert msg.steps[7].target_type == BasicTaskMsg.TARGET_ORIGIN
    assert from_task_plan_msg(msg) == plan
    assert plan.to_dict()['steps'][7] == {'action': 'navigate', 'target_type': 'origin',
                                          'target': 'cloth', 'text': 'navigate(cloth origin)'}


@pytest.fixture(scope='module')
def parser():
    return Parser(KB)


@pytest.mark.parametrize('text, success, query, args, steps', [
    ('I want an banana. I am at bedroom', True, 'Bring', ['banana', 'bedroom'], 5),
    ('I am in the kitchen', True, 'Statement', ['kitchen'], 0),
    ('never mind', True, 'Cancel', [], 0),
    ('tell me a joke', False, '', [], 0),
])
def test_parse_command_response(parser, text, success, query, args, steps):
    response = fill_parse_response(ParseCommand.Response(), parser.parse(text), KB)
    assert response.success is success
    assert (response.plan.query, list(response.plan.args), len(response.plan.steps)) == \
        (query, args, steps)
    assert response.plan.command == text
    assert response.message
    if not success:
        assert 'cannot' in response.message


def test_result_to_plan_for_a_refusal_is_empty(parser):
    assert result_to_plan(parser.parse('')) == TaskPlan('', '', (), ())


def test_basic_task_is_plain_data():
    step = BasicTask(plans.DROP, plans.TARGET_OBJECT, 'cup', 'drop(cup)')
    assert step.action_name == 'drop' and step.to_dict()['target_type'] == 'object'
