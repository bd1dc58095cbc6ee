"""
The figures the READMEs claim, recomputed from scratch against the committed result files.

``bench/explorer_bench.py``, ``segmentation_bench.py`` and ``navigation_bench.py`` write
``bench/results/*.json`` with ``--write``; ``./esni report`` renders those files into
README.md's table against the paper and the packages' figure blocks (esni_bringup's
``test_report.py`` fails when a README differs). These tests recompute every figure the
table against the paper cites, on its deterministic (seeded) path, and compare it with the
file: the step counts exactly, the fractions to 1e-6. So the claim, the README and the test
cannot disagree. After a deliberate change of a method, rerun the bench with ``--write``
and then ``./esni report``.
"""

import functools
import json
import pathlib

from esni_core.home_io import load_home
from esni_core.knowledge import load_knowledge_base
from esni_eval.exploration_evaluation import evaluate
from esni_eval.exploration_experiment import coverage_run, reachable_cells
from esni_eval.navigation_evaluation import evaluate_pairs, EVALUATED, known_home, sample_pairs
from esni_eval.segmentation_experiment import run_experiment, summary_rows
from esni_sim.world import World
import pytest

KB = load_knowledge_base()
RESULTS = pathlib.Path(__file__).resolve().parents[3] / 'bench' / 'results'
RERUN = 'differs from the committed bench result: rerun bench/{}_bench.py --write, then ' \
    './esni report'


@functools.lru_cache(maxsize=None)
def results(name: str) -> dict:
    return json.loads((RESULTS / f'{name}.json').read_text())


def explorer_row(home: str, strategy: str) -> dict:
    return next(row for row in results('explorer')['results']
                if (row['home'], row['strategy']) == (home, strategy))


@functools.lru_cache(maxsize=None)
def evaluated(home: str, strategy: str) -> dict:
    arguments = results('explorer')['arguments']
    world = World.load(home, KB, sensor_radius=arguments['sensor_radius'])
    return evaluate(world, strategy, arguments['seeds'], keep_runs=True)


# --- exploration: README "cells visited at MAS 750" and "steps to visit every cell" --------

@pytest.mark.parametrize('home,strategy', [('paper', 'walking_value'),
                                           ('paper', 'nearest_unvisited'),
                                           ('flat', 'nearest_unvisited')])
def test_exploration_figures_every_seed(home, strategy):
    # paper: 5064 = 3.82 x N (walking_value), 1390 = 1.05 x N (nearest_unvisited); flat 1.05.
    claimed, figures = explorer_row(home, strategy), evaluated(home, strategy)
    message = RERUN.format('explorer')
    runs = figures['runs']
    assert [r.steps_to(r.visited, 1.0) for r in runs] == \
        claimed['steps_to_100_visited_each'], message
    for key in ('walkable_cells', 'cap_steps', 'complete_runs', 'objects_total'):
        assert figures[key] == claimed[key], (key, message)
    for key in ('steps_to_80_visited', 'steps_to_100_visited', 'steps_to_80_seen',
                'steps_to_100_seen', 'ratio_100_visited_to_n', 'worst_ratio_100_visited',
                'steps_mean', 'objects_found'):
        assert figures[key] == pytest.approx(claimed[key], abs=1e-6), (key, message)


@pytest.mark.parametrize('strategy', ['walking_value', 'nearest_unvisited'])
def test_coverage_at_each_mas_of_the_papers_experiment(strategy):
    # README: 36.5 % (walking_value) and 56.0 % (nearest_unvisited) visited at MAS 750. The
    # experiment reads one run per trial at every MAS; the bench's runs are those runs.
    claimed, runs = explorer_row('paper', strategy), evaluated('paper', strategy)['runs']
    for mas, fraction in claimed['visited_at_mas'].items():
        mean = sum(r.visited_at(int(mas)) for r in runs) / len(runs)
        assert mean == pytest.approx(fraction, abs=1e-6), (mas, RERUN.format('explorer'))
    for mas, fraction in claimed['seen_at_mas'].items():
        mean = sum(r.seen_at(int(mas)) for r in runs) / len(runs)
        assert mean == pytest.approx(fraction, abs=1e-6), (mas, RERUN.format('explorer'))


