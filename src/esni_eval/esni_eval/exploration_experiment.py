"""
The paper's exploration experiment: coverage against the maximum allowed steps (MAS).

``./esni experiment exploration [--trials 20] [--mas 50:2000:50] [--home paper]
[--strategy all] [--out out/] [--through-ros N]``

For every strategy and trial (seed = trial number) one run is made up to the largest MAS,
and the coverage at each MAS is read from it. That equals separate runs with
``max_steps = MAS``: a strategy is deterministic given its seed and what it observes and
never sees the step budget, and the world is deterministic, so a run of K steps is exactly
the first K steps of a longer run (``test_experiment.py`` checks it). A run that ends early
(exploration complete) keeps its final coverage for the larger MAS values.

Coverage is measured against the truth, for evaluation only: *visited* = walkable cells
reachable from the spawn that the robot stood on (the paper's measure), *seen* = those cells
known free in the robot's map.
"""

import argparse
import csv
from dataclasses import dataclass
import math
import pathlib
import sys
import time
from typing import Any, Callable, Optional, Sequence

from esni_core.grid import bfs_distances, Cell
from esni_explorer.exploration import ExplorationResult, explore
from esni_explorer.strategies import make_strategy, STRATEGIES
import numpy as np

PAPER_POINTS = ((750, 0.80), (1600, 1.00))  # (MAS, visited fraction) read from the paper
TABLE_MAS = (50, 100, 250, 500, 750, 1000, 1250, 1600, 2000)
ROS_MAS = (50, 200, 750)  # MAS values checked through the real nodes by --through-ros


@dataclass
class CoverageRun:
    """One run with its coverage after every step (index = step)."""

    strategy: str
    seed: int
    walkable_cells: int            # N: walkable cells reachable from the spawn
    visited: list[int]             # reachable cells visited after step i [cells]
    seen: list[int]                # reachable cells known free after step i [cells]
    objects: list[int]             # objects remembered after step i
    result: ExplorationResult

    def at(self, series: list[int], mas: int) -> int:
        """Return the value of ``series`` after ``mas`` steps (the last one if it ended)."""
        return series[min(mas, len(series) - 1)]

    def visited_at(self, mas: int) -> float:
        """Return the visited fraction after ``mas`` steps [0-1]."""
        return self.at(self.visited, mas) / self.walkable_cells

    def seen_at(self, mas: int) -> float:
        """Return the seen fraction after ``mas`` steps [0-1]."""
        return self.at(self.seen, mas) / self.walkable_cells

    def steps_to(self, series: list[int], fraction: float) -> Optional[int]:
        """Return the first step at which ``series`` reaches ``fraction`` of N, or None."""
        need = math.ceil(fraction * self.walkable_cells - 1e-9)
        for index, value in enumerate(series):
            if value >= need:
                return index
        return None


def reachable_cells(world: Any) -> np.ndarray:
    """Return the bool mask of the walkable cells reachable from the robot's cell (truth)."""
    return bfs_distances(np.asarray(world.walkable, dtype=bool), world.robot) >= 0


def coverage_run(world: Any, strategy: str, seed: int, max_steps: int,
                 reachable: Optional[np.ndarray] = None) -> CoverageRun:
    """Reset ``world``, explore it with ``strategy`` seeded ``seed``; record every step."""
    world.reset()
    reachable = reachable_cells(world) if reachable is None else reachable
    visited: list[int] = []
    seen: list[int] = []
    objects: list[int] = []
    visited_mask = np.zeros(reachable.shape, dtype=bool)
    count = [0]

    def record(step: int, memory, result) -> bool:
        x, y = memory.robot
        if reachable[y, x] and not visited_mask[y, x]:
            visited_mask[y, x] = True
            count[0] += 1
        visited.append(count[0])
        seen.append(int(np.count_nonzero(memory.occupancy[reachable] == 0)))
        objects.append(len(memory.objects))
        return False

    result = explore(world, make_strategy(strategy, seed), max_steps, on_step=record)
    return CoverageRun(strategy, seed, int(reachable.sum()), visited, seen, objects, result)


def parse_mas(text: str) -> list[int]:
    """
    Parse ``START:STOP:STEP`` (inclusive) or a comma list into MAS values.

    :raises ValueError: naming the text and the accepted forms.
    """
    try:
        if ':' in text:
            start, stop, step = (int(v) for v in text.split(':'))
            if step <= 0 or start < 0 or stop < start:
                raise ValueError
            values = list(range(start, stop + 1, step))
        else:
            values = sorted({int(v) for v in text.split(',') if v.strip()})
    except ValueError:
        raise ValueError(f'--mas {text!r}: use START:STOP:STEP (e.g. 50:2000:50) or a comma '
                         f'list (e.g. 50,750,1600) of steps >= 0') from None
    if not values or min(values) < 0:
        raise ValueError(f'--mas {text!r} gives no MAS values >= 0')
    return values


