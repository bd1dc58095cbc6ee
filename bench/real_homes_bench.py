#!/usr/bin/env python3
"""
ESNI end to end on real homes: commands in plain words, judged by the simulator's truth.

Usage: source env.sh && python3 bench/real_homes_bench.py [--homes SET|DIR|HOME ...]
       [--commands N] [--seed S] [--explore-steps MAS] [--command-timeout S] [--write [FILE]]

For each home (default ``real``: the eight HouseExpo apartments; also ``real_dev``,
``real_heldout``, ``builtin``, a directory of home files, or homes by name such as
``real/he_65e9511c``) the whole graph of config/graph.yaml is started on that home
(``esni_bringup.reliability.ReliabilityGraph``: sim, explorer, segmentation, navigator and
commander as processes, objects from the home file), a client explores it through the
esni/explore action (frontier, at most ``--explore-steps`` steps; frontier completes every
real home within 2500), waits for the segmentation to settle, then says ``--commands``
generated commands (default 8) on esni/command, one at a time, and waits for each final
TaskStatus. A command that does not end within ``--command-timeout`` s is stopped ("stop")
and counted as no final status.

Commands come from the home's truth, never from what the robot believes: Bring, Navigate
(come/go to) and Find in a user's words ("bring the cup to the bedroom", "please come to
the kitchen", "where is my book"), only for room kinds and movable objects the home has,
seeded by ``--seed`` and the home's name. Each outcome is judged against esni/sim/ground_truth
(robot cell, held object, objects, true sections), not against the reported state; the rule
per kind is in ``esni_bringup.e2e_commands`` (Bring: the object lies in a room of that kind
and is not held; Navigate: the robot stands in a room of that kind; Find: the robot ends
next to the object, or the success reply names its true room).

Printed: a line per command as it ends, a table per home and in total (truly right,
reported SUCCEEDED, false successes = reported SUCCEEDED but truly wrong, honest failures
= FAILED or REFUSED with a reason, other = no final status, canceled or no reason), the
target line (>= 95 % of commands truly right), and every wrong command with the robot's
reply and the truth (a robot in no room is told with the nearest room), and the right Finds
whose reply names a wrong room. About half a minute a home (the eight real homes with 8
commands each: 4 minutes on 2 cores); node logs go to a temporary directory.

``--write [FILE]`` also writes the figures and every command to a JSON result file (default
``bench/results/real_homes.json``, format of ``esni_bringup.report``; data sets
``real_dev``, ``real_heldout``, ``real`` when all eight ran, ``development`` for built-in
homes; other homes cannot be written).
"""

import argparse
import os
import pathlib
import sys
import tempfile
import time
from typing import Optional

from reliability import use_sources
from result_file import add_write_argument, write_result

STOP_WAIT = 60.0  # longest wait for a timed-out command to end after "stop" [s]


def run_command(user, command, args: argparse.Namespace, kinds: list) -> dict:
    """Say one command, wait for its end (stop it after the timeout), judge it by the truth."""
    from esni_bringup.e2e_commands import judge
    from esni_core.codes import TaskState
    before = user.truth()
    begun = time.monotonic()
    outcome = user.say(command.text)
    try:
        final = user.wait_final(outcome, args.command_timeout)
    except TimeoutError:
        user.run('stop')
        user.tasks.wait(outcome, STOP_WAIT)
        final = None
    state = None if final is None else TaskState(final.state)
    reply = '' if final is None else final.message
    verdict = judge(command, before, user.truth(), state, reply, kinds)
    return {'text': command.text, 'expected': command.expected, 'state': state,
            'reply': reply, 'right': verdict.right, 'truth': verdict.truth,
            'note': verdict.note, 'seconds': time.monotonic() - begun,
            'robot_steps': int(final.robot_steps) if final else 0}


