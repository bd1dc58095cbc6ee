"""
The Foxglove bridge against an independent client: ``@foxglove/ws-protocol`` under node.

A node of this process publishes a latched map and pose (``esni_ros.qos.LATCHED``, as the
explorer and the sim do); the bridge serves them from another node of the same process on a
port the system chooses; ``js/foxglove_client.mjs`` connects as Foxglove does, subscribes,
decodes each message with the ``ros2msg`` schema the server advertised and prints JSON
lines. Its modules come from ``tools/js`` (``npm ci --prefix tools/js``); without node or
them the tests fail, saying so.
"""

import json
import os
import pathlib
import re
import shutil
import socket
import subprocess
import threading
from typing import Optional

from esni_ros.conversions import cell_to_pose, grid_to_occupancy
from esni_ros.qos import LATCHED
from esni_ros.testing import ClientNode, NodeProcess, wait_for
from esni_web.foxglove_bridge import FoxgloveBridge, PortInUseError
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
import rclpy

TIMEOUT = 30.0  # [s] for any one thing awaited
ROOT = pathlib.Path(__file__).resolve().parents[3]
CLIENT = pathlib.Path(__file__).resolve().parent / 'js' / 'foxglove_client.mjs'
JS_TOOLS = pathlib.Path(os.environ.get('ESNI_JS_TOOLS', ROOT / 'tools' / 'js'))
JS_PACKAGES = ('@foxglove/ws-protocol', 'ws', '@foxglove/rosmsg',
               '@foxglove/rosmsg2-serialization')

# A 5 x 3 map: row 0 free but for an unknown cell, row 1 a wall in the middle, row 2 unknown.
GRID = np.array([[0, 0, -1, 0, 0],
                 [0, 100, 100, 100, 0],
                 [-1, -1, -1, -1, -1]], dtype=np.int8)
RESOLUTION = 0.25  # [m/cell]
ORIGIN = (-1.0, 2.0)  # [m]


@pytest.fixture(scope='module')
def node_binary() -> str:
    """Return the node executable; fail (not skip) without it or the client's modules."""
    binary = shutil.which('node')
    if binary is None:
        pytest.fail('node is not on PATH: the Foxglove client test needs Node.js 20 '
                    '(apt-get install nodejs), then npm ci --prefix tools/js')
    missing = [name for name in JS_PACKAGES
               if not (JS_TOOLS / 'node_modules' / name / 'package.json').is_file()]
    if missing:
        pytest.fail(f'{", ".join(missing)} missing in {JS_TOOLS / "node_modules"}: run '
                    f'npm ci --prefix {JS_TOOLS} (tools/js/package.json lists them)')
    return binary


class Scene:
    """A publisher node and a bridge node in one context, spun by the test's waits."""

    def __init__(self):
        self.client = ClientNode('foxglove_bridge_test')
        self.publisher = self.client.add_node(
            rclpy.create_node('foxglove_test_publisher', context=self.client.context))
        self.map_pub = self.publisher.create_publisher(OccupancyGrid, 'map', LATCHED)
        self.pose_pub = self.publisher.create_publisher(PoseStamped, 'esni/pose', LATCHED)
        self.bridge = FoxgloveBridge(self.client.node, ['/map', '/esni/pose'], port=0)

    def wait(self, predicate, what: str) -> None:
        wait_for(predicate, TIMEOUT, self.client.spin, what)

    def close(self) -> None:
        self.bridge.stop()
        self.client.close()


@pytest.fixture
def scene():
    """Return a Scene; its bridge is not started yet."""
    value = Scene()
    try:
        yield value
    finally:
        value.close()


