"""Room names for people: sole rooms, rooms told apart by a neighbour or by their rank."""

from esni_core import room_names
from esni_core.knowledge import load_knowledge_base
from esni_core.room_names import person_names, reference, resolve, Rooms
import numpy as np
import pytest

_ = -1


def rooms(rows, names, confidence=None):
    return Rooms.from_labels(np.array(rows, dtype=np.int16), names, confidence)


def test_a_sole_room_is_the_room():
    two = rooms([[0, 0, 1, 1, 1]], ['kitchen', 'living_room'])
    assert person_names(two) == {'kitchen': 'the kitchen', 'living_room': 'the living room'}
    assert two.sizes == {'kitchen': 2, 'living_room': 3}
    assert two.neighbours == {'kitchen': {'living_room'}, 'living_room': {'kitchen'}}


def test_two_bedrooms_told_apart_by_a_neighbour():
    home = rooms([[0, 0, 1, 1, _, 3, 3, 2]], ['bedroom', 'bathroom', 'bedroom_2', 'kitchen'])
    names = person_names(home)
    assert names['bedroom'] == 'the bedroom next to the bathroom'
    assert names['bedroom_2'] == 'the bedroom next to the kitchen'
    assert names['bathroom'] == 'the bathroom' and names['kitchen'] == 'the kitchen'
    # What the parser makes of those words leads back to the same rooms.
    assert resolve(reference('bedroom', neighbour='bathroom'), home) == ['bedroom']
    assert resolve(reference('bedroom', neighbour='kitchen'), home) == ['bedroom_2']


def test_two_bedrooms_that_look_alike_are_said_by_rank():
    home = rooms([[0, 0, 0, 1, 1, 2, 2]], ['bedroom', 'living_room', 'bedroom_2'])
    names = person_names(home)
    assert names['bedroom'] == 'the largest bedroom'
    assert names['bedroom_2'] == 'the second bedroom'
    assert resolve(reference('bedroom', 2), home) == ['bedroom_2']
    assert resolve(reference('bedroom', 1), home) == ['bedroom']  # "the largest bedroom"
    assert resolve('bedroom', home) == ['bedroom']                 # "the bedroom": the first
    assert resolve(reference('bedroom', 3), home) == []
    assert resolve(reference('bedroom', neighbour='living_room'), home) == \
        ['bedroom', 'bedroom_2']


def test_three_bathrooms_by_neighbour_where_one_tells_else_by_rank():
    home = rooms([[3, 3, 0, 0, _, 1, 1, 2, 2],
                  [_, _, _, _, _, 4, 4, _, _]],
                 ['bathroom', 'bedroom', 'bathroom_2', 'kitchen', 'bathroom_3'])
    names = person_names(home)
    assert names['bathroom'] == 'the bathroom next to the kitchen'
    assert names['bathroom_2'] == 'the second bathroom'
    assert names['bathroom_3'] == 'the third bathroom'
    assert names['bedroom'] == 'the bedroom'
    assert all('_' not in said for said in names.values())


def test_a_neighbour_of_a_kind_seen_twice_is_a_one_of_them():
    home = rooms([[0, 1, _, 2, 3, _, 4]],
                 ['bedroom', 'bathroom', 'bedroom_2', 'kitchen', 'bathroom_2'])
    assert person_names(home)['bedroom'] == 'the bedroom next to a bathroom'


def test_the_rank_follows_the_numbering_even_with_a_gap():
    home = rooms([[0, 0, _, 1]], ['bedroom', 'bedroom_3'])
    assert person_names(home)['bedroom_3'] == 'the second bedroom'
    assert resolve('bedroom_2', home) == ['bedroom_3']


@pytest.mark.parametrize('ref, words', [
    ('living_room', 'the living room'), ('bedroom_2', 'the second bedroom'),
    ('bedroom_next_to_bathroom', 'the bedroom next to the bathroom'),
    ('bedroom_12', 'the 12th bedroom'), ('bedroom_22', 'the 22nd bedroom')])
def test_said_without_a_map(ref, words):
    assert room_names.said(ref) == words


def test_reference_kind():
    assert room_names.reference_kind('living_room_next_to_kitchen') == 'living_room'
    assert room_names.reference_kind('bedroom_2') == 'bedroom'