def run_home(home: str, commands: list, args: argparse.Namespace, log_dir: pathlib.Path,
             kinds: list) -> dict:
    """
    Start the graph on ``home``, explore it, run and judge ``commands``; return its row.

    A home whose graph fails (a node not ready, an exploration that never ends) keeps its
    error, and the commands it did not run count as wrong ("not run").
    """
    from esni_bringup.e2e_commands import Tally
    from esni_bringup.reliability import (explore_fully, ReliabilityGraph, User,
                                          wait_sections_settled)
    started = time.monotonic()
    row = {'home': home, 'explored': None, 'error': '', 'commands': []}
    graph = ReliabilityGraph(home, log_dir=log_dir)
    user = None
    try:
        graph.start()
        user = User('real_homes')
        user.wait_commander()
        _, result = explore_fully(user, args.explore_steps, args.explore_timeout)
        wait_sections_settled(user)
        row['explored'] = {'steps': int(result.steps), 'complete': bool(result.complete),
                           'seen_fraction': float(result.seen_fraction),
                           'objects_found': int(result.objects_found),
                           'error': result.error_msg, 'sections': sorted(user.section_names)}
        error = f'; {result.error_msg}' if result.error_msg else ''
        print(f'  explored in {time.monotonic() - started:.0f} s: {result.steps} steps, seen '
              f'{100 * result.seen_fraction:.0f} %, complete {result.complete}, '
              f'{result.objects_found} objects{error}; sections '
              f'{", ".join(sorted(user.section_names))}', flush=True)
        for command in commands:
            done = run_command(user, command, args, kinds)
            row['commands'].append(done)
            print(f'  [{len(row["commands"])}/{len(commands)} {done["seconds"]:5.1f} s] '
                  f'{command.text!r} -> {state_name(done["state"])}, '
                  f'{"right" if done["right"] else "WRONG"}: {done["reply"]}', flush=True)
    except (TimeoutError, RuntimeError, AssertionError) as error:
        row['error'] = f'{type(error).__name__}: {error}'
        print(f'  {home} failed: {row["error"]}', flush=True)
    finally:
        if user is not None:
            user.close()
        graph.stop()
    row['commands'] += [{'text': command.text, 'expected': command.expected, 'state': None,
                         'reply': '', 'right': False, 'truth': f'not run: {row["error"]}',
                         'note': '', 'seconds': 0.0, 'robot_steps': 0}
                        for command in commands[len(row['commands']):]]
    row['tally'] = Tally()
    for done in row['commands']:
        row['tally'].add(done['state'], done['reply'], done['right'])
        done['state'] = state_name(done['state'])
    row['seconds'] = time.monotonic() - started
    return row


def state_name(state) -> str:
    """Return a final state's name, or NO FINAL STATUS."""
    return state.name if state is not None else 'NO FINAL STATUS'


def percent(part: int, whole: int) -> str:
    """Return ``part`` of ``whole`` as a percentage ('-' of nothing)."""
    return f'{100 * part / whole:.0f} %' if whole else '-'


def print_table(rows: list[dict], total) -> None:
    """Print the per-home and total counts as a Markdown table."""
    print('| home | commands | truly right | reported SUCCEEDED | false successes | '
          'honest failures | other | explored steps | minutes |')
    print('|---|---|---|---|---|---|---|---|---|')
    lines = [(row['home'], row['tally'], (row['explored'] or {}).get('steps', '-'),
              row['seconds']) for row in rows]
    lines.append(('**total**', total, '', sum(row['seconds'] for row in rows)))
    for name, t, steps, seconds in lines:
        print(f'| {name} | {t.commands} | {t.right} ({percent(t.right, t.commands)}) | '
              f'{t.succeeded} | {t.false_successes} | {t.honest_failures} | {t.other} | '
              f'{steps} | {seconds / 60:.1f} |')


