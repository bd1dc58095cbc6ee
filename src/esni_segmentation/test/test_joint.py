"""
The joint method on small hand-made homes that each show one case, and on the real homes.

Each case is checked against the method with that step switched off or against ``rooms``,
so that the test fails if the step breaks.
"""

from esni_core.agent_view import full_view
from esni_core.home_io import load_home
from esni_core.homes import HOME_SETS
from esni_segmentation.scoring import score
from esni_segmentation.segmentation import kind, NO_SECTION, segment, Segmentation
from handmade import KB, parse
import numpy as np
import pytest

RESOLUTION = 0.25


def accuracy(labels: np.ndarray, names: list, grid) -> float:
    """Return the fraction of cells with a true section that carry it."""
    truth = grid.sections >= 0
    predicted = np.array([kind(n) for n in names] + [''], dtype=object)[labels[truth]]
    expected = np.array(grid.section_names, dtype=object)[grid.sections[truth]]
    return float(np.mean(predicted == expected))


# One room 11 m x 3.5 m with no wall inside: a kitchen at the west end, a living room east.
OPEN_PLAN = ['#' * 46] + ['#' + 'k' * 16 + 'l' * 28 + '#' for _ in range(14)] + ['#' * 46]
OPEN_PLAN[1] = '#G' + 'k' * 6 + 'F' + 'k' * 8 + 'l' * 20 + 'S' + 'l' * 6 + 'T#'
OPEN_PLAN[14] = '#I' + 'k' * 15 + 'l' * 26 + 'A#'
OPEN_PLAN_OBJECTS = {'G': ('gas_cooker',), 'F': ('fridge',), 'I': ('sink',), 'S': ('sofa',),
                     'T': ('tv',), 'A': ('armchair',)}
OPEN_PLAN_TRUTH = {'k': 'kitchen', 'G': 'kitchen', 'F': 'kitchen', 'I': 'kitchen',
                   'l': 'living_room', 'S': 'living_room', 'T': 'living_room',
                   'A': 'living_room'}


def test_an_open_plan_kitchen_and_living_room_are_split_along_a_clean_line():
    grid = parse(OPEN_PLAN, OPEN_PLAN_OBJECTS, OPEN_PLAN_TRUTH)
    joint = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION)
    assert sorted(joint.names) == ['kitchen', 'living_room']
    assert accuracy(joint.labels, joint.names, grid) >= 0.85
    # no sliver: each part is one piece of at least the smallest part
    for name, cells in joint.sizes().items():
        assert cells * RESOLUTION ** 2 >= 2.5, name
    # without the split step, one of the two sections vanishes
    whole = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION,
                    split=False)
    assert len(whole.names) == 1
    assert accuracy(whole.labels, whole.names, grid) < 0.7


def test_a_bedroom_with_an_armchair_is_not_split():
    rows = ['#' * 18] + ['#' + 'b' * 16 + '#' for _ in range(14)] + ['#' * 18]
    rows[1] = '#D' + 'b' * 14 + 'A#'
    rows[14] = '#W' + 'b' * 15 + '#'
    grid = parse(rows, {'D': ('bed',), 'A': ('armchair',), 'W': ('wardrobe',)},
                 {'b': 'bedroom', 'D': 'bedroom', 'A': 'bedroom', 'W': 'bedroom'})
    joint = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION)
    assert joint.names == ['bedroom']


# A bedroom and a bathroom at the ends of a 1 m wide, 6 m long corridor.
CORRIDOR = [
    '##############################################',
    '#bbbbbbbbbbbbb#################wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb#################wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb#################wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb#################wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb#################wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb.................wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb.................wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb.................wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb.................wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb#################wwwwwwwwwwwwww#',
    '#bbbbbbbbbbbbb#################wwwwwwwwwwwwww#',
    '#Dbbbbbbbbbbbb#################wwwwwwwwwwwwwT#',
    '##############################################',
]


def test_a_corridor_gets_no_section_and_the_rooms_keep_theirs():
    grid = parse(CORRIDOR, {'D': ('bed',), 'T': ('toilet',)},
                 {'b': 'bedroom', 'D': 'bedroom', 'w': 'bathroom', 'T': 'bathroom'})
    joint = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION)
    corridor = np.array([[c == '.' for c in row] for row in CORRIDOR[::-1]])
    assert np.mean(joint.labels[corridor] == NO_SECTION) >= 0.8
    assert accuracy(joint.labels, joint.names, grid) >= 0.95
    # the rooms method gives the corridor to a room
    rooms = segment('rooms', grid.occupancy, grid.objects, KB)
    assert np.mean(rooms.labels[corridor] == NO_SECTION) < 0.5


def drawn(width: int, height: int, rooms: list, marks: dict) -> list:
    """Rows (top first) of a walled canvas with ``(x0, y0, x1, y1, fill)`` rooms carved."""
    canvas = [['#'] * width for _ in range(height)]
    for x0, y0, x1, y1, fill in rooms:
        for y in range(y0, y1 + 1):
            for x in range(x0, x1 + 1):
                canvas[y][x] = fill
    for (x, y), mark in marks.items():
        canvas[y][x] = mark
    return [''.join(row) for row in canvas]


# A 5 m x 3.5 m room with an armchair, a book and a stray computer; a study; a kitchen.
LOUNGE = drawn(36, 16, [(1, 1, 20, 14, 'l'), (22, 1, 34, 7, 's'), (22, 9, 34, 14, 'k'),
                        (21, 4, 21, 5, 's'), (21, 11, 21, 12, 'k')],
               {(1, 1): 'A', (1, 14): 'B', (20, 1): 'C', (34, 1): 'D', (33, 7): 'O',
                (22, 14): 'G', (34, 14): 'F'})


