"""``ros2 daemon start|stop|status``, with ros2cli's (Jazzy) output."""

import argparse
from typing import Union

from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.strategy import is_daemon_running, shutdown_daemon, spawn_daemon


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``start``, ``stop`` and ``status`` verbs."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}
    for name, text, verb_main in (
            ('start', "Start the daemon if it isn't running", start_main),
            ('status', 'Output the status of the daemon', status_main),
            ('stop', 'Stop the daemon if it is running', stop_main)):
        sub = verbs.add_parser(name, help=text, description=text, **common)
        sub.set_defaults(verb_main=verb_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


def start_main(args: argparse.Namespace) -> None:
    """Start the daemon unless one runs."""
    if is_daemon_running():
        print('The daemon is already running')
        return
    spawn_daemon()
    print('The daemon has been started')


def status_main(args: argparse.Namespace) -> None:
    """Say whether the daemon runs."""
    print('The daemon is running' if is_daemon_running() else 'The daemon is not running')


def stop_main(args: argparse.Namespace) -> None:
    """Stop the daemon if it runs."""
    print('The daemon has been stopped' if shutdown_daemon() else 'The daemon is not running')
