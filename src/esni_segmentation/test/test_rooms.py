"""The rooms method: geometry, one label per room, no label through a wall, accuracy."""

import functools
import json
import pathlib

from esni_core.agent_view import full_view
from esni_core.home_io import load_home
from esni_core.homes import BUILTIN_HOMES
from esni_core.room_geometry import flood, merge_small, room_regions
from esni_segmentation.rooms import space_mask
from esni_segmentation.scoring import evaluated_mask, score
from esni_segmentation.segmentation import kind, segment
from handmade import KB, parse
import numpy as np
import pytest
from scipy import ndimage

FOUR = ndimage.generate_binary_structure(2, 1)
# The committed result of bench/segmentation_bench.py --write, which ./esni report renders
# into the READMEs: the accuracy tests recompute its figures, so claim and test agree.
BENCH_RESULTS = pathlib.Path(__file__).resolve().parents[3] / 'bench' / 'results' / \
    'segmentation.json'


def bench_accuracy(home: str, method: str) -> dict:
    """Return the committed bench figures of ``method`` on ``home``, fully known."""
    rows = json.loads(BENCH_RESULTS.read_text())['accuracy']
    return next(row for row in rows if (row['home'], row['method']) == (home, method))


@functools.lru_cache(maxsize=None)
def builtin(name):
    home = load_home(name, KB)
    occupancy, objects = full_view(home, KB)
    return home, occupancy, objects, segment('rooms', occupancy, objects, KB)


def truth_regions(home):
    """Return the ground-truth rooms: 4-connected pieces of one section over evaluated cells."""
    mask = evaluated_mask(home, KB)
    regions = np.zeros(home.shape, dtype=np.int32)
    count = 0
    for index in range(len(home.section_names)):
        parts, n = ndimage.label(mask & (home.sections == index), structure=FOUR)
        regions[parts > 0] = parts[parts > 0] + count
        count += n
    return regions, count


def truth_boundary(home):
    """
    Return the ground-truth boundary points: cells with a 4-neighbour of another section.

    Doorway cells carry the letter of one of the two rooms in the home files (which one
    varies), so they and the cells just inside a door are left out of the one-label checks.
    """
    sections = home.sections
    boundary = np.zeros(home.shape, dtype=bool)
    for axis in (0, 1):
        for shift in (1, -1):
            other = np.roll(sections, shift, axis=axis)
            touching = (sections >= 0) & (other >= 0) & (other != sections)
            if axis == 0:
                touching[0 if shift == 1 else -1, :] = False
            else:
                touching[:, 0 if shift == 1 else -1] = False
            boundary |= touching
    return boundary


@pytest.mark.parametrize('name', BUILTIN_HOMES)
def test_each_ground_truth_room_gets_one_label(name):
    home, _, _, result = builtin(name)
    regions, count = truth_regions(home)
    inner = ~truth_boundary(home)
    for region in range(1, count + 1):
        labels = np.unique(result.labels[(regions == region) & inner])
        assert labels.size == 1 and labels[0] >= 0, (region, labels)


@pytest.mark.parametrize('name', BUILTIN_HOMES)
def test_no_label_spans_two_ground_truth_rooms(name):
    home, _, _, result = builtin(name)
    regions, _ = truth_regions(home)
    inner = ~truth_boundary(home)
    for index in range(len(result.names)):
        rooms = np.unique(regions[(result.labels == index) & inner & (regions > 0)])
        assert rooms.size == 1, (result.names[index], rooms)


@pytest.mark.parametrize('name', BUILTIN_HOMES)
def test_no_label_crosses_a_wall(name):
    # Each section is one connected piece of space (free cells, joined through furniture).
    home, occupancy, objects, result = builtin(name)
    space = space_mask(occupancy, objects, KB)
    for index in range(len(result.names)):
        section = result.labels == index
        joined, _ = ndimage.label(section | (space & (result.labels < 0)), structure=FOUR)
        assert np.unique(joined[section]).size == 1, result.names[index]


@pytest.mark.parametrize('name', BUILTIN_HOMES)
def test_accuracy_on_builtin_homes_fully_known(name):
    # Pinned to the committed bench figures (README: 99.5 % on paper, 100 % flat, 99.95 %
    # house); after a deliberate change, rerun the bench with --write and ./esni report.
    home, _, _, result = builtin(name)
    result_score = score(result, home, KB)
    claimed = bench_accuracy(name, 'rooms')
    assert result_score.accuracy == pytest.approx(claimed['accuracy'], abs=1e-6), result_score
    assert result_score.evaluated_cells == claimed['evaluated_cells']
    assert result_score.sections_recognised == result_score.sections_truth == \
        claimed['sections_truth']
    assert result_score.predicted == claimed['predicted']


