"""
The web app on real uvicorn, against real HTTP and WebSocket clients.

Each test serves ``create_app`` on a port of its own (a socket bound here, as web_node binds
it) on a thread, with :class:`RecordingBackend` for the robot: what the page asks arrives
there. The page's files are a folder of this test with files beside it that must never be
served. WebSocket clients are the ``websockets`` library's; HTTP goes through
``http.client``, which sends a path exactly as given (``..`` and ``%2e%2e`` included).
"""

import base64
import dataclasses
import http.client
import json
import re
import socket
import threading
import time
from typing import Callable, Optional

from esni_web.map_view import Frame, palette
from esni_web.security import AccessPolicy
from esni_web.server import create_app, Hub, Limits, TOKEN_COOKIE
import numpy as np
import pytest
import uvicorn
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

TIMEOUT = 10.0  # [s] for any one thing awaited
SECRET = 'SECRET-OUTSIDE-THE-STATIC-FOLDER'
PAGE = '<!doctype html><title>ESNI test page</title>'
SCRIPT = 'console.log("esni");'
PNG = b'\x89PNG\r\n\x1a\n' + bytes(range(64))
# Small bounds, so that a test reaches them in a few messages; a fast update rate, so that
# replies (sent with the map updates) come at once.
LIMITS = Limits(max_message_bytes=1024, max_command_chars=40, commands_per_minute=1.0,
                command_burst=3, max_clients=3, update_rate=30.0)


def wait_until(predicate: Callable[[], bool], what: str, timeout: float = TIMEOUT) -> None:
    """Wait for ``predicate`` to become true; fail naming ``what``."""
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f'{what} not reached within {timeout:.0f} s'
        time.sleep(0.005)


class RecordingBackend:
    """The robot as the page sees it: records every call, answers as told."""

    def __init__(self):
        self.commands: list[str] = []
        self.cancels = 0
        self.audio_blocks: list[bytes] = []
        self.corrections: list[tuple] = []
        self.correct_result = {'success': True, 'message': 'Renamed.', 'corrections': []}
        self.png_error: Optional[Exception] = None
        self.problem: Optional[str] = None  # what send_command, cancel, listening say
        self.hold_corrections = threading.Event()  # cleared: correct() waits for it
        self.hold_corrections.set()
        self._changed = threading.Condition()

    def _record(self, action: Callable[[], None]) -> None:
        with self._changed:
            action()
            self._changed.notify_all()

    def wait(self, predicate: Callable[[], bool], what: str) -> None:
        with self._changed:
            assert self._changed.wait_for(predicate, TIMEOUT), \
                f'{what} not reached within {TIMEOUT:.0f} s'

    def send_command(self, text: str) -> Optional[str]:
        self._record(lambda: self.commands.append(text))
        return self.problem

    def cancel(self) -> Optional[str]:
        def count():
            self.cancels += 1
        self._record(count)
        return self.problem

    def listening(self) -> Optional[str]:
        return self.problem

    def audio(self, pcm: bytes) -> None:
        self._record(lambda: self.audio_blocks.append(pcm))

    def correct(self, action: str, points: list, name: str) -> dict:
        self._record(lambda: self.corrections.append((action, points, name)))
        assert self.hold_corrections.wait(TIMEOUT), 'the test never let the correction end'
        return self.correct_result

    def render_png(self) -> bytes:
        if self.png_error is not None:
            raise self.png_error
        return PNG


