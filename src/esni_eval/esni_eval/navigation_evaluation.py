"""
``esni evaluate navigation``: success rate, path length ratio and planning time of planners.

**What the agent knows.** By default the fully known home: true occupancy (walls and
furniture occupied, every other cell free), every object remembered, and the home's
**ground-truth sections** (restricted to free cells, as a segmentation labels them; a free
cell without one, like the house's corridor, takes the nearest section) with the section
graph of ``esni_segmentation.graph.section_graph``; a section in several rooms (the
house's two bedrooms) is split into numbered sections (``bedroom``, ``bedroom_2``).
``--sections rooms`` or ``voting`` segments the known map with ``esni_segmentation``
instead (what the robot would really use). ``--explore STRATEGY`` first explores with the
simulated World for ``--max-steps`` steps and plans on what the robot saw (sections: the
ground truth restricted to the cells seen, or a segmentation of its map).

**Pairs.** A pair is a start cell (a known free cell) and a target: every section, and
every remembered object by name (resolved from that start like ``navigate(banana)``: the
nearest one). Sections go to their ``--section-goal`` cell (``targets``). All pairs with
``--pairs 0``, else ``--pairs N`` pairs drawn with ``--seed`` (start and target uniform).

**Measures**, per planner (``esni``, ``astar``, and ``esni_first``: the esni planner with
the first-found boundary points, the naive reading of the paper, for comparison):

- success rate over the *reachable* pairs (the goal cell is reachable on the known map):
  the plan exists and is a valid path (4-connected, only walkable cells, ends at the goal);
- length ratio: path length / optimal (BFS) length from the start to the same goal cell,
  mean / p95 / max over successes (a pair whose start is its goal has ratio 1), and the
  fraction of optimal paths;
- planning time: ``plan_on`` wall time per pair (the target resolution is timed apart),
  median and p95 [ms]; and how many plans took a fallback (``Plan.notes``).

``--homes SET`` runs every home of a set (``esni_eval.home_sets``): a row per home with each
planner's success rate and mean length ratio, then each success rate's mean and worst, and
the homes where every planner planned every reachable pair.
"""

import argparse
from dataclasses import dataclass
import sys
import time
from typing import Any, Optional

from esni_core.agent_view import objects_from_home, occupancy_from_home
from esni_core.grid import bfs_distances, Cell
from esni_core.knowledge import KnowledgeBase, load_knowledge_base
from esni_core.reports import module_main
from esni_eval.home_sets import add_home_arguments, Column, run_home_or_set, SetTable
from esni_navigator.errors import ErrorCode, PlanningError
from esni_navigator.planners import path_problem, plan_on, PLANNERS
from esni_navigator.search import spread_labels
from esni_navigator.sections import SectionLayout
from esni_navigator.targets import resolve, SECTION_GOALS
import networkx as nx
import numpy as np
from scipy import ndimage

PROG = 'esni evaluate navigation'
SECTION_SOURCES = ('ground_truth', 'joint', 'rooms', 'voting')
EVALUATED = PLANNERS + ('esni_first',)
DEFAULT_PAIRS = 500


@dataclass
class KnownHome:
    """What the agent knows of a home: the map, the section map and graph, the objects."""

    name: str
    occupancy: np.ndarray      # int8 [y, x], -1 / 0 / 100
    walkable: np.ndarray       # bool [y, x]
    labels: np.ndarray         # int16 [y, x], -1 none
    names: list[str]
    graph: nx.Graph
    objects: list              # remembered objects (.id, .name, .cell, .movable)
    sections: str              # ground_truth, joint, rooms or voting
    layout: SectionLayout


