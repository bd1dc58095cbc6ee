"""The person's corrections of the room map: each kind, order, re-segmentation, the file."""

import os

from esni_core.agent_view import full_view
from esni_core.codes import CorrectError
from esni_core.home_io import load_home
from esni_core.room_names import person_names, Rooms
from esni_core.synthetic import rooms_home
from esni_segmentation.corrections import (apply_corrections, Correction, CorrectionsFileError,
                                           load_corrections, make_correction, MapFrame,
                                           MIN_PART, NotApplied, put_aside, room_anchor,
                                           save_corrections)
from esni_segmentation.segmentation import NO_SECTION, segment, Segmentation
from handmade import KB
from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest
from scipy import ndimage

SECTIONS = list(KB.sections)
ANNA = "Anna's room"


@pytest.fixture(scope='module')
def house():
    """Return the built-in two-bedroom home, fully known, segmented by the default method."""
    home = load_home('house', KB)
    occupancy, objects = full_view(home, KB)
    result = segment('joint', occupancy, objects, KB, resolution=home.resolution)
    assert 'bedroom_2' in result.names
    return home, occupancy, objects, result, MapFrame(home.resolution, home.origin)


def corrected(result, frame, *corrections):
    applied = apply_corrections(result, list(corrections), frame, SECTIONS)
    assert applied.waiting == [None] * len(corrections), applied.waiting
    return applied.segmentation


def said(segmentation) -> dict[str, str]:
    return person_names(Rooms.from_labels(segmentation.labels, segmentation.names,
                                          segmentation.confidence, segmentation.given_names))


def room_at(segmentation, frame, point) -> str:
    return segmentation.section_at(frame.cell(point))


# --- each kind ----------------------------------------------------------------------------

def test_a_given_name_keeps_the_kind_and_is_what_people_hear(house):
    *_, result, frame = house
    rename = make_correction(result, frame, 'rename', rooms=['bedroom_2'], name="  Anna's  room")
    assert rename.name == ANNA and rename.was == said(result)['bedroom_2']
    fixed = corrected(result, frame, rename)
    assert fixed.names == result.names
    assert np.array_equal(fixed.labels, result.labels)
    assert fixed.given_names[fixed.names.index('bedroom_2')] == ANNA
    assert said(fixed)['bedroom_2'] == ANNA
    assert said(fixed)['bedroom'] == said(result)['bedroom']
    assert rename.sentence(SECTIONS) == \
        f'{said(result)["bedroom_2"].capitalize()}, at ({rename.points[0][0]:.2f}, ' \
        f'{rename.points[0][1]:.2f}) m, is called "{ANNA}".'


@pytest.mark.parametrize('words', ['studio', 'Studio', 'the studio', ' STUDIO '])
def test_a_rename_to_a_kind_changes_the_kind_and_numbers_by_size(house, words):
    *_, result, frame = house
    sizes = result.sizes()
    fixed = corrected(result, frame, make_correction(result, frame, 'rename',
                                                     rooms=['bedroom_2'], name=words))
    assert 'bedroom_2' not in fixed.names
    studios = {name: size for name, size in fixed.sizes().items() if name.startswith('studio')}
    assert sorted(studios.values(), reverse=True) == [studios['studio'], studios['studio_2']]
    assert sorted(studios.values()) == sorted([sizes['studio'], sizes['bedroom_2']])
    moved = fixed.mask('studio') if studios['studio'] == sizes['bedroom_2'] \
        else fixed.mask('studio_2')
    assert np.array_equal(moved, result.mask('bedroom_2'))
    assert fixed.confidence[fixed.names.index(
        'studio' if studios['studio'] == sizes['bedroom_2'] else 'studio_2')] == 1.0


def test_a_rename_to_a_kind_of_two_words(house):
    *_, result, frame = house
    fixed = corrected(result, frame, make_correction(result, frame, 'rename', rooms=['studio'],
                                                     name='living room'))
    assert 'studio' not in fixed.names and 'living_room_2' in fixed.names


