import argparse
import csv
import json

from esni_core.home_io import save_home
from esni_eval import exploration_evaluation as evaluation
from esni_eval import exploration_experiment as experiment
from esni_explorer.exploration import explore
from esni_explorer.strategies import make_strategy, STRATEGIES
from grids import KB, rooms_world
import pytest

MAS = [0, 1, 5, 17, 40, 90, 300]


@pytest.mark.parametrize('name', STRATEGIES)
def test_reading_one_long_run_at_each_mas_equals_separate_runs(name):
    world = rooms_world()
    reachable = experiment.reachable_cells(world)
    for seed in (0, 1, 2):
        long = experiment.coverage_run(world, name, seed, max(MAS), reachable)
        for mas in MAS:
            world.reset()
            alone = explore(world, make_strategy(name, seed), mas)
            assert alone.trajectory == long.result.trajectory[:mas + 1]
            assert long.visited_at(mas) == pytest.approx(alone.memory.visited_fraction(reachable))
            assert long.seen_at(mas) == pytest.approx(alone.memory.seen_fraction(reachable))
            assert long.at(long.objects, mas) == alone.objects_found


def test_steps_to_a_fraction():
    world = rooms_world()
    run = experiment.coverage_run(world, 'nearest_unvisited', 0, 1000)
    n = run.walkable_cells
    assert run.visited[-1] == n and run.steps_to(run.visited, 1.0) == run.result.steps
    to_80 = run.steps_to(run.visited, 0.8)
    assert run.visited[to_80] >= 0.8 * n > run.visited[to_80 - 1]
    assert experiment.coverage_run(world, 'frontier', 0, 1000).steps_to(run.visited[:3], 1.0) \
        is None


def test_parse_mas_and_strategies():
    assert experiment.parse_mas('50:200:50') == [50, 100, 150, 200]
    assert experiment.parse_mas('750, 50,1600') == [50, 750, 1600]
    for bad in ('50:10:5', 'a', '10:20:0', ''):
        with pytest.raises(ValueError, match='--mas'):
            experiment.parse_mas(bad)
    assert experiment.parse_strategies('all') == list(STRATEGIES)
    assert experiment.parse_strategies('frontier,walking_value') == ['frontier', 'walking_value']
    with pytest.raises(ValueError, match='unknown strategy'):
        experiment.parse_strategies('spiral')


@pytest.fixture
def home_file(tmp_path):
    path = tmp_path / 'rooms.yaml'
    save_home(rooms_world().home, path, knowledge_base=KB)
    return path


def parse(module, argv):
    parser = argparse.ArgumentParser()
    module.add_arguments(parser)
    return parser.parse_args(argv)


def test_experiment_writes_csv_png_and_a_table(home_file, tmp_path, capsys):
    out = tmp_path / 'out'
    args = parse(experiment, ['--home', str(home_file), '--trials', '3', '--mas', '10:200:10',
                              '--out', str(out)])
    assert experiment.run(args) == 0
    printed = capsys.readouterr()
    assert 'N = 110 walkable cells' in printed.out and 'nearest_unvisited' in printed.out
    assert 'trial runs 9/9' in printed.err
    rows = list(csv.DictReader(open(out / 'exploration_rooms.csv')))
    assert len(rows) == 3 * 20 and rows[0]['strategy'] == 'walking_value'
    last = [r for r in rows if r['strategy'] == 'nearest_unvisited' and r['mas'] == '200'][0]
    assert float(last['visited_mean']) == 1.0 and float(last['visited_min']) == 1.0
    trials = list(csv.DictReader(open(out / 'exploration_rooms_trials.csv')))
    assert len(trials) == 3 * 3 * 20
    assert (out / 'exploration_rooms.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_experiment_refuses_bad_options(capsys):
    assert experiment.run(parse(experiment, ['--mas', 'x'])) == 2
    assert experiment.run(parse(experiment, ['--home', '/no/such/home.yaml'])) == 2
    assert 'esni experiment exploration:' in capsys.readouterr().err


def test_evaluate_json(home_file, capsys):
    assert evaluation.run(parse(evaluation, ['--home', str(home_file), '--strategy',
                                             'nearest_unvisited', '--seeds', '3', '--json'])) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures['walkable_cells'] == 110
    assert 110 <= figures['steps_to_100_visited'] <= 1.2 * 110
    assert figures['steps_to_80_visited'] < figures['steps_to_100_visited']
    assert figures['steps_to_100_seen'] <= figures['steps_to_100_visited']
    assert figures['objects_found'] == 3


def test_evaluate_text_and_nulls(home_file, capsys):
    assert evaluation.run(parse(evaluation, ['--home', str(home_file), '--strategy', 'frontier',
                                             '--seeds', '2', '--json'])) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures['steps_to_100_visited'] is None and figures['steps_to_100_seen'] > 0
    assert evaluation.run(parse(evaluation, ['--home', str(home_file), '--seeds', '2'])) == 0
    text = capsys.readouterr().out
    assert 'walkable cells (reachable from the spawn) N = 110' in text
    assert 'mean steps to 100 % visited:' in text
    assert evaluation.run(parse(evaluation, ['--strategy', 'spiral'])) == 2


def test_through_ros_matches_the_direct_runs_step_for_step(home_file):
    runs = experiment.run_experiment(lambda: rooms_world(), ['walking_value',
                                                             'nearest_unvisited'], 2, [60])
    from esni_eval.exploration_ros_check import check_through_ros
    lines = []
    assert check_through_ros(str(home_file), ['walking_value', 'nearest_unvisited'], 2,
                             [15, 60], 3.0, runs, log=lines.append), '\n'.join(lines)
    assert sum(' match (' in line for line in lines) == 8