def test_confidence_is_kept_per_id_and_must_be_parallel():
    home = rooms([[0, 1]], ['kitchen', 'studio'], [0.9, 0.25])
    assert home.confidence == {'kitchen': pytest.approx(0.9), 'studio': pytest.approx(0.25)}
    assert rooms([[0, 1]], ['kitchen', 'studio']).confidence == {}
    with pytest.raises(ValueError, match='1 confidences for 2 section names'):
        rooms([[0, 1]], ['kitchen', 'studio'], [0.5])


def test_describe_by_size_and_largest_neighbour():
    home = rooms([[0, 0, 1, 1, 1, 1, 2, 3, 3]], ['kitchen', 'bedroom', 'studio', 'balcony'])
    assert room_names.describe('bedroom', home) == 'the largest room next to the kitchen'
    assert room_names.describe('kitchen', home) == 'the large room next to the bedroom'
    assert room_names.describe('studio', home) == 'the small room next to the bedroom'
    assert room_names.describe('kitchen', rooms([[0]], ['kitchen'])) == 'the room'


def test_likeliest_room_weighs_objects_by_the_kind_and_the_doubt():
    kb = load_knowledge_base()
    home = rooms([[0, 0, 1, 1, 2]], ['kitchen', 'bedroom', 'studio'], [0.4, 0.4, 1.0])
    contents = {'kitchen': ['fridge'], 'bedroom': ['bed', 'sofa'], 'studio': ['sofa']}
    guess = room_names.likeliest_room('living_room', home, contents, kb)
    assert guess.name == 'bedroom' and guess.telling == 'sofa'  # the studio is sure
    assert room_names.likeliest_room('living_room', home, {}, kb) is None


def test_rooms_of_a_kind_are_numbered_largest_first_ties_to_the_first_room():
    sections = ['kitchen', 'bedroom', 'bathroom']
    names, name_of = room_names.number_rooms([1, 2, 1, -1, 1, 0], [12, 4, 15, 30, 12, 9],
                                             sections)
    assert names == ['kitchen', 'bedroom', 'bedroom_2', 'bedroom_3', 'bathroom']
    assert name_of == [2, 4, 1, -1, 3, 0]


def test_a_given_name_is_what_people_hear_and_a_reference_finds_it_again():
    labels = np.array([[0, 0, 1, 1, 1, 2, 2]], dtype=np.int16)
    names = ['kitchen', 'bedroom', 'bedroom_2']
    home = Rooms.from_labels(labels, names, given_names=['', '', "Anna's room"])
    assert home.given == {'bedroom_2': "Anna's room"}
    said = person_names(home)
    assert said['bedroom_2'] == "Anna's room"
    assert said['bedroom'] == 'the bedroom next to the kitchen'
    ref = reference('bedroom', given="Anna's room")
    assert ref == "bedroom=Anna's room"
    assert room_names.reference_kind(ref) == 'bedroom'
    assert room_names.phrase(ref) == room_names.said(ref) == "Anna's room"
    assert resolve(ref, home) == ['bedroom_2']
    assert resolve("bedroom=ANNA'S  room", home) == ['bedroom_2']  # case and spaces aside
    # the name follows the room, whatever its id and kind have become
    moved = Rooms.from_labels(labels, ['kitchen', 'studio', 'bedroom'],
                              given_names=['', "Anna's room", ''])
    assert resolve(ref, moved) == ['studio']
    assert resolve(ref, rooms([[0]], ['kitchen'])) == []
    assert Rooms.from_labels(labels, names, given_names=['', '', '']).given == {}
    with pytest.raises(ValueError, match='1 given names for 3 section names'):
        Rooms.from_labels(labels, names, given_names=['x'])


@pytest.mark.parametrize('text, words', [
    ('', 'the name is empty'), ('   ', 'the name is empty'),
    ('x' * 41, '41 characters long'), ('12', 'cannot be said'), ('a=b', 'cannot be said'),
    ('tab\there', None),
])
def test_a_given_name_is_tidied_or_refused_saying_what_is_accepted(text, words):
    if words is None:
        assert room_names.given_name(text) == 'tab here'
        return
    with pytest.raises(ValueError, match=words):
        room_names.given_name(text)
    assert room_names.given_name('  Grandpa\u2019s   room ') == "Grandpa's room"
