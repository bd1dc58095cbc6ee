"""
``ros2 param list|get|set|describe|dump|load|delete``, with ros2param's (Jazzy) output.

Mirrors ros2cli's ``ros2param/ros2param/verb/*.py`` and the service calls of
``ros2param/ros2param/api/__init__.py``; the texts and rules are in ``api.param``. The node
is looked up in the graph (``NodeStrategy``: the daemon's, else a direct node's), waiting up
to ``--timeout`` s for it to appear (ros2node's wait_for_node); then the direct node calls the
node's parameter services through rclpy's ``AsyncParameterClient``. Every wait is bounded:
the services get ros2param's 5 s to appear (``Wait for service timed out``, exit code 1) and
each answer ``SERVICE_TIMEOUT`` s (Jazzy waits for ever). ``list`` without a node prints a
node's failure (services not there, a failed call) to stderr and goes on with the next, as
ros2param does for a failed call, then exits with code 1. As in ros2cli, a refused ``set``,
``load`` or ``delete`` prints the node's reason to stderr and still exits with code 0.
"""

import argparse
import contextlib
from dataclasses import dataclass
import sys
import time
from typing import Any, Callable, Iterator, Optional, Union

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.api import node as node_api, param as param_api
from esni_bringup.ros2cli.api.graph import NodeInfo
from esni_bringup.ros2cli.direct import add_graph_arguments, DirectNode
from esni_bringup.ros2cli.strategy import NodeStrategy
from rcl_interfaces.msg import Parameter, ParameterValue
from rclpy.parameter_client import AsyncParameterClient

# ros2param's wait for a node's parameter services [s].
SERVICE_WAIT = 5.0
# Longest wait for one answer of a parameter service [s] (the stand-in's bound).
SERVICE_TIMEOUT = 10.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``list``, ``get``, ``set``, ``describe``, ``dump``, ``load``, ``delete`` verbs."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}

    def verb(name: str, text: str, verb_main, node_optional: bool = False,
             timeout: bool = True) -> argparse.ArgumentParser:
        sub = verbs.add_parser(name, help=text, description=text, **common)
        sub.add_argument('node_name', nargs='?' if node_optional else None,
                         help='Name of the ROS node')
        sub.add_argument('--include-hidden-nodes', action='store_true',
                         help='Consider hidden nodes as well')
        if timeout:
            sub.add_argument('--timeout', metavar='N', type=int, default=1,
                             help='Wait for N seconds until node becomes available '
                                  '(default %(default)s sec)')
        add_graph_arguments(sub)
        sub.set_defaults(verb_main=verb_main)
        return sub

    sub = verb('list', 'Output a list of available parameters', list_main,
               node_optional=True, timeout=False)
    sub.add_argument('--param-prefixes', nargs='+', default=[],
                     help='Only list parameters with the provided prefixes')
    sub.add_argument('--param-type', action='store_true',
                     help='Print parameter types with parameter names')
    sub.add_argument('--filter', metavar='filter_regex',
                     help='Filter parameters with a regular expression')

    sub = verb('get', 'Get parameter', get_main)
    sub.add_argument('parameter_name', help='Name of the parameter')
    sub.add_argument('--hide-type', action='store_true', help='Hide the type information')

    sub = verb('set', 'Set parameter', set_main)
    sub.add_argument('parameter_name', help='Name of the parameter')
    sub.add_argument('value', help='Value of the parameter')

    sub = verb('describe', 'Show descriptive information about declared parameters',
               describe_main)
    sub.add_argument('parameter_names', nargs='+', help='Names of the parameters')

    verb('dump', 'Show all of the parameters of a node in a YAML file format', dump_main)

    sub = verb('load', 'Load parameter file for a node', load_main)
    sub.add_argument('parameter_file', help='Parameter file')
    sub.add_argument('--use-wildcard', action='store_true',
                     help="Load parameters in the '/**' namespace into the node")

    sub = verb('delete', 'Delete parameter', delete_main)
    sub.add_argument('parameter_names', nargs='+', metavar='parameter_name',
                     help='Name of the parameter')


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


# --- nodes and calls ------------------------------------------------------------------------

