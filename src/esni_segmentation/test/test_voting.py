"""Histogram voting: the vectorised method against a slow reference, and the paper's rules."""

import json
import pathlib

from esni_core.agent_view import full_view, KnownObject
from esni_core.grid import line_cells
from esni_core.home_io import load_home
from esni_core.homes import BUILTIN_HOMES
from esni_segmentation.scoring import score
from esni_segmentation.segmentation import segment
from esni_segmentation.voting import histograms, sight_lines, sight_radius
from handmade import KB, parse, reference_votes
import numpy as np
import pytest

OBJECT_NAMES = sorted(KB.objects)


def random_grid(rng: np.random.Generator, height: int, width: int):
    """Return (occupancy, objects): random walls and partition walls with gaps, objects."""
    occupancy = np.zeros((height, width), dtype=np.int8)
    occupancy[0, :] = occupancy[-1, :] = occupancy[:, 0] = occupancy[:, -1] = 100
    for _ in range(rng.integers(0, 3)):              # partition walls with a door
        if rng.random() < 0.5:
            x = int(rng.integers(2, width - 2))
            occupancy[:, x] = 100
            occupancy[int(rng.integers(1, height - 1)), x] = 0
        else:
            y = int(rng.integers(2, height - 2))
            occupancy[y, :] = 100
            occupancy[y, int(rng.integers(1, width - 1))] = 0
    occupancy[rng.random((height, width)) < 0.06] = 100   # scattered wall cells
    occupancy[rng.random((height, width)) < 0.05] = -1    # unknown cells
    free = np.argwhere(occupancy == 0)
    objects = []
    for index in rng.choice(len(free), size=min(len(free), int(rng.integers(0, 9))),
                            replace=False):
        y, x = (int(v) for v in free[index])
        name = OBJECT_NAMES[int(rng.integers(len(OBJECT_NAMES)))]
        movable = KB.objects[name].movable
        objects.append(KnownObject(name, (x, y), movable, len(objects) + 1))
        if not movable:
            occupancy[y, x] = 100
    return occupancy, objects


def test_sight_lines_are_grid_line_cells():
    lines = sight_lines(12)
    side = lines.side
    dense = lines.matrix.toarray()
    for t, (dx, dy) in enumerate(zip(lines.dx.tolist(), lines.dy.tolist())):
        between = line_cells((0, 0), (dx, dy))[1:-1]
        expected = sorted((y + 12) * side + (x + 12) for x, y in between)
        assert np.nonzero(dense[t])[0].tolist() == expected, (dx, dy)
    assert dx * dx + dy * dy <= 144
    assert len(lines.dx) == sum(1 for x in range(-12, 13) for y in range(-12, 13)
                                if x * x + y * y <= 144)


@pytest.mark.parametrize('seed', range(40))
def test_voting_matches_slow_reference(seed):
    rng = np.random.default_rng(seed)
    height, width = int(rng.integers(5, 13)), int(rng.integers(5, 13))
    occupancy, objects = random_grid(rng, height, width)
    discount = float(rng.choice([1.0, 3.0, 10.0]))
    sight_range = [0, 3, 5.5][seed % 3]
    votes = histograms(occupancy, objects, KB, discount=discount, sight_range=sight_range)
    bins, keys = reference_votes(occupancy, objects, KB, discount, sight_range)
    labels = segment('voting', occupancy, objects, KB, discount=discount,
                     sight_range=sight_range)
    for (x, y), expected in bins.items():
        np.testing.assert_allclose(votes.bins[:, y, x], expected, rtol=1e-9, atol=1e-12)
        assert int(votes.key[y, x]) == keys.get((x, y), -1), (x, y)
        if (x, y) in keys:
            want = KB.section_names[keys[(x, y)]]
        elif sum(expected) == 0:
            want = ''
        else:
            ordered = sorted(expected, reverse=True)
            if ordered[0] - ordered[1] < 1e-9:
                continue  # a tie up to rounding: either is right
            want = KB.section_names[int(np.argmax(expected))]
        assert labels.section_at((x, y)) == want, (x, y)
    # Only known free cells get a label.
    assert np.all(labels.labels[occupancy != 0] == -1)