def known_home(home: Any, knowledge_base: KnowledgeBase, sections: str = 'ground_truth',
               explore: Optional[str] = None, max_steps: int = 2000, seed: int = 0
               ) -> KnownHome:
    """
    Return what the agent knows of ``home`` (module docstring), ready for planning.

    :param sections: ``ground_truth`` or a segmentation method (``joint``, ``rooms``,
        ``voting``).
    :param explore: an exploration strategy, or None for the fully known home.
    :raises ValueError: for an unknown section source or strategy, or a home without
        ground-truth sections when they are asked for.
    """
    from esni_eval.segmentation_evaluation import explored_home
    from esni_segmentation.graph import section_graph
    from esni_segmentation.segmentation import segment
    if sections not in SECTION_SOURCES:
        raise ValueError(f'unknown section source {sections!r}: use one of '
                         f'{", ".join(SECTION_SOURCES)}')
    if explore:
        occupancy, objects, _ = explored_home(home, knowledge_base, explore, max_steps, seed)
    else:
        occupancy = occupancy_from_home(home, knowledge_base)
        objects = objects_from_home(home, knowledge_base)
        # Ids 1..n in the home's order, as World numbers them, whatever ids the home has.
        objects = [type(obj)(obj.name, obj.cell, obj.movable, index, obj.category)
                   for index, obj in enumerate(objects, start=1)]
    walkable = occupancy == 0
    if sections == 'ground_truth':
        if not (home.sections >= 0).any():
            raise ValueError(f'home {home.name} has no ground-truth sections: use --sections '
                             'joint, rooms or voting')
        # Free cells the ground truth leaves out (the house's corridor) go to the nearest
        # section, as the navigator does with any unlabelled cell; else the graph would not
        # connect the rooms they join.
        labels = np.where(walkable, home.sections, -1).astype(np.int16)
        labels = np.where(walkable, spread_labels(labels, walkable), -1).astype(np.int16)
        labels, names = split_rooms(labels, list(home.section_names))
    else:
        segmentation = segment(sections, occupancy, objects, knowledge_base,
                               resolution=home.resolution)
        labels, names = segmentation.labels.astype(np.int16), list(segmentation.names)
    graph = section_graph(labels, names)
    return KnownHome(home.name, occupancy, walkable, labels, names, graph, list(objects),
                     sections, SectionLayout(walkable, labels, names, graph))


def split_rooms(labels: np.ndarray, names: list[str]) -> tuple[np.ndarray, list[str]]:
    """
    Give each 4-connected room of a section its own name, like a segmentation does.

    The house's two bedrooms share the letter B: here they become ``bedroom`` (the larger)
    and ``bedroom_2`` (``esni_segmentation.segmentation.numbered_name``).
    """
    from esni_segmentation.segmentation import numbered_name
    result = np.full(labels.shape, -1, dtype=np.int16)
    new_names: list[str] = []
    for index, name in enumerate(names):
        parts, count = ndimage.label(labels == index)
        sizes = np.bincount(parts.ravel(), minlength=count + 1)[1:]
        for rank, part in enumerate(np.argsort(-sizes, kind='stable')):
            result[parts == part + 1] = len(new_names)
            new_names.append(numbered_name(name, rank))
    return result, new_names


def targets_of(known: KnownHome) -> list[tuple[str, str]]:
    """Return the targets ``(kind, name)``: every section, every remembered object name."""
    sections = [('section', name) for name in known.names if known.layout.mask(name).any()]
    objects = [('object', name) for name in sorted({obj.name for obj in known.objects})]
    return sections + objects


def sample_pairs(known: KnownHome, count: int, seed: int) -> list[tuple[Cell, tuple[str, str]]]:
    """Return ``count`` seeded (start, target) pairs, or every pair when ``count`` is 0."""
    free = [(int(x), int(y)) for y, x in np.argwhere(known.walkable)]
    targets = targets_of(known)
    if not free or not targets:
        return []
    if count <= 0:
        return [(start, target) for start in free for target in targets]
    rng = np.random.default_rng(seed)
    starts = rng.integers(0, len(free), size=count)
    chosen = rng.integers(0, len(targets), size=count)
    return [(free[int(s)], targets[int(t)]) for s, t in zip(starts, chosen)]


