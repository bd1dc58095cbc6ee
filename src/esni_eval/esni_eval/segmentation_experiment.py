"""
The paper's segmentation experiment: sections recognised (and accuracy) against MAS.

``./esni experiment segmentation [--trials 20] [--mas 50:2000:50] [--home paper]
[--strategy walking_value] [--method voting,rooms] [--out out/]``

For every strategy and trial (seed = trial number) the simulated robot explores once, up to
the largest MAS; ``explore(..., on_step=...)`` snapshots the agent's map and object memory
after exactly MAS steps for every MAS value. A run of K steps is the first K steps of a
longer one (the strategy never sees the budget), so each snapshot is what a run with
``max_steps = MAS`` would end with. A run that ends early (exploration complete) keeps its
final memory for the larger MAS. Every snapshot is segmented with every method and scored
like ``esni evaluate segmentation`` (``evaluation.score``): accuracy over the free cells with
a ground-truth section (unknown and unlabelled cells count as wrong) and sections recognised
(ground-truth kinds with IoU >= 0.5).
"""

import argparse
from dataclasses import dataclass
import pathlib
import sys
import time
from typing import Any, Callable, Optional, Sequence

from esni_core.knowledge import KnowledgeBase, load_knowledge_base
from esni_core.reports import module_main
# One MAS syntax and CSV format for both experiments: the exploration experiment's.
from esni_eval.exploration_experiment import parse_mas, write_csv
from esni_eval.segmentation_evaluation import add_method_arguments, method_params
from esni_segmentation.scoring import IOU_THRESHOLD, score
from esni_segmentation.segmentation import kind, METHODS, segment
import numpy as np

TABLE_MAS = (50, 100, 250, 500, 750, 1000, 1250, 1600, 2000)


@dataclass
class Snapshot:
    """The agent's map and object memory after ``steps`` moves."""

    steps: int
    occupancy: np.ndarray
    objects: list


def exploration_snapshots(world: Any, strategy: str, seed: int,
                          mas_values: Sequence[int]) -> dict[int, Snapshot]:
    """
    Explore once up to ``max(mas_values)``; return the memory after each MAS.

    :raises ValueError: for an unknown strategy.
    """
    from esni_explorer.exploration import explore
    from esni_explorer.strategies import make_strategy
    wanted = set(mas_values)
    snapshots: dict[int, Snapshot] = {}

    def on_step(step: int, memory, result) -> bool:
        if step in wanted:
            snapshots[step] = Snapshot(step, np.array(memory.occupancy, copy=True),
                                       list(memory.objects.values()))
        return False

    world.reset()
    result = explore(world, make_strategy(strategy, seed), max(mas_values), on_step=on_step)
    final = Snapshot(result.steps, np.array(result.memory.occupancy, copy=True),
                     list(result.memory.objects.values()))
    # Every MAS up to the run's length was snapshotted; larger ones keep the final memory.
    return {mas: snapshots.get(mas, final) for mas in mas_values}


def trial_rows(home: Any, knowledge_base: KnowledgeBase, snapshots: dict[int, Snapshot],
               strategy: str, trial: int, methods: Sequence[str],
               params: Callable[[str], dict], iou_threshold: float = IOU_THRESHOLD
               ) -> list[dict]:
    """Return one row per MAS and method: the score of the snapshot's segmentation."""
    rows = []
    cache: dict[tuple[int, str], dict] = {}
    for mas, snapshot in snapshots.items():
        for method in methods:
            key = (id(snapshot), method)
            if key not in cache:
                segmentation = segment(method, snapshot.occupancy, snapshot.objects,
                                       knowledge_base, resolution=home.resolution,
                                       **params(method))
                result = score(segmentation, home, knowledge_base, iou_threshold)
                cache[key] = {
                    'steps': snapshot.steps,
                    'known_fraction': float(np.mean(snapshot.occupancy >= 0)),
                    'objects_known': len(snapshot.objects),
                    'sections_predicted': len({kind(n) for n in segmentation.names}),
                    'sections_recognised': result.sections_recognised,
                    'accuracy': result.accuracy}
            rows.append({'strategy': strategy, 'method': method, 'trial': trial, 'mas': mas,
                         **cache[key]})
    return rows


