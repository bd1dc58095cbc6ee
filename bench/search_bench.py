#!/usr/bin/env python3
"""
Search for moved objects in an explored home: semantic search, blind rescan and the oracle.

Usage: source env.sh && python3 bench/search_bench.py [--homes SET|HOME,...] [--rounds R]
       [--moved M] [--seed S] [--sensor-radius 3] [--quick] [--write [FILE]]

Runs from the sources (every src/* package goes first on the path). For each home (default
the ``development`` set, the built-in paper, flat and house, and ``real_dev``; ``--homes
real_heldout`` for the held-out real homes, run once at the end; ``--homes all`` for the
three sets) the robot has seen the whole home (``esni_core.agent_view.full_view``: the
map and every object where the home file puts it, each cell seen before the search began),
and its sections come from the real segmentation of that known map
(``esni_segmentation.segmentation.segment('joint', ...)``, what the segmentation node
runs). Then, ``--rounds`` times per home, ``--moved`` movable objects are moved at random by
the household rule of issue 17 (the destination section kind drawn by the object's
knowledge-base weights, with probability ``ANYWHERE`` any free cell of the home; a free
cell reachable from the spawn, not furniture, not another object's) -- the same rule as
``esni_sim.household``, written here because the bench must not depend on the sim's
random stream -- and the robot starts on a seeded random reachable free cell. Each moved
object is then searched for by its name (any object of that name counts as found) with:

- ``semantic`` (``esni_explorer.search``): the likeliest sections first, from few viewpoints;
- ``rescan``: the blind re-exploration of the cells not seen since the search began;
- the oracle: the shortest path from the start to the nearest cell from which an object of
  that name is in sight, by the sim's own perception (``World.visible_cells``).

A search counts the moves until the object is seen, with the World in-process
(``esni_sim.world.World`` built with the moved objects and the start as its spawn) and the
memory updated with each observation. One that has not seen it within ``BUDGET`` x the
walkable cells is a failure, counted at the budget. Printed: a row per home and per data set,
mean and median steps of each, semantic / rescan of the means, semantic / oracle of the
medians, failures; the issue's targets (semantic mean <= 0.5 x rescan mean over all objects
and homes, semantic median within 2 x the oracle's), each met or NOT met; the exit status
is 1 when one is missed. ``--write [FILE]`` writes
``bench/results/search.json`` (format of ``esni_bringup.report``; per case ``data_set``:
``development``, ``real_dev`` or ``real_heldout``).

Defaults: 4 rounds x 5 moved objects per home (a few fewer where a home has fewer movable
objects), seed 0, radius 3. The default run (development + real_dev, 145 searches) takes
about 30 s on 2 shared cores, ``--homes all`` (193 searches) about 1 minute, ``--quick``
under a second. The held-out homes were run once, after the tuning (COVERAGE etc. in
``esni_explorer.search`` were chosen on development + real_dev only).
"""

import argparse
import copy
import dataclasses
import pathlib
import random
import statistics
import sys
import time
import zlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES
from result_file import add_write_argument, write_result  # noqa: E402

ANYWHERE = 0.1        # P(a moved object goes to any free cell, not by the weights)
BUDGET = 4            # a search fails after this many x the walkable cells [steps]
STRATEGIES = ('semantic', 'rescan')
SETS = {'development': ('paper', 'flat', 'house')}


def homes_of(text: str) -> list[str]:
    """Return the homes of ``--homes``: sets (development, real_dev, ...) or names, by commas."""
    from esni_core.homes import HOME_SETS
    homes: list[str] = []
    for word in [w.strip() for w in text.split(',') if w.strip()]:
        if word == 'all':
            homes += [*SETS['development'], *HOME_SETS['real_dev'], *HOME_SETS['real_heldout']]
        elif word in SETS:
            homes += SETS[word]
        elif word in HOME_SETS:
            homes += HOME_SETS[word]
        else:
            homes.append(word)
    return list(dict.fromkeys(homes))