def test_a_merge_joins_the_second_room_to_the_first(house):
    *_, result, frame = house
    merge = make_correction(result, frame, 'merge', rooms=['kitchen', 'living_room'])
    fixed = corrected(result, frame, merge)
    assert 'living_room' not in fixed.names
    assert np.array_equal(fixed.mask('kitchen'),
                          result.mask('kitchen') | result.mask('living_room'))
    assert (fixed.labels >= 0).sum() == (result.labels >= 0).sum()
    assert 'are one room' in merge.sentence(SECTIONS)


def test_merging_rooms_that_do_not_touch_or_one_room_is_refused(house):
    *_, result, frame = house
    apart = [name for name in result.names
             if name != 'balcony' and not _touch(result, name, 'balcony')]
    with pytest.raises(NotApplied, match='share no border') as refused:
        make_and_check(result, frame, 'merge', rooms=['balcony', apart[0]])
    assert refused.value.code == CorrectError.NOT_TOUCHING
    point = room_anchor(result, frame, 'kitchen')
    with pytest.raises(NotApplied, match='one room') as refused:
        make_and_check(result, frame, 'merge', points=[point, (point[0] + 0.25, point[1])])
    assert refused.value.code == CorrectError.SAME_ROOM


def _touch(result, a, b) -> bool:
    rooms = Rooms.from_labels(result.labels, result.names)
    return b in rooms.neighbours[a]


def make_and_check(result, frame, action, **request):
    """Make a correction as the node does: refused when it cannot apply now."""
    correction = make_correction(result, frame, action, **request)
    reason = apply_corrections(result, [correction], frame, SECTIONS).waiting[-1]
    if reason is not None:
        raise reason
    return correction


BOX = MapFrame(0.5, (-1.0, 2.0))


def box_room(width=12, height=6) -> Segmentation:
    labels = np.full((height + 2, width + 2), NO_SECTION, dtype=np.int16)
    labels[1:-1, 1:-1] = 0
    labels[1:-1, width + 1 - 3:width + 1] = 1  # a kitchen at the right end
    return Segmentation(labels, ['bedroom', 'kitchen'], 'test', [0.7, 0.9])


def test_a_split_makes_a_second_room_of_the_same_kind_the_larger_part_keeps_the_room():
    room = box_room()
    anna = make_correction(room, BOX, 'rename', rooms=['bedroom'], name=ANNA)
    x = BOX.point((4, 0))[0]   # a vertical line at column 4, drawn only part of the way
    split = make_correction(corrected(room, BOX, anna), BOX, 'split', rooms=[ANNA],
                            line=((x, BOX.point((0, 3))[1]), (x, BOX.point((0, 4))[1])))
    fixed = corrected(room, BOX, anna, split)
    assert fixed.names == ['kitchen', 'bedroom', 'bedroom_2']  # knowledge-base order
    sizes = fixed.sizes()
    assert sizes['bedroom'] == 6 * 6 and sizes['bedroom_2'] == 3 * 6  # the line goes left
    assert fixed.given_names == ['', ANNA, '']
    assert fixed.confidence == [0.9, 0.7, 0.7]
    assert set(fixed.labels[1:-1, 4]) == {1} and set(fixed.labels[1:-1, 1]) == {2}


def test_a_split_without_a_room_cuts_the_room_under_the_line():
    room = box_room()
    x = BOX.point((5, 0))[0]
    fixed = corrected(room, BOX, make_correction(
        room, BOX, 'split', line=((x, BOX.point((0, 0))[1]), (x, BOX.point((0, 7))[1]))))
    assert fixed.names == ['kitchen', 'bedroom', 'bedroom_2']


@pytest.mark.parametrize('line, words', [
    (((0, 2), (0, 2)), 'shorter than a cell'),
    (((11, 3), (12, 4)), 'does not cut the room in two'),  # drawn in the kitchen beside it
])
def test_a_line_that_does_not_cut_the_room_is_refused(line, words):
    room = box_room()
    ends = tuple(BOX.point(cell) for cell in line)
    with pytest.raises(NotApplied, match=words) as refused:
        make_and_check(room, BOX, 'split', rooms=['bedroom'], line=ends)
    assert refused.value.code == CorrectError.BAD_LINE


