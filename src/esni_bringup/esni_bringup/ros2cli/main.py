"""
``ros2``: the command line of ESNI's ros2cli stand-in (one module per command, see COMMANDS).

Installed as the ``ros2`` console script of esni_bringup; ``env.sh`` links it into PATH only
where ``command -v ros2`` finds nothing. Run from sources as
``python -m esni_bringup.ros2cli.main``.
"""

import argparse
import importlib
import signal
import sys
from typing import Optional, Sequence

from esni_bringup.ros2cli import STANDIN_NOTE

# Command name -> one-line help; each is the module esni_bringup.ros2cli.<name>.
COMMANDS = {
    'action': 'Various action related sub-commands',
    'bag': 'Various rosbag related sub-commands',
    'daemon': 'Various daemon related sub-commands',
    'interface': 'Show information about ROS interfaces',
    'node': 'Various node related sub-commands',
    'param': 'Various param related sub-commands',
    'run': 'Run a package specific executable',
    'service': 'Various service related sub-commands',
    'topic': 'Various topic related sub-commands',
}


def build_parser(argv: Sequence[str] = ()) -> argparse.ArgumentParser:
    """
    Return the parser of ``ros2``: one sub-parser per command.

    Only the command named in ``argv`` gets its module imported and its arguments, so that
    ``ros2 run`` does not pay for importing rclpy.
    """
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}
    parser = argparse.ArgumentParser(
        prog='ros2', description='ros2 is an extensible command-line tool for ROS 2 '
        "(here: ESNI's stand-in, with the commands below only).", **common)
    commands = parser.add_subparsers(dest='command', metavar='Commands')
    chosen = next((arg for arg in argv if not arg.startswith('-')), None)
    for name, text in COMMANDS.items():
        sub = commands.add_parser(name, help=text, description=text, **common)
        if name == chosen:
            module = importlib.import_module(f'esni_bringup.ros2cli.{name}')
            module.add_arguments(sub)
            sub.set_defaults(command_main=module.main, command_parser=sub)
    return parser


def main(argv: Optional[list[str]] = None) -> int:
    """
    Run ``ros2`` with ``argv``; return the exit code.

    As ros2cli does: an error text goes to stderr with exit code 1, Ctrl-C ends with code 2
    (SIGINT), and a command or verb left out prints its help.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    if getattr(args, 'verb', '') is None:
        args.command_parser.print_help()
        print(f'\nCall `ros2 {args.command} <command> -h` for more detailed usage.')
        return 0
    try:
        rc = args.command_main(args)
    except KeyboardInterrupt:
        rc = int(signal.SIGINT)
    except (ValueError, RuntimeError) as error:
        rc = str(error)
    except Exception as error:
        # A topic, service or node name rclpy refuses: its text says what is wrong. Looked up
        # in sys.modules, as ros2 run never imports rclpy (and then raises none of these).
        names = sys.modules.get('rclpy.exceptions')
        if names is None or not isinstance(error, names.NameValidationException):
            raise
        rc = str(error)
    if isinstance(rc, str):
        print(rc, file=sys.stderr)
        return 1
    return 0 if rc is None else rc


if __name__ == '__main__':
    sys.exit(main())