def _nodes(strategy: NodeStrategy, include_hidden: bool) -> list[NodeInfo]:
    return node_api.visible_nodes(strategy.graph(), include_hidden)


def _wait_for_node(strategy: NodeStrategy, args: argparse.Namespace) -> Optional[str]:
    """
    Return the node's full name once the graph has it, None ``--timeout`` s after.

    The timeout counts from the first graph read, as ros2cli's counts from after its direct
    node's discovery spin: without a daemon that read already waited for discovery to settle.
    """
    name = param_api.absolute_node_name(args.node_name)
    deadline = None
    while True:
        if any(node.full_name == name for node in _nodes(strategy, args.include_hidden_nodes)):
            return name
        deadline = deadline or time.monotonic() + args.timeout
        if time.monotonic() >= deadline:
            return None
        strategy.direct_node().spin_for(0.1)


def _client(node: DirectNode, node_name: str) -> Optional[AsyncParameterClient]:
    """Return a client of the node's parameter services, None if they did not appear."""
    client = AsyncParameterClient(node.node, node_name)
    return client if node.spin_until(client.services_are_ready, SERVICE_WAIT) else None


def _answer(node: DirectNode, future: Any, node_name: str, service: str = '') -> Any:
    """
    Spin until the service answered; return the response.

    :raises RuntimeError: ros2param's text, when it failed or gave no answer in time.
    """
    if not node.spin_until(future.done, SERVICE_TIMEOUT):
        future.cancel()
        raise RuntimeError(param_api.service_error(
            node_name, f'no answer within {SERVICE_TIMEOUT:g} s', service))
    if future.result() is None:
        raise RuntimeError(param_api.service_error(node_name, future.exception(), service))
    return future.result()


@dataclass
class _Connection:
    """The direct node and a ready client of one node's parameter services."""

    node: DirectNode
    client: AsyncParameterClient
    node_name: str

    def call(self, future: Any, service: str = '') -> Any:
        """Return the answer to a request of ``client`` (see ``_answer``)."""
        return _answer(self.node, future, self.node_name, service)


@contextlib.contextmanager
def _connect(args: argparse.Namespace,
             timed_out: Callable[[str], str] = lambda _: param_api.SERVICE_TIMED_OUT
             ) -> Iterator[_Connection]:
    """
    Find the node of ``args`` and connect to its parameter services.

    :param timed_out: the error text when its services do not appear, given the node name.
    :raises RuntimeError: ``Node not found``, or the ``timed_out`` text.
    """
    with NodeStrategy(args) as strategy:
        node_name = _wait_for_node(strategy, args)
        if node_name is None:
            raise RuntimeError(param_api.NODE_NOT_FOUND)
        direct = strategy.direct_node()
        client = _client(direct, node_name)
        if client is None:
            raise RuntimeError(timed_out(node_name))
        yield _Connection(direct, client, node_name)


def _value(msg: ParameterValue) -> param_api.Value:
    # The fields as they are (message_to_ordereddict would turn a byte array into text).
    return param_api.value_of({field: getattr(msg, field)
                               for field in msg.get_fields_and_field_types()})


def _parameter_msg(name: str, value: param_api.Value) -> Parameter:
    msg = Parameter(name=name)
    api.set_message_fields(msg.value, param_api.value_fields(value))
    return msg


def _print_results(verb: str, names: list[str], results: list, prefixed: bool) -> None:
    for name, result in zip(names, results):
        print(param_api.result_line(verb, result.successful, result.reason, name, prefixed),
              file=sys.stdout if result.successful else sys.stderr)


# --- list -----------------------------------------------------------------------------------

def _list(node: DirectNode, client: AsyncParameterClient, node_name: str,
          args: argparse.Namespace) -> tuple[list[str], Optional[dict[str, int]]]:
    """
    Return the node's parameter names that ``args`` asks for, and their types if asked.

    :raises RuntimeError: see ``_answer``.
    """
    response = _answer(node, client.list_parameters(args.param_prefixes or None), node_name)
    names = param_api.filter_names(response.result.names, args.filter)
    if not args.param_type:
        return names, None
    described = _answer(node, client.describe_parameters(names), node_name)
    return names, {descriptor.name: descriptor.type for descriptor in described.descriptors}


