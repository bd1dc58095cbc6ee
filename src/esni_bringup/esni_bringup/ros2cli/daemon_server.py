"""
The ros2 daemon: a long-lived hidden node that answers graph queries over XML-RPC.

Started by ``ros2 daemon start`` or by the first verb that needs the graph
(``strategy.spawn_daemon``); run by hand as ``python -m esni_bringup.ros2cli.daemon_server
--rmw-implementation rmw_fastrtps_cpp --ros-domain-id N``. It serves on localhost only, at
``strategy.daemon_port()`` and ``strategy.daemon_path()``:

- ``graph()``: the graph as ``api.graph.Graph`` JSON;
- ``system.shutdown()``: stop (``ros2 daemon stop``); also served at ``/``, so that a daemon
  of other discovery settings in this domain can be stopped too (it holds the port).

It binds its port first (so that a second verb does not start a second daemon), then lets
discovery settle before it answers its first query, and stops after ``--timeout`` s without a
query (ros2cli's default: 2 h).
"""

import argparse
import os
import sys
import threading
import time
from typing import Optional, Sequence
from xmlrpc.server import MultiPathXMLRPCServer, SimpleXMLRPCDispatcher
from xmlrpc.server import SimpleXMLRPCRequestHandler

from esni_bringup.ros2cli.direct import DirectNode, graph_of
from esni_bringup.ros2cli.strategy import daemon_path, daemon_port
import rclpy

DEFAULT_TIMEOUT = 2 * 60 * 60
REQUEST_TIMEOUT = 10.0  # longest time one client may take to send its request [s]
# The daemon settles once, at start, and every later query trusts it: past one announcement
# period (direct.SETTLE_MINIMUM), it waits for a longer quiet time than a direct node does.
SETTLE_MINIMUM = 3.5
SETTLE_QUIET = 1.0
SETTLE_CAP = 10.0
TEARDOWN_GRACE = 5.0  # longest wait for rclpy to let the stopped daemon go [s]


class _LocalServer(MultiPathXMLRPCServer):
    """An XML-RPC server that refuses every client but this machine's."""

    allow_reuse_address = True

    def get_request(self):
        # One client that connects and stalls must not hold up every other query.
        connection, address = super().get_request()
        connection.settimeout(REQUEST_TIMEOUT)
        return connection, address

    def verify_request(self, request, client_address) -> bool:
        local = client_address[0] == '127.0.0.1'
        return local and super().verify_request(request, client_address)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Serve graph queries until told to stop or idle for ``--timeout`` s."""
    parser = argparse.ArgumentParser(prog='_ros2_daemon', description=__doc__.split('\n')[1],
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument('--rmw-implementation', required=True,
                        help='The RMW implementation name (must be the one rclpy uses)')
    parser.add_argument('--ros-domain-id', metavar='N', type=int, required=True,
                        help='The ROS domain id (must match ROS_DOMAIN_ID)')
    parser.add_argument('--timeout', metavar='N', type=float, default=DEFAULT_TIMEOUT,
                        help='Shutdown the daemon after N seconds of inactivity')
    args = parser.parse_args(argv)
    # The arguments are there for the process list; a mismatch is a caller's mistake.
    if args.rmw_implementation != rclpy.get_rmw_implementation_identifier():
        return f'--rmw-implementation {args.rmw_implementation} is not the RMW rclpy uses'
    if args.ros_domain_id != int(os.environ.get('ROS_DOMAIN_ID', '0') or 0):
        return f'--ros-domain-id {args.ros_domain_id} does not match ROS_DOMAIN_ID'

    class Handler(SimpleXMLRPCRequestHandler):
        rpc_paths = (daemon_path() + '/', '/')

    try:
        server = _LocalServer(('localhost', daemon_port()), requestHandler=Handler,
                              logRequests=False, allow_none=True)
    except OSError as error:
        return f'Cannot serve on port {daemon_port()}: {error} (is a daemon running already?)'
    with server, DirectNode(node_name=f'_ros2cli_daemon_{args.ros_domain_id}',
                            spin_time=0.0) as node:
        lock = threading.Lock()  # the node is used by one request at a time
        node.settle(SETTLE_MINIMUM, SETTLE_QUIET, SETTLE_CAP)
        stop = threading.Event()
        last_request = time.monotonic()

        def graph() -> str:
            nonlocal last_request
            last_request = time.monotonic()
            with lock:
                return graph_of(node.node).to_json()

        def shutdown() -> bool:
            stop.set()
            return True

        queries = SimpleXMLRPCDispatcher(allow_none=True)
        queries.register_function(graph, 'graph')
        queries.register_function(shutdown, 'system.shutdown')
        queries.register_introspection_functions()
        control = SimpleXMLRPCDispatcher(allow_none=True)
        control.register_function(shutdown, 'system.shutdown')
        server.add_dispatcher(daemon_path() + '/', queries)
        server.add_dispatcher('/', control)
        server.timeout = 0.5
        print(f'Serving XML-RPC on localhost:{daemon_port()}{daemon_path()}/', flush=True)
        while not stop.is_set() and time.monotonic() - last_request < args.timeout:
            server.handle_request()
        # Stopped: the port is free at once, so callers see the daemon gone. Fast DDS can
        # then block for good destroying a publisher whose readers died unseen (seen after
        # a whole graph was killed): past TEARDOWN_GRACE the process just exits.
        server.server_close()
        watchdog = threading.Timer(TEARDOWN_GRACE, os._exit, args=(0,))
        watchdog.daemon = True
        watchdog.start()
    return 0


if __name__ == '__main__':
    sys.exit(main())
