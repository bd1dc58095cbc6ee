"""
How fast a strategy covers a home: ``./esni evaluate exploration``.

``./esni evaluate exploration --home H --strategy S [--seeds 20] [--sensor-radius R]
[--json]``.

For each seed the strategy explores the home until it is done or a cap of 20 x N steps
(N = walkable cells reachable from the spawn). Printed: N, the mean steps to 80 % and to
100 % of N visited and seen (known free), the mean objects found (of the objects the robot
could see), and the run times. A mean is null (``-`` in text) unless every seed reached the
mark within the cap. Coverage is measured against the truth, for evaluation only.
"""

import argparse
import json
import sys
import time
from typing import Optional

from esni_eval.exploration_experiment import coverage_run, CoverageRun, reachable_cells
from esni_explorer.strategies import DEFAULT_STRATEGY, make_strategy, STRATEGIES
import numpy as np

CAP_FACTOR = 20  # step cap = CAP_FACTOR x walkable cells


def mean_steps(runs: list[CoverageRun], measure: str, fraction: float) -> Optional[float]:
    """Return the mean steps to reach ``fraction`` of N, or None unless every run did."""
    steps = [r.steps_to(getattr(r, measure), fraction) for r in runs]
    return None if not steps or None in steps else float(np.mean(steps))


def evaluate(world, strategy: str, seeds: int, keep_runs: bool = False) -> dict:
    """Explore ``world`` with ``strategy`` for seeds 0..seeds-1; return the figures."""
    reachable = reachable_cells(world)
    walkable = int(reachable.sum())
    cap = CAP_FACTOR * walkable
    started = time.perf_counter()
    runs = [coverage_run(world, strategy, seed, cap, reachable) for seed in range(seeds)]
    elapsed = time.perf_counter() - started
    total_steps = sum(len(r.visited) - 1 for r in runs)
    to_100 = mean_steps(runs, 'visited', 1.0)
    each_100 = [r.steps_to(r.visited, 1.0) for r in runs]
    figures = {
        'home': world.source or world.home.name,
        'strategy': strategy,
        'seeds': seeds,
        'sensor_radius': world.sensor_radius,
        'walkable_cells': walkable,
        'walkable_cells_total': int(np.count_nonzero(world.walkable)),
        'cap_steps': cap,
        'steps_to_80_visited': mean_steps(runs, 'visited', 0.8),
        'steps_to_100_visited': to_100,
        'steps_to_80_seen': mean_steps(runs, 'seen', 0.8),
        'steps_to_100_seen': mean_steps(runs, 'seen', 1.0),
        'ratio_100_visited_to_n': None if to_100 is None else to_100 / walkable,
        'worst_ratio_100_visited': None if None in each_100 else max(each_100) / walkable,
        'complete_runs': sum(r.result.complete for r in runs),
        'steps_mean': float(np.mean([len(r.visited) - 1 for r in runs])),
        'objects_found': float(np.mean([r.objects[-1] for r in runs])),
        'objects_total': len(world.objects),
        'seconds': elapsed,
        'steps_per_second': total_steps / elapsed if elapsed > 0 else None,
    }
    if keep_runs:
        figures['runs'] = runs
    return figures


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the evaluation's options to ``parser``."""
    parser.add_argument('--home', default='paper', help='built-in home name or home file '
                        '(default paper)')
    parser.add_argument('--strategy', default=DEFAULT_STRATEGY,
                        help=f'one of {", ".join(STRATEGIES)} (default {DEFAULT_STRATEGY})')
    parser.add_argument('--seeds', type=int, default=20, help='runs, seeded 0..N-1 '
                        '(default 20)')
    parser.add_argument('--sensor-radius', type=float, default=3.0,
                        help='Euclidean sensing radius [cells] (default 3)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def _fmt(value: Optional[float], n: int) -> str:
    return '-' if value is None else f'{value:.1f}  ({value / n:.3f} x N)'


def run(args: argparse.Namespace) -> int:
    """Run the evaluation and print it; return the exit code (2 on bad options)."""
    from esni_sim.world import World
    try:
        make_strategy(args.strategy)
        if args.seeds < 1:
            raise ValueError(f'--seeds {args.seeds}: need at least 1')
        world = World.load(args.home, sensor_radius=args.sensor_radius)
    except ValueError as error:
        print(f'esni evaluate exploration: {error}', file=sys.stderr)
        return 2
    figures = evaluate(world, args.strategy, args.seeds)
    if args.json:
        print(json.dumps(figures))
        return 0
    n = figures['walkable_cells']
    print(f'home {figures["home"]}, strategy {args.strategy}, {args.seeds} seeds, sensor '
          f'radius {args.sensor_radius:g} cells, cap {figures["cap_steps"]} steps')
    print(f'  walkable cells (reachable from the spawn) N = {n}'
          + (f' (of {figures["walkable_cells_total"]} walkable)'
             if figures['walkable_cells_total'] != n else ''))
    print(f'  mean steps to  80 % visited: {_fmt(figures["steps_to_80_visited"], n)}')
    print(f'  mean steps to 100 % visited: {_fmt(figures["steps_to_100_visited"], n)}')
    print(f'  mean steps to  80 % seen:    {_fmt(figures["steps_to_80_seen"], n)}')
    print(f'  mean steps to 100 % seen:    {_fmt(figures["steps_to_100_seen"], n)}')
    print(f'  objects found: {figures["objects_found"]:.1f} of {figures["objects_total"]} '
          f'(mean at the end); {figures["complete_runs"]}/{args.seeds} runs complete')
    print(f'  {figures["seconds"]:.2f} s, {figures["steps_per_second"]:.0f} steps/s')
    return 0
