"""
Measure segmentation time and accuracy: every method, built-in, generated and real homes.

Usage: source env.sh && python3 bench/segmentation_bench.py [--repeat N] [--seed S]
Runs from the sources (every src/* package goes first on the path). For each case it prints
the first call (``cold``: imports done, but the cached sight-line matrix is built on the
first voting call) and the median of ``--repeat`` further calls (``warm``), plus the
boundary points and section graph time. Cases:
- the built-in ``paper`` home, fully known (true occupancy and all its objects);
- a procedurally generated 400x400 home (seeded): rooms made by recursive splitting with
  1-cell walls and a 2-cell door in every split wall, and 200 objects of the knowledge base
  on random free cells (furniture occupies its cell). Target: under 1 s per method.

Then joint's and rooms' warm time on each real home and their ratio (target: joint at most
2x rooms), the accuracy of every method on every built-in home, fully known (as ``./esni evaluate
segmentation --home H --method M`` scores it), and the paper's segmentation experiment on
the ``paper`` home (``esni_eval.segmentation_experiment``: ``--experiment-trials`` trials,
seed = trial, MAS 50..2000 every 50, strategies ``--experiment-strategies``, every method;
about 2 min for the default two strategies; 0 trials skips it).

Then the real homes (``esni_core/data/homes/real``, HouseExpo): per method of
``--real-methods`` (default all), with the whole home known and after exploring with
``nearest_unvisited`` for ``--real-max-steps`` steps (default: until explored), the mean and
worst accuracy and the homes fully recognised (every true section with IoU >= 0.5) on the
sets ``real``, ``real_dev``, ``real_heldout`` and ``builtin``, as ``./esni evaluate
segmentation --homes SET --method M [--explore nearest_unvisited]`` scores them (each home
evaluated once: ``real`` is ``real_dev`` and ``real_heldout`` together); explored, also the
mean label flip rate.
``--real-methods none`` skips them.

``--write [FILE]`` also writes every figure to a JSON result file (default
``bench/results/segmentation.json``, the file ``./esni report`` renders into the READMEs;
format: ``esni_bringup.report``). Data sets: the built-in homes are ``development``, the
generated grid ``synthetic``, the real homes ``real_dev``, ``real_heldout`` and ``real`` (both).
"""

import argparse
import os
import pathlib
import statistics
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES

from esni_core.agent_view import full_view, KnownObject  # noqa: E402
from esni_core.home_io import load_home  # noqa: E402
from esni_core.homes import BUILTIN_HOMES, home_set  # noqa: E402
from esni_core.knowledge import load_knowledge_base  # noqa: E402
from esni_eval.segmentation_experiment import parse_list  # noqa: E402
from esni_segmentation.graph import section_graph  # noqa: E402
from esni_segmentation.scoring import score  # noqa: E402
from esni_segmentation.segmentation import METHODS, segment  # noqa: E402
import numpy as np  # noqa: E402
from result_file import add_write_argument, write_result  # noqa: E402


def generated_home(size: int, objects: int, seed: int, knowledge_base,
                   min_room: int = 24, max_room: int = 60):
    """Return (occupancy, objects) of a seeded procedural home of ``size`` x ``size`` cells."""
    rng = np.random.default_rng(seed)
    occupancy = np.zeros((size, size), dtype=np.int8)
    occupancy[0, :] = occupancy[-1, :] = occupancy[:, 0] = occupancy[:, -1] = 100

    def split(x0, y0, x1, y1):
        """Split the room with inner cells [x0, x1) x [y0, y1) by a wall with a door."""
        width, height = x1 - x0, y1 - y0
        small = max(width, height) < 2 * min_room + 1
        if max(width, height) <= max_room and (small or rng.random() < 0.3):
            return
        if width >= height:
            x = int(rng.integers(x0 + min_room, x1 - min_room))
            occupancy[y0:y1, x] = 100
            door = int(rng.integers(y0, y1 - 2))
            occupancy[door:door + 2, x] = 0
            split(x0, y0, x, y1)
            split(x + 1, y0, x1, y1)
        else:
            y = int(rng.integers(y0 + min_room, y1 - min_room))
            occupancy[y, x0:x1] = 100
            door = int(rng.integers(x0, x1 - 2))
            occupancy[y, door:door + 2] = 0
            split(x0, y0, x1, y)
            split(x0, y + 1, x1, y1)

    split(1, 1, size - 1, size - 1)
    free = np.argwhere(occupancy == 0)
    names = sorted(knowledge_base.objects)
    placed = []
    for index in rng.choice(len(free), size=objects, replace=False):
        y, x = (int(v) for v in free[index])
        name = names[int(rng.integers(len(names)))]
        movable = knowledge_base.objects[name].movable
        placed.append(KnownObject(name, (x, y), movable, len(placed) + 1))
        if not movable:
            occupancy[y, x] = 100
    return occupancy, placed