def summary_rows(rows: list[dict]) -> list[dict]:
    """Return one row per strategy, method and MAS: mean, std, min, max over the trials."""
    groups: dict[tuple[str, str, int], list[dict]] = {}
    for row in rows:
        groups.setdefault((row['strategy'], row['method'], row['mas']), []).append(row)
    summary = []
    for (strategy, method, mas), members in groups.items():
        recognised = np.array([r['sections_recognised'] for r in members], dtype=float)
        accuracy = np.array([r['accuracy'] for r in members])
        summary.append({
            'strategy': strategy, 'method': method, 'mas': mas, 'trials': len(members),
            'recognised_mean': recognised.mean(), 'recognised_std': recognised.std(),
            'recognised_min': recognised.min(), 'recognised_max': recognised.max(),
            'accuracy_mean': accuracy.mean(), 'accuracy_std': accuracy.std(),
            'accuracy_min': accuracy.min(), 'accuracy_max': accuracy.max(),
            'predicted_mean': float(np.mean([r['sections_predicted'] for r in members])),
            'known_mean': float(np.mean([r['known_fraction'] for r in members]))})
    return summary


def plot(path: pathlib.Path, summary: list[dict], home: str, sections: int,
         trials: int) -> None:
    """Draw sections recognised and accuracy vs MAS (mean line, min-max band)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    series = list(dict.fromkeys((r['strategy'], r['method']) for r in summary))
    for axis, measure, title, scale in (
            (axes[0], 'recognised', 'sections recognised (IoU >= 0.5)', 1.0),
            (axes[1], 'accuracy', 'cell accuracy (unknown cells count as wrong)', 100.0)):
        for strategy, method in series:
            mine = sorted((r for r in summary
                           if r['strategy'] == strategy and r['method'] == method),
                          key=lambda r: r['mas'])
            mas = [r['mas'] for r in mine]
            line, = axis.plot(mas, [scale * r[f'{measure}_mean'] for r in mine],
                              label=f'{method} / {strategy}', linewidth=1.8)
            axis.fill_between(mas, [scale * r[f'{measure}_min'] for r in mine],
                              [scale * r[f'{measure}_max'] for r in mine],
                              color=line.get_color(), alpha=0.15, linewidth=0)
        axis.set_title(title)
        axis.set_xlabel('maximum allowed steps (MAS)')
        axis.grid(alpha=0.3)
        axis.legend(loc='lower right', fontsize=8)
    axes[0].set_ylabel('sections')
    axes[0].set_ylim(0, sections + 0.3)
    axes[1].set_ylabel('accuracy [%]')
    axes[1].set_ylim(0, 102)
    figure.suptitle(f'Segmentation of home {home!r} vs MAS ({sections} ground-truth section '
                    f'kinds; mean and min-max of {trials} trials)')
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def format_table(summary: list[dict], mas_values: Sequence[int]) -> str:
    """Return the short table: mean sections recognised (accuracy %) at a few MAS values."""
    shown = [m for m in TABLE_MAS if m in mas_values]
    if len(shown) < 3:   # a custom MAS list: about nine evenly spaced values of it
        values = sorted(mas_values)
        shown = sorted({values[round(i * (len(values) - 1) / 8)] for i in range(9)})
    series = list(dict.fromkeys((r['strategy'], r['method']) for r in summary))
    index = {(r['strategy'], r['method'], r['mas']): r for r in summary}
    width = max(18, *(len(f'{m}/{s}') + 2 for s, m in series))
    lines = ['mean sections recognised (mean accuracy %)',
             f'{"MAS":>6}  ' + ''.join(f'{m + "/" + s:>{width}}' for s, m in series)]
    for mas in shown:
        cells = [f'{index[(s, m, mas)]["recognised_mean"]:4.2f} '
                 f'({100 * index[(s, m, mas)]["accuracy_mean"]:5.1f})' for s, m in series]
        lines.append(f'{mas:>6}  ' + ''.join(f'{c:>{width}}' for c in cells))
    return '\n'.join(lines)


def parse_list(text: str, option: str, known: Optional[Sequence[str]] = None) -> list[str]:
    """
    Return the names of a comma list (``all`` = every known name).

    :raises ValueError: naming an unknown name and the known ones.
    """
    if known is not None and text.strip() == 'all':
        return list(known)
    names = list(dict.fromkeys(n.strip() for n in text.split(',') if n.strip()))
    if not names:
        raise ValueError(f'{option} {text!r} names nothing')
    for name in names:
        if known is not None and name not in known:
            raise ValueError(f'{option}: unknown {name!r} (known: {", ".join(known)})')
    return names


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``esni experiment segmentation``."""
    parser.add_argument('--trials', type=int, default=20,
                        help='seeded trials per MAS (trial t uses seed t; default 20)')
    parser.add_argument('--mas', default='50:2000:50',
                        help='MAS values: START:STOP:STEP inclusive or a comma list '
                             '(default 50:2000:50)')
    parser.add_argument('--home', default='paper',
                        help='built-in home name or home file with ground-truth sections '
                             '(default paper)')
    parser.add_argument('--strategy', default='walking_value',
                        help='exploration strategies, a comma list or all (default '
                             'walking_value, the strategy of the paper)')
    parser.add_argument('--method', default='voting,rooms',
                        help='segmentation methods, a comma list (default voting,rooms)')
    parser.add_argument('--sensor-radius', type=float, default=3.0,
                        help='Euclidean sensing radius [cells] (default 3)')
    add_method_arguments(parser)
    parser.add_argument('--out', default='out', help='output directory (default out/)')


