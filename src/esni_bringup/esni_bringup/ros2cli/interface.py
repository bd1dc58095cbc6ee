"""
``ros2 interface list|package|packages|show``, with ros2interface's (Jazzy) options and output.

Mirrors ros2cli's ``ros2interface/command/interface.py`` and ``ros2interface/verb/list.py``,
``package.py``, ``packages.py`` and ``show.py``; the logic is ``api.interface``. No rclpy and
no graph: everything comes from the ament index and the installed interface files.
"""

import argparse
import sys
from typing import Union

from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.api import interface as interface_api


class ReadStdinPipe(argparse.Action):
    """Take the argument from stdin when it is ``-`` (ros2interface's action)."""

    def __call__(self, parser, namespace, values, option_string=None):
        if values == '-':
            if sys.stdin.isatty():
                parser.error('expected stdin pipe')
            values = sys.stdin.readline().strip()
        if not values:
            parser.error('the passed value is empty')
        setattr(namespace, self.dest, values)


def _kind_arguments(parser: argparse.ArgumentParser, what: str = 'Print out only the {} types',
                    actions: str = 'action') -> None:
    parser.add_argument('-m', '--only-msgs', action='store_true', help=what.format('message'))
    parser.add_argument('-s', '--only-srvs', action='store_true', help=what.format('service'))
    parser.add_argument('-a', '--only-actions', action='store_true', help=what.format(actions))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``list``, ``package``, ``packages`` and ``show`` verbs."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}

    sub = verbs.add_parser('list', help='List all interface types available',
                           description='List all interface types available', **common)
    _kind_arguments(sub)
    sub.set_defaults(verb_main=list_main)

    text = 'Output a list of available interface types within one package'
    sub = verbs.add_parser('package', help=text, description=text, **common)
    _kind_arguments(sub)
    sub.add_argument('package_name', help="Name of the ROS package (e.g. 'example_interfaces')")
    sub.set_defaults(verb_main=package_main)

    text = 'Output a list of packages that provide interfaces'
    sub = verbs.add_parser('packages', help=text, description=text, **common)
    _kind_arguments(sub, 'Only list packages that generate {}s', 'action')
    sub.set_defaults(verb_main=packages_main)

    sub = verbs.add_parser('show', help='Output the interface definition',
                           description='Output the interface definition', **common)
    comments = sub.add_mutually_exclusive_group()
    comments.add_argument('--all-comments', action='store_true',
                          help='Show all comments, including for nested interface definitions')
    comments.add_argument('--no-comments', action='store_true',
                          help='Show no comments or whitespace')
    sub.add_argument('type', action=ReadStdinPipe,
                     help="Show an interface definition (e.g. 'example_interfaces/msg/String'). "
                          "Passing '-' reads the argument from stdin (e.g. "
                          "'ros2 topic type /chatter | ros2 interface show -').")
    sub.set_defaults(verb_main=show_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


def _kinds(args: argparse.Namespace) -> tuple[bool, bool, bool]:
    return args.only_msgs, args.only_srvs, args.only_actions


def list_main(args: argparse.Namespace) -> int:
    """Print every interface type, by kind."""
    for line in interface_api.list_lines(interface_api.get_interfaces(), *_kinds(args)):
        print(line)
    return 0


def package_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the interface types of one package."""
    try:
        interfaces = interface_api.get_interfaces([args.package_name])
    except LookupError as error:
        return str(error)
    for line in interface_api.package_lines(interfaces, *_kinds(args)):
        print(line)
    return 0


def packages_main(args: argparse.Namespace) -> int:
    """Print the packages that have interfaces (of the kinds asked)."""
    for line in interface_api.packages_lines(interface_api.get_interfaces(), *_kinds(args)):
        print(line)
    return 0


def _read(identifier: str) -> str:
    return interface_api.interface_text(identifier,
                                        note=lambda text: print(text, file=sys.stderr))


def show_main(args: argparse.Namespace) -> Union[int, str]:
    """Print an interface's definition, nested types expanded one tab deeper."""
    try:
        for line in interface_api.show_lines(args.type, args.all_comments or not args.no_comments,
                                             args.all_comments, read=_read):
            print(line)
    except (ValueError, LookupError) as error:
        return str(error)
    return 0