def evaluate_pairs(known: KnownHome, pairs: list, planners: tuple[str, ...],
                   section_goal: str = 'inside') -> dict[str, Any]:
    """
    Plan every pair with every planner; return the measures (module docstring).

    A pair is ``(start, (kind, name))`` with kind ``section`` or ``object``, or
    ``(start, ('cell', (x, y)))``.

    :returns: ``{'pairs': …, 'reachable': …, 'unreachable': …, 'resolve_ms': {…},
        'planners': {planner: {…}}}``.
    """
    records: dict[str, dict[str, list]] = {
        planner: {'ratios': [], 'times': [], 'failures': [], 'fallbacks': []}
        for planner in planners}
    resolve_times = []
    reachable = unreachable = 0
    distance_cache: dict[Cell, np.ndarray] = {}
    for start, (kind, name) in pairs:
        if start not in distance_cache:
            if len(distance_cache) > 256:
                distance_cache.clear()
            distance_cache[start] = bfs_distances(known.walkable, start)
        distances = distance_cache[start]
        began = time.perf_counter()
        try:
            cell = name if kind == 'cell' else None
            target = resolve(kind, known.walkable, known.layout, known.objects, start,
                             name='' if cell else name, cell=cell, distances=distances,
                             section_goal=section_goal)
        except PlanningError as error:
            if error.code != ErrorCode.UNREACHABLE:
                raise
            unreachable += 1
            continue
        resolve_times.append(time.perf_counter() - began)
        goal = target.cell
        optimum = int(distances[goal[1], goal[0]])
        reachable += 1
        for planner in planners:
            record = records[planner]
            name_of = 'esni' if planner == 'esni_first' else planner
            choice = 'first' if planner == 'esni_first' else 'shortest'
            began = time.perf_counter()
            try:
                result = plan_on(name_of, known.walkable, known.layout, start, goal, choice)
            except PlanningError as error:
                record['times'].append(time.perf_counter() - began)
                record['failures'].append(f'{start} -> {kind} {name}: {error}')
                continue
            record['times'].append(time.perf_counter() - began)
            problem = path_problem(known.walkable, result.path, start, goal)
            if problem:
                record['failures'].append(f'{start} -> {kind} {name}: {problem}')
                continue
            record['ratios'].append(1.0 if optimum == 0 else result.length / optimum)
            if result.notes:
                record['fallbacks'].append(f'{start} -> {kind} {name}: {result.notes[0]}')
    return {'pairs': len(pairs), 'reachable': reachable, 'unreachable': unreachable,
            'resolve_ms': _times(resolve_times),
            'planners': {planner: _summary(records[planner], reachable)
                         for planner in planners}}


def _times(seconds: list[float]) -> dict[str, float]:
    if not seconds:
        return {'median': 0.0, 'p95': 0.0, 'max': 0.0}
    values = 1000 * np.asarray(seconds)
    return {'median': round(float(np.median(values)), 3),
            'p95': round(float(np.percentile(values, 95)), 3),
            'max': round(float(values.max()), 3)}


