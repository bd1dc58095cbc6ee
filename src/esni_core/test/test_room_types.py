"""The joint room naming: priors, counts, corridors, confidence (esni_core.room_types)."""

import math

from esni_core.knowledge import load_knowledge_base, parse_knowledge_base, RoomPrior
from esni_core.room_types import (corridor_shaped, count_costs, name_rooms, NO_SECTION,
                                  object_evidence, Room, room_costs)
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
import yaml

KB = load_knowledge_base()
SECTIONS = KB.section_names


def names(naming) -> list[str]:
    return [SECTIONS[s] if s != NO_SECTION else '-' for s in naming.sections]


def by_objects_alone(room: Room) -> str:
    """Return what the room would be called by its objects alone, one room at a time."""
    return SECTIONS[int(np.argmax(object_evidence(room.objects, KB)[:-1]))]


STUDY = Room(9.0, ('desk', 'office_chair', 'book'))
KITCHEN = Room(10.0, ('gas_cooker', 'fridge', 'cup'))
BEDROOM = Room(12.0, ('bed', 'wardrobe'))
BATHROOM = Room(4.0, ('toilet', 'bathtub'))


def test_a_sparse_living_room_is_named_by_the_whole_home_not_by_its_own_objects():
    # The case: an armchair, a book and a stray computer, in the large room most
    # others open onto. On its own it would be a studio; the home already has a studio.
    lounge = Room(24.0, ('armchair', 'book', 'computer'), hub=True)
    assert by_objects_alone(lounge) == 'studio'
    naming = name_rooms([lounge, STUDY, KITCHEN, BEDROOM, BATHROOM], KB)
    assert names(naming) == ['living_room', 'studio', 'kitchen', 'bedroom', 'bathroom']


def test_a_home_has_one_kitchen_but_may_have_several_bedrooms_and_bathrooms():
    second_kitchenish = Room(20.0, ('cup', 'apple', 'sofa'))
    naming = name_rooms([KITCHEN, second_kitchenish, BEDROOM, BEDROOM, BATHROOM, BATHROOM],
                        KB)
    assert names(naming) == ['kitchen', 'living_room', 'bedroom', 'bedroom', 'bathroom',
                             'bathroom']


def test_a_corridor_or_an_empty_hall_gets_no_section():
    corridor = Room(6.0, (), hub=True, narrow=True)
    storage = Room(1.5, ())
    naming = name_rooms([KITCHEN, corridor, BEDROOM, storage, BATHROOM], KB)
    assert names(naming) == ['kitchen', '-', 'bedroom', '-', 'bathroom']


def test_a_plan_without_objects_is_typed_by_size_and_place():
    # A large room most others open onto, two medium rooms and a small one: a living room,
    # a bedroom and a kitchen (a home has one), a bathroom; not three studios.
    rooms = [Room(26.0, hub=True), Room(12.5), Room(10.0), Room(4.0)]
    naming = name_rooms(rooms, KB, objects_seen=False)
    assert names(naming) == ['living_room', 'bedroom', 'kitchen', 'bathroom']


def test_confidence_is_lower_where_the_evidence_is_thin():
    lounge = Room(24.0, ('book',), hub=True)
    naming = name_rooms([lounge, STUDY, KITCHEN, BEDROOM, BATHROOM], KB)
    assert all(0.5 <= c <= 1.0 for c in naming.confidence)
    assert naming.confidence[0] < naming.confidence[2]   # one book against a gas cooker
    assert naming.confidence[2] > 0.95


def test_no_rooms_no_names():
    naming = name_rooms([], KB)
    assert naming.sections == [] and naming.confidence == []


def test_corridor_shape():
    assert corridor_shaped(4.0, 0.5, KB)              # narrower than narrow_m
    assert corridor_shaped(30.0, 1.2, KB)             # 2.4 m wide and 12.5 m long
    assert not corridor_shaped(16.0, 2.0, KB)         # a 4 m square


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=6), st.integers(1, 8))
def test_count_costs_never_decrease(weights, rooms):
    total = sum(weights)
    count = tuple(w / total for w in weights) if total > 0 else (1.0,)
    costs = count_costs(RoomPrior(10.0, 0.5, count), rooms)
    assert len(costs) == rooms
    assert all(b >= a for a, b in zip(costs, costs[1:]))


def test_count_costs_are_the_log_ratios():
    costs = count_costs(RoomPrior(10.0, 0.5, (0.1, 0.85, 0.05)), 3)
    assert costs[0] == pytest.approx(-math.log(8.5))
    assert costs[1] == pytest.approx(-math.log(0.05 / 0.85))
    assert costs[2] > costs[1]


def shipped_data() -> dict:
    with open(KB.source) as stream:
        return yaml.safe_load(stream)


@pytest.mark.parametrize('change, message', [
    (lambda rooms: rooms['sections'].update(garage={'area_m2': 20, 'area_spread': 0.5}),
     "rooms: unknown section 'garage'"),
    (lambda rooms: rooms['sections']['kitchen'].update(count=[0.5, 0.2]),
     'rooms.sections.kitchen.count: the probabilities sum to 0.7, not 1'),
    (lambda rooms: rooms['sections']['kitchen'].update(area_m2='big'),
     "rooms.sections.kitchen.area_m2: expected a number, got 'big'"),
    (lambda rooms: rooms['sections']['kitchen'].update(colour='red'),
     'rooms.sections.kitchen: unknown key colour (known: area_m2, area_spread, count, hub, '
     'narrow)'),
    (lambda rooms: rooms.update(movable=1.5), 'rooms.movable: 1.5 must be in (0, 1]'),
    (lambda rooms: rooms.pop('no_section'), 'rooms: expected a mapping with `sections`'),
])
def test_a_bad_rooms_block_is_refused_naming_the_entry(change, message):
    data = shipped_data()
    change(data['rooms'])
    with pytest.raises(ValueError, match='knowledge base test: ' + message.replace('(', r'\(')
                       .replace(')', r'\)')):
        parse_knowledge_base(data, 'test')


def test_without_a_rooms_block_every_kind_is_equally_likely_at_any_size():
    data = shipped_data()
    del data['rooms']
    plain = parse_knowledge_base(data, 'test')
    assert plain.room_priors.sections == {}
    costs = room_costs([Room(500.0), Room(0.5)], plain, objects_seen=False)
    assert np.allclose(costs, costs[0, 0])
