"""esni_navigator.doors: which closed door keeps a goal out of reach, said as people say it."""

from esni_navigator.doors import closed_openings, ClosedDoor, door_sentence, explain_unreachable
from helpers import ascii_grid
import numpy as np
import pytest

# Kitchen (K) and hall (H) share the doorway at (5, 4), the hall and the bedroom (B) the one
# at (6, 2) (rows top first, so row 0 of the plan is y = 6; '.' is a doorway without a label).
HOME = [
    '##########',
    '#KKKK#HHH#',
    '#KKKK.HHH#',
    '#KKKK#HHH#',
    '######.###',
    '#BBBBBBBB#',
    '##########',
]
NAMES = ['kitchen', 'hall', 'bedroom']
KITCHEN_DOOR, BEDROOM_DOOR = (5, 4), (6, 2)


def home(closed=(), plan=HOME):
    walkable, labels, _ = ascii_grid(plan, 'KHB')
    ever_free = walkable.copy()
    now = walkable.copy()
    for x, y in closed:
        assert walkable[y, x], (x, y)
        now[y, x] = False
    return now, ever_free, labels


def test_the_door_between_two_rooms_is_named_goal_side_first():
    walkable, ever_free, labels = home([KITCHEN_DOOR])
    found = explain_unreachable(walkable, ever_free, (7, 4), [(2, 4)], labels, NAMES)
    assert found.sentence == 'the door between the kitchen and the hall is closed'
    assert found.doors == (ClosedDoor((KITCHEN_DOOR,), ('kitchen', 'hall')),)


def test_several_closed_doors_on_the_way_are_all_named_in_path_order():
    walkable, ever_free, labels = home([KITCHEN_DOOR, BEDROOM_DOOR])
    found = explain_unreachable(walkable, ever_free, (2, 4), [(3, 1)], labels, NAMES)
    assert [door.cells for door in found.doors] == [(KITCHEN_DOOR,), (BEDROOM_DOOR,)]
    assert found.sentence == ('the doors between the hall and the kitchen and between the '
                              'bedroom and the hall are closed')


def test_only_the_doors_the_fewest_doors_route_needs_are_named():
    # The kitchen door is closed, the bedroom one too, but the way to the hall needs only one.
    walkable, ever_free, labels = home([KITCHEN_DOOR, BEDROOM_DOOR])
    found = explain_unreachable(walkable, ever_free, (2, 4), [(8, 5)], labels, NAMES)
    assert [door.cells for door in found.doors] == [(KITCHEN_DOOR,)]


@pytest.mark.parametrize('closed, start, goal', [
    ([], (7, 4), (2, 4)),                 # nothing is closed
    ([BEDROOM_DOOR], (7, 4), (2, 4)),     # a closed door off the way: the goal is reachable
    ([KITCHEN_DOOR], (7, 4), (0, 0)),     # a wall, not a door, is in the way
])
def test_no_explanation_when_no_closed_door_is_to_blame(closed, start, goal):
    walkable, ever_free, labels = home(closed)
    assert explain_unreachable(walkable, ever_free, start, [goal], labels, NAMES) is None


def test_a_wide_door_is_one_door_and_without_sections_it_is_named_by_its_cell():
    plan = ['#####',
            '#K#H#',
            '#...#',
            '#...#',
            '#K#H#',
            '#####']
    walkable, ever_free, labels = home([(2, 2), (2, 3)], plan)
    found = explain_unreachable(walkable, ever_free, (1, 1), [(3, 4)])
    assert len(found.doors) == 1 and found.doors[0].cells == ((2, 2), (2, 3))
    assert found.sentence == 'the door at (2, 2) is closed'
    found = explain_unreachable(walkable, ever_free, (1, 1), [(3, 4)], labels,
                                ['kitchen', 'hall'])
    # Unlabelled cells by the door take the nearest label on their own side of it.
    assert found.sentence == 'the door between the hall and the kitchen is closed'


def test_rooms_are_said_as_people_call_them():
    names = ['living_room', 'bedroom', 'bedroom_2']
    walkable, ever_free, labels = home([KITCHEN_DOOR])
    found = explain_unreachable(walkable, ever_free, (7, 4), [(2, 4)], labels, names)
    # The hall is the larger of two bedrooms here (no bedroom touches the living room).
    assert found.sentence == 'the door between the living room and the largest bedroom is closed'
    renamed = explain_unreachable(walkable, ever_free, (7, 4), [(2, 4)], labels, names,
                                  ['', "Grandpa's room", ''])
    assert renamed.sentence == "the door between the living room and Grandpa's room is closed"


def test_door_sentence_merges_doors_between_the_same_rooms():
    doors = [ClosedDoor(((1, 1),), ('kitchen', 'hall')), ClosedDoor(((5, 1),),
                                                                    ('kitchen', 'hall'))]
    said = {'kitchen': 'the kitchen', 'hall': 'the hall'}
    assert door_sentence(doors, said) == 'the doors between the kitchen and the hall are closed'
    assert door_sentence([ClosedDoor(((1, 1),), ('kitchen', ''))], said) == \
        'the door of the kitchen is closed'
    with pytest.raises(ValueError, match='no closed doors'):
        door_sentence([])


def test_closed_openings_are_cells_free_once_and_blocked_now():
    walkable, ever_free, _ = home([KITCHEN_DOOR])
    assert np.argwhere(closed_openings(ever_free, walkable)).tolist() == [[4, 5]]
    with pytest.raises(ValueError, match='3x2 but the map is 10x7'):
        closed_openings(np.zeros((2, 3), bool), walkable)


def test_the_robot_goes_to_look_at_a_door_it_is_not_next_to():
    from esni_navigator.doors import door_approach
    walkable, ever_free, labels = home([KITCHEN_DOOR])
    found = explain_unreachable(walkable, ever_free, (8, 5), [(2, 4)], labels, NAMES)
    assert door_approach(walkable, found, (8, 5)) == (6, 4)  # the hall side of the door
    assert door_approach(walkable, found, (6, 4)) is None      # there: it sees the door


def test_a_goal_behind_a_door_is_resolved_with_the_doors_open():
    from esni_navigator.doors import explain_closed
    from esni_navigator.errors import ErrorCode, PlanningError
    walkable, ever_free, labels = home([KITCHEN_DOOR])
    opened = []

    def resolve_goal(cells):
        opened.append(bool(cells[KITCHEN_DOOR[1], KITCHEN_DOOR[0]]))
        return (2, 4)

    found = explain_closed(walkable, ever_free, (8, 5), None, resolve_goal, labels, NAMES)
    assert found.sentence == 'the door between the kitchen and the hall is closed'
    assert opened == [True]

    def unresolvable(cells):
        raise PlanningError(ErrorCode.UNKNOWN_TARGET, 'no such room')

    assert explain_closed(walkable, ever_free, (8, 5), None, unresolvable, labels, NAMES) is None
    assert explain_closed(walkable, walkable, (8, 5), None, resolve_goal) is None  # none closed