class Later:
    """A World whose observations come ``offset`` steps later: after the exploration's."""

    def __init__(self, world, offset: int):
        """Wrap ``world``; its steps are reported ``offset`` later."""
        self.world = world
        self.offset = offset

    def observe(self):
        """Return the world's observation, its step moved on by the offset."""
        observation = self.world.observe()
        return dataclasses.replace(observation, step=observation.step + self.offset)

    def move(self, direction):
        """Move the robot; the observation's step moved on by the offset."""
        result = self.world.move(direction)
        return dataclasses.replace(result, observation=dataclasses.replace(
            result.observation, step=result.observation.step + self.offset))


def explored_memory(home, kb):
    """Return the memory of a robot that has seen all of ``home`` (at step 0)."""
    from esni_core.agent_view import full_view
    from esni_explorer.memory import AgentMemory, RememberedObject
    occupancy, objects = full_view(home, kb)
    memory = AgentMemory(home.shape)
    memory.occupancy = occupancy.astype('int8')
    memory.seen_step[occupancy != -1] = 0
    memory.last_step = 0
    memory.robot = tuple(home.spawn)
    for obj in objects:
        memory.objects[obj.id] = RememberedObject(obj.id, obj.name, tuple(obj.cell),
                                                  obj.movable, obj.category, 0, 0, False)
    return memory, objects


def move_objects(home, kb, rng: random.Random, count: int, reachable) -> tuple[list, dict]:
    """
    Move ``count`` movable objects by the household rule; return (objects, {index: cell}).

    The destination kind is drawn by the object's weights over the section kinds the home
    has (with ``ANYWHERE`` probability, or when it has none of them: any free cell).
    """
    from esni_core.home import PlacedObject
    from esni_core.room_names import kind
    import numpy as np
    immovable = {name for name, info in kb.objects.items() if not info.movable}
    free = reachable & ~home.blocked(immovable)
    taken = {tuple(o.cell) for o in home.objects}
    kinds = {}
    for index, name in enumerate(home.section_names):
        kinds.setdefault(kind(name), []).append(index)
    movable = [i for i, o in enumerate(home.objects) if kb.objects[o.name].movable]
    chosen = rng.sample(movable, min(count, len(movable)))
    objects = list(home.objects)
    moved = {}
    for index in chosen:
        obj = objects[index]
        weights = {k: w for k, w in kb.objects[obj.name].sections.items() if k in kinds}
        if rng.random() < ANYWHERE or not weights:
            allowed = free.copy()
        else:
            names = sorted(weights)
            section = rng.choices(names, [weights[n] for n in names])[0]
            allowed = free & np.isin(home.sections, kinds[section])
        allowed &= ~np.isin(np.arange(free.size).reshape(free.shape),
                            [y * free.shape[1] + x for x, y in taken])
        ys, xs = np.nonzero(allowed)
        if not len(xs):
            continue
        pick = rng.randrange(len(xs))
        cell = (int(xs[pick]), int(ys[pick]))
        taken.discard(tuple(obj.cell))
        taken.add(cell)
        objects[index] = PlacedObject(obj.name, cell, obj.id)
        moved[index] = cell
    return objects, moved


def oracle_steps(world, name: str, start, walkable) -> int:
    """Return the shortest path from ``start`` to a cell that sees an object named ``name``."""
    from esni_core.grid import bfs_distances, disc_offsets, in_bounds
    distances = bfs_distances(walkable, start)
    best = None
    for obj in world.objects.values():
        if obj.name != name:
            continue
        for dx, dy in disc_offsets(world.sensor_radius):
            cell = (obj.cell[0] + dx, obj.cell[1] + dy)
            if not in_bounds(cell, walkable.shape) or distances[cell[1], cell[0]] < 0:
                continue
            seen = world.visible_cells(cell)
            if ((seen[:, 0] == obj.cell[0]) & (seen[:, 1] == obj.cell[1])).any():
                steps = int(distances[cell[1], cell[0]])
                best = steps if best is None else min(best, steps)
    return -1 if best is None else best


