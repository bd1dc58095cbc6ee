"""``--homes DIR|SET`` of the evaluations, real homes by name, and label stability."""

import json
from types import SimpleNamespace

from esni_eval import navigation_evaluation, segmentation_evaluation as evaluation
from esni_eval.home_sets import summarise
from esni_eval.segmentation_evaluation import (kind_map, label_flips, LabelStability,
                                               UNKNOWN, UNLABELLED)
import numpy as np
import pytest
from test_segmentation_evaluation import parse_args, TWO_ROOMS  # the single-home tests' own


def run_json(module, argv, capsys, code=0):
    assert module.run(parse_args(module, argv + ['--json'])) == code
    return json.loads(capsys.readouterr().out)


def test_builtin_set_json_has_a_row_per_home_and_a_consistent_summary(capsys):
    report = run_json(evaluation, ['--homes', 'builtin', '--method', 'rooms'], capsys)
    rows = report['rows']
    assert [row['home'] for row in rows] == ['paper', 'flat', 'house']
    assert [r['home'] for r in report['reports']] == ['paper', 'flat', 'house']
    summary = report['summary']
    accuracies = [row['accuracy'] for row in rows]
    assert summary['accuracy']['mean'] == pytest.approx(np.mean(accuracies))
    assert summary['accuracy']['worst'] == min(accuracies)
    assert summary['accuracy']['worst_home'] == rows[int(np.argmin(accuracies))]['home']
    assert summary['complete'] == sum(not row['missed'] for row in rows)
    assert summary['homes'] == 3 and report['complete_means'] == 'every true section recognised'
    for row, single in zip(rows, report['reports']):
        # Each row is the single-home evaluation of that home, with the same options.
        alone = run_json(evaluation, ['--home', row['home'], '--method', 'rooms'], capsys)
        assert alone['accuracy'] == single['accuracy'] == row['accuracy']
        assert row['sections_recognised'] == alone['sections_recognised']
        assert row['missed'] == [s for s in alone['truth'] if s not in alone['recognised']]
        assert row['worst_iou'] == min(alone['iou'][s] for s in alone['truth'])


def test_builtin_set_text_table(capsys):
    args = parse_args(evaluation, ['--homes', 'builtin', '--method', 'rooms'])
    assert evaluation.run(args) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:3] == ['home', 'accuracy', 'worst']
    assert [line.split()[0] for line in lines[1:4]] == ['paper', 'flat', 'house']
    accuracies = [float(line.split()[1]) for line in lines[1:4]]
    summary = next(line for line in lines if line.startswith('accuracy: mean'))
    # The rows are rounded to 0.01 %: their mean is the summary's within that.
    assert float(summary.split()[2]) == pytest.approx(np.mean(accuracies), abs=0.01)
    worst = ['paper', 'flat', 'house'][int(np.argmin(accuracies))]
    assert f'worst {min(accuracies):.2f} % ({worst})' in summary
    assert any(line.startswith('every true section recognised: ') and 'of 3 homes' in line
               for line in lines)


def test_a_real_home_by_name(capsys):
    report = run_json(evaluation, ['--home', 'real/he_0e1b7541', '--method', 'rooms'], capsys)
    assert report['home'] == 'he_0e1b7541' and report['sections_truth'] == 3


def test_a_directory_of_homes(tmp_path, capsys):
    (tmp_path / 'two_rooms.yaml').write_text(TWO_ROOMS)
    (tmp_path / 'also.yaml').write_text(TWO_ROOMS.replace('two_rooms', 'also'))
    report = run_json(evaluation, ['--homes', str(tmp_path)], capsys)
    assert [row['home'] for row in report['rows']] == ['also', 'two_rooms']
    assert report['rows'][0]['source'] == str(tmp_path / 'also.yaml')


@pytest.mark.parametrize('argv,words', [
    (['--homes', 'castles'], 'sets: builtin, real, real_dev, real_heldout'),
    (['--home', 'real'], 'real: a set of homes, not a home'),
])
def test_set_errors_exit_2(argv, words, capsys):
    assert evaluation.run(parse_args(evaluation, argv)) == 2
    assert words in capsys.readouterr().err


def test_empty_directory_exits_2(tmp_path, capsys):
    assert evaluation.run(parse_args(evaluation, ['--homes', str(tmp_path)])) == 2
    assert 'holds no home files' in capsys.readouterr().err


