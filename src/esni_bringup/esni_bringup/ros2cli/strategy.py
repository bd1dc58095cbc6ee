"""
Where a verb reads the graph: the ros2 daemon when it runs, else a direct node.

This is ros2cli's ``NodeStrategy``. A direct node has to discover the whole graph before it can
answer, and a fixed short spin misses endpoints (the issue that brought the daemon in). The
daemon is a long-lived node that already knows the graph: ``ros2 topic list`` asks it over
XML-RPC on localhost, port 11511 + ROS_DOMAIN_ID, as ros2cli's does. The first verb that finds
no daemon starts one and waits for its first answer, which the daemon gives once its discovery
has settled (ros2cli answers that first call from a direct node); every later call asks the
running daemon. When no daemon of ours answers, a direct node reads the graph once discovery
settled. ``--no-daemon`` neither starts nor uses one.
"""

import errno
import http.client
import os
import socket
import subprocess
import sys
import time
from typing import Optional
import urllib.parse
import xmlrpc.client

from esni_bringup.ros2cli.api.graph import Graph
from esni_bringup.ros2cli.direct import DirectNode, graph_of, SETTLE_MINIMUM
import rclpy

DAEMON_BASE_PORT = 11511
# Longest wait for one answer of the daemon [s]: it answers a fresh start once settled.
DAEMON_TIMEOUT = 15.0
# A stand-in setting: the idle time [s] after which a daemon started by a verb stops (the
# daemon's --timeout; ros2cli's 2 h by default). Test sessions set it short.
DAEMON_IDLE_TIMEOUT_VARIABLE = 'ESNI_ROS2_DAEMON_TIMEOUT'
# Longest wait for a daemon this verb started to listen [s] (Python and rclpy start-up).
DAEMON_START_WAIT = 10.0


def daemon_port(environ: Optional[dict] = None) -> int:
    """Return the daemon's port for this ROS domain: 11511 + ROS_DOMAIN_ID (as ros2cli)."""
    environ = os.environ if environ is None else environ
    return DAEMON_BASE_PORT + int(environ.get('ROS_DOMAIN_ID', '0') or 0)


def daemon_path(environ: Optional[dict] = None) -> str:
    """
    Return the XML-RPC path the daemon serves: the RMW and the discovery settings.

    A daemon started with other discovery settings sees another graph: its path differs, it
    answers 404, and the verb falls back to a direct node (as ros2cli does for another RMW).
    """
    environ = os.environ if environ is None else environ
    discovery = environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE', '') or 'SUBNET'
    peers = environ.get('ROS_STATIC_PEERS', '').replace(';', ',')
    return '/{}/{}/{}'.format(rclpy.get_rmw_implementation_identifier(), discovery.upper(),
                              urllib.parse.quote(peers, safe='') or '-')


def is_daemon_running() -> bool:
    """Return whether something holds the daemon's port (ros2cli's check: try to bind it)."""
    probe = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        probe.bind(('localhost', daemon_port()))
    except OSError as error:
        return error.errno == errno.EADDRINUSE
    finally:
        probe.close()
    return False


def spawn_daemon() -> None:
    """
    Start the daemon in the background, detached from this terminal and its Ctrl-C.

    It inherits this environment (domain, discovery range); its output goes nowhere, as
    ros2cli's does. ``ESNI_ROS2_DAEMON_TIMEOUT`` [s], when set, is its idle timeout.
    """
    idle = os.environ.get(DAEMON_IDLE_TIMEOUT_VARIABLE)
    subprocess.Popen(
        [sys.executable, '-m', 'esni_bringup.ros2cli.daemon_server',
         '--rmw-implementation', rclpy.get_rmw_implementation_identifier(),
         '--ros-domain-id', str(daemon_port() - DAEMON_BASE_PORT),
         *(['--timeout', idle] if idle else [])],
        stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        start_new_session=True, close_fds=True)