def test_a_line_that_cuts_off_a_sliver_is_refused():
    labels = np.full((6, 10), NO_SECTION, dtype=np.int16)
    labels[1:5, 1:7] = 0
    labels[1, 7:9] = 0  # two cells sticking out: a cut across the first leaves 1 cell
    room = Segmentation(labels, ['studio'], 'test')
    ends = (BOX.point((7, 0)), BOX.point((7, 3)))
    with pytest.raises(NotApplied, match=f'only 1 cells.*at least {MIN_PART}'):
        make_and_check(room, BOX, 'split', rooms=['studio'], line=ends)


# --- order ----------------------------------------------------------------------------------

def test_a_rename_after_a_merge_names_the_merged_room(house):
    *_, result, frame = house
    merge = make_correction(result, frame, 'merge', rooms=['kitchen', 'living_room'])
    merged = corrected(result, frame, merge)
    # a point in what was the living room names the whole merged room
    point = room_anchor(result, frame, 'living_room')
    rename = make_correction(merged, frame, 'rename', points=[point], name='the family room')
    fixed = corrected(result, frame, merge, rename)
    index = fixed.names.index('kitchen')
    assert fixed.given_names[index] == 'the family room'
    assert np.array_equal(fixed.mask('kitchen'),
                          result.mask('kitchen') | result.mask('living_room'))


def test_a_merge_keeps_the_given_name_of_either_room(house):
    *_, result, frame = house
    anna = make_correction(result, frame, 'rename', rooms=['living_room'], name=ANNA)
    merge = make_correction(corrected(result, frame, anna), frame, 'merge',
                            rooms=['kitchen', ANNA.upper()])
    fixed = corrected(result, frame, anna, merge)
    assert fixed.given_names[fixed.names.index('kitchen')] == ANNA


def test_a_name_belongs_to_one_room_and_a_kind_rename_drops_it(house):
    *_, result, frame = house
    first = make_correction(result, frame, 'rename', rooms=['bedroom'], name=ANNA)
    second = make_correction(result, frame, 'rename', rooms=['bedroom_2'], name="anna's ROOM")
    fixed = corrected(result, frame, first, second)
    assert [g for g in fixed.given_names if g] == ["anna's ROOM"]
    assert fixed.given_names[fixed.names.index('bedroom_2')] == "anna's ROOM"
    kitchen = make_correction(fixed, frame, 'rename', rooms=["Anna's room"], name='kitchen')
    assert corrected(result, frame, first, second, kitchen).given_names is None


# --- re-segmentation ---------------------------------------------------------------------

def partly_known(home, occupancy, objects, columns):
    """Return the house as seen with only its first ``columns`` columns explored."""
    seen = occupancy.copy()
    seen[:, columns:] = -1
    return seen, [obj for obj in objects if obj.cell[0] < columns]


def test_corrections_stick_to_the_room_when_the_map_grows_and_ids_renumber(house):
    home, occupancy, objects, full, frame = house
    seen, known = partly_known(home, occupancy, objects, 40)
    early = segment('joint', seen, known, KB, resolution=home.resolution)
    assert early.names != full.names  # the ids of the grown map differ
    bedrooms = [name for name in early.names if name.startswith('bedroom')]
    target = bedrooms[-1]
    rename = make_correction(early, frame, 'rename', rooms=[target], name=ANNA)
    later_room = make_correction(full, frame, 'rename', rooms=['studio'],
                                 name='the sun room')
    assert frame.cell(later_room.points[0])[0] >= 40  # not explored early: waits
    applied = apply_corrections(early, [rename, later_room], frame, SECTIONS)
    assert applied.waiting[0] is None and applied.waiting[1].code == CorrectError.NO_ROOM_THERE
    assert 'waiting' in later_room.sentence(SECTIONS, applied.waiting[1])
    grown = corrected(full, frame, rename, later_room)
    named = grown.names[grown.given_names.index(ANNA)]
    # the same room: most of what it was early, and it holds the anchor
    was = early.mask(target)
    assert (grown.mask(named) & was).sum() >= 0.9 * was.sum()
    assert room_at(grown, frame, rename.points[0]) == named
    assert grown.given_names[grown.names.index('studio')] == 'the sun room'


