#!/usr/bin/env python3
"""
ESNI reliability under load: run the load cases and print a table (case, expected, observed).

Usage: source env.sh && python3 bench/reliability.py [--soak-minutes M] [--quick]
       [--cases burst moves pipeline soak] [--seed S] [--pipeline-size N] [--moves N]

Cases:
- ``burst``: 200 commands published at once on /esni/command to the whole graph (paper home,
  explored first). The commander's documented rule: one task runs, at most ``queue_size``
  (10) wait, every further command is REFUSED ("my queue is full"); statements run at once.
  Every command must get exactly one final status and one reply: none silently lost.
- ``moves``: 10 000 /esni/sim/move calls (seeded random directions, 4 in flight) to a
  sim_node: the sim's step count must equal the number of successful moves, every call is
  answered, and a ground-truth call made meanwhile is answered quickly (responsive).
- ``pipeline``: a seeded 400x400 rooms home explored (frontier strategy, pure World) and
  segmented (rooms method) with the section graph; times printed.
- ``soak``: random commands on random homes (built-in and seeded synthetic, objects sampled
  with a seed) through the whole graph, for ``--soak-minutes`` of wall time (default 1; the
  long run is ``--soak-minutes 60``): every command ends within its timeout (no stuck goal,
  no goal left active), every object is accounted for after each command (held or on the
  floor), and the RSS of each node process (/proc/PID/status VmRSS) grows by at most
  ``RSS_BOUND_MB`` from the first sample after warm-up to the last.

The harness and the cases live in ``esni_bringup.reliability``, which the reliability tests
(``src/esni_bringup/test/test_reliability_*.py``) share; this file is the command line.
"""

import argparse
import os
import pathlib
import sys
import tempfile
from typing import Optional

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [path for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]


def use_sources() -> None:
    """Put every src/* package first on sys.path and PYTHONPATH (as tools/dev-pytest does)."""
    paths = [str(path) for path in SOURCES]
    sys.path[:0] = [p for p in paths if p not in sys.path]
    old = os.environ.get('PYTHONPATH', '')
    os.environ['PYTHONPATH'] = os.pathsep.join(paths + ([old] if old else []))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')


def print_table(rows: list) -> None:
    """Print the rows as a Markdown table."""
    print('| case | expected | observed | ok |')
    print('|---|---|---|---|')
    for row in rows:
        print(f'| {row.case} | {row.expected} | {row.observed} | '
              f'{"yes" if row.ok else "NO"} |')


def main(argv: Optional[list[str]] = None) -> int:
    """Run the selected load cases and print the table; exit 1 if one fails."""
    use_sources()
    from esni_bringup.reliability import (BURST, case_burst, case_moves, case_pipeline,
                                          explore_fully, MOVES, PIPELINE_SIZE,
                                          ReliabilityGraph, soak, soak_row, User)
    from esni_ros.testing import claim_domain_id
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--cases', nargs='+', default=['burst', 'moves', 'pipeline', 'soak'],
                        choices=['burst', 'moves', 'pipeline', 'soak'])
    parser.add_argument('--soak-minutes', type=float, default=1.0)
    parser.add_argument('--moves', type=int, default=MOVES)
    parser.add_argument('--burst', type=int, default=BURST)
    parser.add_argument('--pipeline-size', type=int, default=PIPELINE_SIZE)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--quick', action='store_true',
                        help='the CI sizes: 1000 moves, a 120x120 home, a 1-minute soak')
    parser.add_argument('-v', '--verbose', action='store_true')
    args = parser.parse_args(argv)
    if args.quick:
        args.moves, args.pipeline_size = min(args.moves, 1000), min(args.pipeline_size, 120)
        args.soak_minutes = min(args.soak_minutes, 1.0)
    claim_domain_id()
    print(f'load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores', flush=True)
    rows = []
    if 'moves' in args.cases:
        rows.append(case_moves(args.moves, seed=args.seed))
        print(rows[-1].observed, flush=True)
    if 'pipeline' in args.cases:
        rows.append(case_pipeline(args.pipeline_size, args.seed))
        print(rows[-1].observed, flush=True)
    if 'burst' in args.cases or 'soak' in args.cases:
        log_dir = pathlib.Path(tempfile.mkdtemp(prefix='esni-reliability-'))
        graph = ReliabilityGraph('paper', overrides={
            'sim': {'objects': 'sampled'}, 'commander': {'timeouts.server': 3.0}},
            log_dir=log_dir)
        user = None
        try:
            graph.start()
            user = User()
            user.wait_commander()
            status, result = explore_fully(user)
            print(f'explored the paper home: {result.steps} steps', flush=True)
            if 'burst' in args.cases:
                rows.append(case_burst(user, args.burst))
                print(rows[-1].observed, flush=True)
            if 'soak' in args.cases:
                seconds = 60.0 * args.soak_minutes
                report = soak(graph, user, seconds, args.seed, log=print if args.verbose
                              else lambda line: None)
                rows.append(soak_row(report, seconds))
                for problem in report.stuck + report.lost:
                    print(f'  problem: {problem}')
        finally:
            if user is not None:
                user.close()
            graph.stop()
            print(f'node logs in {log_dir}')
    print()
    print_table(rows)
    return 0 if all(row.ok for row in rows) else 1


if __name__ == '__main__':
    sys.exit(main())