class Server:
    """``create_app`` on uvicorn on a thread, on a free port of 127.0.0.1."""

    def __init__(self, static_dir, token: str = '', allowed_origins=(), limits=LIMITS):
        self.backend = RecordingBackend()
        self.hub = Hub()
        self.limits = limits
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(('127.0.0.1', 0))
        self.sock.listen(64)
        self.port = self.sock.getsockname()[1]
        self.token = token
        self.policy = AccessPolicy('127.0.0.1', self.port, token, allowed_origins)
        app = create_app(self.backend, self.hub, self.policy, static_dir, limits)
        self.server = uvicorn.Server(uvicorn.Config(
            app, ws_max_size=4 * limits.max_message_bytes, lifespan='on',
            log_level='warning'))
        self.thread = threading.Thread(target=self.server.run, kwargs={'sockets': [self.sock]},
                                       daemon=True)
        self.thread.start()
        wait_until(lambda: self.server.started or not self.thread.is_alive(),
                   'the server to start')
        assert self.server.started, 'uvicorn did not start'

    @property
    def origin(self) -> str:
        return f'http://127.0.0.1:{self.port}'

    def ws_url(self, query: str = '') -> str:
        return f'ws://127.0.0.1:{self.port}/ws' + query

    def page(self, **kwargs) -> 'PageClient':
        """Return a connected page that has read its hello."""
        return PageClient(self.ws_url(kwargs.pop('query', '')), **kwargs)

    def get(self, path: str, headers: Optional[dict] = None) -> tuple[int, dict, bytes]:
        """GET ``path`` exactly as given; return the status, headers and body."""
        connection = http.client.HTTPConnection('127.0.0.1', self.port, timeout=TIMEOUT)
        try:
            connection.request('GET', path, headers=headers or {})
            response = connection.getresponse()
            return response.status, response.headers, response.read()
        finally:
            connection.close()

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(TIMEOUT)
        assert not self.thread.is_alive(), 'uvicorn did not stop'
        self.sock.close()


class PageClient:
    """A WebSocket client as the page is one: JSON messages, read one at a time."""

    def __init__(self, url: str, read_hello: bool = True, **kwargs):
        kwargs.setdefault('proxy', None)
        self.ws = connect(url, open_timeout=TIMEOUT, close_timeout=TIMEOUT, legacy=True,
                          **kwargs)
        self.hello = self.next_of('hello') if read_hello else None

    def send(self, message) -> None:
        self.ws.send(message if isinstance(message, (str, bytes)) else json.dumps(message))

    def receive(self) -> dict:
        return json.loads(self.ws.recv(timeout=TIMEOUT))

    def next_of(self, kind: str) -> dict:
        """Return the next message of type ``kind``, skipping map updates on the way."""
        while True:
            message = self.receive()
            if message['type'] == kind:
                return message
            assert message['type'] in ('grid', 'grid_diff', 'rooms', 'scene', 'trajectory'), \
                f'{message} before a {kind}'

    def usable(self, backend: RecordingBackend) -> None:
        """Check that the connection still takes commands and answers errors."""
        self.send({'type': 'no such thing'})
        assert 'unknown message type' in self.next_of('error')['message']
        before = backend.cancels
        self.send({'type': 'cancel'})
        backend.wait(lambda: backend.cancels > before, 'the cancel at the backend')

    def close(self) -> None:
        self.ws.close()


@pytest.fixture(scope='module')
def static_dir(tmp_path_factory):
    """Return the page's folder, with files beside and above it that are not the page's."""
    tmp_path = tmp_path_factory.mktemp('web')
    site = tmp_path / 'site'
    static = site / 'static'
    static.mkdir(parents=True)
    (static / 'index.html').write_text(PAGE)
    (static / 'app.js').write_text(SCRIPT)
    for name in ('server.py', 'web_node.py'):
        (site / name).write_text(f'# {SECRET}\n')
    (tmp_path / 'server.py').write_text(f'# {SECRET}\n')
    (static / 'link.py').symlink_to(site / 'server.py')
    return static


@pytest.fixture
def make_server(static_dir):
    """Return a function that starts a Server (stopped after the test)."""
    servers, pages = [], []

    def make(**kwargs) -> Server:
        server = Server(static_dir, **kwargs)
        servers.append(server)
        original = server.page

        def page(**page_kwargs) -> PageClient:
            client = original(**page_kwargs)
            pages.append(client)
            return client
        server.page = page
        return server
    try:
        yield make
    finally:
        for client in pages:
            client.close()
        for server in servers:
            server.stop()


@pytest.fixture
def server(make_server) -> Server:
    """Return a server on loopback without a token."""
    return make_server()