def test_rooms_are_named_for_the_whole_home_not_one_at_a_time():
    grid = parse(LOUNGE, {'A': ('armchair',), 'B': ('book',), 'C': ('computer',),
                          'D': ('desk',), 'O': ('office_chair',), 'G': ('gas_cooker',),
                          'F': ('fridge',)},
                 {'l': 'living_room', 'A': 'living_room', 'B': 'living_room',
                  'C': 'living_room', 's': 'studio', 'D': 'studio', 'O': 'studio',
                  'k': 'kitchen', 'G': 'kitchen', 'F': 'kitchen'})
    joint = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION)
    assert sorted(joint.names) == ['kitchen', 'living_room', 'studio']
    assert accuracy(joint.labels, joint.names, grid) >= 0.95
    # one room at a time, the lounge is a second study
    rooms = segment('rooms', grid.occupancy, grid.objects, KB)
    assert 'living_room' not in rooms.names


def test_every_name_has_a_confidence_and_a_guess_is_less_sure():
    grid = parse(OPEN_PLAN, OPEN_PLAN_OBJECTS, OPEN_PLAN_TRUTH)
    joint = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION)
    assert len(joint.confidence) == len(joint.names)
    assert all(0.5 <= c <= 1.0 for c in joint.confidence)
    bare = [obj for obj in grid.objects if obj.name in ('gas_cooker', 'armchair')]
    thin = segment('joint', grid.occupancy, bare, KB, resolution=RESOLUTION)
    sure = dict(zip(joint.names, joint.confidence))
    for name, confidence in zip(thin.names, thin.confidence):
        assert confidence <= sure.get(name, 1.0)


def test_segment_hands_the_maps_cell_size_to_the_methods_that_judge_metres():
    grid = parse(LOUNGE, {'A': ('armchair',), 'B': ('book',), 'C': ('computer',),
                          'D': ('desk',), 'O': ('office_chair',), 'G': ('gas_cooker',),
                          'F': ('fridge',)})
    # joint takes it: the same grid in 1 m cells is a home of 16 times the floor area
    quarter = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION)
    metre = segment('joint', grid.occupancy, grid.objects, KB, resolution=1.0)
    assert quarter.names != metre.names or quarter.confidence != metre.confidence
    assert segment('joint', grid.occupancy, grid.objects, KB).names == quarter.names  # 0.25
    # rooms and voting work in cells: the cell size changes nothing
    for method in ('rooms', 'voting'):
        cells = segment(method, grid.occupancy, grid.objects, KB)
        given = segment(method, grid.occupancy, grid.objects, KB, resolution=1.0)
        assert np.array_equal(cells.labels, given.labels) and cells.names == given.names


@pytest.mark.parametrize('value', [0.0, -1.0])
def test_a_bad_resolution_is_refused(value):
    grid = parse(OPEN_PLAN, OPEN_PLAN_OBJECTS, OPEN_PLAN_TRUTH)
    with pytest.raises(ValueError, match='resolution'):
        segment('joint', grid.occupancy, grid.objects, KB, resolution=value)


def real_scores(names):
    scores = {}
    for name in names:
        home = load_home(name)
        occupancy, objects = full_view(home, KB)
        result = segment('joint', occupancy, objects, KB, resolution=home.resolution)
        scores[name] = score(result, home, KB)
    return scores


def test_the_real_homes_stay_segmented():
    """A regression guard on the real homes; the figures themselves come from bench/."""
    scores = real_scores(HOME_SETS['real'])
    accuracies = [s.accuracy for s in scores.values()]
    assert min(accuracies) >= 0.85, {n: round(s.accuracy, 3) for n, s in scores.items()}
    assert np.mean(accuracies) >= 0.93
    complete = sum(s.sections_recognised == s.sections_truth for s in scores.values())
    assert complete >= 7


def test_while_exploring_a_room_keeps_its_name_unless_the_evidence_says_otherwise():
    grid = parse(LOUNGE, {'A': ('armchair',), 'B': ('book',), 'C': ('computer',),
                          'D': ('desk',), 'O': ('office_chair',), 'G': ('gas_cooker',),
                          'F': ('fridge',)})
    fresh = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION)
    lounge = fresh.section_at((5, 5))
    assert kind(lounge) == 'living_room'
    # The last map called the lounge a bedroom: an armchair, a book and a computer do not
    # say otherwise clearly enough, so it stays one.
    before = fresh.labels.copy()
    names = list(fresh.names) + ['bedroom']
    before[fresh.mask(lounge)] = len(names) - 1
    previous = Segmentation(before, names, 'joint', [0.6] * len(names))
    kept = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION,
                   previous=previous)
    assert kind(kept.section_at((5, 5))) == 'bedroom'
    # ... but a kitchen called a bathroom last time is a kitchen now: it has a gas cooker.
    before = fresh.labels.copy()
    kitchen = fresh.section_at((30, 3))
    assert kind(kitchen) == 'kitchen'
    before[fresh.mask(kitchen)] = fresh.names.index(lounge)
    wrong = Segmentation(before, list(fresh.names), 'joint', [0.6] * len(fresh.names))
    corrected = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION,
                        previous=wrong)
    assert kind(corrected.section_at((30, 3))) == 'kitchen'
    # a previous map of another size is ignored
    other = Segmentation(np.zeros((3, 3), dtype=np.int16), ['studio'], 'joint', [1.0])
    again = segment('joint', grid.occupancy, grid.objects, KB, resolution=RESOLUTION,
                    previous=other)
    assert np.array_equal(again.labels, fresh.labels)