class _TimeoutTransport(xmlrpc.client.Transport):
    """An XML-RPC transport whose connections time out (the stock one waits forever)."""

    def __init__(self, timeout: float):
        super().__init__()
        self._timeout = timeout

    def make_connection(self, host):
        connection = super().make_connection(host)
        connection.timeout = self._timeout
        return connection


def daemon_proxy(timeout: float = DAEMON_TIMEOUT,
                 path: Optional[str] = None) -> xmlrpc.client.ServerProxy:
    """
    Return an XML-RPC proxy of this domain's daemon.

    :param path: the path to ask; ``daemon_path()`` by default.
    """
    path = daemon_path() if path is None else path
    return xmlrpc.client.ServerProxy(f'http://localhost:{daemon_port()}{path}/',
                                     transport=_TimeoutTransport(timeout))


def shutdown_daemon(timeout: float = 10.0) -> bool:
    """
    Ask the daemon to stop and wait until its port is free; return whether one was running.

    :raises RuntimeError: when the daemon did not stop within ``timeout`` s.
    """
    if not is_daemon_running():
        return False
    try:
        daemon_proxy(timeout, path='').system.shutdown()  # any daemon serves it at /
    except (OSError, xmlrpc.client.Error):
        pass  # it went away meanwhile, or is not ours: the port check below decides
    deadline = time.monotonic() + timeout
    while is_daemon_running():
        if time.monotonic() >= deadline:
            raise RuntimeError(f'The daemon on port {daemon_port()} did not stop within '
                               f'{timeout:g} s')
        time.sleep(0.05)
    return True


class NodeStrategy:
    """
    The graph from the daemon when one runs, else from a direct node; a context manager.

    :param args: the verb's arguments; ``no_daemon`` and ``spin_time`` are read when present
        (``node.add_graph_arguments``).
    """

    def __init__(self, args=None):
        self._spin_time = getattr(args, 'spin_time', SETTLE_MINIMUM)
        self._direct: Optional[DirectNode] = None
        self._settled = False
        self._proxy: Optional[xmlrpc.client.ServerProxy] = None
        self._spawned_at: Optional[float] = None
        if not getattr(args, 'no_daemon', False):
            if not is_daemon_running():
                spawn_daemon()
                self._spawned_at = time.monotonic()
            self._proxy = daemon_proxy()

    def graph(self) -> Graph:
        """
        Return the graph: the daemon's, or the direct node's once discovery settled.

        A daemon this verb just started is waited for (``DAEMON_START_WAIT``): it answers
        once its discovery has settled, which it gives more time than a direct node, so the
        first answer on a fresh login is as complete as the later ones (ros2cli answers it
        from a direct node, and then often misses nodes).
        """
        while self._proxy is not None:
            try:
                return Graph.from_json(self._proxy.graph())
            except ConnectionRefusedError:
                # Not listening yet: a daemon just spawned is still importing rclpy.
                if self._spawned_at is None or \
                        time.monotonic() - self._spawned_at > DAEMON_START_WAIT:
                    self._proxy = None
                else:
                    time.sleep(0.05)
            except (OSError, xmlrpc.client.Error, http.client.HTTPException):
                self._proxy = None  # not a daemon of ours, or it stopped: ask directly
        node = self.direct_node()
        if self._settled:
            return graph_of(node.node)
        self._settled = True
        return node.settle(minimum=self._spin_time)

    def direct_node(self) -> DirectNode:
        """Return this verb's own node (made on first use) for subscriptions and clients."""
        if self._direct is None:
            self._direct = DirectNode(spin_time=0.0)
        return self._direct

    def close(self) -> None:
        """Destroy the direct node, if one was made."""
        if self._direct is not None:
            self._direct.close()
            self._direct = None

    def __enter__(self) -> 'NodeStrategy':
        return self

    def __exit__(self, *exc) -> None:
        self.close()