class JsClient:
    """``foxglove_client.mjs`` as a subprocess; its JSON lines collected as they come."""

    def __init__(self, node_binary: str, url: str, topics: list[str]):
        self.process = subprocess.Popen(
            [node_binary, str(CLIENT), '--url', url, '--topics', ','.join(topics),
             '--timeout', str(int(TIMEOUT)), '--modules', str(JS_TOOLS)],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.events: list[dict] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.process.stdout:
            self.events.append(json.loads(line))

    def messages(self, topic: str) -> list[dict]:
        return [e['message'] for e in list(self.events)
                if e['event'] == 'message' and e['topic'] == topic]

    def advertised(self, topic: str) -> Optional[dict]:
        return next((e for e in list(self.events)
                     if e['event'] == 'advertise' and e['topic'] == topic), None)

    def finish(self, scene: Scene) -> None:
        """Spin until the client exits, and assert that it got everything (exit 0)."""
        scene.wait(lambda: self.process.poll() is not None, 'the Foxglove client to finish')
        self._reader.join(TIMEOUT)
        errors = self.process.stderr.read()
        assert self.process.returncode == 0, (
            f'foxglove_client.mjs exited {self.process.returncode}: {errors}\n'
            f'events: {self.events}')

    def kill(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


def _run_client(scene: Scene, node_binary: str, topics: list[str]) -> JsClient:
    client = JsClient(node_binary, scene.bridge.url, topics)
    try:
        client.finish(scene)
    finally:
        client.kill()
    return client


def _assert_map(message: dict, grid: np.ndarray) -> None:
    info = message['info']
    assert (info['width'], info['height']) == (grid.shape[1], grid.shape[0])
    assert info['resolution'] == pytest.approx(RESOLUTION)
    assert (info['origin']['position']['x'], info['origin']['position']['y']) == ORIGIN
    assert message['header']['frame_id'] == 'map'
    assert message['data'] == grid.flatten().tolist()  # row-major, row 0 first


def _pose_xy(message: dict) -> tuple[float, float]:
    return message['pose']['position']['x'], message['pose']['position']['y']


def test_late_client_gets_latched_map_and_pose_then_live_poses(scene, node_binary):
    # Published before the bridge starts: the bridge gets them as a late ROS subscriber,
    # the client (later still) from the bridge's replay on subscribe.
    scene.map_pub.publish(grid_to_occupancy(GRID, RESOLUTION, ORIGIN))
    scene.pose_pub.publish(cell_to_pose((1, 2), RESOLUTION, ORIGIN))
    scene.bridge.start()
    scene.wait(lambda: scene.bridge.received('/map') and scene.bridge.received('/esni/pose'),
               'the bridge to receive the latched map and pose')
    assert sorted(scene.bridge.topics) == ['/esni/pose', '/map']

    client = JsClient(node_binary, scene.bridge.url, ['/map', '/esni/pose:2'])
    try:
        scene.wait(lambda: client.messages('/esni/pose') or client.process.poll() is not None,
                   'the latched pose at the client')
        if client.process.poll() is not None:
            client.finish(scene)  # it gave up: say why
        assert scene.bridge.subscribers('/esni/pose') == 1
        scene.pose_pub.publish(cell_to_pose((3, 0), RESOLUTION, ORIGIN))  # live
        client.finish(scene)
    finally:
        client.kill()

    advertised = client.advertised('/map')
    assert advertised == {'event': 'advertise', 'topic': '/map', 'encoding': 'cdr',
                          'schemaName': 'nav_msgs/msg/OccupancyGrid',
                          'schemaEncoding': 'ros2msg'}
    assert client.advertised('/esni/pose')['schemaName'] == 'geometry_msgs/msg/PoseStamped'
    [map_message] = client.messages('/map')
    _assert_map(map_message, GRID)
    poses = [_pose_xy(m) for m in client.messages('/esni/pose')]
    assert poses == [(-1.0 + 1.5 * RESOLUTION, 2.0 + 2.5 * RESOLUTION),
                     (-1.0 + 3.5 * RESOLUTION, 2.0 + 0.5 * RESOLUTION)]
    scene.wait(lambda: scene.bridge.subscribers('/esni/pose') == 0,
               'the bridge to see the client go')


def test_each_late_client_gets_only_the_newest_map(scene, node_binary):
    scene.bridge.start()
    scene.map_pub.publish(grid_to_occupancy(GRID, RESOLUTION, ORIGIN))
    scene.wait(lambda: scene.bridge.received('/map') == 1, 'the first map at the bridge')
    first = _run_client(scene, node_binary, ['/map'])
    _assert_map(first.messages('/map')[0], GRID)

    wider = np.hstack([GRID, np.full((3, 2), 100, dtype=np.int8)])
    scene.map_pub.publish(grid_to_occupancy(wider, RESOLUTION, ORIGIN))
    scene.wait(lambda: scene.bridge.received('/map') == 2, 'the second map at the bridge')
    second = _run_client(scene, node_binary, ['/map'])
    [latest] = second.messages('/map')  # the client stops after one: it must be the newest
    _assert_map(latest, wider)


def test_port_in_use_is_named_and_stop_frees_the_port(scene):
    scene.bridge.start()
    port = scene.bridge.port
    assert port > 0 and scene.bridge.url == f'ws://127.0.0.1:{port}'
    other = FoxgloveBridge(scene.client.node, ['/map'], port=port)
    with pytest.raises(PortInUseError, match=f'port {port} on 127.0.0.1 is already in use.*'
                       'foxglove.port') as raised:
        other.start()
    assert raised.value.port == port and not other.running
    other.stop()  # never started: nothing to do

    scene.bridge.stop()
    scene.bridge.stop()  # twice is fine
    assert not scene.bridge.running and scene.bridge.port == 0
    with socket.create_server(('127.0.0.1', port)):  # free again
        pass
    again = FoxgloveBridge(scene.client.node, ['/map'], port=port)
    again.start()
    try:
        assert again.port == port and again.topics == ['/map']
    finally:
        again.stop()


def test_unknown_topic_names_are_refused():
    with pytest.raises(ValueError, match="no default Foxglove topic '/nowhere'.*/esni/pose"):
        FoxgloveBridge(None, ['/map', '/nowhere'])
    with pytest.raises(ValueError, match='twice'):
        FoxgloveBridge(None, ['/map', 'map'])


def test_the_web_node_serves_foxglove_when_its_parameter_says_so(scene, node_binary):
    # The switch `esni up --foxglove` sets: the web node's foxglove.enabled.
    web_node = ROOT / 'install' / 'esni_web' / 'lib' / 'esni_web' / 'web_node'
    assert web_node.exists(), f'{web_node} is missing: ./esni build'
    scene.map_pub.publish(grid_to_occupancy(GRID, RESOLUTION, ORIGIN))
    scene.pose_pub.publish(cell_to_pose((3, 0), RESOLUTION, ORIGIN))
    with NodeProcess([str(web_node), '--ros-args', '-p', 'port:=0', '-p',
                      'foxglove.enabled:=true', '-p', 'foxglove.port:=0']) as web:
        announced = re.compile(r'connect Foxglove or Lichtblick to (ws://127\.0\.0\.1:\d+)')
        scene.wait(lambda: announced.search(web.output()) or not web.alive(),
                   'the web node to announce its Foxglove server')
        assert web.alive(), web.output()
        url = announced.search(web.output()).group(1)
        client = JsClient(node_binary, url, ['/map', '/esni/pose'])
        try:
            client.finish(scene)
        finally:
            client.kill()
        _assert_map(client.messages('/map')[0], GRID)
        assert _pose_xy(client.messages('/esni/pose')[0]) == pytest.approx(
            (ORIGIN[0] + 3.5 * RESOLUTION, ORIGIN[1] + 0.5 * RESOLUTION))