def search(world, memory, name: str, strategy_name: str, sections, kb, budget: int,
           seed: int) -> tuple[int, bool]:
    """Return (steps, found) of one search for ``name`` from the world's robot cell."""
    from esni_explorer.exploration import explore
    from esni_explorer.strategies import make_strategy
    strategy = make_strategy(strategy_name, seed, wanted=[name], knowledge_base=kb,
                             sensor_radius=world.sensor_radius, sections=lambda: sections)

    result = explore(Later(world, 1), strategy, budget, memory=memory, stop=strategy.found)
    return (result.steps, True) if result.target_seen else (budget, False)


def run_home(home_name: str, args: argparse.Namespace, kb) -> list[dict]:
    """Return the cases of one home: every moved object searched by each strategy."""
    from esni_core.grid import bfs_distances
    from esni_core.home import Home
    from esni_core.homes import data_set
    from esni_segmentation.segmentation import segment
    from esni_sim.world import World
    base = World.load(home_name, kb, sensor_radius=args.sensor_radius)
    home = base.home
    memory, known = explored_memory(home, kb)
    segmentation = segment('joint', memory.occupancy, known, kb, resolution=home.resolution)
    sections = (segmentation.labels, list(segmentation.names))
    walkable = base.walkable
    reachable = bfs_distances(walkable, tuple(home.spawn)) >= 0
    budget = BUDGET * int(reachable.sum())
    rng = random.Random(args.seed * 1_000_003 + zlib.crc32(home_name.encode()))
    cases = []
    for round_index in range(args.rounds):
        objects, moved = move_objects(home, kb, rng, args.moved, reachable)
        ys, xs = (reachable & walkable).nonzero()
        pick = rng.randrange(len(xs))
        start = (int(xs[pick]), int(ys[pick]))
        moved_home = Home(home.name, home.walls, home.sections, home.section_names, objects,
                          start, home.resolution, home.origin, home.metadata)
        for index, cell in sorted(moved.items()):
            name = objects[index].name
            world = World(moved_home, kb, args.sensor_radius)
            case = {'home': home_name, 'data_set': data_set(home_name),
                    'round': round_index, 'object': name, 'from': list(home.objects[index].cell),
                    'to': list(cell), 'start': list(start),
                    'oracle': oracle_steps(world, name, start, walkable)}
            for strategy_name in STRATEGIES:
                world = World(moved_home, kb, args.sensor_radius)
                steps, found = search(world, copy.deepcopy(memory), name, strategy_name,
                                      sections, kb, budget, args.seed)
                case[strategy_name] = steps
                case[f'{strategy_name}_found'] = found
            cases.append(case)
    return cases


def summary(cases: list[dict]) -> dict:
    """Return the means, medians, ratios and failures of a group of cases."""
    figures = {'cases': len(cases)}
    for key in ('oracle', *STRATEGIES):
        values = [c[key] for c in cases]
        figures[f'{key}_mean'] = round(statistics.fmean(values), 2) if values else None
        figures[f'{key}_median'] = statistics.median(values) if values else None
    for key in STRATEGIES:
        figures[f'{key}_failures'] = sum(not c[f'{key}_found'] for c in cases)
    figures['semantic_over_rescan_mean'] = round(
        figures['semantic_mean'] / figures['rescan_mean'], 3) if figures['rescan_mean'] else None
    figures['semantic_over_oracle_median'] = round(
        figures['semantic_median'] / figures['oracle_median'], 3) \
        if figures['oracle_median'] else None
    return figures


