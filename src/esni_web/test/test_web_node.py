"""
The web node as its own process, over real DDS and real HTTP and WebSocket.

A peer node of this process publishes what the robot does (a latched map and pose, task
statuses) and listens to what the page asks (commands, audio); a WebSocket client plays
the page. One node process serves the module's tests on a port the system chooses; the
tests of the start-up rules (a token on a network address, a port in use) start their own.
"""

import base64
import http.client
import json
import socket
import sys
import time
from typing import Callable
from urllib.parse import parse_qs, urlsplit

from esni_core.codes import TaskState
from esni_interfaces.msg import TaskStatus
from esni_ros.conversions import cell_to_pose, grid_to_occupancy
from esni_ros.node_main import READY_MESSAGE
from esni_ros.qos import AUDIO, EVENTS, LATCHED
from esni_ros.testing import assert_start_refused, ClientNode, NodeProcess
from esni_web.map_view import cell_codes, FREE, UNKNOWN, WALL
from esni_web.page_url import find_page_url
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
from std_msgs.msg import String, UInt8MultiArray
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

TIMEOUT = 20.0  # [s] for any one thing awaited
WEB_NODE = [sys.executable, '-m', 'esni_web.web_node', '--ros-args']
# A 6 x 4 map: the bottom row a wall, an unknown cell, the rest free.
GRID = np.array([[100, 100, 100, 100, 100, 100],
                 [0, 0, 0, 0, -1, 0],
                 [0, 0, 0, 0, 0, 0],
                 [0, 0, 0, 0, 0, 0]], dtype=np.int8)
RESOLUTION = 0.5  # [m/cell]
ORIGIN = (-1.0, 3.0)  # [m]
ROBOT = (2, 1)  # its cell


def wait_until(predicate: Callable[[], bool], what: str, timeout: float = TIMEOUT) -> None:
    """Wait for ``predicate`` (the peer spins on its own thread); fail naming ``what``."""
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f'{what} not reached within {timeout:.0f} s'
        time.sleep(0.01)


class Peer(ClientNode):
    """The rest of the robot: publishes the map, the pose and statuses; records the asks."""

    def __init__(self):
        super().__init__('web_node_test_peer')
        self.map_pub = self.node.create_publisher(OccupancyGrid, 'map', LATCHED)
        self.pose_pub = self.node.create_publisher(PoseStamped, 'esni/pose', LATCHED)
        self.status_pub = self.node.create_publisher(TaskStatus, 'esni/task_status', EVENTS)
        self.commands: list[str] = []
        self.audio: list[bytes] = []
        self.node.create_subscription(String, 'esni/command',
                                      lambda msg: self.commands.append(msg.data), EVENTS)
        self.node.create_subscription(UInt8MultiArray, 'esni/audio',
                                      lambda msg: self.audio.append(bytes(msg.data)), AUDIO)
        self.spin_in_background()


class WebProcess(NodeProcess):
    """The web node's process, and the page URL it logged."""

    def __init__(self, *parameters: str):
        args = [part for p in ('port:=0', *parameters) for part in ('-p', p)]
        super().__init__([*WEB_NODE, *args])
        self.url = ''
        wait_until(self._started, 'the web node to log its page URL and be ready')
        parts = urlsplit(self.url)
        self.port = parts.port
        self.token = parse_qs(parts.query).get('token', [''])[0]

    def _started(self) -> bool:
        output = self.output()
        if not self.alive():
            raise AssertionError(f'the web node exited {self.process.returncode}:\n{output}')
        urls = [find_page_url(line) for line in output.splitlines()]
        urls = [url for url in urls if url]
        if urls and READY_MESSAGE in output:
            self.url = urls[0]
            return True
        return False

    def get(self, path: str) -> tuple[int, bytes, str]:
        """GET ``path`` of the page; return the status, body and content type."""
        connection = http.client.HTTPConnection('127.0.0.1', self.port, timeout=TIMEOUT)
        try:
            connection.request('GET', path)
            response = connection.getresponse()
            return response.status, response.read(), response.getheader('Content-Type', '')
        finally:
            connection.close()

    def ws_url(self, query: str = '') -> str:
        return f'ws://127.0.0.1:{self.port}/ws{query}'