def list_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the parameters of one node, or of every node with parameter services."""
    failed = False
    with NodeStrategy(args) as strategy:
        nodes = _nodes(strategy, args.include_hidden_nodes)
        wanted = param_api.absolute_node_name(args.node_name)
        if wanted is not None:
            nodes = [node for node in nodes if node.full_name == wanted]
            if not nodes:
                return param_api.NODE_NOT_FOUND
        else:
            # ros2cli's list skips nodes without the service (a direct node, the daemon).
            nodes = [node for node in nodes if any(
                service == f'{node.full_name}/list_parameters'
                for service, _ in node.service_servers)]
        direct = strategy.direct_node()
        for info in sorted(nodes, key=lambda node: node.full_name):
            client = _client(direct, info.full_name)
            if client is None:
                if wanted is not None:
                    return param_api.services_timed_out(info.full_name)
                print(param_api.services_timed_out(info.full_name), file=sys.stderr)
                failed = True
                continue
            try:
                names, types = _list(direct, client, info.full_name, args)
            except RuntimeError as error:
                if wanted is not None:
                    raise
                # ros2param reports the node's failed call and lists the next nodes.
                print(error, file=sys.stderr)
                failed = True
                continue
            if wanted is None:
                print(f'{info.full_name}:')
            for line in param_api.list_lines(names, types):
                print(line)
    return 1 if failed else 0


# --- get, set, describe ---------------------------------------------------------------------

def get_main(args: argparse.Namespace) -> Union[int, str]:
    """Print one parameter's value, with its type unless ``--hide-type``."""
    with _connect(args) as connection:
        response = connection.call(connection.client.get_parameters([args.parameter_name]))
    if not response.values:
        return param_api.PARAMETER_NOT_SET
    print(param_api.get_line(_value(response.values[0]), args.hide_type))
    return 0


def set_main(args: argparse.Namespace) -> Union[int, str]:
    """Set one parameter to the value the VALUE text is (``api.param.parse_value``)."""
    parameter = _parameter_msg(args.parameter_name, param_api.parse_value(args.value))
    with _connect(args) as connection:
        response = connection.call(connection.client.set_parameters([parameter]))
    _print_results('set', [args.parameter_name], response.results, prefixed=False)
    return 0


def describe_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the descriptors of the parameters (nothing when the node lacks one of them)."""
    with _connect(args) as connection:
        response = connection.call(
            connection.client.describe_parameters(args.parameter_names))
    for descriptor in response.descriptors:
        for line in param_api.describe_lines(api.message_to_ordereddict(descriptor)):
            print(line)
    return 0


# --- dump, load, delete ---------------------------------------------------------------------

def dump_main(args: argparse.Namespace) -> Union[int, str]:
    """Print every parameter of the node as a parameter file (YAML)."""
    with _connect(args, param_api.services_timed_out) as connection:
        listed = connection.call(connection.client.list_parameters(), 'list_parameters')
        names = sorted(listed.result.names)
        got = connection.call(connection.client.get_parameters(names), 'get_parameters')
    values = {name: _value(value).value for name, value in zip(names, got.values)}
    print(param_api.dump_yaml(connection.node_name, values))
    return 0


def load_main(args: argparse.Namespace) -> Union[int, str]:
    """Set the parameters a parameter file gives the node, printing each result."""
    with _connect(args) as connection:
        values = param_api.read_parameter_file(args.parameter_file, connection.node_name,
                                               args.use_wildcard)
        parameters = [_parameter_msg(name, value) for name, value in values.items()]
        response = connection.call(connection.client.set_parameters(parameters))
    _print_results('load', list(values), response.results, prefixed=False)
    return 0


def delete_main(args: argparse.Namespace) -> Union[int, str]:
    """Unset (undeclare) parameters; rclpy refuses it for statically typed ones."""
    with _connect(args) as connection:
        response = connection.call(connection.client.delete_parameters(args.parameter_names))
    _print_results('delete', args.parameter_names, response.results,
                   prefixed=len(args.parameter_names) > 1)
    return 0