def main(argv: Optional[list[str]] = None) -> int:
    """Run the homes, print the table and the wrong commands; exit 1 below the target."""
    use_sources()
    from esni_bringup.e2e_commands import generate_commands, resolve_homes, Tally, TARGET
    from esni_core.home_io import load_home
    from esni_core.homes import data_set, HOME_SETS
    from esni_core.knowledge import load_knowledge_base
    from esni_ros.testing import claim_domain_id
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--homes', nargs='+', default=['real'], metavar='SET|DIR|HOME',
                        help=f'sets ({", ".join(HOME_SETS)}), directories of *.yaml homes or '
                             'homes by name or file (default real)')
    parser.add_argument('--commands', type=int, default=8, help='commands per home')
    parser.add_argument('--seed', type=int, default=0, help='seed of the commands')
    parser.add_argument('--explore-steps', type=int, default=3000,
                        help='step budget of the exploration [steps] (default 3000)')
    parser.add_argument('--explore-timeout', type=float, default=600.0,
                        help='longest exploration [s]')
    parser.add_argument('--command-timeout', type=float, default=240.0,
                        help='longest command before it is stopped [s]')
    add_write_argument(parser, 'real_homes')
    args = parser.parse_args(argv)
    try:
        homes = resolve_homes(args.homes)
    except ValueError as error:
        parser.error(str(error))
    if args.write and any(data_set(home) is None for home in homes):
        parser.error('--write records the shipped homes only (their data sets): '
                     f'{", ".join(h for h in homes if data_set(h) is None)} are none')
    knowledge_base = load_knowledge_base()
    kinds = list(knowledge_base.section_names)
    claim_domain_id()
    log_root = pathlib.Path(tempfile.mkdtemp(prefix='esni-real-homes-e2e-'))
    print(f'{len(homes)} homes, {args.commands} commands each, seed {args.seed}; load '
          f'average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; node logs in '
          f'{log_root}', flush=True)
    started = time.monotonic()
    rows, total = [], Tally()
    for number, home in enumerate(homes, 1):
        commands = generate_commands(load_home(home, knowledge_base), knowledge_base,
                                     args.commands, args.seed)
        print(f'[{number}/{len(homes)}] {home}', flush=True)
        log_dir = log_root / home.replace('/', '_')
        log_dir.mkdir(parents=True, exist_ok=True)
        rows.append(run_home(home, commands, args, log_dir, kinds))
        rows[-1]['data_set'] = data_set(home)
        total += rows[-1]['tally']
    print()
    print_table(rows, total)
    share = total.right / total.commands if total.commands else 0.0
    print(f'\ntarget: >= {100 * TARGET:.0f} % of commands truly right: measured '
          f'{100 * share:.1f} % ({total.right}/{total.commands}), '
          f'{"met" if share >= TARGET else "MISSED"}')
    wrong = [(row['home'], c) for row in rows for c in row['commands'] if not c['right']]
    if wrong:
        print('\nwrong commands (reply, then the truth):')
    for home, c in wrong:
        print(f'- {home}: {c["text"]!r} ({c["expected"]}) -> {c["state"]}: {c["reply"]!r}\n'
              f'  truth: {c["truth"]}')
    notes = [(row['home'], c) for row in rows for c in row['commands'] if c['note']]
    if notes:
        print('\nright, with a note:')
    for home, c in notes:
        print(f'- {home}: {c["text"]!r} -> {c["reply"]!r}\n  {c["note"]}; truth: {c["truth"]}')
    if args.write:
        sets = [row['data_set'] for row in rows]
        if set(HOME_SETS['real']) <= set(homes):
            sets.append('real')
        payload = {'target': TARGET, 'share_right': share, 'total': vars(total),
                   'homes': [{**row, 'tally': vars(row['tally'])} for row in rows]}
        command = (f'python3 bench/real_homes_bench.py --homes {" ".join(args.homes)} '
                   f'--commands {args.commands} --seed {args.seed} --explore-steps '
                   f'{args.explore_steps} --write')
        write_result(args.write, 'bench/real_homes_bench.py', command,
                     {'homes': args.homes, 'commands': args.commands, 'seed': args.seed,
                      'explore_steps': args.explore_steps,
                      'command_timeout': args.command_timeout},
                     time.monotonic() - started, sets, payload)
    return 0 if share >= TARGET else 1


if __name__ == '__main__':
    sys.exit(main())