class Page:
    """A WebSocket client as the page is one."""

    def __init__(self, url: str):
        self.ws = connect(url, open_timeout=TIMEOUT, proxy=None, legacy=True)
        self.trajectory: list = []  # as the page builds it from the trajectory messages
        self.hello = self.next_of('hello')

    def receive(self) -> dict:
        message = json.loads(self.ws.recv(timeout=TIMEOUT))
        if message['type'] == 'trajectory':
            if message['start'] == 0:
                self.trajectory = []
            assert message['start'] == len(self.trajectory), f'a gap: {message}'
            self.trajectory += message['cells']
        return message

    def next_of(self, kind: str, where: Callable[[dict], bool] = lambda m: True) -> dict:
        """Return the next message of type ``kind`` for which ``where`` holds."""
        deadline = time.monotonic() + TIMEOUT
        while True:
            assert time.monotonic() < deadline, f'no {kind} message within {TIMEOUT:.0f} s'
            message = self.receive()
            if message['type'] == kind and where(message):
                return message

    def send(self, message) -> None:
        self.ws.send(message if isinstance(message, bytes) else json.dumps(message))

    def close(self) -> None:
        self.ws.close()


@pytest.fixture(scope='module')
def peer():
    """Return the peer, with the map and the pose published (latched) before the node starts."""
    value = Peer()
    value.map_pub.publish(grid_to_occupancy(GRID, RESOLUTION, ORIGIN))
    value.pose_pub.publish(cell_to_pose(ROBOT, RESOLUTION, ORIGIN))
    try:
        yield value
    finally:
        value.close()


@pytest.fixture(scope='module')
def web(peer):
    """Return the web node's process on a free port of 127.0.0.1, shared by the module."""
    process = WebProcess()
    with process:
        yield process


@pytest.fixture
def page(web):
    """Return a page connected to the shared node."""
    value = Page(web.ws_url())
    try:
        yield value
    finally:
        value.close()


def test_the_url_is_logged_with_the_port_chosen(web):
    assert web.url == f'http://127.0.0.1:{web.port}/'
    assert web.port > 0 and web.token == ''
    status, body, kind = web.get('/')
    assert status == 200 and kind.startswith('text/html') and b'<html' in body.lower()


def test_the_latched_map_and_pose_reach_the_page(web, page):
    assert page.hello['limits']['max_message_bytes'] == 65536
    grid = page.next_of('grid')
    assert (grid['width'], grid['height'], grid['resolution'], grid['origin']) == \
        (6, 4, RESOLUTION, list(ORIGIN))
    codes = np.frombuffer(base64.b64decode(grid['codes']), dtype=np.uint8).reshape(4, 6)
    assert np.array_equal(codes, cell_codes(GRID))
    assert codes[0].tolist() == [WALL] * 6 and codes[1, 4] == UNKNOWN and codes[3, 0] == FREE
    page.next_of('scene', lambda m: m['robot'] == list(ROBOT))


def test_a_moved_robot_reaches_the_page(web, page, peer):
    page.next_of('scene', lambda m: m['robot'] == list(ROBOT))
    peer.pose_pub.publish(cell_to_pose((4, 3), RESOLUTION, ORIGIN))
    try:
        page.next_of('scene', lambda m: m['robot'] == [4, 3])
        page.next_of('trajectory', lambda m: [4, 3] in m['cells'])
        assert page.trajectory[-1] == [4, 3]
        # the cell before, if the node had the map when that pose came
        assert page.trajectory[:-1] in ([], [list(ROBOT)])
    finally:
        peer.pose_pub.publish(cell_to_pose(ROBOT, RESOLUTION, ORIGIN))  # for the other tests


