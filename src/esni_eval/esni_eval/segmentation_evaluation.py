"""
``esni evaluate segmentation``: score a segmentation against a home's ground truth.

The measures are those of ``esni_segmentation.scoring``.

Without ``--explore`` the agent knows the whole home (true occupancy, every object); with
it, the agent first explores with the simulated World and that strategy for K steps and
segments its own map and object memory.

**Label stability** (with ``--explore``): every ``--stability-every`` steps (and at the end)
the agent's map is segmented, and each map is compared with the one before. The cells
compared are those labelled in the earlier map and still known free in the later one; a
*flip* is such a cell whose section kind changed (or that lost its label: a cell labelled
for the first time is news, not a flip). ``label_flips`` is the total over the comparisons,
``flip_rate`` = flips / cells compared, summed over the comparisons.

``--homes SET`` runs every home of a set (``esni_eval.home_sets``): a row per home with the
accuracy, the worst IoU, the sections recognised and missed, then the mean, the worst and
the homes whose every true section was recognised.
"""

import argparse
from dataclasses import asdict, dataclass, field
import importlib
import sys
import time
from typing import Any, Callable, Optional

from esni_core.agent_view import full_view
from esni_core.knowledge import KnowledgeBase, load_knowledge_base
from esni_core.reports import module_main
from esni_core.room_names import kind
from esni_eval.home_sets import add_home_arguments, Column, run_home_or_set, SetTable
from esni_explorer.exploration import explore
from esni_explorer.strategies import make_strategy
from esni_segmentation.scoring import IOU_THRESHOLD, score
from esni_segmentation.segmentation import METHODS, segment
from esni_sim.world import World
import numpy as np

PROG = 'esni evaluate segmentation'
UNLABELLED = -1   # kind map: a known free cell without a section
UNKNOWN = -2      # kind map: a cell not known free (unknown, wall or furniture)


def explored_home(home: Any, knowledge_base: KnowledgeBase, strategy: str, max_steps: int,
                  seed: int = 0, sensor_radius: float = 3.0,
                  on_step: Optional[Callable[[int, Any, Any], Any]] = None
                  ) -> tuple[np.ndarray, list, Any]:
    """
    Explore ``home`` with the sim World and return (occupancy, objects, result).

    :param on_step: passed to ``explore`` (called after every move with the memory).
    :raises ValueError: for an unknown strategy or a bad parameter.
    """
    world = World(home, knowledge_base, sensor_radius=sensor_radius, seed=seed)
    result = explore(world, make_strategy(strategy, seed), max_steps, on_step=on_step)
    memory = result.memory
    return np.array(memory.occupancy, copy=True), list(memory.objects.values()), result


def kind_map(labels: np.ndarray, names: list[str], occupancy: np.ndarray,
             codes: dict[str, int]) -> np.ndarray:
    """
    Return a segmentation as a kind map for ``label_flips``: a kind code per known free cell.

    :param codes: kind -> code, shared by the maps to compare (new kinds are added).
    """
    code = np.array([codes.setdefault(kind(name), len(codes)) for name in names]
                    + [UNLABELLED], dtype=np.int16)
    return np.where(occupancy == 0, code[labels], UNKNOWN)   # label -1 takes the last code


def label_flips(earlier: np.ndarray, later: np.ndarray) -> tuple[int, int]:
    """
    Return (flips, compared) between two kind maps of the same grid (module docstring).

    Compared: the cells labelled in ``earlier`` and known free in ``later``; a flip: one of
    them whose kind code differs in ``later`` (``UNLABELLED`` included).
    """
    compared = (earlier >= 0) & (later != UNKNOWN)
    return int(np.count_nonzero(earlier[compared] != later[compared])), \
        int(np.count_nonzero(compared))


@dataclass
class LabelStability:
    """Label flips between successive segmentations of the agent's map while it explores."""

    # (occupancy, objects, the last segmentation or None) -> Segmentation
    segment_map: Callable[[np.ndarray, list, Any], Any]
    every: int                                       # [steps] between segmentations
    flips: int = 0
    compared: int = 0
    maps: int = 0
    last: Optional[np.ndarray] = None                # the last kind map
    last_segmentation: Any = None                    # what the node would remember
    last_step: int = -1
    codes: dict[str, int] = field(default_factory=dict)   # kind -> code, for every map

    def add(self, step: int, segmentation: Any, occupancy: np.ndarray) -> None:
        """Compare the segmentation of the map after ``step`` steps with the previous one."""
        kinds = kind_map(segmentation.labels, segmentation.names, occupancy, self.codes)
        if self.last is not None:
            flips, compared = label_flips(self.last, kinds)
            self.flips += flips
            self.compared += compared
        self.last, self.last_step, self.maps = kinds, step, self.maps + 1
        self.last_segmentation = segmentation

    def on_step(self, step: int, memory: Any, _result: Any) -> bool:
        """Segment the map every ``every`` steps (``explore``'s on_step); never stop."""
        if step % self.every == 0:
            objects = list(memory.objects.values())
            self.add(step, self.segment_map(memory.occupancy, objects, self.last_segmentation),
                     memory.occupancy)
        return False

    def figures(self) -> dict[str, Any]:
        """Return the report's stability figures."""
        return {'stability_every': self.every, 'stability_maps': self.maps,
                'label_flips': self.flips, 'flip_cells_compared': self.compared,
                'flip_rate': self.flips / self.compared if self.compared else 0.0}