def timed(function, repeat: int) -> tuple[float, float, float, object]:
    """
    Return the first call's wall time, the median wall and CPU time of ``repeat`` more calls.

    The CPU time (this process) is what the call costs on a machine shared with other
    work; the wall time is what a caller waits. Times in seconds; last: the last result.
    """
    start = time.perf_counter()
    result = function()
    cold = time.perf_counter() - start
    walls, cpus = [], []
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.process_time()
        result = function()
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    return cold, statistics.median(walls), statistics.median(cpus), result


def main() -> int:
    """Time, score and print every method on every case (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--repeat', type=int, default=5, help='warm calls per case (default 5)')
    parser.add_argument('--seed', type=int, default=0, help='seed of the generated home')
    parser.add_argument('--size', type=int, default=400, help='generated grid side [cells]')
    parser.add_argument('--objects', type=int, default=200, help='objects in the generated home')
    parser.add_argument('--experiment-trials', type=int, default=20,
                        help="trials of the paper's experiment (default 20; 0 skips it)")
    parser.add_argument('--experiment-strategies', default='walking_value,nearest_unvisited',
                        help='exploration strategies of the experiment (comma list)')
    parser.add_argument('--real-methods', default='all',
                        help='methods scored on the real and built-in sets (comma list of '
                             f'{",".join(METHODS)}, all or none; default all)')
    parser.add_argument('--real-max-steps', type=int, default=20000,
                        help='exploration steps of the explored real-home figures (default '
                             '20000: until the home is explored)')
    add_write_argument(parser, 'segmentation')
    args = parser.parse_args()
    try:
        real_methods = [] if args.real_methods == 'none' else \
            parse_list(args.real_methods, '--real-methods', METHODS)
    except ValueError as error:
        parser.error(str(error))
    started = time.perf_counter()
    timing = []
    knowledge_base = load_knowledge_base()
    home = load_home('paper', knowledge_base)
    cases = [(f'paper 40x40, {len(home.objects)} objects', *full_view(home, knowledge_base))]
    occupancy, objects = generated_home(args.size, args.objects, args.seed, knowledge_base)
    cases.append((f'generated {args.size}x{args.size}, {len(objects)} objects (seed '
                  f'{args.seed})', occupancy, objects))
    print(f'{"case":<42}{"method":<8}{"cold":>9}{"warm":>9}{"cpu":>9}{"graph":>9}  sections')
    worst = 0.0
    for label, occupancy, objects in cases:
        for method in METHODS:
            cold, warm, cpu, result = timed(
                lambda: segment(method, occupancy, objects, knowledge_base,
                                resolution=home.resolution), args.repeat)
            _, graph_time, _, graph = timed(
                lambda: section_graph(result.labels, result.names), args.repeat)
            if label.startswith('generated'):
                worst = max(worst, warm)
            print(f'{label:<42}{method:<8}{1000 * cold:7.1f}ms{1000 * warm:7.1f}ms'
                  f'{1000 * cpu:7.1f}ms{1000 * graph_time:7.1f}ms  {len(result.names)} '
                  f'({graph.number_of_edges()} edges)')
            timing.append({'case': label, 'data_set': 'synthetic' if label.startswith(
                'generated') else 'development', 'method': method, 'cold_ms': 1000 * cold,
                'warm_ms': 1000 * warm, 'cpu_ms': 1000 * cpu, 'graph_ms': 1000 * graph_time,
                'sections': len(result.names), 'edges': graph.number_of_edges()})
    verdict = 'meets' if worst < 1.0 else 'MISSES'
    print(f'slowest warm method on the generated grid: {1000 * worst:.0f} ms wall ({verdict} '
          f'the 1 s target); load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs')
    load = os.getloadavg()[0]   # the timings' load: the experiment below adds to it
    real_timing = real_home_timing(knowledge_base, args.repeat)
    accuracy = builtin_accuracy(knowledge_base)
    experiment = None
    if args.experiment_trials > 0:
        experiment = paper_experiment(knowledge_base, args.experiment_trials,
                                      args.experiment_strategies.split(','))
    real_homes = real_home_figures(real_methods, args.real_max_steps)
    if args.write:
        arguments = {'repeat': args.repeat, 'seed': args.seed, 'size': args.size,
                     'objects': args.objects, 'experiment_trials': args.experiment_trials,
                     'experiment_strategies': args.experiment_strategies.split(','),
                     'real_methods': real_methods, 'real_max_steps': args.real_max_steps}
        command = (f'python3 bench/segmentation_bench.py --repeat {args.repeat} --seed '
                   f'{args.seed} --size {args.size} --objects {args.objects} '
                   f'--experiment-trials {args.experiment_trials} --experiment-strategies '
                   f'{args.experiment_strategies} --real-methods {args.real_methods} '
                   f'--real-max-steps {args.real_max_steps} --write')
        data_sets = ['development', 'synthetic'] + \
            (['real', 'real_dev', 'real_heldout'] if real_homes else [])
        write_result(args.write, 'bench/segmentation_bench.py', command, arguments,
                     time.perf_counter() - started, data_sets,
                     {'timing': timing, 'real_timing': real_timing, 'accuracy': accuracy,
                      'experiment': experiment, 'real_homes': real_homes}, load)
    return 0


def real_home_timing(knowledge_base, repeat: int) -> list[dict]:
    """Print and return joint's and rooms' warm time on each real home, and their ratio."""
    rows = []
    print(f'{"real home":<14}{"rooms":>9}{"joint":>9}{"ratio":>7}   (warm median, whole home)')
    for name in home_set('real'):
        home = load_home(name, knowledge_base)
        occupancy, objects = full_view(home, knowledge_base)
        warm = {}
        for method in ('rooms', 'joint'):
            warm[method] = timed(lambda: segment(method, occupancy, objects, knowledge_base,
                                                 resolution=home.resolution), repeat)[1]
        ratio = warm['joint'] / warm['rooms']
        rows.append({'home': name, 'data_set': 'real', 'rooms_ms': 1000 * warm['rooms'],
                     'joint_ms': 1000 * warm['joint'], 'ratio': ratio})
        print(f'{name[5:]:<14}{1000 * warm["rooms"]:7.1f}ms{1000 * warm["joint"]:7.1f}ms'
              f'{ratio:6.2f}x')
    total = sum(row['joint_ms'] for row in rows) / sum(row['rooms_ms'] for row in rows)
    print(f'joint / rooms over the real homes: {total:.2f}x (target: at most 2x)')
    return rows


def builtin_accuracy(knowledge_base) -> list[dict]:
    """Print and return the accuracy of every method on every built-in home, fully known."""
    rows = []
    print(f'{"home":<8}{"method":<8}{"cells":>7}{"accuracy":>10}  sections recognised')
    for name in BUILTIN_HOMES:
        home = load_home(name, knowledge_base)
        occupancy, objects = full_view(home, knowledge_base)
        for method in METHODS:
            result = score(segment(method, occupancy, objects, knowledge_base,
                                   resolution=home.resolution), home, knowledge_base)
            height, width = home.shape
            rows.append({'home': name, 'data_set': 'development', 'method': method,
                         'shape': [width, height], 'objects': len(objects),
                         'evaluated_cells': result.evaluated_cells,
                         'unlabelled_cells': result.unlabelled_cells,
                         'accuracy': result.accuracy,
                         'sections_recognised': result.sections_recognised,
                         'sections_truth': result.sections_truth,
                         'predicted': result.predicted})
            print(f'{name:<8}{method:<8}{result.evaluated_cells:>7}'
                  f'{100 * result.accuracy:>9.2f}%  {result.sections_recognised} of '
                  f'{result.sections_truth}')
    return rows


REAL_SETS = {'real': 'real', 'real_dev': 'real_dev', 'real_heldout': 'real_heldout',
             'builtin': 'development'}   # set -> its data set


def real_home_figures(methods: list[str], max_steps: int) -> list[dict]:
    """Print and return the figures on the real and built-in sets per method and map."""
    from esni_eval import segmentation_evaluation as evaluation
    from esni_eval.home_sets import evaluate_homes, summarise
    if not methods:
        return []
    parser = argparse.ArgumentParser()
    evaluation.add_arguments(parser)   # the defaults of ./esni evaluate segmentation
    explore = ['--explore', 'nearest_unvisited', '--max-steps', str(max_steps)]
    cases = []
    print(f'{"set":<14}{"method":<8}{"map":<24}{"homes":>6}{"mean":>9}{"worst":>9}  '
          f'{"(home)":<14}{"fully recognised":>17}{"flip rate":>10}')
    for method in methods:
        for known in (True, False):
            argv = ['--method', method] + ([] if known else explore)
            rows = {}
            for union in ('real', 'builtin'):    # every home once; the subsets from its rows
                report = evaluate_homes(evaluation.evaluate, evaluation.SET_TABLE,
                                        parser.parse_args(argv + ['--homes', union]))
                rows.update({row['source']: row for row in report['rows']})
            how = 'known' if known else f'nearest_unvisited {max_steps}'
            for name, data_set in REAL_SETS.items():
                members = [rows[home] for home in home_set(name)]
                summary = summarise(members, ('accuracy',))
                flip_rate = None if known else \
                    sum(row['flip_rate'] for row in members) / len(members)
                cases.append({'set': name, 'data_set': data_set, 'method': method,
                              'explore': None if known else 'nearest_unvisited',
                              'max_steps': None if known else max_steps,
                              'homes': len(members), **summary['accuracy'],
                              'fully_recognised': summary['complete'],
                              'flip_rate_mean': flip_rate,
                              'rows': [{key: row[key] for key in ('home', 'accuracy', 'missed')}
                                       for row in members]})
                accuracy = summary['accuracy']
                fully = f'{summary["complete"]}/{len(members)}'
                flips = '-' if flip_rate is None else f'{100 * flip_rate:.2f}%'
                print(f'{name:<14}{method:<8}{how:<24}{len(members):>6}'
                      f'{100 * accuracy["mean"]:>8.2f}%{100 * accuracy["worst"]:>8.2f}%  '
                      f'{accuracy["worst_home"]:<14}{fully:>17}{flips:>10}')
    return cases


def paper_experiment(knowledge_base, trials: int, strategies: list[str]) -> dict:
    """Run the paper's segmentation experiment on the paper home; print and return it."""
    from esni_eval.exploration_experiment import parse_mas
    from esni_eval.segmentation_experiment import (format_table, run_experiment,
                                                   summary_rows, TABLE_MAS)
    from esni_segmentation.segmentation import kind
    from esni_sim.world import World
    home = load_home('paper', knowledge_base)
    world = World(home, knowledge_base)
    mas_values = parse_mas('50:2000:50')
    methods = list(METHODS)
    start = time.perf_counter()
    rows = run_experiment(world, home, knowledge_base, strategies, methods, trials,
                          mas_values, lambda method: {})
    seconds = time.perf_counter() - start
    summary = summary_rows(rows)
    print(f'experiment on paper: {trials} trials x {len(mas_values)} MAS, {seconds:.1f} s')
    print(format_table(summary, mas_values))
    keep = ('strategy', 'method', 'mas', 'trials', 'recognised_mean', 'recognised_min',
            'recognised_max', 'accuracy_mean', 'accuracy_min', 'accuracy_max')
    return {'home': 'paper', 'data_set': 'development', 'trials': trials,
            'strategies': strategies, 'methods': methods, 'mas': mas_values,
            'table_mas': list(TABLE_MAS),
            'sections_truth': len({kind(name) for name in home.section_names}),
            'seconds': seconds,
            'summary': [{key: row[key] for key in keep} for row in summary]}


if __name__ == '__main__':
    sys.exit(main())