@pytest.fixture(scope='module')
def shared_server(static_dir) -> Server:
    """Return one server on loopback for the tests that only read from it."""
    value = Server(static_dir)
    try:
        yield value
    finally:
        value.stop()


def refused_status(url: str, **kwargs) -> int:
    """Return the HTTP status a refused WebSocket handshake got."""
    kwargs.setdefault('proxy', None)
    with pytest.raises(InvalidStatus) as refused:
        connect(url, open_timeout=TIMEOUT, legacy=True, **kwargs).close()
    return refused.value.response.status_code


def decode(text: str, dtype: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(text), dtype=dtype)


def frame(codes: np.ndarray, **fields) -> Frame:
    codes = np.array(codes, dtype=np.uint8)
    height, width = codes.shape
    return Frame(width=width, height=height, resolution=0.05, origin=(1.0, -2.0), codes=codes,
                 **fields)


def task(task_id: int, state: str, **fields) -> dict:
    return {'type': 'task', 'task_id': task_id, 'command': 'go to the kitchen', 'state': state,
            'final': state == 'SUCCEEDED', 'step_index': 0, 'step_count': 1,
            'current_step': 'go', 'message': '', **fields}


# --- what the page gets -------------------------------------------------------------------

def test_hello_carries_limits_palette_and_nothing_else_yet(server):
    page = server.page()
    assert page.hello == {'type': 'hello', 'limits': dataclasses.asdict(LIMITS),
                          'palette': palette(), 'tasks': [], 'replies': []}
    assert page.hello['limits']['max_message_bytes'] == 1024
    page.send({'type': 'ping'})
    message = page.receive()  # no frame yet: no map message came before the answer
    assert message['type'] == 'error' and "unknown message type 'ping'" in message['message']


def test_a_frame_reaches_the_page_as_grid_then_a_changed_frame_as_grid_diff(server):
    page = server.page()
    codes = np.random.default_rng(11).integers(0, 5, size=(20, 30)).astype(np.uint8)
    server.hub.post_frame(frame(codes, robot=(4, 5)))
    grid = page.next_of('grid')
    assert (grid['width'], grid['height'], grid['origin']) == (30, 20, [1.0, -2.0])
    assert np.array_equal(decode(grid['codes'], 'u1').reshape(20, 30), codes)
    assert page.next_of('scene')['robot'] == [4, 5]

    changed = codes.copy()
    changed[3, 7] = 17
    changed[19, 29] = 4 if codes[19, 29] != 4 else 0
    server.hub.post_frame(frame(changed, robot=(4, 5)))
    diff = page.next_of('grid_diff')
    indices = decode(diff['indices'], '<u4')
    assert sorted(indices.tolist()) == [3 * 30 + 7, 19 * 30 + 29]
    rebuilt = decode(grid['codes'], 'u1').copy()
    rebuilt[indices] = decode(diff['codes'], 'u1')
    assert np.array_equal(rebuilt.reshape(20, 30), changed)

    server.hub.post_frame(frame(changed, robot=(5, 5)))  # only the robot moved
    assert page.receive() == {'type': 'scene', 'objects': [], 'robot': [5, 5], 'plan': []}


def test_a_new_page_gets_the_scene_as_it_stands(server):
    codes = np.full((4, 6), 1, dtype=np.uint8)
    server.hub.post_frame(frame(codes, robot=(1, 1)))
    page = server.page()
    assert np.array_equal(decode(page.next_of('grid')['codes'], 'u1').reshape(4, 6), codes)
    assert page.next_of('scene')['robot'] == [1, 1]