def test_no_objects_no_sections():
    occupancy = np.zeros((4, 5), dtype=np.int8)
    result = segment('voting', occupancy, [], KB)
    assert result.names == [] and np.all(result.labels == -1)


def test_object_on_the_cell_counts_as_half_a_cell_away():
    occupancy = np.zeros((3, 3), dtype=np.int8)
    votes = histograms(occupancy, [KnownObject('remote', (1, 1), True)], KB)
    living = KB.section_names.index('living_room')
    assert votes.bins[living, 1, 1] == pytest.approx(1.0 / 0.5)
    assert votes.bins[living, 1, 2] == pytest.approx(1.0)
    assert votes.bins[living, 2, 2] == pytest.approx(0.5)


KEY_ROOM = [
    '###########',
    '#k.k.k#...#',
    '#.........#',
    '#k.b.k#...#',
    '###########',
]


def test_a_key_object_decides_every_cell_it_sees():
    grid = parse(KEY_ROOM, objects={'k': ('fridge', 'apple', 'banana', 'cup'),
                                    'b': ('bed',)})
    result = segment('voting', grid.occupancy, grid.objects, KB)
    # The bed sees every cell of the left room: bedroom, although five kitchen objects
    # stand around it.
    for x in range(1, 6):
        for y in range(1, 4):
            if grid.occupancy[y, x] == 0:
                assert result.section_at((x, y)) == 'bedroom', (x, y)
    # Through the gap at (6, 2) the bed sees (9, 3) but not (9, 1): the line to (9, 1)
    # crosses the wall at (6, 1), so that cell is voted, and the kitchen objects win.
    assert result.section_at((9, 3)) == 'bedroom'
    assert result.section_at((9, 1)) == 'kitchen'


def test_the_nearer_key_object_wins():
    grid = parse(['##########', '#t......c#', '##########'],
                 objects={'t': ('toilet',), 'c': ('gas_cooker',)})
    result = segment('voting', grid.occupancy, grid.objects, KB)
    row = [result.section_at((x, 1)) for x in range(2, 8)]
    assert row == ['bathroom'] * 3 + ['kitchen'] * 3


def test_equal_distance_key_tie_goes_to_the_first_section_of_the_kb():
    grid = parse(['#######', '#t...c#', '#######'],
                 objects={'t': ('toilet',), 'c': ('gas_cooker',)})
    result = segment('voting', grid.occupancy, grid.objects, KB)
    assert KB.section_names.index('kitchen') < KB.section_names.index('bathroom')
    assert result.section_at((3, 1)) == 'kitchen'


def test_a_key_object_behind_a_wall_does_not_decide():
    grid = parse(['#########', '#b..#.r.#', '#########'],
                 objects={'b': ('bed',), 'r': ('remote',)})
    result = segment('voting', grid.occupancy, grid.objects, KB)
    assert result.section_at((5, 1)) == 'living_room'
    assert result.section_at((7, 1)) == 'living_room'
    assert result.section_at((3, 1)) == 'bedroom'


def test_furniture_does_not_stop_the_line_of_sight():
    grid = parse(['#######', '#b.s..#', '#######'], objects={'b': ('bed',), 's': ('sofa',)})
    result = segment('voting', grid.occupancy, grid.objects, KB)
    assert result.section_at((5, 1)) == 'bedroom'   # the bed sees past the sofa