def test_room_anchors_lie_deep_inside_the_room(house):
    *_, result, frame = house
    for name in result.names:
        x, y = frame.cell(room_anchor(result, frame, name))
        assert result.labels[y, x] == result.names.index(name)
        assert all(result.labels[y + dy, x + dx] == result.names.index(name)
                   for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)))


# --- bad requests -------------------------------------------------------------------------

@pytest.mark.parametrize('request_, code, words', [
    ({'rooms': ['attic'], 'name': 'x'}, CorrectError.UNKNOWN_ROOM,
     r"no room 'attic' on the map \(rooms: kitchen, living_room"),
    ({'points': [(-3.0, 1.0)], 'name': 'x'}, CorrectError.OFF_MAP,
     r'off the map \(x 0 to 20 m, y 0 to 15 m\)'),
    ({'rooms': ['kitchen'], 'name': '   '}, CorrectError.BAD_NAME, 'the name is empty'),
    ({'rooms': ['kitchen'], 'name': 'x' * 41}, CorrectError.BAD_NAME, '41 characters long'),
    ({'rooms': ['kitchen'], 'name': '42'}, CorrectError.BAD_NAME, 'cannot be said'),
    ({'rooms': ['kitchen'], 'name': 'bedroom_2'}, CorrectError.BAD_NAME, 'is a room id'),
    ({'rooms': ['kitchen', 'studio'], 'name': 'x'}, CorrectError.INVALID_REQUEST,
     'a rename takes 1 room, got 2'),
    ({'rooms': ['kitchen'], 'points': [(1.0, 1.0)], 'name': 'x'},
     CorrectError.INVALID_REQUEST, 'either as points or as names'),
])
def test_bad_renames_are_refused_saying_what_is_accepted(house, request_, code, words):
    *_, result, frame = house
    with pytest.raises(NotApplied, match=words) as refused:
        make_and_check(result, frame, 'rename', **request_)
    assert refused.value.code == code


def test_a_point_in_no_room_is_refused_but_one_on_furniture_takes_the_room_around(house):
    home, occupancy, objects, result, frame = house
    lone = np.ones((3, 3), dtype=int)
    none_near = ndimage.binary_erosion(result.labels < 0, lone, border_value=1)
    y, x = np.argwhere(none_near)[len(np.argwhere(none_near)) // 2]
    with pytest.raises(NotApplied, match=r'cell \d+, \d+\) is in no room: a wall') as refused:
        make_and_check(result, frame, 'rename', points=[frame.point((int(x), int(y)))], name='x')
    assert refused.value.code == CorrectError.NO_ROOM_THERE
    bed = next(obj for obj in objects if obj.name == 'bed')
    fixed = corrected(result, frame, make_correction(result, frame, 'rename',
                                                     points=[frame.point(bed.cell)], name=ANNA))
    assert ANNA in fixed.given_names


def test_a_correction_needs_the_right_number_of_anchors():
    with pytest.raises(ValueError, match='a merge takes 2 points, got 1'):
        Correction('merge', ((1.0, 1.0),))
    with pytest.raises(ValueError, match='unknown correction'):
        Correction('paint', ((1.0, 1.0),))


# --- the file -----------------------------------------------------------------------------

def test_the_file_round_trip_gives_back_the_corrections_and_the_same_map(house, tmp_path):
    *_, result, frame = house
    rename = make_correction(result, frame, 'rename', rooms=['bedroom_2'], name=ANNA)
    merge = make_correction(result, frame, 'merge', rooms=['kitchen', 'living_room'])
    path = tmp_path / 'state' / 'section_corrections.yaml'
    save_corrections(path, [rename, merge])
    assert os.listdir(path.parent) == ['section_corrections.yaml']  # no temp file left
    loaded = load_corrections(path)
    assert loaded == [rename, merge]
    again = corrected(result, frame, *loaded)
    first = corrected(result, frame, rename, merge)
    assert again.names == first.names and again.given_names == first.given_names
    assert np.array_equal(again.labels, first.labels)
    save_corrections(path, [])
    assert load_corrections(path) == []


def test_a_missing_file_is_no_corrections(tmp_path):
    assert load_corrections(tmp_path / 'none.yaml') == []


@pytest.mark.parametrize('text, words', [
    ('corrections: [', 'cannot read it'),
    ('- 1\n- 2\n', 'expected a mapping with a list "corrections"'),
    ('corrections:\n  - {action: paint, points: [[1, 2]]}\n', r'corrections\[0\]: unknown '
     'correction'),
    ('corrections:\n  - {action: rename, points: [[1, x]], name: a}\n',
     r'corrections\[0\]: points must be a list of \[x, y\]'),
    ('corrections:\n  - {action: rename, points: [[1, 2]], name: a, colour: red}\n',
     'unknown key colour'),
    ('version: 7\ncorrections: []\n', 'version 7'),
])
def test_a_bad_file_names_itself_and_what_is_wrong(tmp_path, text, words):
    path = tmp_path / 'section_corrections.yaml'
    path.write_text(text)
    with pytest.raises(CorrectionsFileError, match=words) as error:
        load_corrections(path)
    assert str(path) in str(error.value)


def test_a_bad_file_is_put_aside_not_overwritten(tmp_path):
    path = tmp_path / 'c.yaml'
    path.write_text('corrections: [')
    assert put_aside(path) == tmp_path / 'c.yaml.bad'
    path.write_text('again [')
    assert put_aside(path) == tmp_path / 'c.yaml.bad.2'
    assert (tmp_path / 'c.yaml.bad').read_text() == 'corrections: ['
    assert not path.exists()


# --- properties -----------------------------------------------------------------------------

@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.lists(st.tuples(st.sampled_from(['rename', 'merge']),
                                                  st.integers(0, 50), st.integers(0, 50),
                                                  st.sampled_from(SECTIONS + [ANNA, 'den'])),
                                        max_size=6))