@pytest.mark.parametrize('module', [evaluation, navigation_evaluation])
def test_home_and_homes_exclude_each_other(module, capsys):
    with pytest.raises(SystemExit):
        parse_args(module, ['--home', 'flat', '--homes', 'builtin'])
    assert 'not allowed with argument' in capsys.readouterr().err


def test_navigation_over_a_set(capsys):
    report = run_json(navigation_evaluation, ['--homes', 'builtin', '--pairs', '30',
                                              '--planner', 'esni'], capsys)
    rows = report['rows']
    assert [row['home'] for row in rows] == ['paper', 'flat', 'house']
    assert set(report['summary']) >= {'esni_success', 'complete'}
    assert 'astar_success' not in report['summary']
    assert report['summary']['esni_success']['worst'] == min(r['esni_success'] for r in rows)
    assert report['summary']['complete'] == sum(row['complete'] for row in rows) == 3


def test_summarise_picks_the_first_worst_home():
    rows = [{'home': 'a', 'x': 0.5, 'complete': True, 'seconds': 1.0},
            {'home': 'b', 'x': 0.25, 'complete': False, 'seconds': 2.0},
            {'home': 'c', 'x': 0.25, 'complete': True, 'seconds': 0.5}]
    summary = summarise(rows, ('x', 'not_in_rows'))
    assert summary == {'homes': 3, 'complete': 2, 'seconds': 3.5,
                       'x': {'mean': pytest.approx(1 / 3), 'worst': 0.25, 'worst_home': 'b'}}


def test_label_flips_on_contrived_maps():
    u, n = UNKNOWN, UNLABELLED
    first = np.array([[0, 0, 1, n, u]])
    second = np.array([[0, 1, 1, 2, 0]])   # one flip; the new label at n is not one
    third = np.array([[2, n, u, 2, 2]])    # 0->2 twice and 1->unlabelled; the wall: not compared
    assert label_flips(first, second) == (1, 3)
    assert label_flips(second, third) == (3, 4)
    assert label_flips(third, third) == (0, 3)


def test_kind_map_codes_kinds_not_names():
    codes = {}
    occupancy = np.array([[0, 0, 0, 100, -1]], dtype=np.int8)
    labels = np.array([[0, 1, -1, 0, 1]], dtype=np.int16)
    kinds = kind_map(labels, ['bedroom', 'bedroom_2'], occupancy, codes)
    assert kinds.tolist() == [[0, 0, UNLABELLED, UNKNOWN, UNKNOWN]] and codes == {'bedroom': 0}
    again = kind_map(labels, ['kitchen', 'bedroom'], occupancy, codes)
    assert again.tolist() == [[1, 0, UNLABELLED, UNKNOWN, UNKNOWN]]
    assert label_flips(kinds, again) == (1, 2)


def test_stability_sums_over_successive_maps():
    maps = iter(SimpleNamespace(labels=np.array([labels]), names=['kitchen', 'bedroom'])
                for labels in ([0, 0, 1], [0, 1, 1], [1, 1, 1]))
    stability = LabelStability(lambda occupancy, objects, last: next(maps), every=10)
    memory = SimpleNamespace(occupancy=np.zeros((1, 3), dtype=np.int8), objects={})
    for step in range(25):
        assert stability.on_step(step, memory, None) is False
    assert (stability.maps, stability.last_step) == (3, 20)
    assert stability.figures() == {'stability_every': 10, 'stability_maps': 3,
                                   'label_flips': 2, 'flip_cells_compared': 6,
                                   'flip_rate': 2 / 6}


def test_label_flips_on_a_tiny_explored_home(tmp_path, capsys):
    path = tmp_path / 'two_rooms.yaml'
    path.write_text(TWO_ROOMS)
    report = run_json(evaluation, ['--home', str(path), '--explore', 'nearest_unvisited',
                                   '--max-steps', '30', '--stability-every', '4'], capsys)
    explored = report['explored']
    steps = explored['steps']
    assert explored['stability_maps'] == steps // 4 + 1 + (steps % 4 != 0)
    assert 0 <= explored['label_flips'] <= explored['flip_cells_compared']
    assert explored['flip_rate'] == pytest.approx(
        explored['label_flips'] / explored['flip_cells_compared'])
    off = run_json(evaluation, ['--home', str(path), '--explore', 'nearest_unvisited',
                                '--max-steps', '30', '--stability-every', '0'], capsys)
    assert 'label_flips' not in off['explored'] and off['accuracy'] == report['accuracy']