# The paper's edge case: a bathroom (toothbrush and towel; no toilet) next to a kitchen full
# of objects near the shared wall; both open on a corridor below.
BATHROOM_NEXT_TO_KITCHEN = [
    '##############',
    '#WWWW#kKkKKKK#',
    '#WWWW#KKKKKKK#',
    '#bWWW#kKkKKKK#',
    '#WWWW#KKKKKKK#',
    '#tWWW#kKkKKKK#',
    '#WWWW#KKKKKKK#',
    '#WWWW#kKkKKKK#',
    '##.#######.###',
    '#............#',
    '##############',
]


def test_the_wall_discount_keeps_the_bathroom_near_the_kitchen_wall():
    grid = parse(BATHROOM_NEXT_TO_KITCHEN,
                 objects={'b': ('toothbrush',), 't': ('towel',),
                          'k': ('fridge', 'apple', 'banana', 'cup', 'orange', 'sink',
                                'dining_table', 'water_bottle', 'medicine')},
                 sections={'W': 'bathroom', 'b': 'bathroom', 't': 'bathroom',
                           'K': 'kitchen', 'k': 'kitchen'})
    truth = {(x, y) for y in range(7) for x in range(13)
             if grid.sections[y, x] == grid.section_names.index('bathroom')
             and grid.occupancy[y, x] == 0}
    without = segment('voting', grid.occupancy, grid.objects, KB, discount=1.0)
    wrong = {cell for cell in truth if without.section_at(cell) != 'bathroom'}
    assert wrong, 'without the discount the kitchen should outvote bathroom cells'
    assert all(without.section_at(cell) == 'kitchen' for cell in wrong)
    with_discount = segment('voting', grid.occupancy, grid.objects, KB, discount=10.0)
    assert all(with_discount.section_at(cell) == 'bathroom' for cell in truth)


def test_sight_radius():
    assert sight_radius(0, (40, 40)) == 57
    assert sight_radius(None, (3, 4)) == 5
    assert sight_radius(64, (40, 40)) == 57
    assert sight_radius(10.7, (40, 40)) == 10.7
    assert len(sight_lines(1.5).dx) == 9


@pytest.mark.parametrize('method,params,message', [
    ('votes', {}, 'unknown segmentation method'),
    ('voting', {'discout': 2}, 'no parameter discout'),
    ('voting', {'discount': 0.5}, 'discount must be >= 1'),
])
def test_errors_name_the_problem(method, params, message):
    with pytest.raises(ValueError, match=message):
        segment(method, np.zeros((3, 3), np.int8), [], KB, **params)


def test_object_off_the_map_is_an_error():
    with pytest.raises(ValueError, match='off the 3x3 map'):
        segment('voting', np.zeros((3, 3), np.int8), [KnownObject('apple', (3, 0), True)], KB)


def test_memory_order_does_not_matter():
    rng = np.random.default_rng(7)
    occupancy, objects = random_grid(rng, 12, 12)
    forward = segment('voting', occupancy, objects, KB)
    backward = segment('voting', occupancy, {o.id: o for o in reversed(objects)}, KB)
    assert forward.names == backward.names
    assert np.array_equal(forward.labels, backward.labels)


@pytest.mark.parametrize('name', BUILTIN_HOMES)
def test_accuracy_on_builtin_homes_fully_known(name):
    # Pinned to the committed result of bench/segmentation_bench.py --write, which ./esni
    # report renders into the READMEs (88.9 % on paper); after a deliberate change, rerun the
    # bench with --write and ./esni report.
    path = pathlib.Path(__file__).resolve().parents[3] / 'bench' / 'results' / \
        'segmentation.json'
    claimed = next(row for row in json.loads(path.read_text())['accuracy']
                   if (row['home'], row['method']) == (name, 'voting'))
    home = load_home(name, KB)
    occupancy, objects = full_view(home, KB)
    result = score(segment('voting', occupancy, objects, KB), home, KB)
    assert result.accuracy == pytest.approx(claimed['accuracy'], abs=1e-6), result
    assert result.evaluated_cells == claimed['evaluated_cells']
    assert result.sections_recognised == claimed['sections_recognised']
