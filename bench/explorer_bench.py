"""
Measure the exploration strategies on every built-in home.

Usage: source env.sh && python3 bench/explorer_bench.py [--seeds 20] [--homes paper,flat,house]
       [--strategies walking_value,nearest_unvisited,frontier] [--sensor-radius 3]
Runs from the sources (every src/* package goes first on the path, as tools/dev-pytest does).
For each home and strategy, runs seeds 0..S-1 until the strategy is done or 20 x N steps
(N = walkable cells reachable from the spawn) and prints N, the mean steps to 80 % and to
100 % of N visited and seen, the ratio of the mean steps to 100 % visited to N (the lower
bound is about N - 1; the target for the best strategy is <= 1.10), the worst seed's ratio,
and steps per second of the whole loop (strategy + World + memory).

``--write [FILE]`` also writes every figure, with the per-seed steps to 100 % visited and
the mean visited and seen coverage after each MAS of the paper's experiment table (read
from the same runs: a run of K steps is the first K steps of a longer one), to a JSON result
file (default ``bench/results/explorer.json``, the file ``./esni report`` renders into the
READMEs; format: ``esni_bringup.report``). The built-in homes are the ``development`` data
set. The full run takes 3-4.5 minutes on 2 shared cores (load 5-7); every run is full size.
"""

import argparse
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES
from result_file import add_write_argument, write_result  # noqa: E402


def result_row(home: str, figures: dict, data_set: str) -> dict:
    """Return the figures of one home and strategy for the result file (runs summarised)."""
    from esni_eval.exploration_experiment import TABLE_MAS
    runs = figures['runs']
    row = {'home': home, 'data_set': data_set,
           **{key: value for key, value in figures.items() if key not in ('runs', 'home')}}
    row['steps_to_100_visited_each'] = [r.steps_to(r.visited, 1.0) for r in runs]
    row['visited_at_mas'] = {str(mas): sum(r.visited_at(mas) for r in runs) / len(runs)
                             for mas in TABLE_MAS}
    row['seen_at_mas'] = {str(mas): sum(r.seen_at(mas) for r in runs) / len(runs)
                          for mas in TABLE_MAS}
    return row


def main() -> int:
    """Print the table; return 0."""
    from esni_core.homes import BUILTIN_HOMES
    from esni_core.knowledge import load_knowledge_base
    from esni_eval.exploration_evaluation import evaluate
    from esni_explorer.strategies import STRATEGIES
    from esni_sim.world import World
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--seeds', type=int, default=20)
    parser.add_argument('--homes', default=','.join(BUILTIN_HOMES))
    parser.add_argument('--strategies', default=','.join(STRATEGIES))
    parser.add_argument('--sensor-radius', type=float, default=3.0)
    add_write_argument(parser, 'explorer')
    args = parser.parse_args()
    started = time.perf_counter()
    rows = []
    kb = load_knowledge_base()

    def fmt(value, width=8):
        return f'{"-":>{width}}' if value is None else f'{value:>{width}.1f}'

    print(f'{args.seeds} seeds per home and strategy, sensor radius {args.sensor_radius:g} '
          f'cells, cap 20 x N steps; means over the seeds (- = not reached by every seed)')
    print(f'{"home":<7}{"strategy":<19}{"N":>6}{"80%vis":>8}{"100%vis":>8}{"ratio":>7}'
          f'{"worst":>7}{"80%seen":>8}{"100%seen":>9}{"steps/s":>9}')
    for home in args.homes.split(','):
        world = World.load(home, kb, sensor_radius=args.sensor_radius)
        for name in args.strategies.split(','):
            figures = evaluate(world, name, args.seeds, keep_runs=True)
            n = figures['walkable_cells']
            ratio = figures['ratio_100_visited_to_n']
            worst = figures['worst_ratio_100_visited']
            print(f'{home:<7}{name:<19}{n:>6}{fmt(figures["steps_to_80_visited"])}'
                  f'{fmt(figures["steps_to_100_visited"])}'
                  f'{"-" if ratio is None else f"{ratio:.3f}":>7}'
                  f'{"-" if worst is None else f"{worst:.3f}":>7}'
                  f'{fmt(figures["steps_to_80_seen"])}{fmt(figures["steps_to_100_seen"], 9)}'
                  f'{figures["steps_per_second"]:>9.0f}', flush=True)
            rows.append(result_row(home, figures, 'development' if home in BUILTIN_HOMES
                                   else 'other'))
    if args.write:
        write_results(args.write, args, rows, time.perf_counter() - started)
    return 0


def write_results(path: str, args: argparse.Namespace, rows: list[dict],
                  seconds: float) -> None:
    """Write the result file (format: ``esni_bringup.report``)."""
    arguments = {'seeds': args.seeds, 'homes': args.homes.split(','),
                 'strategies': args.strategies.split(','), 'sensor_radius': args.sensor_radius}
    command = (f'python3 bench/explorer_bench.py --seeds {args.seeds} --homes {args.homes} '
               f'--strategies {args.strategies} --sensor-radius {args.sensor_radius:g} --write')
    write_result(path, 'bench/explorer_bench.py', command, arguments, seconds,
                 sorted({row['data_set'] for row in rows}), {'results': rows})


if __name__ == '__main__':
    sys.exit(main())