def method_params(args: argparse.Namespace, method: str) -> dict[str, Any]:
    """Return the keyword parameters of ``method`` given on the command line."""
    if method == 'joint':
        return {'min_room_size': args.min_room_size}
    params: dict[str, Any] = {'discount': args.discount, 'sight_range': args.sight_range}
    if method == 'rooms':
        params['min_room_size'] = args.min_room_size
    return params


def add_method_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the segmentation parameters shared by evaluate and experiment."""
    parser.add_argument('--discount', type=float, default=10.0,
                        help='voting discount N for objects behind a wall (default 10)')
    parser.add_argument('--sight-range', type=float, default=64.0,
                        help='longest line of sight of the voting [cells]; 0 = unlimited '
                             '(default 64)')
    parser.add_argument('--min-room-size', type=int, default=16,
                        help='rooms and joint: smaller geometric rooms merge into a neighbour '
                             '[cells] (default 16)')
    parser.add_argument('--iou-threshold', type=float, default=IOU_THRESHOLD,
                        help='a section is recognised when its IoU reaches this (default 0.5)')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``esni evaluate segmentation``."""
    add_home_arguments(parser, 'shipped home (paper, flat, house, real/he_0b9a23c7, …) or a '
                               'home file with ground-truth section letters (default paper)')
    parser.add_argument('--method', choices=METHODS, default='joint',
                        help='segmentation method (default joint; rooms names each room on '
                             "its own; voting is the paper's)")
    parser.add_argument('--explore', metavar='STRATEGY', default=None,
                        help='explore first with this strategy (e.g. walking_value); '
                             'default: the agent knows the whole home')
    parser.add_argument('--max-steps', type=int, default=2000,
                        help='steps of exploration with --explore (MAS, default 2000)')
    parser.add_argument('--seed', type=int, default=0,
                        help='seed of the exploration strategy and sampled objects')
    parser.add_argument('--objects', choices=('home', 'sampled'), default='home',
                        help='objects of the home file, or sampled from the knowledge base '
                             'with --seed')
    parser.add_argument('--sensor-radius', type=float, default=3.0,
                        help='robot sensing radius with --explore [cells] (default 3)')
    parser.add_argument('--stability-every', type=int, default=50, metavar='N',
                        help='with --explore, segment the map every N steps and count label '
                             'flips (default 50; 0: do not)')
    add_method_arguments(parser)
    parser.add_argument('--json', action='store_true',
                        help='print one JSON object (keys accuracy, iou, sections_recognised)')


def evaluate(args: argparse.Namespace) -> dict[str, Any]:
    """
    Run the evaluation described by ``args`` and return the report as a dict.

    :raises ValueError: for a bad home, strategy or parameter.
    """
    from esni_core.home_io import load_home
    knowledge_base = load_knowledge_base()
    home = load_home(args.home, knowledge_base, seed=args.seed, objects=args.objects)
    if not (home.sections >= 0).any():
        raise ValueError(f'home {args.home} has no ground-truth sections to evaluate against')
    params = dict(method_params(args, args.method), resolution=home.resolution)
    explored: Optional[dict[str, Any]] = None
    stability = None
    if args.explore:
        if args.max_steps < 0:
            raise ValueError(f'--max-steps must be >= 0, got {args.max_steps}')
        if args.stability_every < 0:
            raise ValueError(f'--stability-every must be >= 0, got {args.stability_every}')
        if args.stability_every:
            # As the segmentation node does: joint is given its last result.
            stability = LabelStability(
                lambda occupancy, objects, last: segment(
                    args.method, occupancy, objects, knowledge_base,
                    **(dict(params, previous=last) if args.method == 'joint' else params)),
                args.stability_every)
        occupancy, objects, result = explored_home(
            home, knowledge_base, args.explore, args.max_steps, args.seed, args.sensor_radius,
            stability.on_step if stability else None)
        explored = {'strategy': args.explore, 'max_steps': args.max_steps,
                    'steps': int(getattr(result, 'steps', args.max_steps)),
                    'known_cells': int(np.sum(occupancy >= 0)),
                    'objects_known': len(objects)}
    else:
        occupancy, objects = full_view(home, knowledge_base)
    importlib.import_module(f'esni_segmentation.{args.method}')   # imports are not timed
    if stability and args.method == 'joint':
        # the final map as the node segments it: given the last result
        params = dict(params, previous=stability.last_segmentation)
    start = time.perf_counter()
    segmentation = segment(args.method, occupancy, objects, knowledge_base, **params)
    seconds = time.perf_counter() - start
    if stability:
        if stability.last_step != explored['steps']:   # the final map, unless just compared
            stability.add(explored['steps'], segmentation, occupancy)
        explored.update(stability.figures())
    result_score = score(segmentation, home, knowledge_base, args.iou_threshold)
    report = asdict(result_score)
    report.update({'home': home.name, 'method': args.method, 'seed': args.seed,
                   'explored': explored, 'seconds': round(seconds, 4),
                   'iou_threshold': args.iou_threshold})
    return report