def test_exploration_of_the_house_sampled_seeds():
    # README: house 1.03 x N. 20 seeds of the house take a minute: recompute five exactly,
    # and check the claimed mean and ratio are those of the recorded seeds.
    claimed = explorer_row('house', 'nearest_unvisited')
    world = World.load('house', KB, sensor_radius=results('explorer')['arguments'][
        'sensor_radius'])
    reachable = reachable_cells(world)
    each = claimed['steps_to_100_visited_each']
    for seed in range(5):
        run = coverage_run(world, 'nearest_unvisited', seed, claimed['cap_steps'], reachable)
        assert run.steps_to(run.visited, 1.0) == each[seed], (seed, RERUN.format('explorer'))
    assert claimed['walkable_cells'] == int(reachable.sum())
    assert sum(each) / len(each) == pytest.approx(claimed['steps_to_100_visited'], abs=1e-6)
    assert claimed['ratio_100_visited_to_n'] == pytest.approx(
        claimed['steps_to_100_visited'] / claimed['walkable_cells'], abs=1e-6)


# --- segmentation experiment: README "sections recognised at MAS 2000" ---------------------

def experiment_summary(strategy: str, method: str, mas_values: list[int]) -> dict[int, dict]:
    experiment = results('segmentation')['experiment']
    home = load_home(experiment['home'], KB)
    rows = run_experiment(World(home, KB), home, KB, [strategy], [method],
                          experiment['trials'], mas_values, lambda method: {})
    return {row['mas']: row for row in summary_rows(rows)}


def claimed_series(strategy: str, method: str) -> dict[int, dict]:
    return {row['mas']: row for row in results('segmentation')['experiment']['summary']
            if (row['strategy'], row['method']) == (strategy, method)}


def test_the_papers_method_at_the_largest_mas():
    # README: 4.65 of 6 sections recognised at MAS 2000 (voting after walking_value).
    claimed = claimed_series('walking_value', 'voting')
    largest = max(claimed)
    row = experiment_summary('walking_value', 'voting', [largest])[largest]
    for key in ('recognised_mean', 'recognised_min', 'recognised_max', 'accuracy_mean'):
        assert row[key] == pytest.approx(claimed[largest][key], abs=1e-6), \
            (key, RERUN.format('segmentation'))


def test_the_best_method_recognises_every_section_from_the_claimed_mas():
    # README: 6 of 6 from MAS X (rooms after nearest_unvisited): all trials from X on, and not
    # at the MAS before it.
    claimed = claimed_series('nearest_unvisited', 'rooms')
    sections = results('segmentation')['experiment']['sections_truth']
    full = [mas for mas in sorted(claimed) if claimed[mas]['recognised_mean'] >= sections]
    first = full[0]
    assert full == [mas for mas in sorted(claimed) if mas >= first]
    before = max(mas for mas in claimed if mas < first)
    recomputed = experiment_summary('nearest_unvisited', 'rooms', [before] + full)
    for mas, row in recomputed.items():
        for key in ('recognised_mean', 'accuracy_mean'):
            assert row[key] == pytest.approx(claimed[mas][key], abs=1e-6), \
                (mas, key, RERUN.format('segmentation'))
    assert recomputed[before]['recognised_mean'] < sections


# --- navigation: README "route length / optimal" -------------------------------------------

def test_route_length_ratios_on_the_paper_home():
    # README: 1.033 with the first-found boundary points, 1.000 for esni and A*.
    claimed = results('navigation')['paper']
    known = known_home(load_home(claimed['home'], KB), KB)
    report = evaluate_pairs(known, sample_pairs(known, claimed['pairs'], claimed['seed']),
                            EVALUATED)
    assert (report['pairs'], report['reachable']) == \
        (claimed['report']['pairs'], claimed['report']['reachable'])
    for planner, summary in report['planners'].items():
        expected = claimed['report']['planners'][planner]
        for key in ('successes', 'fallbacks'):
            assert summary[key] == expected[key], (planner, key, RERUN.format('navigation'))
        for key in ('success_rate', 'length_ratio_mean', 'length_ratio_p95',
                    'length_ratio_max', 'optimal_fraction'):
            assert summary[key] == pytest.approx(expected[key], abs=1e-6), \
                (planner, key, RERUN.format('navigation'))