def test_a_command_and_cancel_from_the_page_arrive_on_esni_command(web, page, peer):
    wait_until(lambda: peer.node.count_publishers('/esni/command') >= 1,
               "the web node's esni/command publisher")
    before = len(peer.commands)
    page.send({'type': 'command', 'text': '  bring me the banana '})
    wait_until(lambda: len(peer.commands) > before, 'the command on esni/command')
    page.send({'type': 'cancel'})
    wait_until(lambda: len(peer.commands) > before + 1, 'the cancel on esni/command')
    assert peer.commands[before:] == ['bring me the banana', 'stop']


def test_audio_from_the_page_arrives_on_esni_audio(web, page, peer):
    wait_until(lambda: peer.node.count_publishers('/esni/audio') >= 1,
               "the web node's esni/audio publisher")
    blocks = [bytes(range(256)) * 2, b'\x00\x80' * 320]
    page.send({'type': 'audio_start'})
    for block in blocks:
        page.send(block)
    page.send({'type': 'audio_end'})
    wait_until(lambda: len(peer.audio) >= 2, 'the audio on esni/audio')
    assert peer.audio == blocks


def test_a_task_status_reaches_the_page_with_its_state_name(web, page, peer):
    wait_until(lambda: peer.status_pub.get_subscription_count() >= 1,
               "the web node's esni/task_status subscription")
    status = TaskStatus(task_id=7, command='go to the kitchen', state=TaskStatus.RUNNING,
                        step_index=0, step_count=2, current_step='goto(kitchen)')
    peer.status_pub.publish(status)
    task = page.next_of('task', lambda m: m['task_id'] == 7)
    assert task == {'type': 'task', 'task_id': 7, 'command': 'go to the kitchen',
                    'state': 'RUNNING', 'final': False, 'step_index': 0, 'step_count': 2,
                    'current_step': 'goto(kitchen)', 'message': ''}
    status.state, status.message = TaskState.SUCCEEDED.value, 'Done.'
    peer.status_pub.publish(status)
    task = page.next_of('task', lambda m: m['task_id'] == 7 and m['state'] != 'RUNNING')
    assert (task['state'], task['final'], task['message']) == ('SUCCEEDED', True, 'Done.')
    late = Page(web.ws_url())  # a page opened later gets the task in its hello
    try:
        assert [t['state'] for t in late.hello['tasks'] if t['task_id'] == 7] == ['SUCCEEDED']
    finally:
        late.close()


def test_the_map_png_is_drawn_from_the_topics(web, page):
    page.next_of('grid')  # the node has the map
    status, body, kind = web.get('/map.png')
    assert status == 200 and kind == 'image/png'
    assert body.startswith(b'\x89PNG\r\n\x1a\n')


def test_on_a_network_address_a_token_is_printed_and_needed(peer):
    with WebProcess('host:=0.0.0.0') as web:
        assert len(web.token) >= 32
        assert web.url == f'http://127.0.0.1:{web.port}/?token={web.token}'
        assert 'the page needs the token' in web.output()
        status, body, _ = web.get('/')
        assert status == 403 and b'a token is needed' in body
        with pytest.raises(InvalidStatus) as refused:
            connect(web.ws_url(), open_timeout=TIMEOUT, proxy=None, legacy=True)
        assert refused.value.response.status_code == 403
        parts = urlsplit(web.url)
        status, body, _ = web.get(f'{parts.path}?{parts.query}')  # the printed URL works
        assert status == 200 and b'<html' in body.lower()
        page = Page(web.ws_url(f'?token={web.token}'))
        try:
            page.next_of('grid')
        finally:
            page.close()


def test_ctrl_c_stops_the_node_with_exit_0(peer):
    with WebProcess() as web:  # stopped as soon as it is ready: the hardest case
        code = web.stop()
        output = web.output()
    assert code == 0, f'exit code {code}:\n{output}'
    assert 'Traceback' not in output and 'terminate called' not in output, output


def test_a_port_in_use_is_named_and_the_node_exits_1():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as taken:
        taken.bind(('127.0.0.1', 0))
        taken.listen(1)
        port = taken.getsockname()[1]
        line = assert_start_refused([*WEB_NODE, '-p', f'port:={port}'],
                                    [f'127.0.0.1:{port}', 'port:='], TIMEOUT)
    assert 'in use' in line
