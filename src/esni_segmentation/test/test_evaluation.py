"""The segmentation evaluation and experiment: scores, CLI output, snapshots at MAS."""

import argparse
import csv
import json

from esni_core.home_io import load_home, save_home
from esni_explorer.exploration import explore
from esni_explorer.strategies import make_strategy
from esni_segmentation import evaluation, experiment
from esni_segmentation.segmentation import Segmentation
from esni_sim.world import World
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
    result = evaluation.score(truth, home, KB)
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
    result = evaluation.score(Segmentation(labels, names, 'test'), home, KB)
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
    result = evaluation.score(Segmentation(labels, ['bedroom'], 'test'), home, KB)
    assert result.iou == {'living_room': 0.0, 'bedroom': pytest.approx(19 / 35)}
    # A kind the home does not have counts in iou (0) but not in the truth's kinds.
    labels = np.where(home.walls, -1, 0).astype(np.int16)
    result = evaluation.score(Segmentation(labels, ['studio'], 'test'), home, KB)
    assert result.iou['studio'] == 0.0 and result.sections_truth == 2
    assert result.sections_recognised == 0


def test_shape_mismatch_is_an_error():
    with pytest.raises(ValueError, match='segmentation is 2x2'):
        evaluation.score(Segmentation(np.zeros((2, 2), np.int16), ['bedroom'], 't'),
                         small_home(), KB)


def parse_args(module, argv):
    parser = argparse.ArgumentParser()
    module.add_arguments(parser)
    return parser.parse_args(argv)


@pytest.mark.parametrize('method,floor', [('rooms', 0.97), ('voting', 0.75)])
def test_evaluate_json_on_the_flat(method, floor, capsys):
    args = parse_args(evaluation, ['--home', 'flat', '--method', method, '--json'])
    assert evaluation.run(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert {'accuracy', 'iou', 'sections_recognised'} <= set(report)
    assert report['accuracy'] >= floor
    assert report['sections_truth'] == 4
    assert report['sections_recognised'] >= (4 if method == 'rooms' else 3)
    assert report['explored'] is None


def test_evaluate_text_after_exploring(capsys):
    args = parse_args(evaluation, ['--home', 'flat', '--explore', 'nearest_unvisited',
                                   '--max-steps', '40', '--seed', '3'])
    assert evaluation.run(args) == 0
    out = capsys.readouterr().out
    assert 'after exploring with nearest_unvisited for 40 steps' in out
    assert 'unlabelled cells count as wrong' in out
    assert 'sections recognised' in out


def test_exploring_zero_steps_knows_little(capsys):
    args = parse_args(evaluation, ['--home', 'flat', '--explore', 'walking_value',
                                   '--max-steps', '0', '--json'])
    assert evaluation.run(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert report['accuracy'] < 0.5 and report['unlabelled_cells'] > 0


def test_any_home_file_with_sections(tmp_path, capsys):
    path = tmp_path / 'two_rooms.yaml'
    save_home(small_home(), path)
    args = parse_args(evaluation, ['--home', str(path), '--json'])
    assert evaluation.run(args) == 0
    # All but possibly the door cell, which is the living room's in the file.
    assert json.loads(capsys.readouterr().out)['accuracy'] >= 34 / 35


@pytest.mark.parametrize('argv,words', [
    (['--home', 'no_such_home'], 'no_such_home'),
    (['--home', 'flat', '--explore', 'teleport'], 'teleport'),
])
def test_errors_exit_2_with_a_message(argv, words, capsys):
    assert evaluation.run(parse_args(evaluation, argv)) == 2
    assert words in capsys.readouterr().err


def test_snapshots_equal_separate_runs():
    home = load_home('flat', KB)
    world = World(home, KB)
    snapshots = experiment.exploration_snapshots(world, 'walking_value', 4, [0, 30, 75, 5000])
    for mas in (0, 30, 75):
        world.reset()
        alone = explore(world, make_strategy('walking_value', 4), mas)
        assert snapshots[mas].steps == mas
        assert np.array_equal(snapshots[mas].occupancy, alone.memory.occupancy)
        assert sorted(o.id for o in snapshots[mas].objects) == sorted(alone.memory.objects)
    assert snapshots[5000].steps < 5000     # the run ended early: its final memory


def test_experiment_writes_csv_png_and_a_table(tmp_path, capsys):
    args = parse_args(experiment, ['--home', 'flat', '--trials', '2', '--mas', '0,50,400',
                                   '--strategy', 'walking_value,nearest_unvisited',
                                   '--out', str(tmp_path)])
    assert experiment.run(args) == 0
    out = capsys.readouterr().out
    assert 'mean sections recognised' in out and 'rooms/nearest_unvisited' in out
    with open(tmp_path / 'segmentation_flat.csv') as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2 * 2 * 3            # strategies x methods x MAS
    by_key = {(r['strategy'], r['method'], int(r['mas'])): r for r in rows}
    assert float(by_key[('nearest_unvisited', 'rooms', 0)]['recognised_mean']) <= 1
    assert float(by_key[('nearest_unvisited', 'rooms', 400)]['accuracy_mean']) > 0.97
    with open(tmp_path / 'segmentation_flat_trials.csv') as handle:
        assert len(list(csv.DictReader(handle))) == 2 * 2 * 2 * 3
    assert (tmp_path / 'segmentation_flat.png').stat().st_size > 10000


@pytest.mark.parametrize('argv,words', [
    (['--mas', '5:1'], '--mas'),
    (['--method', 'voting,magic'], "unknown 'magic'"),
    (['--strategy', 'teleport'], "unknown 'teleport'"),
    (['--trials', '0'], '--trials'),
])
def test_experiment_bad_options(argv, words, tmp_path, capsys):
    args = parse_args(experiment, argv + ['--out', str(tmp_path)])
    assert experiment.run(args) == 2
    assert words in capsys.readouterr().err
