#!/usr/bin/env python3
"""
Tasks in a home that changes: people move things and close doors while the robot works.

Usage: source env.sh && python3 bench/changing_home_bench.py [--homes SET ...]
       [--tasks N] [--seed S] [--move-rate P] [--door-rate P] [--door-wait S] [--write [FILE]]

For each home (default: the built-in homes and the real development homes; ``real_heldout``
is a held-out measure, run it apart) the robot first explores the home while it stands
still (frontier), its map is segmented (``esni_segmentation``, the segmentation node's
default method) and then ``--tasks`` seeded random tasks run one after the other with the
executor of the commander, in one process (``esni_eval.changing_home``: the World and its
household, the explorer's memory and search, the navigator's planners and door reasoning).
Meanwhile the household (``esni_sim.household``) moves a movable object with probability
``--move-rate`` per step (by the knowledge base's weights, sometimes anywhere) and opens or
closes a door with probability ``--door-rate`` per step; the robot counts
``STEPS_PER_SECOND`` household steps per second while it waits at a closed door.

Tasks: Bring to the user's room, Find, Navigate to a room, and on purpose 5 % impossible
ones of each kind that the bench controls: an object the home does not hold, and a room
whose every door the bench keeps shut for that task. Each is judged by the world's truth at
its end (``changing_home.judge``): a task is *possible* if its goal can truly be reached
then; a possible one must truly succeed; an impossible one must fail with a true reason
(not seen and truly absent; a door truly closed on the only way). Also checked: no object
left in the robot's hands after a task, every task ended.

Targets (issue 17): >= 95 % of the possible tasks succeed; every impossible one fails with
a true reason; nothing lost, nothing hanging. ``--write`` writes
``bench/results/changing_home.json`` (data sets ``development`` for the built-in homes,
``real_dev`` and ``real_heldout`` for the real ones).
"""

import argparse
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path[:0] = [str(path) for path in sorted((ROOT / 'src').iterdir())
                if (path / 'setup.py').exists()]
from result_file import add_write_argument, write_result  # noqa: E402

DEFAULT_HOMES = ['builtin', 'real_dev']
TUNED_ON = ('development', 'real_dev')  # the data sets the methods were tuned on


def segmenter(kb, resolution: float):
    """Return ``memory -> (labels, names, confidence)`` with the segmentation node's method."""
    from esni_segmentation.segmentation import segment

    def run(memory):
        result = segment('joint', memory.occupancy, memory.objects, kb, resolution=resolution)
        return result.labels, list(result.names), result.confidence
    return run


def run_one(home: str, args: argparse.Namespace) -> dict:
    """Run the tasks of one home; return its row."""
    from esni_core.homes import data_set
    from esni_core.knowledge import load_knowledge_base
    from esni_eval.changing_home import run_home
    from esni_sim.household import ChangeConfig
    from esni_sim.world import World
    kb = load_knowledge_base()
    world = World.load(home, kb)
    changes = ChangeConfig(enabled=True, seed=args.seed, move_rate=args.move_rate,
                           door_rate=args.door_rate, reopen_rate=args.reopen_rate)
    started = time.monotonic()

    def progress(done: int, total: int) -> None:
        if done % 10 == 0 or done == total:
            print(f'  {home}: {done}/{total} tasks, {time.monotonic() - started:.0f} s',
                  flush=True)

    run = run_home(world, kb, changes, args.tasks, args.seed,
                   segmenter(kb, float(world.home.resolution)), door_wait=args.door_wait,
                   progress=progress)
    outcomes = run.outcomes
    possible = [o for o in outcomes if o.possible]
    impossible = [o for o in outcomes if not o.possible]
    row = {
        'home': home, 'data_set': data_set(home) or 'other', 'tasks': len(outcomes),
        'possible': len(possible), 'succeeded': sum(o.success for o in possible),
        'impossible': len(impossible),
        'true_reasons': sum(o.true_reason and not o.success for o in impossible),
        'changes': run.changes, 'door_changes': run.doors_changed,
        'lost': run.lost, 'hanging': run.hanging,
        'steps': sum(o.steps for o in outcomes), 'seconds': time.monotonic() - started,
        'wrong': [{'task': str(o.case.query), 'user_room': o.case.user_room,
                   'state': o.state.name, 'reply': o.message, 'why': o.why}
                  for o in outcomes if (o.possible and not o.success)
                  or (not o.possible and not o.true_reason)],
    }
    row['success_rate'] = row['succeeded'] / row['possible'] if possible else 1.0
    return row


