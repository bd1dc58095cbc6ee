"""``esni record [-o FILE.mcap] [--duration S] [--topics ...]``: record ESNI topics to MCAP."""

import argparse
import sys
import time

HELP = 'record every ESNI topic (/esni/*) and /map into an MCAP file (Foxglove, ros2 bag)'


def default_output() -> str:
    """Return a new file name in ``out/``, named like rosbag2's bags by the local time."""
    return time.strftime('out/esni_%Y_%m_%d-%H_%M_%S.mcap')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``record``."""
    parser.add_argument('-o', '--output', metavar='FILE.mcap',
                        help='MCAP file to write (default: out/esni_<date>-<time>.mcap)')
    parser.add_argument('--duration', type=float, metavar='S',
                        help='stop after S seconds (default: at Ctrl-C)')
    parser.add_argument('--topics', nargs='+', metavar='TOPIC',
                        help='record only these topics (default: /esni/* and /map, '
                        'hidden action topics left out)')


def run(args: argparse.Namespace) -> int:
    """
    Record until the duration ends or Ctrl-C, then print a summary.

    :returns: 0 when the file was written, 1 when it cannot be written.
    """
    from esni_bringup.recording import record, summary

    output = args.output or default_output()
    if args.duration is not None and args.duration <= 0:
        print('esni record: --duration must be positive', file=sys.stderr)
        return 2
    until = f'for {args.duration:g} s' if args.duration else 'until Ctrl-C'

    def ready() -> None:
        print(f'recording to {output} {until}', flush=True)

    try:
        writer = record(output, args.duration, args.topics,
                        log=lambda line: print(line, flush=True), on_ready=ready)
    except OSError as error:
        print(f'esni record: cannot write {output}: {error}', file=sys.stderr)
        return 1
    print(summary(writer), flush=True)
    if not writer.counts:
        print('esni record: no ESNI topic was published (is the robot running?)',
              file=sys.stderr)
    return 0
