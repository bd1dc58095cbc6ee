"""
``ros2 bag info``, with ros2bag's (Jazzy) options and output, for single MCAP files.

Mirrors ``ros2bag/ros2bag/verb/info.py`` and ``ros2bag/ros2bag/api/__init__.py``
(``add_standard_reader_args``, ``check_path_exists``); the reading and the text are
``api.bag``. rosbag2 has no wheels: only ``.mcap`` files (``esni record``'s, or rosbag2's own
``<bag>/<bag>_0.mcap``) are read, not bag directories with their ``metadata.yaml``.
"""

import argparse
import os
from typing import Union

from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.api import bag as bag_api


def check_path_exists(value: str) -> str:
    """Argparse type of the bag path: it must exist (ros2bag's message otherwise)."""
    if os.path.exists(value):
        return value
    raise argparse.ArgumentTypeError(f"Bag path '{value}' does not exist!")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``info`` verb."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}
    text = 'Print information about a bag to the screen'
    sub = verbs.add_parser('info', help=text, description=text, **common)
    sub.add_argument('bag_path', type=check_path_exists,
                     help='Bag to open (here: an .mcap file)')
    sub.add_argument('-s', '--storage', default='', choices=[bag_api.STORAGE_ID],
                     help='Storage implementation of bag. By default attempts to detect '
                          'automatically - use this argument to override.')
    sub.add_argument('-t', '--topic-name', action='store_true',
                     help='Only display topic names.')
    sub.set_defaults(verb_main=info_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


def info_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the bag's metadata as rosbag2 does (or only its topic names)."""
    if os.path.isdir(args.bag_path):
        return (f"'{args.bag_path}' is a bag directory: this stand-in reads single .mcap "
                'files only (give the .mcap file inside it)')
    try:
        metadata = bag_api.read_mcap_metadata(args.bag_path)
    except (OSError, ValueError) as error:
        return str(error)
    if args.topic_name:
        for name in bag_api.topic_names(metadata):
            print(name)
    else:
        print(bag_api.format_bag_metadata(metadata))
    return 0