def run_experiment(make_world: Callable[[], Any], strategies: Sequence[str], trials: int,
                   mas_values: Sequence[int],
                   progress: Optional[Callable[[int, int], None]] = None
                   ) -> dict[str, list[CoverageRun]]:
    """Return the coverage runs per strategy (trial t seeded t), each up to max(MAS)."""
    world = make_world()
    reachable = reachable_cells(world)
    longest = max(mas_values)
    runs: dict[str, list[CoverageRun]] = {}
    done, total = 0, len(strategies) * trials
    for name in strategies:
        runs[name] = []
        for trial in range(trials):
            runs[name].append(coverage_run(world, name, trial, longest, reachable))
            done += 1
            if progress is not None:
                progress(done, total)
    return runs


def summary_rows(runs: dict[str, list[CoverageRun]], mas_values: Sequence[int]) -> list[dict]:
    """Return one row per strategy and MAS: mean, std, min and max of both coverages."""
    rows = []
    for name, trials in runs.items():
        for mas in mas_values:
            visited = np.array([r.visited_at(mas) for r in trials])
            seen = np.array([r.seen_at(mas) for r in trials])
            rows.append({'strategy': name, 'mas': mas, 'trials': len(trials),
                         'visited_mean': visited.mean(), 'visited_std': visited.std(),
                         'visited_min': visited.min(), 'visited_max': visited.max(),
                         'seen_mean': seen.mean(), 'seen_std': seen.std(),
                         'seen_min': seen.min(), 'seen_max': seen.max()})
    return rows


def write_csv(path: pathlib.Path, rows: list[dict]) -> None:
    """Write dict rows (floats to 4 decimals) as a CSV file with a header."""
    with open(path, 'w', newline='') as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f'{v:.4f}' if isinstance(v, float) else v)
                             for k, v in row.items()})


def trial_rows(runs: dict[str, list[CoverageRun]], mas_values: Sequence[int]) -> list[dict]:
    """Return one row per strategy, trial and MAS."""
    rows = []
    for name, trials in runs.items():
        for run in trials:
            for mas in mas_values:
                rows.append({'strategy': name, 'trial': run.seed, 'mas': mas,
                             'steps': min(mas, len(run.visited) - 1),
                             'visited_fraction': run.visited_at(mas),
                             'seen_fraction': run.seen_at(mas),
                             'objects_found': run.at(run.objects, mas),
                             'walkable_cells': run.walkable_cells})
    return rows


