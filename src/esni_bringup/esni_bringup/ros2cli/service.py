"""
``ros2 service list|type|find|call``, with ros2service's (Jazzy) options, output and errors.

Mirrors ros2cli's ``ros2service/command/service.py`` and ``ros2service/verb/list.py``,
``type.py``, ``find.py`` and ``call.py``; the logic is ``api.service``. ``call`` runs its own
hidden node named as ros2service's (``_ros2cli_requester_<pkg>_<Type>``), which neither needs
the graph nor starts a daemon (as ros2service's does not).
"""

import argparse
import sys
import time
from typing import Union

from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.api import service as service_api
from esni_bringup.ros2cli.direct import add_graph_arguments, DirectNode, NODE_NAME_PREFIX
from esni_bringup.ros2cli.strategy import NodeStrategy


def _hidden_services_argument(parser: argparse.ArgumentParser) -> None:
    # ros2service has it on the command and, for visibility, on the verbs that read the graph.
    parser.add_argument('--include-hidden-services', action='store_true',
                        default=argparse.SUPPRESS, help='Consider hidden services as well')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``list``, ``type``, ``find`` and ``call`` verbs."""
    parser.add_argument('--include-hidden-services', action='store_true',
                        help='Consider hidden services as well')
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}

    sub = verbs.add_parser('call', help='Call a service', description='Call a service',
                           **common)
    sub.add_argument('service_name',
                     help="Name of the ROS service to call to (e.g. '/add_two_ints')")
    sub.add_argument('service_type', help="Type of the ROS service (e.g. 'std_srvs/srv/Empty')")
    group = sub.add_mutually_exclusive_group()
    group.add_argument('values', nargs='?', default='{}',
                       help='Values to fill the service request with in YAML format (e.g. '
                            "'{a: 1, b: 2}'), otherwise the service request will be published "
                            'with default values')
    group.add_argument('--stdin', action='store_true', help='Read values from standard input')
    sub.add_argument('-r', '--rate', metavar='N', type=float,
                     help='Repeat the call at a specific rate in Hz')
    sub.set_defaults(verb_main=call_main)

    sub = verbs.add_parser('find', help='Output a list of available services of a given type',
                           description='Output a list of available services of a given type',
                           **common)
    sub.add_argument('service_type', help='Name of the ROS service type to filter for '
                                          "(e.g. 'rcl_interfaces/srv/ListParameters')")
    sub.add_argument('-c', '--count-services', action='store_true',
                     help='Only display the number of services discovered')
    _hidden_services_argument(sub)
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=find_main)

    sub = verbs.add_parser('list', help='Output a list of available services',
                           description='Output a list of available services', **common)
    sub.add_argument('-t', '--show-types', action='store_true',
                     help='Additionally show the service type')
    sub.add_argument('-c', '--count-services', '--count', action='store_true',
                     help='Only display the number of services discovered')
    _hidden_services_argument(sub)
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=list_main)

    sub = verbs.add_parser('type', help="Output a service's type",
                           description="Output a service's type", **common)
    sub.add_argument('service_name', help='Name of the ROS service to get type '
                                          "(e.g. '/talker/list_parameters')")
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=type_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


def _services(args: argparse.Namespace) -> list:
    with NodeStrategy(args) as strategy:
        return strategy.graph().services


def list_main(args: argparse.Namespace) -> int:
    """Print the services of the graph, sorted, one a line."""
    for line in service_api.list_lines(_services(args), args.show_types,
                                       args.include_hidden_services, args.count_services):
        print(line)
    return 0


def type_main(args: argparse.Namespace) -> int:
    """Print a service's type; exit code 1 (and no output) when there is no such service."""
    type_name = service_api.service_type(_services(args), args.service_name,
                                         args.include_hidden_services)
    if type_name is None:
        return 1
    print(type_name)
    return 0


def find_main(args: argparse.Namespace) -> int:
    """Print the services of a type."""
    for line in service_api.find_lines(_services(args), args.service_type,
                                       args.include_hidden_services, args.count_services):
        print(line)
    return 0


def call_main(args: argparse.Namespace) -> Union[int, str]:
    """Call a service once, or at ``--rate`` until Ctrl-C; print the request and response."""
    if args.rate is not None and args.rate <= 0:
        raise RuntimeError('rate must be greater than zero')
    period = 1.0 / args.rate if args.rate else None
    srv_class = service_api.service_class(args.service_type)
    values = sys.stdin.read() if args.stdin else args.values
    package, name = args.service_type.split('/')[0], args.service_type.split('/')[-1]
    with DirectNode(node_name=f'{NODE_NAME_PREFIX}_requester_{package}_{name}',
                    spin_time=0.0) as node:
        client = node.node.create_client(srv_class, args.service_name)
        request = service_api.make_request(srv_class, values)
        if not client.service_is_ready():
            print(service_api.WAITING, flush=True)
            node.spin_until(client.service_is_ready)
        while True:
            print(service_api.request_text(request), flush=True)
            last_call = time.monotonic()
            future = client.call_async(request)
            response = node.spin_until_future_complete(future)
            if response is None:
                raise RuntimeError('Exception while calling service: %r' % future.exception())
            print(service_api.response_text(response), flush=True)
            if period is None:
                break
            node.spin_for(last_call + period - time.monotonic())
        node.node.destroy_client(client)
    return 0