def test_the_house_has_two_bedrooms():
    home, _, _, result = builtin('house')
    assert 'bedroom' in result.names and 'bedroom_2' in result.names
    bedroom = home.section_names.index('bedroom')
    regions, _ = truth_regions(home)
    inner = ~truth_boundary(home)
    rooms = np.unique(regions[(home.sections == bedroom) & (regions > 0)])
    assert rooms.size == 2
    labels = {int(np.unique(result.labels[(regions == r) & inner])[0]) for r in rooms}
    assert {result.names[i] for i in labels} == {'bedroom', 'bedroom_2'}
    # bedroom is the larger of the two.
    sizes = result.sizes()
    assert sizes['bedroom'] >= sizes['bedroom_2']


def test_only_free_cells_are_labelled():
    _, occupancy, _, result = builtin('paper')
    assert np.all(result.labels[occupancy != 0] == -1)
    assert np.all(result.labels[occupancy == 0] >= 0)


TWO_ROOMS = [
    '#############',
    '#.....#.....#',
    '#.b...#.....#',
    '#...........#',
    '#.....#...s.#',
    '#.....#.....#',
    '#############',
]


def test_two_rooms_split_at_the_door():
    grid = parse(TWO_ROOMS, objects={'b': ('bed',), 's': ('sofa',)})
    space = space_mask(grid.occupancy, grid.objects, KB)
    regions = room_regions(space)
    assert regions.max() == 2
    left, right = regions[3, 1], regions[3, 11]
    assert left != right
    assert np.all(regions[1:6, 1:6] == left) and np.all(regions[1:6, 7:12] == right)
    result = segment('rooms', grid.occupancy, grid.objects, KB)
    assert result.section_at((1, 1)) == 'bedroom' and result.section_at((5, 3)) == 'bedroom'
    assert result.section_at((7, 3)) == 'living_room'
    # The key-object rule of voting would let the bed claim the living room cells it sees
    # through the door; rooms does not.
    voting = segment('voting', grid.occupancy, grid.objects, KB)
    assert voting.section_at((7, 3)) == 'bedroom'


def test_an_empty_room_takes_the_vote_or_stays_unlabelled():
    grid = parse(TWO_ROOMS, objects={'b': ('bed',)})
    voted = segment('rooms', grid.occupancy, grid.objects, KB)
    # The empty right room votes bedroom (the bed is the only object): it joins the bedroom.
    assert voted.names == ['bedroom']
    assert voted.section_at((10, 1)) == 'bedroom'
    unlabelled = segment('rooms', grid.occupancy, grid.objects, KB, empty_rooms='none')
    assert unlabelled.section_at((10, 1)) == '' and unlabelled.section_at((1, 1)) == 'bedroom'


def test_two_rooms_of_one_kind_get_two_sections():
    grid = parse(TWO_ROOMS, objects={'b': ('bed',), 's': ('wardrobe',)})
    result = segment('rooms', grid.occupancy, grid.objects, KB)
    assert sorted(result.names) == ['bedroom', 'bedroom_2']
    assert {kind(name) for name in result.names} == {'bedroom'}
    assert result.section_at((1, 1)) != result.section_at((11, 1))


def test_key_objects_outrank_many_ordinary_objects():
    grid = parse(['########', '#cccccc#', '#c.t..c#', '#cccccc#', '########'],
                 objects={'c': ('cup', 'apple', 'banana'), 't': ('toilet',)})
    result = segment('rooms', grid.occupancy, grid.objects, KB)
    assert result.names == ['bathroom']


def test_unknown_cells_separate_and_are_not_labelled():
    grid = parse(TWO_ROOMS, objects={'b': ('bed',), 's': ('sofa',)})
    occupancy = grid.occupancy.copy()
    occupancy[:, 9:] = -1     # the agent has not seen the right part yet
    result = segment('rooms', occupancy, grid.objects, KB)
    assert np.all(result.labels[:, 9:] == -1)
    assert result.section_at((7, 3)) != ''


def test_small_regions_merge_into_the_longest_border():
    regions = np.array([[1, 1, 1, 2, 2],
                        [1, 1, 3, 2, 2],
                        [1, 1, 1, 2, 2]], dtype=np.int32)
    merged = merge_small(regions, min_room_size=2)
    assert merged[1, 2] == 1     # region 3 borders 1 on three sides, 2 on one
    assert set(np.unique(merged)) == {1, 2}


def test_flood_meets_in_the_narrowest_place():
    space = np.ones((5, 11), dtype=bool)
    space[[0, 1, 3, 4], 5] = False        # a wall with a one-cell door at (5, 2)
    edt = ndimage.distance_transform_edt(np.pad(space, 1))[1:-1, 1:-1]
    seeds = np.zeros(space.shape, dtype=np.int32)
    seeds[2, 2], seeds[2, 9] = 1, 2       # a seed off-centre on the right
    grown = flood(seeds, edt, space)
    assert np.all(grown[:, :5] == 1) and np.all(grown[:, 6:] == 2)


@pytest.mark.parametrize('params,message', [
    ({'empty_rooms': 'guess'}, 'empty_rooms'),
    ({'min_room_size': 0}, 'min_room_size'),
])
def test_bad_parameters(params, message):
    with pytest.raises(ValueError, match=message):
        segment('rooms', np.zeros((3, 3), np.int8), [], KB, **params)