def plot(path: pathlib.Path, rows: list[dict], home: str, walkable_cells: int,
         trials: int) -> None:
    """Draw visited and seen coverage vs MAS (mean line, min-max band) per strategy."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    for axis, measure, title in ((axes[0], 'visited', "cells visited (the paper's measure)"),
                                 (axes[1], 'seen', 'cells seen (known free)')):
        for name in dict.fromkeys(r['strategy'] for r in rows):
            mine = [r for r in rows if r['strategy'] == name]
            mas = [r['mas'] for r in mine]
            mean = [100 * r[f'{measure}_mean'] for r in mine]
            line, = axis.plot(mas, mean, label=name, linewidth=1.8)
            axis.fill_between(mas, [100 * r[f'{measure}_min'] for r in mine],
                              [100 * r[f'{measure}_max'] for r in mine],
                              color=line.get_color(), alpha=0.2, linewidth=0)
        if measure == 'visited':
            axis.plot([p[0] for p in PAPER_POINTS], [100 * p[1] for p in PAPER_POINTS], 'k*',
                      markersize=12, label='paper: 80 % at MAS 750, 100 % at ~1600')
        axis.set_title(title)
        axis.set_xlabel('maximum allowed steps (MAS)')
        axis.grid(alpha=0.3)
        axis.set_ylim(0, 102)
        axis.legend(loc='lower right', fontsize=8)
    axes[0].set_ylabel('coverage of reachable walkable cells [%]')
    figure.suptitle(f'Exploration of home {home!r} (N = {walkable_cells} walkable cells; '
                    f'mean and min-max of {trials} trials)')
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def format_table(runs: dict[str, list[CoverageRun]], mas_values: Sequence[int]) -> str:
    """Return the short table: mean visited (seen) % per strategy at a few MAS values."""
    shown = [m for m in TABLE_MAS if m in mas_values] or list(mas_values)[:9]
    names = list(runs)
    width = max(len(n) for n in names) + 2
    lines = ['mean coverage, visited % (seen %)',
             f'{"MAS":>6}  ' + ''.join(f'{n:>{max(width, 16)}}' for n in names)]
    for mas in shown:
        cells = []
        for name in names:
            visited = np.mean([r.visited_at(mas) for r in runs[name]]) * 100
            seen = np.mean([r.seen_at(mas) for r in runs[name]]) * 100
            cells.append(f'{visited:6.1f} ({seen:5.1f})')
        lines.append(f'{mas:>6}  ' + ''.join(f'{c:>{max(width, 16)}}' for c in cells))
    lines.append('mean steps to 80 % / 100 % visited (- if not reached in every trial):')
    for name in names:
        parts = []
        for fraction in (0.8, 1.0):
            steps = [r.steps_to(r.visited, fraction) for r in runs[name]]
            parts.append('-' if None in steps else f'{np.mean(steps):.0f}')
        lines.append(f'  {name:<{width}} {parts[0]:>6} / {parts[1]:>6}')
    return '\n'.join(lines)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the experiment's options to ``parser``."""
    parser.add_argument('--trials', type=int, default=20, help='seeded trials per MAS '
                        '(trial t uses seed t; default 20)')
    parser.add_argument('--mas', default='50:2000:50', help='MAS values: START:STOP:STEP '
                        'inclusive or a comma list (default 50:2000:50)')
    parser.add_argument('--home', default='paper', help='built-in home name or home file '
                        '(default paper)')
    parser.add_argument('--strategy', default='all', help='a strategy, a comma list or all '
                        f'({", ".join(STRATEGIES)}; default all)')
    parser.add_argument('--sensor-radius', type=float, default=3.0,
                        help='Euclidean sensing radius [cells] (default 3)')
    parser.add_argument('--out', default='out', help='output directory (default out/)')
    parser.add_argument('--through-ros', type=int, default=0, metavar='N',
                        help='also run N trials x MAS ' + ','.join(map(str, ROS_MAS))
                        + ' through sim_node and explorer_node and check they match the '
                        'direct run step for step')


def parse_strategies(text: str) -> list[str]:
    """
    Return the strategies named by ``all`` or a comma list.

    :raises ValueError: naming an unknown strategy and the known ones.
    """
    if text.strip() == 'all':
        return list(STRATEGIES)
    names = [n.strip() for n in text.split(',') if n.strip()]
    for name in names:
        make_strategy(name)
    if not names:
        raise ValueError(f'--strategy {text!r} names no strategy')
    return names


def _progress(done: int, total: int) -> None:
    sys.stderr.write(f'\r[exploration] trial runs {done}/{total}')
    if done == total:
        sys.stderr.write('\n')
    sys.stderr.flush()


def run(args: argparse.Namespace) -> int:
    """Run the experiment; return the exit code (1 on a ROS mismatch, 2 on bad options)."""
    from esni_sim.world import World
    try:
        mas_values = parse_mas(args.mas)
        strategies = parse_strategies(args.strategy)
        if args.trials < 1:
            raise ValueError(f'--trials {args.trials}: need at least 1')
        world = World.load(args.home, sensor_radius=args.sensor_radius)
    except ValueError as error:
        print(f'esni experiment exploration: {error}', file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    runs = run_experiment(lambda: world, strategies, args.trials, mas_values, _progress)
    elapsed = time.monotonic() - started
    stem = f'exploration_{pathlib.Path(args.home).stem}'
    rows = summary_rows(runs, mas_values)
    walkable_cells = next(iter(runs.values()))[0].walkable_cells
    write_csv(out / f'{stem}.csv', rows)
    write_csv(out / f'{stem}_trials.csv', trial_rows(runs, mas_values))
    plot(out / f'{stem}.png', rows, args.home, walkable_cells, args.trials)
    print(f'home {args.home}: N = {walkable_cells} walkable cells reachable from the spawn; '
          f'{args.trials} trials x {len(mas_values)} MAS values '
          f'({min(mas_values)}..{max(mas_values)}), one run per trial read at every MAS; '
          f'{elapsed:.1f} s')
    print(format_table(runs, mas_values))
    print(f'wrote {out / (stem + ".csv")}, {out / (stem + "_trials.csv")}, '
          f'{out / (stem + ".png")}')
    if args.through_ros > 0:
        from esni_eval.exploration_ros_check import check_through_ros
        ok = check_through_ros(args.home, strategies, args.through_ros, ROS_MAS,
                               args.sensor_radius, runs)
        return 0 if ok else 1
    return 0


def trajectory_prefix(run: CoverageRun, mas: int) -> list[Cell]:
    """Return the trajectory of the first ``mas`` steps of a run."""
    return run.result.trajectory[:mas + 1]
