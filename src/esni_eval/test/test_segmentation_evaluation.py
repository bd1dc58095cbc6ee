"""The segmentation evaluation and experiment: scores, CLI output, snapshots at MAS."""

import argparse
import csv
import json
import pathlib

from esni_core.home_io import load_home
from esni_core.knowledge import load_knowledge_base
from esni_eval import segmentation_evaluation as evaluation
from esni_eval import segmentation_experiment as experiment
from esni_explorer.exploration import explore
from esni_explorer.strategies import make_strategy
from esni_sim.world import World
import numpy as np
import pytest

KB = load_knowledge_base()

TWO_ROOMS = """name: two_rooms
resolution: 1.0
spawn: [1, 1]
layout: |
  ############
  #BBBBB#LLLL#
  #BBBBBLLLLL#
  #BBBBB#LLLL#
  #BBBBB#LLLL#
  ############
objects:
  - {name: bed, cell: [3, 2]}
  - {name: sofa, cell: [9, 2]}
"""   # bedroom: 20 cells (19 free + the bed, 20 m²), living room: 16 + the door cell (one sofa)


def parse_args(module, argv):
    parser = argparse.ArgumentParser()
    module.add_arguments(parser)
    return parser.parse_args(argv)


def bench_accuracy(home, method):
    """Return the accuracy in the committed bench/results/segmentation.json (README figures)."""
    path = pathlib.Path(__file__).resolve().parents[3] / 'bench' / 'results' / \
        'segmentation.json'
    return next(row for row in json.loads(path.read_text())['accuracy']
                if (row['home'], row['method']) == (home, method))['accuracy']


@pytest.mark.parametrize('method', ['rooms', 'voting'])
def test_evaluate_json_on_the_flat(method, capsys):
    args = parse_args(evaluation, ['--home', 'flat', '--method', method, '--json'])
    assert evaluation.run(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert {'accuracy', 'iou', 'sections_recognised'} <= set(report)
    # What the bench records and the segmentation README shows (100 % rooms, 81.34 % voting).
    assert report['accuracy'] == pytest.approx(bench_accuracy('flat', method), abs=1e-6)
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
    path.write_text(TWO_ROOMS)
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