def test_tasks_and_replies_reach_pages_and_a_late_page_gets_them_in_hello(server):
    early = server.page()
    server.hub.post(task(1, 'RUNNING'))
    assert early.next_of('task') == task(1, 'RUNNING')
    server.hub.post({'type': 'reply', 'text': 'I am going to the kitchen.'})
    assert early.next_of('reply') == {'type': 'reply', 'text': 'I am going to the kitchen.'}
    server.hub.post(task(1, 'SUCCEEDED'))
    server.hub.post(task(2, 'QUEUED', command='stop'))
    server.hub.post({'type': 'heard', 'text': 'stop', 'confidence': 0.9})
    assert early.next_of('task')['state'] == 'SUCCEEDED'
    assert early.next_of('task')['task_id'] == 2
    assert early.next_of('heard') == {'type': 'heard', 'text': 'stop', 'confidence': 0.9}

    late = server.page()
    assert late.hello['tasks'] == [task(1, 'SUCCEEDED'), task(2, 'QUEUED', command='stop')]
    assert late.hello['replies'] == ['I am going to the kitchen.']


def test_the_hub_keeps_tasks_in_arrival_order_when_a_restarted_commander_counts_again():
    hub = Hub(history=3)
    for task_id in (7, 8, 9, 1):  # the commander restarted after task 9
        hub.post(task(task_id, 'SUCCEEDED'))
    assert list(hub.tasks) == [8, 9, 1]


def test_the_hub_keeps_the_newest_tasks_and_replies():
    hub = Hub(history=3)  # no server yet: it keeps the state for the first page
    for task_id in range(1, 7):
        hub.post(task(task_id, 'QUEUED'))
        hub.post({'type': 'reply', 'text': f'reply {task_id}'})
    assert sorted(hub.tasks) == [4, 5, 6]
    assert list(hub.replies) == ['reply 4', 'reply 5', 'reply 6']
    hub.post_frame(frame(np.zeros((2, 2))))
    assert hub.frame is not None and hub.frame_version == 1


# --- what the page asks -------------------------------------------------------------------

def test_commands_cancel_audio_and_corrections_reach_the_backend(server):
    page = server.page()
    page.send({'type': 'command', 'text': '  go to the kitchen '})
    page.send({'type': 'cancel'})
    page.send({'type': 'audio_start'})
    page.send(b'\x01\x00' * 160)
    page.send({'type': 'audio_end'})
    backend = server.backend
    backend.wait(lambda: backend.commands and backend.cancels and backend.audio_blocks,
                 'the command, the cancel and the audio at the backend')
    assert backend.commands == ['go to the kitchen']
    assert backend.cancels == 1
    assert backend.audio_blocks == [b'\x01\x00' * 160]

    backend.correct_result = {'success': True, 'message': "The room is Anna's room now.",
                              'corrections': ["rename bedroom_2 Anna's room"]}
    page.send({'type': 'correct', 'action': 'rename', 'points': [[1, 2.5]],
               'name': " Anna's room "})
    assert page.next_of('corrected') == {'type': 'corrected', **backend.correct_result}
    assert backend.corrections == [('rename', [(1.0, 2.5)], "Anna's room")]
    assert all(isinstance(v, float) for v in backend.corrections[0][1][0])
    page.send({'type': 'correct', 'action': 'undo'})
    assert page.next_of('corrected')['success']
    assert backend.corrections[-1] == ('undo', [], '')


def test_stop_is_not_kept_waiting_behind_a_slow_correction(server):
    page = server.page()
    backend = server.backend
    backend.hold_corrections.clear()  # the segmentation node takes its time
    page.send({'type': 'correct', 'action': 'list'})
    backend.wait(lambda: backend.corrections, 'the correction at the backend')
    page.send({'type': 'cancel'})
    backend.wait(lambda: backend.cancels == 1, 'the cancel while the correction waits')
    page.send({'type': 'correct', 'action': 'list'})
    assert 'still being made' in page.next_of('error')['message']
    backend.hold_corrections.set()
    assert page.next_of('corrected')['success']


def test_what_nobody_is_there_to_do_is_said(server):
    page = server.page()
    server.backend.problem = 'the commander is not running'
    for message in ({'type': 'command', 'text': 'go to the kitchen'}, {'type': 'cancel'},
                    {'type': 'audio_start'}):
        page.send(message)
        assert page.next_of('error')['message'] == 'the commander is not running'


