"""
The ``esni`` command line: one sub-command per module of ``esni_bringup.commands``.

Each command module defines ``HELP`` (one line), ``add_arguments(parser)`` and
``run(args) -> int`` (the exit code). Adding a command is adding a module and its name here.
"""

import argparse
import importlib
import sys
from typing import Optional

COMMANDS = ['demo', 'up', 'say', 'rooms', 'parse', 'evaluate', 'experiment', 'report', 'render',
            'record', 'replay', 'watch']


def build_parser(selected: Optional[str] = None) -> argparse.ArgumentParser:
    """
    Return the argument parser with every command's sub-parser.

    Only the ``selected`` command's options are added: some pull in heavy libraries (NLTK,
    matplotlib), and ``esni --help`` or ``esni up`` should not wait for them.
    """
    parser = argparse.ArgumentParser(
        prog='esni', description='ESNI: a household robot that explores, segments, navigates '
        'and follows instructions (ROS 2 Jazzy).')
    subparsers = parser.add_subparsers(dest='command', metavar='COMMAND')
    subparsers.add_parser('build', help='set up .venv and build the workspace (./esni only)')
    subparsers.add_parser('test', help='build, then run every test (./esni only)')
    for name in COMMANDS:
        module = importlib.import_module(f'esni_bringup.commands.{name}')
        sub = subparsers.add_parser(name, help=module.HELP, description=module.HELP)
        if name != selected:
            continue
        try:
            module.add_arguments(sub)
        except ImportError as error:  # a node package is not built (yet)
            sub.set_defaults(run=_unavailable(name, error))
            continue
        sub.set_defaults(run=module.run)
    return parser


def _unavailable(name: str, error: ImportError):
    def run(args: argparse.Namespace) -> int:
        print(f'esni {name}: not available ({error}); build the workspace with ./esni build',
              file=sys.stderr)
        return 1
    return run


def main(argv: Optional[list[str]] = None) -> int:
    """Run the command named on the command line; return its exit code."""
    argv = sys.argv[1:] if argv is None else argv
    parser = build_parser(next((word for word in argv if not word.startswith('-')), None))
    args = parser.parse_args(argv)
    if not getattr(args, 'run', None):
        parser.print_help()
        return 0 if args.command is None else 2
    try:
        return args.run(args)
    except KeyboardInterrupt:
        return 130


if __name__ == '__main__':
    sys.exit(main())
