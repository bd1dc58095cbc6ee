"""
The pure parts of ``bench/real_homes_bench.py``: commands from a true home, judged by a truth.

No node is started here: the bench itself is the end-to-end run.
"""

from esni_bringup.e2e_commands import (BRING, Command, FIND, generate_commands, judge,
                                       named_room, NAVIGATE, resolve_homes, room_kinds, Tally)
from esni_core.codes import TaskState
from esni_core.home_io import load_home
from esni_core.homes import data_set, home_set
from esni_core.knowledge import load_knowledge_base
from esni_core.room_names import kind
from esni_language.parser import parse
import numpy as np
import pytest

KB = load_knowledge_base()
KINDS = KB.section_names
HOMES = home_set('real') + home_set('builtin')


@pytest.fixture(scope='module', params=HOMES)
def home(request):
    return load_home(request.param, KB)


def test_commands_name_only_what_the_true_home_has_and_parse_as_meant(home):
    commands = generate_commands(home, KB, 12, seed=0)
    assert len(commands) == 12
    assert {command.query for command in commands} == {BRING, NAVIGATE, FIND}
    movable = {obj.name for obj in home.objects if KB.object(obj.name).movable}
    for command in commands:
        assert parse(command.text, KB).expect == command.expected, command.text
        assert command.room in room_kinds(home) + [''], command
        assert command.obj in movable | {''}, command


def test_a_bring_is_never_right_before_the_robot_moves(home):
    commands = generate_commands(home, KB, 12, seed=3)
    brought = [command.obj for command in commands if command.query == BRING]
    assert len(brought) == len(set(brought)), 'an object brought twice'
    for command in commands:
        if command.query == BRING:
            rooms = {kind(home.section_at(obj.cell)) for obj in home.objects
                     if obj.name == command.obj}
            assert command.room not in rooms, command


def test_commands_are_seeded_per_home():
    paper, flat = load_home('paper', KB), load_home('flat', KB)
    assert generate_commands(paper, KB, 8, 1) == generate_commands(paper, KB, 8, 1)
    assert generate_commands(paper, KB, 8, 1) != generate_commands(paper, KB, 8, 2)
    assert generate_commands(flat, KB, 8, 1) != generate_commands(paper, KB, 8, 1)


# --- the rule on a fake truth: columns 0-1 kitchen, 2 no room, 3-4 bedroom_2 ---------------

def truth(robot, objects, held=0):
    labels = np.array([[0, 0, -1, 1, 1]] * 3, dtype=np.int16)
    return {'robot': robot, 'held': held, 'labels': labels,
            'section_names': ['kitchen', 'bedroom_2'],
            'objects': {object_id: (name, cell, True)
                        for object_id, (name, cell) in objects.items()}}


CUP_IN_KITCHEN = {7: ('cup', (0, 1)), 8: ('book', (1, 1))}
BRING_CUP = Command('bring the cup to the bedroom', BRING, 'cup', 'bedroom')
FIND_CUP = Command('where is my cup', FIND, 'cup')


def verdict(command, after, state=TaskState.SUCCEEDED, reply='', before=None):
    return judge(command, before or truth((4, 0), CUP_IN_KITCHEN), after, state, reply, KINDS)


def test_navigate_is_right_in_a_room_of_that_kind_only():
    command = Command('go to the bedroom', NAVIGATE, room='bedroom')
    assert verdict(command, truth((4, 2), {})).right
    outside = verdict(command, truth((2, 1), {}))
    assert not outside.right
    assert outside.truth == 'the robot is at (2, 1), in no room (the nearest is the ' \
        'kitchen, 1 cell away)'
    assert not verdict(command, truth((0, 0), {})).right


def test_bring_is_right_when_the_object_was_moved_into_the_room_and_let_go():
    moved = {7: ('cup', (3, 1)), 8: ('book', (1, 1))}
    assert verdict(BRING_CUP, truth((3, 0), moved)).right
    held = verdict(BRING_CUP, truth((3, 1), moved, held=7))
    assert not held.right and 'cup 7 held' in held.truth
    assert not verdict(BRING_CUP, truth((0, 0), CUP_IN_KITCHEN)).right
    already = truth((0, 0), moved)  # the cup lay there before: nothing was brought
    assert not verdict(BRING_CUP, truth((3, 0), moved), before=already).right


def test_find_is_right_next_to_the_object_or_with_its_true_room_in_a_success_reply():
    said = 'I found the cup in the kitchen: I am next to it.'
    assert verdict(FIND_CUP, truth((0, 2), CUP_IN_KITCHEN), reply=said).right
    far = truth((4, 2), CUP_IN_KITCHEN)
    assert verdict(FIND_CUP, far, reply=said).right
    assert not verdict(FIND_CUP, far, TaskState.FAILED, said).right
    wrong_room = 'I found the cup in the second bedroom: I am next to it.'
    assert not verdict(FIND_CUP, far, reply=wrong_room).right
    near = verdict(FIND_CUP, truth((1, 2), {7: ('cup', (1, 1))}), reply=wrong_room)
    assert near.right and near.note == 'next to the cup, but the reply names the bedroom'


def test_the_first_room_a_reply_names_is_the_place():
    assert named_room('I found the book in the bedroom next to the bathroom.', KINDS) == \
        'bedroom'
    assert named_room('I found the cup in the Living Room: I am next to it.', KINDS) == \
        'living_room'
    assert named_room('I found the cup at (3, 4): I am next to it.', KINDS) == ''


def test_the_tally_puts_each_command_in_one_column():
    tally = Tally()
    tally.add(TaskState.SUCCEEDED, 'I am in the kitchen.', True)
    tally.add(TaskState.SUCCEEDED, 'I am in the kitchen.', False)
    tally.add(TaskState.REFUSED, "I don't know a studio here.", False)
    tally.add(TaskState.FAILED, '', False)
    tally.add(None, '', False)
    assert (tally.commands, tally.right, tally.succeeded, tally.false_successes,
            tally.honest_failures, tally.other) == (5, 1, 2, 1, 1, 2)
    total = Tally()
    total += tally
    total += tally
    assert total.commands == 10 and total.other == 4


def test_homes_come_from_sets_and_names_each_once():
    homes = resolve_homes(['real_dev', 'real/he_65e9511c', 'paper'])
    assert homes == list(home_set('real_dev')) + ['paper']
    homes = ('real/he_2deaa98e', 'real/he_65e9511c', 'flat', 'x.yaml')
    assert [data_set(home) for home in homes] == ['real_heldout', 'real_dev', 'development',
                                                  None]