def _summary(record: dict[str, list], reachable: int) -> dict[str, Any]:
    ratios = np.asarray(record['ratios'], dtype=float)
    successes = int(ratios.size)
    return {
        'successes': successes,
        'success_rate': round(successes / reachable, 6) if reachable else 0.0,
        'length_ratio_mean': round(float(ratios.mean()), 6) if successes else 0.0,
        'length_ratio_p95': round(float(np.percentile(ratios, 95)), 6) if successes else 0.0,
        'length_ratio_max': round(float(ratios.max()), 6) if successes else 0.0,
        'optimal_fraction': round(float(np.mean(ratios <= 1.0 + 1e-9)), 6)
        if successes else 0.0,
        'plan_ms': _times(record['times']),
        'fallbacks': len(record['fallbacks']),
        'failures': record['failures'][:5],
        'fallback_examples': record['fallbacks'][:3],
    }


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``esni evaluate navigation``."""
    add_home_arguments(parser, 'shipped home (paper, flat, house, real/he_0b9a23c7, …) or a '
                               'home file (default paper)')
    parser.add_argument('--planner', choices=EVALUATED + ('all',), default='all',
                        help='planner to evaluate; esni_first is esni with the first-found '
                             'boundary points (default all)')
    parser.add_argument('--pairs', type=int, default=DEFAULT_PAIRS,
                        help=f'(start, target) pairs drawn with --seed; 0 = all pairs '
                             f'(default {DEFAULT_PAIRS})')
    parser.add_argument('--seed', type=int, default=0,
                        help='seed of the pair sample, sampled objects and exploration')
    parser.add_argument('--sections', choices=SECTION_SOURCES, default='ground_truth',
                        help="the section map: the home's ground truth (default) or a "
                             'segmentation method')
    parser.add_argument('--section-goal', choices=SECTION_GOALS, default='inside',
                        help='goal cell of a section: well inside it (default) or its cell '
                             'nearest to the robot')
    parser.add_argument('--objects', choices=('home', 'sampled'), default='home',
                        help='objects of the home file, or sampled with --seed')
    parser.add_argument('--explore', metavar='STRATEGY', default=None,
                        help='explore first with this strategy for --max-steps; default: '
                             'the agent knows the whole home')
    parser.add_argument('--max-steps', type=int, default=2000,
                        help='steps of exploration with --explore (default 2000)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def evaluate(args: argparse.Namespace) -> dict[str, Any]:
    """
    Run the evaluation described by ``args``; return the report as a dict.

    :raises ValueError: for a bad home, section source or parameter.
    """
    from esni_core.home_io import load_home
    if args.pairs < 0:
        raise ValueError(f'--pairs must be >= 0, got {args.pairs}')
    knowledge_base = load_knowledge_base()
    home = load_home(args.home, knowledge_base, seed=args.seed, objects=args.objects)
    known = known_home(home, knowledge_base, args.sections, args.explore, args.max_steps,
                       args.seed)
    planners = EVALUATED if args.planner == 'all' else (args.planner,)
    pairs = sample_pairs(known, args.pairs, args.seed)
    report = {'home': home.name, 'size': [int(home.width), int(home.height)],
              'sections': args.sections, 'section_goal': args.section_goal,
              'explored': args.explore, 'seed': args.seed,
              'free_cells': int(known.walkable.sum()), 'targets': len(targets_of(known)),
              'section_names': known.names}
    report.update(evaluate_pairs(known, pairs, planners, args.section_goal))
    return report


def format_report(report: dict[str, Any]) -> str:
    """Return the human-readable text of a report."""
    how = 'fully known home' if not report['explored'] else \
        f'after exploring with {report["explored"]}'
    lines = [f'home {report["home"]} ({report["size"][0]}x{report["size"][1]}, '
             f'{report["free_cells"]} free cells), {how}, sections {report["sections"]} '
             f'({len(report["section_names"])}), section goal {report["section_goal"]}',
             f'pairs {report["pairs"]} (seed {report["seed"]}; {report["targets"]} targets): '
             f'{report["reachable"]} reachable, {report["unreachable"]} unreachable; '
             f'target resolution median {report["resolve_ms"]["median"]:.2f} ms',
             f'{"planner":<11} {"success":>8} {"ratio mean":>10} {"p95":>6} {"max":>6} '
             f'{"optimal":>8} {"plan ms med":>11} {"p95":>7} {"fallbacks":>9}']
    for planner, summary in report['planners'].items():
        lines.append(f'{planner:<11} {100 * summary["success_rate"]:>7.2f}% '
                     f'{summary["length_ratio_mean"]:>10.4f} {summary["length_ratio_p95"]:>6.3f} '
                     f'{summary["length_ratio_max"]:>6.3f} '
                     f'{100 * summary["optimal_fraction"]:>7.1f}% '
                     f'{summary["plan_ms"]["median"]:>11.3f} {summary["plan_ms"]["p95"]:>7.3f} '
                     f'{summary["fallbacks"]:>9}')
        for failure in summary['failures']:
            lines.append(f'  failed: {failure}')
    return '\n'.join(lines)


def all_planned(report: dict[str, Any]) -> bool:
    """Return whether every planner planned every reachable pair of a home's report."""
    return all(summary['success_rate'] == 1.0 or not report['reachable']
               for summary in report['planners'].values())


def home_row(report: dict[str, Any]) -> dict[str, Any]:
    """Return the ``--homes`` row of a home's report (``SET_TABLE``)."""
    row: dict[str, Any] = {'free_cells': report['free_cells'], 'reachable': report['reachable'],
                           'complete': all_planned(report)}
    for planner, summary in report['planners'].items():
        row[f'{planner}_success'] = summary['success_rate']
        row[f'{planner}_ratio'] = summary['length_ratio_mean']
    return row


SET_TABLE = SetTable(
    home_row,
    (Column('free cells', 'free_cells'), Column('reachable', 'reachable'))
    + tuple(column for planner in EVALUATED for column in (
        Column(f'{planner} success', f'{planner}_success',
               lambda row, key=f'{planner}_success': f'{100 * row[key]:.2f} %'),
        Column('ratio', f'{planner}_ratio',
               lambda row, key=f'{planner}_ratio': f'{row[key]:.3f}'))),
    tuple(f'{planner}_success' for planner in EVALUATED),
    'every reachable pair planned by every planner')


def run(args: argparse.Namespace) -> int:
    """Run ``esni evaluate navigation``; return the exit code (1 if a planner failed)."""
    report = run_home_or_set(PROG, evaluate, format_report, SET_TABLE, args)
    if report is None:
        return 2
    return 0 if all(map(all_planned, report['reports'] if args.homes else [report])) else 1


def main(argv: Optional[list[str]] = None) -> int:
    """Run the evaluation as ``python -m esni_eval.navigation_evaluation``."""
    return module_main(PROG, __doc__, add_arguments, run, argv)


if __name__ == '__main__':
    sys.exit(main())