def test_every_answer_forbids_framing_and_foreign_scripts(shared_server):
    for path in ('/', '/static/app.js', '/map.png', '/static/nothing.js'):
        status, headers, _ = shared_server.get(path)
        assert headers['X-Frame-Options'] == 'DENY', path
        policy = headers['Content-Security-Policy']
        assert "frame-ancestors 'none'" in policy and "script-src 'self'" in policy, path
        assert headers['X-Content-Type-Options'] == 'nosniff', path


@pytest.mark.parametrize('message, says', [
    ('{"type": "command"', 'not JSON'),
    ('[1, 2]', 'JSON object with a "type" string'),
    ('"command"', 'JSON object with a "type" string'),
    ('{"text": "go"}', 'JSON object with a "type" string'),
    ('{"type": 5}', 'JSON object with a "type" string'),
    ('{"type": "shutdown"}', "unknown message type 'shutdown'"),
    ('{"type": "command"}', 'non-empty "text"'),
    ('{"type": "command", "text": "   "}', 'non-empty "text"'),
    ('{"type": "command", "text": ["go"]}', 'non-empty "text"'),
    ('{"type": "command", "text": "' + 'a' * 41 + '"}', '41 characters is too long: at most 40'),
    ('{"type": "correct", "action": "delete"}', "unknown correction 'delete'"),
    ('{"type": "correct", "action": "split", "points": [[1, 2, 3]]}', '"points" must be'),
    ('{"type": "correct", "action": "split", "points": [[1, "2"]]}', '"points" must be'),
    ('{"type": "correct", "action": "split", "points": [[true, 2]]}', '"points" must be'),
    ('{"type": "correct", "action": "split", "points": [1, 2]}', '"points" must be'),
    ('{"type": "correct", "action": "split", "points": "1,2"}', '"points" must be'),
    ('{"type": "correct", "action": "split", "points": ' + json.dumps([[0, 0]] * 9) + '}',
     'at most 8'),
    ('{"type": "correct", "action": "rename", "points": [[0, 0]], "name": 7}', '"name" must'),
    ('{"type": "correct", "action": "rename", "points": [[0, 0]], "name": "' + 'n' * 41 + '"}',
     'at most 40 characters'),
    # Numbers JSON has not, which Python's parser takes: a room under them would crash.
    ('{"type": "correct", "action": "rename", "points": [[NaN, 0]], "name": "x"}',
     'NaN is not a number JSON has'),
    ('{"type": "correct", "action": "rename", "points": [[1e999, 0]], "name": "x"}',
     'finite numbers'),
    ('[' * 1000, 'not JSON'),  # nested deeper than the parser goes
])
def test_a_bad_message_gets_an_error_and_the_connection_stays_usable(server, message, says):
    page = server.page()
    page.send(message)
    error = page.next_of('error')
    assert says in error['message']
    page.usable(server.backend)
    assert server.backend.commands == [] and server.backend.corrections == []


def test_an_oversized_text_message_gets_an_error_and_the_connection_keeps_working(server):
    page = server.page()
    page.send(json.dumps({'type': 'command', 'text': 'x' * 1100}))
    assert re.fullmatch(r'message of 11\d\d bytes refused: at most 1024 bytes a message',
                        page.next_of('error')['message'])
    page.send(json.dumps({'type': 'command', 'text': 'é' * 510}))  # bytes, not characters
    assert 'bytes refused' in page.next_of('error')['message']
    page.send({'type': 'command', 'text': 'go to the kitchen'})
    server.backend.wait(lambda: server.backend.commands, 'the command after the big ones')
    assert server.backend.commands == ['go to the kitchen']


def test_an_oversized_binary_message_gets_an_error_and_the_connection_keeps_working(server):
    page = server.page()
    page.send(bytes(1026))
    assert page.next_of('error')['message'] == ('message of 1026 bytes refused: at most '
                                                '1024 bytes a message')
    page.send(bytes(1024))  # at the bound: taken
    server.backend.wait(lambda: server.backend.audio_blocks, 'the audio after the big one')
    assert [len(block) for block in server.backend.audio_blocks] == [1024]
    page.usable(server.backend)