def test_any_renames_and_merges_keep_the_labelled_cells_and_a_consistent_numbering(seed, steps):
    home = rooms_home(30, 24, seed, max_room=12)
    kinds = np.random.default_rng(seed).integers(0, len(SECTIONS), len(home.names))
    names = [SECTIONS[k] for k in kinds]
    base = _numbered(home.labels, names)
    frame = MapFrame(0.25)
    corrections = []
    for action, a, b, name in steps:
        current = apply_corrections(base, corrections, frame, SECTIONS).segmentation
        rooms = current.names
        if not rooms:
            break
        chosen = [rooms[a % len(rooms)], rooms[b % len(rooms)]][:1 if action == 'rename' else 2]
        try:
            corrections.append(make_and_check(current, frame, action, rooms=chosen, name=name))
        except NotApplied as refused:
            assert refused.code in (CorrectError.SAME_ROOM, CorrectError.NOT_TOUCHING)
    fixed = apply_corrections(base, corrections, frame, SECTIONS)
    assert fixed.waiting == [None] * len(corrections)
    result = fixed.segmentation
    assert np.array_equal(result.labels >= 0, base.labels >= 0)
    sizes = result.sizes()
    for kind in SECTIONS:
        ids = [name for name in result.names if name == kind or name.startswith(f'{kind}_')]
        assert ids == [kind, *(f'{kind}_{n}' for n in range(2, len(ids) + 1))][:len(ids)]
        assert [sizes[name] for name in ids] == sorted((sizes[name] for name in ids),
                                                       reverse=True)
    assert len([g for g in result.given_names or [] if g]) <= 2  # one room per name


def _numbered(labels, names) -> Segmentation:
    """Return rooms of the given kinds as a segmentation numbered the one way."""
    from esni_core.room_names import number_rooms
    sizes = np.bincount(labels[labels >= 0].ravel(), minlength=len(names))
    ids, name_of = number_rooms([SECTIONS.index(n) for n in names], sizes.tolist(), SECTIONS)
    remap = np.append(np.array(name_of, dtype=np.int16), NO_SECTION)
    out = remap[np.where(labels >= 0, labels, len(names))]
    return Segmentation(out.astype(np.int16), ids, 'test')
