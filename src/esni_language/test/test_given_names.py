"""Names the person gave rooms ("Anna's room"), learnt from the section map, not a list."""

import sys

from esni_core.room_names import Rooms
from esni_interfaces.msg import BasicTask, SectionMap
from esni_interfaces.srv import ParseCommand
from esni_language.parser import parse
from esni_language.plans import make_plan
from esni_ros.conversions import labels_to_section_map, map_info
from esni_ros.qos import LATCHED
from esni_ros.testing import call_service, ClientNode, NodeProcess
import numpy as np
import pytest

LABELS = np.array([[0, 0, 1, 1, 2, 2, 3]], dtype=np.int16)
NAMES = ['kitchen', 'living_room', 'bedroom', 'bedroom_2']


def rooms(*given: str) -> Rooms:
    return Rooms.from_labels(LABELS, NAMES, given_names=list(given) or None)


@pytest.mark.parametrize('name, kind', [
    ("Anna's room", 'bedroom_2'), ("Grandpa's room", 'bedroom_2'),
    ('the music room', 'living_room'),
    ('Studio Ghibli', 'living_room'), ('the blue bathroom', 'kitchen'),
])
@pytest.mark.parametrize('text, expect', [
    ('go to {}', 'Navigate[{}]'),
    ('can you come to {} to serve me?', 'Navigate[{}]'),
    ('bring the cup to {}', 'Bring[cup, {}]'),
    ('bring me a banana, I am in {}', 'Bring[banana, {}]'),
    ('I want an apple. I am at {}', 'Bring[apple, {}]'),
])
def test_any_given_name_is_one_room_in_any_command(name, kind, text, expect):
    given = {'bedroom_2': ['', '', '', name], 'living_room': ['', name, '', '']}.get(
        kind, [name, '', '', ''])
    ref = f'{kind.split("_2")[0]}={name}'
    result = parse(text.format(name), rooms=rooms(*given))
    assert result.expect == expect.format(ref), result
    if 'I am' in text:
        assert result.user_location == ref


def test_the_plan_says_the_given_name_and_goes_to_a_section():
    result = parse("bring me a banana, I am in Anna's room",
                   rooms=rooms('', '', '', "Anna's room"))
    plan = make_plan(result.text, result.query)
    assert [step.text for step in plan.steps] == [
        'find(banana)', 'navigate(banana)', 'pickup(banana)', "navigate(Anna's room)",
        'drop(banana)']
    assert plan.steps[3].target_type == BasicTask.TARGET_SECTION
    assert parse("I am in Anna's room", rooms=rooms('', '', '', "Anna's room")).message() == \
        "OK, you are in Anna's room."


@pytest.mark.parametrize('text', ['go to annas room', 'go to anna s room', "go to ANNA'S ROOM"])
def test_a_given_name_said_without_its_apostrophe_or_case(text):
    assert parse(text, rooms=rooms('', '', '', "Anna's room")).expect == \
        "Navigate[bedroom=Anna's room]"


def test_without_the_map_a_given_name_is_an_unknown_place_and_kinds_still_work():
    assert parse("go to Anna's room").expect == 'Refusal[unknown_word]'
    assert parse("go to Anna's room", rooms=rooms()).expect == 'Refusal[unknown_word]'
    assert parse('go to the second bedroom', rooms=rooms('', '', '', "Anna's room")).expect == \
        'Navigate[bedroom_2]'


def test_the_parser_node_learns_given_names_from_esni_sections():
    with NodeProcess([sys.executable, '-m', 'esni_language.parser_node']) as process, \
            ClientNode('given_names_test') as user:
        sections = user.node.create_publisher(SectionMap, 'esni/sections', LATCHED)
        client = user.node.create_client(ParseCommand, 'esni/parse_command')
        assert client.wait_for_service(timeout_sec=30.0), process.output()

        def call(text):
            return call_service(client, ParseCommand.Request(text=text), 30.0, user.spin)
        assert not call("go to Grandpa's room").success
        sections.publish(labels_to_section_map(LABELS, NAMES, map_info(LABELS.shape, 0.25),
                                               'joint', given_names=['', '', "Grandpa's room",
                                                                     '']))
        deadline = 100
        while not call("go to Grandpa's room").success and deadline:
            deadline -= 1  # until the latched map reached the node: an answer each time
        response = call("go to Grandpa's room")
        assert response.success, (response.message, process.output())
        assert list(response.plan.args) == ["bedroom=Grandpa's room"]
        assert response.plan.steps[0].text == "navigate(Grandpa's room)"