def test_a_message_far_over_the_bound_closes_the_connection(server):
    page = server.page()
    page.send(bytes(4 * 1024 + 1))
    with pytest.raises(ConnectionClosed) as closed:
        while True:
            page.receive()
    assert closed.value.rcvd is not None and closed.value.rcvd.code == 1009  # too big
    assert server.backend.audio_blocks == []
    server.page().usable(server.backend)  # the server itself goes on


def test_a_command_flood_is_cut_to_the_burst(server):
    page = server.page()
    for i in range(7):
        page.send({'type': 'command', 'text': f'command {i}'})
    errors = [page.next_of('error')['message'] for _ in range(4)]
    for message in errors:
        assert re.fullmatch(r'too many commands: wait \d+ s \(at most 1 a minute\)', message)
    assert int(errors[0].split()[4]) > 50  # one a minute: about a minute to wait
    assert server.backend.commands == ['command 0', 'command 1', 'command 2']
    page.send({'type': 'cancel'})  # a cancel is never held back
    server.backend.wait(lambda: server.backend.cancels == 1, 'the cancel after the flood')
    other = server.page()  # the bound is per page
    other.send({'type': 'command', 'text': 'from another page'})
    server.backend.wait(lambda: len(server.backend.commands) == 4, 'the other page command')


def test_audio_faster_than_real_time_is_cut(server):
    page = server.page()
    started = time.monotonic()
    blocks = 20
    for _ in range(blocks):
        page.send(bytes(1000))  # 1000 bytes: 31 ms of 16 kHz s16le, sent at once
    page.send({'type': 'end'})  # its error comes after every block is dealt with
    errors = []
    while 'unknown message type' not in (errors or [''])[-1]:
        errors.append(page.next_of('error')['message'])
    elapsed = time.monotonic() - started
    errors.pop()
    assert errors and all(e == 'audio refused: it comes faster than real time' for e in errors)
    taken = len(server.backend.audio_blocks)
    assert taken + len(errors) == blocks
    burst = LIMITS.max_message_bytes * 4  # bytes
    assert taken >= burst // 1000
    assert taken * 1000 <= burst + LIMITS.audio_seconds_per_second * 32000 * elapsed


# --- the safety rules ---------------------------------------------------------------------

def test_without_the_token_the_page_and_the_websocket_are_refused(make_server):
    server = make_server(token='the-token')
    status, _, body = server.get('/')
    assert status == 403 and b'a token is needed' in body
    assert server.get('/?token=wrong')[0] == 403
    assert server.get('/map.png')[0] == 403
    assert server.get('/static/app.js')[0] == 403
    assert refused_status(server.ws_url()) == 403
    assert refused_status(server.ws_url('?token=wrong')) == 403
    assert refused_status(server.ws_url(), additional_headers={
        'Cookie': f'{TOKEN_COOKIE}=wrong'}) == 403
    assert server.backend.commands == []

    status, headers, body = server.get('/?token=the-token')
    assert status == 200 and body.decode() == PAGE
    cookie = headers['Set-Cookie']
    assert cookie.startswith(f'{TOKEN_COOKIE}=the-token;')
    assert 'HttpOnly' in cookie and 'SameSite=strict' in cookie
    pair = cookie.split(';')[0]
    assert server.get('/', headers={'Cookie': pair})[0] == 200
    assert server.get('/static/app.js', headers={'Cookie': pair})[0] == 200

    by_query = server.page(query='?token=the-token')
    by_query.usable(server.backend)
    by_cookie = server.page(additional_headers={'Cookie': pair})
    by_cookie.send({'type': 'command', 'text': 'go'})
    server.backend.wait(lambda: server.backend.commands == ['go'], 'the command by cookie')


def test_a_page_without_a_token_sets_no_cookie(server):
    status, headers, _ = server.get('/?token=anything')
    assert status == 200 and 'Set-Cookie' not in headers
    assert headers['Cache-Control'] == 'no-store'