def format_report(report: dict[str, Any]) -> str:
    """Return the human-readable text of an evaluation report."""
    explored = report['explored']
    how = 'fully known home' if explored is None else \
        (f'after exploring with {explored["strategy"]} for {explored["max_steps"]} steps '
         f'({explored["known_cells"]} cells known, {explored["objects_known"]} objects)')
    lines = [f'home {report["home"]}, method {report["method"]}, {how}',
             f'evaluated cells {report["evaluated_cells"]} (free, with a ground-truth section)',
             f'accuracy        {100 * report["accuracy"]:.2f} %  '
             f'({report["unlabelled_cells"]} unlabelled cells count as wrong)',
             'section       IoU']
    for section, value in report['iou'].items():
        mark = '' if section in report['recognised'] else \
            '   (not recognised)' if section in report['truth'] else '   (not in the home)'
        lines.append(f'  {section:<12}{value:.3f}{mark}')
    lines.append(f'sections recognised {report["sections_recognised"]} of '
                 f'{report["sections_truth"]} (IoU >= {report["iou_threshold"]:g})')
    lines.append(f'predicted sections: {", ".join(report["predicted"]) or "none"}')
    if explored and 'label_flips' in explored:
        lines.append(f'label flips {explored["label_flips"]} of '
                     f'{explored["flip_cells_compared"]} labelled cells compared '
                     f'({100 * explored["flip_rate"]:.2f} %), {explored["stability_maps"]} '
                     f'maps every {explored["stability_every"]} steps')
    lines.append(f'segmentation time {1000 * report["seconds"]:.1f} ms')
    return '\n'.join(lines)


def home_row(report: dict[str, Any]) -> dict[str, Any]:
    """Return the ``--homes`` row of a home's report (``SET_TABLE``)."""
    missed = [section for section in report['truth'] if section not in report['recognised']]
    worst = min(report['truth'], key=lambda section: report['iou'][section], default=None)
    row = {'accuracy': report['accuracy'],
           'worst_iou': report['iou'][worst] if worst else 0.0, 'worst_iou_section': worst,
           'sections_recognised': report['sections_recognised'],
           'sections_truth': report['sections_truth'], 'missed': missed,
           'complete': not missed, 'segmentation_ms': round(1000 * report['seconds'], 1)}
    explored = report['explored'] or {}
    row.update({key: explored[key] for key in ('known_cells', 'label_flips', 'flip_rate')
                if key in explored})
    return row


SET_TABLE = SetTable(
    home_row,
    (Column('accuracy', 'accuracy', lambda row: f'{100 * row["accuracy"]:.2f} %'),
     Column('worst IoU', 'worst_iou',
            lambda row: f'{row["worst_iou"]:.3f} {row["worst_iou_section"] or ""}', left=True),
     Column('recognised', 'sections_recognised',
            lambda row: f'{row["sections_recognised"]}/{row["sections_truth"]}'),
     Column('missed (IoU < threshold)', 'missed',
            lambda row: ', '.join(row['missed']) or '-', left=True),
     Column('known cells', 'known_cells'),
     Column('flips', 'label_flips'),
     Column('flip rate', 'flip_rate', lambda row: f'{100 * row["flip_rate"]:.2f} %'),
     Column('seg ms', 'segmentation_ms', lambda row: f'{row["segmentation_ms"]:.1f}')),
    ('accuracy',), 'every true section recognised')


def run(args: argparse.Namespace) -> int:
    """Run ``esni evaluate segmentation``; return the exit code (2 on bad options)."""
    return 2 if run_home_or_set(PROG, evaluate, format_report, SET_TABLE, args) is None else 0


def main(argv: Optional[list[str]] = None) -> int:
    """Run the evaluation as ``python -m esni_eval.segmentation_evaluation``."""
    return module_main(PROG, __doc__, add_arguments, run, argv)


if __name__ == '__main__':
    sys.exit(main())