def table(groups: list[tuple[str, dict]]) -> str:
    """Return the printed table: a row per home or data set."""
    lines = [f'{"home / set":28} {"n":>4} {"sem mean":>9} {"med":>6} {"rescan":>8} {"med":>6} '
             f'{"oracle":>7} {"med":>5} {"sem/res":>8} {"sem/orc med":>11} {"fail s/r":>8}']
    for label, f in groups:
        ratio = f['semantic_over_oracle_median']
        lines.append(
            f'{label:28} {f["cases"]:4d} {f["semantic_mean"]:9.1f} {f["semantic_median"]:6.1f} '
            f'{f["rescan_mean"]:8.1f} {f["rescan_median"]:6.1f} {f["oracle_mean"]:7.1f} '
            f'{f["oracle_median"]:5.1f} {f["semantic_over_rescan_mean"]:8.3f} '
            f'{"-" if ratio is None else f"{ratio:.3f}":>11} '
            f'{f["semantic_failures"]:>4d}/{f["rescan_failures"]:<3d}')
    return '\n'.join(lines)


def main() -> int:
    """Run the bench, print the table, write the result file when asked."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--homes', default='development,real_dev',
                        help='sets (development, real_dev, real_heldout, all) or homes, by '
                             'commas (default development,real_dev)')
    parser.add_argument('--rounds', type=int, default=4, help='rounds of moves per home')
    parser.add_argument('--moved', type=int, default=5, help='objects moved per round')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--sensor-radius', type=float, default=3.0)
    parser.add_argument('--quick', action='store_true',
                        help='one round of 3 objects on the flat home only')
    add_write_argument(parser, 'search')
    args = parser.parse_args()
    if args.quick:
        args.homes, args.rounds, args.moved = 'flat', 1, 3
    from esni_core.knowledge import load_knowledge_base
    kb = load_knowledge_base()
    started = time.perf_counter()
    cases: list[dict] = []
    groups: list[tuple[str, dict]] = []
    for home_name in homes_of(args.homes):
        home_started = time.perf_counter()
        home_cases = run_home(home_name, args, kb)
        cases += home_cases
        groups.append((home_name, summary(home_cases)))
        print(f'{home_name}: {len(home_cases)} searches in '
              f'{time.perf_counter() - home_started:.1f} s', file=sys.stderr)
    data_sets = list(dict.fromkeys(c['data_set'] for c in cases))
    for data_set in data_sets:
        groups.append((f'[{data_set}]', summary([c for c in cases if c['data_set'] == data_set])))
    tuned = [c for c in cases if c['data_set'] != 'real_heldout']
    if tuned and len(data_sets) > 1:
        groups.append(('[development + real_dev]', summary(tuned)))
    seconds = time.perf_counter() - started
    print(table(groups))
    met = True
    for label, group in (('tuned sets', tuned),
                         ('real_heldout', [c for c in cases if c['data_set'] == 'real_heldout'])):
        if group:
            f = summary(group)
            means = f['semantic_over_rescan_mean'] <= 0.5
            medians = f['semantic_over_oracle_median'] <= 2
            met &= means and medians
            print(f'{label}: semantic mean / rescan mean = {f["semantic_over_rescan_mean"]:.3f} '
                  f'(target <= 0.5: {"met" if means else "NOT met"}), semantic median / '
                  f'oracle median = {f["semantic_over_oracle_median"]} (target <= 2: '
                  f'{"met" if medians else "NOT met"})')
    print(f'{len(cases)} searches x 2 strategies + oracle in {seconds:.1f} s')
    if args.write:
        arguments = {'homes': args.homes, 'rounds': args.rounds, 'moved': args.moved,
                     'seed': args.seed, 'sensor_radius': args.sensor_radius,
                     'anywhere': ANYWHERE, 'budget_per_cell': BUDGET}
        write_result(args.write, 'bench/search_bench.py', 'python3 bench/search_bench.py ' +
                     ' '.join(sys.argv[1:]), arguments, seconds, data_sets,
                     {'cases': cases, 'groups': [{'group': label, **f} for label, f in groups]})
    return 0 if met else 1  # 1: a target is missed (the figures are printed and written)


if __name__ == '__main__':
    raise SystemExit(main())