def test_a_websocket_from_another_origin_is_refused(make_server):
    server = make_server(allowed_origins=['https://care.example.org'])
    assert refused_status(server.ws_url(), origin='http://evil.example') == 403
    assert refused_status(server.ws_url(), origin=f'http://localhost:{server.port}') == 403
    assert refused_status(server.ws_url(), origin='null') == 403
    server.page(origin=server.origin).usable(server.backend)
    server.page(origin='https://care.example.org').usable(server.backend)
    server.page().usable(server.backend)  # no Origin: not a browser


def test_a_token_does_not_let_another_origin_in(make_server):
    server = make_server(token='the-token')
    assert refused_status(server.ws_url('?token=the-token'), origin='http://evil.example') == 403
    server.page(query='?token=the-token', origin=server.origin).usable(server.backend)


@pytest.mark.parametrize('host', ['evil.example', f'evil.example:{8080}',
                                  '127.0.0.1.evil.example'])
def test_another_host_name_is_refused_on_loopback(shared_server, host):
    """DNS rebinding: a site whose name resolves to 127.0.0.1 gets nothing."""
    server = shared_server
    status, _, body = server.get('/', headers={'Host': host})
    assert status == 400 and b'does not answer for host' in body
    assert PAGE.encode() not in body
    assert server.get('/map.png', headers={'Host': host})[0] == 400
    with socket.create_connection(('127.0.0.1', server.port), TIMEOUT) as sock:
        with pytest.raises(InvalidStatus) as refused:  # the WebSocket, with that Host header
            connect(f'ws://{host}/ws', sock=sock, open_timeout=TIMEOUT, proxy=None, legacy=True)
    assert refused.value.response.status_code == 403
    assert server.get('/', headers={'Host': f'localhost:{server.port}'})[0] == 200


@pytest.mark.parametrize('path', [
    '/static/../server.py',
    '/static/../web_node.py',
    '/static/../../server.py',
    '/static/%2e%2e/server.py',
    '/static/%2e%2e/%2e%2e/etc/passwd',
    '/static/..%2fweb_node.py',
    '/static/..%2f..%2fserver.py',
    '/static/%2e%2e%2fserver.py',
    '/static/..%5cserver.py',
    '/static//etc/passwd',
    '/static/%2fetc%2fpasswd',
    '/static/link.py',  # a symbolic link out of the folder
    '/../server.py',
    '/%2e%2e/server.py',
])
def test_no_path_serves_a_file_outside_the_static_folder(shared_server, path):
    status, _, body = shared_server.get(path)
    assert SECRET.encode() not in body and b'root:' not in body
    assert status in (400, 404), (status, body[:200])


def test_the_static_files_and_the_page_are_served(shared_server):
    server = shared_server
    status, headers, body = server.get('/static/app.js')
    assert status == 200 and body.decode() == SCRIPT
    status, headers, body = server.get('/')
    assert status == 200 and body.decode() == PAGE
    assert headers['Content-Type'].startswith('text/html')
    assert server.get('/static/nothing.js')[0] == 404


def test_the_map_png_is_the_backends_and_404_without_a_map(server):
    status, headers, body = server.get('/map.png')
    assert status == 200 and body == PNG
    assert headers['Content-Type'] == 'image/png'
    assert headers['Content-Disposition'] == 'attachment; filename="esni-map.png"'
    server.backend.png_error = LookupError('no map has been received yet')
    status, headers, body = server.get('/map.png')
    assert status == 404
    assert body.decode() == 'no picture yet: no map has been received yet\n'


def test_pages_beyond_max_clients_are_refused_until_one_goes(server):
    pages = [server.page() for _ in range(LIMITS.max_clients)]
    wait_until(lambda: server.hub.client_count == LIMITS.max_clients, 'every page attached')
    extra = server.page(read_hello=False)
    with pytest.raises(ConnectionClosed) as closed:
        extra.receive()
    assert closed.value.rcvd.code == 1013
    assert closed.value.rcvd.reason == 'too many pages are open'
    assert server.hub.client_count == LIMITS.max_clients
    pages[0].close()
    wait_until(lambda: server.hub.client_count == LIMITS.max_clients - 1, 'a page gone')
    server.page().usable(server.backend)
    for page in pages[1:]:
        page.usable(server.backend)
