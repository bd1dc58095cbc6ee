"""
Measure the planners: success rate, path length ratio to optimal, planning time.

Usage: source env.sh && python3 bench/navigation_bench.py [--pairs N] [--grid-pairs N]
       [--seed S] [--size N]
Runs from the sources (every src/* package goes first on the path, as tools/dev-pytest does).
Two maps, each fully known, planned with esni (the paper's section planner, boundary points
chosen for the shortest whole route), esni_first (first-found boundary points) and astar:

- the ``paper`` home with its ground-truth sections, targets every section and every
  object (``esni_eval.navigation_evaluation``, as ``./esni evaluate navigation`` does);
- a SIZE x SIZE grid (default 400) generated with the seed: rooms with doors
  (``esni_core.synthetic.rooms_home``: rooms of at most 40 cells a side, 1-2 doors per
  wall, 2 % furniture), each room a section; targets every section (its well-inside cell)
  and random free cells.

For each: success rate over reachable pairs, mean / p95 / max ratio of the path length to
the BFS optimum, and the planning time median / p95 [ms] (one ``plan_on`` call; the section
map and graph are prepared once per map, as the node does).

``--write [FILE]`` also writes both reports to a JSON result file (default
``bench/results/navigation.json``, the file ``./esni report`` renders into the READMEs;
format: ``esni_bringup.report``). Data sets: the paper home is ``development``, the grid
``synthetic``. The full run took 5 minutes on 2 shared cores at load 7 (the A* plans on
the 400x400 grid dominate); every run is full size.
"""

import argparse
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES
from result_file import add_write_argument, write_result  # noqa: E402


def grid_home(size: int, seed: int):
    """Return the KnownHome of a generated rooms grid, and its build time [s]."""
    import numpy as np
    from esni_eval.navigation_evaluation import KnownHome
    from esni_navigator.sections import SectionLayout
    from esni_core.synthetic import rooms_home
    from esni_segmentation.graph import section_graph
    start = time.perf_counter()
    home = rooms_home(size, size, seed, max_room=40, furniture=0.02)
    walkable = home.walkable
    labels = np.where(walkable, home.labels, -1).astype(np.int16)
    graph = section_graph(labels, home.names)
    occupancy = np.where(walkable, 0, 100).astype(np.int8)
    known = KnownHome(f'rooms {size}x{size}', occupancy, walkable, labels, home.names, graph,
                      [], 'synthetic', SectionLayout(walkable, labels, home.names, graph))
    return known, time.perf_counter() - start


def grid_pairs(known, count: int, seed: int) -> list:
    """Return seeded pairs: random start, target a section or a random free cell."""
    import numpy as np
    rng = np.random.default_rng(seed)
    free = [(int(x), int(y)) for y, x in np.argwhere(known.walkable)]
    pairs = []
    for _ in range(count):
        start = free[int(rng.integers(len(free)))]
        if rng.random() < 0.5:
            pairs.append((start, ('section', known.names[int(rng.integers(len(known.names)))])))
        else:
            pairs.append((start, ('cell', free[int(rng.integers(len(free)))])))
    return pairs


def print_report(title: str, report: dict) -> None:
    """Print one map's figures."""
    print(title)
    print(f'  pairs {report["pairs"]}, reachable {report["reachable"]}')
    print(f'  {"planner":<11} {"success":>8} {"ratio mean":>10} {"p95":>6} {"max":>6} '
          f'{"optimal":>8} {"plan ms median":>15} {"p95":>8} {"fallbacks":>9}')
    for planner, summary in report['planners'].items():
        print(f'  {planner:<11} {100 * summary["success_rate"]:>7.2f}% '
              f'{summary["length_ratio_mean"]:>10.4f} {summary["length_ratio_p95"]:>6.3f} '
              f'{summary["length_ratio_max"]:>6.3f} {100 * summary["optimal_fraction"]:>7.1f}% '
              f'{summary["plan_ms"]["median"]:>15.3f} {summary["plan_ms"]["p95"]:>8.3f} '
              f'{summary["fallbacks"]:>9}')
        for failure in summary['failures']:
            print(f'    failed: {failure}')


def main() -> int:
    """Run the benchmark; print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--pairs', type=int, default=2000,
                        help='pairs on the paper home (default 2000)')
    parser.add_argument('--grid-pairs', type=int, default=200,
                        help='pairs on the generated grid (default 200)')
    parser.add_argument('--size', type=int, default=400, help='generated grid side [cells]')
    parser.add_argument('--seed', type=int, default=0, help='seed of pairs and grid')
    add_write_argument(parser, 'navigation')
    args = parser.parse_args()
    started = time.perf_counter()
    from esni_core.home_io import load_home
    from esni_core.knowledge import load_knowledge_base
    from esni_eval.navigation_evaluation import EVALUATED, evaluate_pairs, known_home, sample_pairs
    kb = load_knowledge_base()
    known = known_home(load_home('paper', kb), kb)
    report = evaluate_pairs(known, sample_pairs(known, args.pairs, args.seed), EVALUATED)
    title = (f'paper home (40x40, ground-truth sections), {args.pairs} pairs, seed '
             f'{args.seed}')
    print_report(title, report)
    cases = {'paper': {'home': 'paper', 'data_set': 'development', 'title': title,
                       'pairs': args.pairs, 'seed': args.seed, 'report': report}}
    grid, built = grid_home(args.size, args.seed)
    report = evaluate_pairs(grid, grid_pairs(grid, args.grid_pairs, args.seed), EVALUATED)
    title = (f'{grid.name} grid, seed {args.seed}: {len(grid.names)} rooms, '
             f'{grid.graph.number_of_edges()} graph edges, {int(grid.walkable.sum())} '
             f'free cells, {args.grid_pairs} pairs')
    print_report(title.replace(' free cells,', f' free cells (built in {built:.2f} s),'),
                 report)
    cases['grid'] = {'home': grid.name, 'data_set': 'synthetic', 'title': title,
                     'pairs': args.grid_pairs, 'seed': args.seed, 'build_seconds': built,
                     'report': report}
    if args.write:
        arguments = {'pairs': args.pairs, 'grid_pairs': args.grid_pairs, 'size': args.size,
                     'seed': args.seed}
        command = (f'python3 bench/navigation_bench.py --pairs {args.pairs} --grid-pairs '
                   f'{args.grid_pairs} --size {args.size} --seed {args.seed} --write')
        write_result(args.write, 'bench/navigation_bench.py', command, arguments,
                     time.perf_counter() - started, ['development', 'synthetic'], cases)
    return 0


if __name__ == '__main__':
    sys.exit(main())
