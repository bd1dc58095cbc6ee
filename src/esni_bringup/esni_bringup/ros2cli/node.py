"""
``ros2 node list|info``, with ros2node's (Jazzy) options, output and errors.

Mirrors ros2cli's ``ros2node/command/node.py`` and ``ros2node/verb/list.py`` and ``info.py``;
the logic is ``api.node``.
"""

import argparse
import sys
from typing import Union

from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.api import node as node_api
from esni_bringup.ros2cli.direct import add_graph_arguments
from esni_bringup.ros2cli.strategy import NodeStrategy


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``list`` and ``info`` verbs."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}

    sub = verbs.add_parser('list', help='Output a list of available nodes',
                           description='Output a list of available nodes', **common)
    sub.add_argument('-a', '--all', action='store_true',
                     help='Display all nodes even hidden ones')
    sub.add_argument('-c', '--count-nodes', '--count', action='store_true',
                     help='Only display the number of nodes discovered')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=list_main)

    sub = verbs.add_parser('info', help='Output information about a node',
                           description='Output information about a node', **common)
    sub.add_argument('node_name', help='Fully qualified node name to request information')
    sub.add_argument('--include-hidden', action='store_true',
                     help='Display hidden topics, services, and actions as well')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=info_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


def _print(lines: list[str], warnings: list[str]) -> None:
    for warning in warnings:
        print(warning, file=sys.stderr)
    for line in lines:
        print(line)


def list_main(args: argparse.Namespace) -> int:
    """Print the nodes' full names, sorted, or their number."""
    with NodeStrategy(args) as strategy:
        graph = strategy.graph()
    _print(*node_api.list_output(graph, args.all, args.count_nodes))
    return 0


def info_main(args: argparse.Namespace) -> int:
    """Print a node's subscribers, publishers, services and actions."""
    with NodeStrategy(args) as strategy:
        graph = strategy.graph()
    _print(*node_api.info_output(graph, args.node_name, args.include_hidden))
    return 0