def _progress(done: int, total: int, started: float) -> None:
    elapsed = time.monotonic() - started
    left = elapsed / done * (total - done) if done else 0.0
    sys.stderr.write(f'\r[segmentation] trial runs {done}/{total}, {elapsed:.0f} s '
                     f'(about {left:.0f} s left)   ')
    if done == total:
        sys.stderr.write('\n')
    sys.stderr.flush()


def run_experiment(world: Any, home: Any, knowledge_base: KnowledgeBase,
                   strategies: Sequence[str], methods: Sequence[str], trials: int,
                   mas_values: Sequence[int], params: Callable[[str], dict],
                   iou_threshold: float = IOU_THRESHOLD,
                   progress: Optional[Callable[[int, int], None]] = None) -> list[dict]:
    """Return the per-trial rows for every strategy, trial (seed = trial), MAS and method."""
    rows = []
    done, total = 0, len(strategies) * trials
    for strategy in strategies:
        for trial in range(trials):
            snapshots = exploration_snapshots(world, strategy, trial, mas_values)
            rows += trial_rows(home, knowledge_base, snapshots, strategy, trial, methods,
                               params, iou_threshold)
            done += 1
            if progress is not None:
                progress(done, total)
    return rows


def run(args: argparse.Namespace) -> int:
    """Run ``esni experiment segmentation``; return the exit code (2 on bad options)."""
    from esni_core.home_io import load_home
    from esni_explorer.strategies import STRATEGIES
    from esni_sim.world import World
    try:
        mas_values = parse_mas(args.mas)
        strategies = parse_list(args.strategy, '--strategy', STRATEGIES)
        methods = parse_list(args.method, '--method', METHODS)
        if args.trials < 1:
            raise ValueError(f'--trials {args.trials}: need at least 1')
        knowledge_base = load_knowledge_base()
        home = load_home(args.home, knowledge_base)
        if not (home.sections >= 0).any():
            raise ValueError(f'home {args.home} has no ground-truth sections')
        world = World(home, knowledge_base, sensor_radius=args.sensor_radius)
    except ValueError as error:
        print(f'esni experiment segmentation: {error}', file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    rows = run_experiment(world, home, knowledge_base, strategies, methods, args.trials,
                          mas_values, lambda method: method_params(args, method),
                          args.iou_threshold,
                          lambda done, total: _progress(done, total, started))
    elapsed = time.monotonic() - started
    summary = summary_rows(rows)
    stem = f'segmentation_{pathlib.Path(args.home).stem}'
    write_csv(out / f'{stem}.csv', summary)
    write_csv(out / f'{stem}_trials.csv', rows)
    sections = len({kind(name) for name in home.section_names})
    plot(out / f'{stem}.png', summary, home.name, sections, args.trials)
    print(f'home {home.name}: {sections} ground-truth section kinds; {args.trials} trials x '
          f'{len(mas_values)} MAS values ({min(mas_values)}..{max(mas_values)}), one run per '
          f'trial snapshotted at every MAS; {len(methods)} methods; {elapsed:.1f} s')
    print(format_table(summary, mas_values))
    print(f'wrote {out / (stem + ".csv")}, {out / (stem + "_trials.csv")}, '
          f'{out / (stem + ".png")}')
    return 0


def main(argv: Optional[list[str]] = None) -> int:
    """Run the experiment as ``python -m esni_eval.segmentation_experiment``."""
    return module_main('esni experiment segmentation', __doc__, add_arguments, run, argv)


if __name__ == '__main__':
    sys.exit(main())
