"""Scoring a segmentation against the ground truth: accuracy, IoU, sections recognised."""

from esni_segmentation.scoring import score
from esni_segmentation.segmentation import Segmentation
from handmade import home_from_grid, KB, parse
import numpy as np
import pytest

ROOMS = [
    '############',
    '#BBBBB#LLLL#',
    '#BBBBBLLLLL#',
    '#BBbBB#LLsL#',
    '#BBBBB#LLLL#',
    '############',
]   # bedroom: 20 cells (19 free + the bed), living room: 16 + the door cell (one sofa)


def small_home():
    grid = parse(ROOMS, objects={'b': ('bed',), 's': ('sofa',)},
                 sections={'B': 'bedroom', 'b': 'bedroom', 'L': 'living_room',
                           's': 'living_room'})
    return home_from_grid(grid)


def labels_from(rows, names):
    """Return int16 labels from rows of name initials (top row first; ' ' = none)."""
    initials = {name[0]: i for i, name in enumerate(names)}
    return np.array([[initials.get(c, -1) for c in row] for row in rows[::-1]],
                    dtype=np.int16)


def test_perfect_prediction():
    home = small_home()
    truth = Segmentation(home.sections.copy(), list(home.section_names), 'truth')
    result = score(truth, home, KB)
    assert result.accuracy == 1.0
    assert result.iou == {'living_room': 1.0, 'bedroom': 1.0}
    assert result.sections_recognised == 2 and result.unlabelled_cells == 0
    # Furniture (the bed and the sofa) and walls are not evaluated.
    assert result.evaluated_cells == int((~home.walls).sum()) - 2


def test_unlabelled_cells_are_wrong_and_numbered_rooms_count_as_their_kind():
    home = small_home()
    names = ['bedroom_2', 'living_room']
    labels = labels_from(['############',
                          '#bbb  #llll#',
                          '#     lllll#',
                          '#     #ll l#',
                          '#     #llll#',
                          '############'], names)
    result = score(Segmentation(labels, names, 'test'), home, KB)
    assert result.evaluated_cells == 35
    assert result.unlabelled_cells == 16
    assert result.accuracy == pytest.approx(19 / 35)
    assert result.iou['bedroom'] == pytest.approx(3 / 19)
    assert result.iou['living_room'] == pytest.approx(1.0)
    assert result.recognised == ['living_room'] and result.sections_recognised == 1
    assert result.predicted == names


def test_iou_counts_false_positives():
    home = small_home()
    labels = np.where(home.walls, -1, 0).astype(np.int16)     # everything bedroom
    result = score(Segmentation(labels, ['bedroom'], 'test'), home, KB)
    assert result.iou == {'living_room': 0.0, 'bedroom': pytest.approx(19 / 35)}
    # A kind the home does not have counts in iou (0) but not in the truth's kinds.
    labels = np.where(home.walls, -1, 0).astype(np.int16)
    result = score(Segmentation(labels, ['studio'], 'test'), home, KB)
    assert result.iou['studio'] == 0.0 and result.sections_truth == 2
    assert result.sections_recognised == 0


def test_shape_mismatch_is_an_error():
    with pytest.raises(ValueError, match='segmentation is 2x2'):
        score(Segmentation(np.zeros((2, 2), np.int16), ['bedroom'], 't'), small_home(), KB)