def print_rows(rows: list[dict]) -> None:
    """Print a row per home and the total, as Markdown."""
    print('| home | data set | tasks | possible | succeeded | impossible | true reasons | '
          'household changes (doors) | lost | hanging | steps | s |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for row in rows:
        print(f'| {row["home"]} | {row["data_set"]} | {row["tasks"]} | {row["possible"]} | '
              f'{row["succeeded"]} ({100 * row["success_rate"]:.1f} %) | {row["impossible"]} | '
              f'{row["true_reasons"]} | {row["changes"]} ({row["door_changes"]}) | '
              f'{len(row["lost"])} | {row["hanging"]} | {row["steps"]} | '
              f'{row["seconds"]:.0f} |')


def totals(rows: list[dict]) -> dict:
    """Return the sums over ``rows`` and the targets' verdicts."""
    possible = sum(row['possible'] for row in rows)
    succeeded = sum(row['succeeded'] for row in rows)
    impossible = sum(row['impossible'] for row in rows)
    true_reasons = sum(row['true_reasons'] for row in rows)
    rate = succeeded / possible if possible else 1.0
    worst = min(rows, key=lambda row: row['success_rate'])
    return {'tasks': sum(row['tasks'] for row in rows), 'possible': possible,
            'succeeded': succeeded, 'success_rate': rate, 'impossible': impossible,
            'true_reasons': true_reasons,
            'worst_home': worst['home'], 'worst_success_rate': worst['success_rate'],
            'lost': sum(len(row['lost']) for row in rows),
            'hanging': sum(row['hanging'] for row in rows),
            'meets_success': rate >= 0.95, 'meets_reasons': true_reasons == impossible}


def groups(rows: list[dict]) -> dict[str, dict]:
    """Return the totals per data set, and of the tuned sets together (never the held out)."""
    sets = list(dict.fromkeys(row['data_set'] for row in rows))
    grouped = {name: totals([row for row in rows if row['data_set'] == name]) for name in sets}
    tuned = [row for row in rows if row['data_set'] in TUNED_ON]
    if tuned and len(sets) > 1:
        grouped[' + '.join(name for name in sets if name in TUNED_ON)] = totals(tuned)
    return grouped


def main() -> int:
    """Run the bench; return 0 when every target is met."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--homes', nargs='+', default=DEFAULT_HOMES,
                        help='home sets or homes (default: builtin real_dev)')
    parser.add_argument('--tasks', type=int, default=40, help='tasks per home (default 40)')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--move-rate', type=float, default=0.004,
                        help='probability per step that a person moves an object (0.004: '
                             'one move every 2 minutes at 2 steps a second)')
    parser.add_argument('--door-rate', type=float, default=0.002,
                        help='probability per step that a random door opens or closes '
                             '(0.002: every 4 minutes)')
    parser.add_argument('--reopen-rate', type=float, default=0.02,
                        help='probability per step that a door closed by chance opens again '
                             '(0.02: shut for 25 s on average)')
    parser.add_argument('--door-wait', type=float, default=20.0,
                        help="the executor's wait at a closed door [s] (20)")
    add_write_argument(parser, 'changing_home')
    args = parser.parse_args()
    from esni_core.homes import home_set, HOME_SETS
    homes = [home for name in args.homes
             for home in (home_set(name) if name in HOME_SETS else [name])]
    started = time.monotonic()
    rows = []
    for home in homes:
        print(f'{home}: exploring, then {args.tasks} tasks', flush=True)
        rows.append(run_one(home, args))
    print_rows(rows)
    summaries = groups(rows)
    for name, summary in summaries.items():
        print(f'\n[{name}] possible tasks that succeeded: {summary["succeeded"]}/'
              f'{summary["possible"]} ({100 * summary["success_rate"]:.1f} %; worst home '
              f'{summary["worst_home"]} {100 * summary["worst_success_rate"]:.1f} %), target '
              f'>= 95 %: {"met" if summary["meets_success"] else "NOT met"}; impossible tasks '
              f'that failed with a true reason: {summary["true_reasons"]}/'
              f'{summary["impossible"]} ({"met" if summary["meets_reasons"] else "NOT met"}); '
              f'objects lost: {summary["lost"]}, tasks left hanging: {summary["hanging"]}')
    for row in rows:
        for wrong in row['wrong']:
            print(f'  {row["home"]}: {wrong["task"]} (user in {wrong["user_room"] or "-"}) '
                  f'-> {wrong["state"]}: {wrong["reply"]} [{wrong["why"]}]')
    seconds = time.monotonic() - started
    print(f'{seconds:.0f} s in all')
    if args.write:
        sets = list(dict.fromkeys(row['data_set'] for row in rows))
        write_result(args.write, 'bench/changing_home_bench.py',
                     'python3 bench/changing_home_bench.py ' + ' '.join(sys.argv[1:]),
                     vars(args) | {'write': None}, seconds, sets,
                     {'rows': rows, 'groups': summaries})
    met = all(summary['meets_success'] and summary['meets_reasons'] and not summary['lost']
              and not summary['hanging'] for summary in summaries.values())
    return 0 if met else 1


if __name__ == '__main__':
    sys.exit(main())
