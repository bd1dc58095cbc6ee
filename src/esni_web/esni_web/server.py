"""
The web app: one page, its static files, a PNG of the map, and a WebSocket for everything live.

Starlette on uvicorn, with no rclpy: the node hands it a :class:`Backend` (what the page can
ask of the robot) and feeds a :class:`Hub` (what the robot does) from its executor thread.
No polling: the page opens ``/ws`` once and the server pushes, at most ``update_rate``
times a second, only what changed (``esni_web.map_view``).

The protocol is JSON text messages with a ``type``; audio is binary messages of 16 kHz mono
signed 16-bit little-endian PCM, as the speech node takes it on ``esni/audio``.

From the page: ``command`` {text}; ``cancel``; ``audio_start``, binary audio, ``audio_end``;
``correct`` {action: rename | merge | split | undo | clear | list, points: [[x, y], ...]
in metres, frame map, name}. To the page: ``hello`` {limits, tasks, replies}; the map
messages of ``map_view``; ``task`` (a TaskStatus); ``reply`` {text}; ``heard`` {text, confidence};
``corrected`` {success, message, corrections}; ``error`` {message}: a message the server
could not take, and why (also a command nobody is there to carry out). A bad message never
closes the connection, but one far over the size bound (4 x ``max_message_bytes``), which
the WebSocket layer refuses with 1009.
"""

import asyncio
from collections import deque
import contextlib
from dataclasses import dataclass
import json
import math
import pathlib
from typing import Optional, Protocol

from esni_web.map_view import Frame, MapView, palette
from esni_web.security import AccessPolicy, RateLimit
from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import HTTPConnection, Request
from starlette.responses import FileResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

TOKEN_COOKIE = 'esni_token'
CORRECTIONS = ('rename', 'merge', 'split', 'undo', 'clear', 'list')
MAX_NAME_CHARS = 40  # as the segmentation node takes a room's name
# Messages a slow page may fall behind by before it is disconnected (it reloads).
MAX_PENDING = 200


@dataclass(frozen=True)
class Limits:
    """The bounds every connection is held to."""

    max_message_bytes: int = 65536     # one WebSocket message, text or audio
    max_command_chars: int = 500       # one typed command
    commands_per_minute: float = 20.0  # average, bursts of ``command_burst``
    command_burst: int = 5
    audio_seconds_per_second: float = 1.5  # audio faster than real time beyond this is cut
    max_clients: int = 16
    update_rate: float = 10.0          # map updates a page gets at most [Hz]

    def as_dict(self) -> dict:
        """Return the limits as the page is told them."""
        return dict(self.__dict__)


class Backend(Protocol):
    """What the page may ask of the robot (the node implements it with ROS)."""

    def send_command(self, text: str) -> Optional[str]:
        """Give the robot a typed command; return why it could not be given, or None."""

    def cancel(self) -> Optional[str]:
        """Stop what the robot is doing; return why it could not be asked, or None."""

    def listening(self) -> Optional[str]:
        """Return why the page's microphone would not be heard now, or None."""

    def audio(self, pcm: bytes) -> None:
        """Pass a block of the page's microphone to the speech node."""

    def correct(self, action: str, points: list, name: str) -> dict:
        """Correct the room map (blocking); return {success, message, corrections}."""

    def render_png(self) -> bytes:
        """Return the map drawn as ``esni render`` draws it; raise LookupError without one."""


class Hub:
    """What the robot does, for every page: the latest frame, the tasks and the replies."""

    def __init__(self, history: int = 20):
        self._loop: Optional[asyncio.AbstractEventLoop] = None
        self.frame: Optional[Frame] = None
        self.frame_version = 0
        self.tasks: dict[int, dict] = {}
        self.replies: deque = deque(maxlen=history)
        self._history = history
        self._clients: set['_Client'] = set()

    def bind(self, loop: asyncio.AbstractEventLoop) -> None:
        """Deliver to pages on ``loop`` (the server's event loop) from now on."""
        self._loop = loop

    # Called from any thread (the node's executor) -------------------------------------

    def post_frame(self, frame: Frame) -> None:
        """Take a new frame of the scene."""
        self._call(self._set_frame, frame)

    def post(self, message: dict) -> None:
        """Send an event (``task``, ``reply``, ``heard``) to every page."""
        self._call(self._broadcast, message)

    def _call(self, function, argument) -> None:
        loop = self._loop
        if loop is None or loop.is_closed():
            function(argument)  # no server yet: keep the state for the first page
            return
        try:
            loop.call_soon_threadsafe(function, argument)
        except RuntimeError:
            pass  # the loop closed meanwhile: the server is stopping

    # On the event loop -----------------------------------------------------------------

    def _set_frame(self, frame: Frame) -> None:
        self.frame = frame
        self.frame_version += 1
        for client in self._clients:
            client.wake.set()

    def _broadcast(self, message: dict) -> None:
        if message.get('type') == 'task':
            # Kept in arrival order, not by id: a restarted commander counts from 1 again.
            self.tasks.pop(message['task_id'], None)
            self.tasks[message['task_id']] = message
            for old in list(self.tasks)[:-self._history]:
                del self.tasks[old]
        elif message.get('type') == 'reply':
            self.replies.append(message['text'])
        for client in list(self._clients):
            client.push(message)

    def attach(self, client: '_Client') -> None:
        """Start delivering to a page."""
        self._clients.add(client)

    def detach(self, client: '_Client') -> None:
        """Stop delivering to a page."""
        self._clients.discard(client)

    @property
    def client_count(self) -> int:
        """Return the number of pages connected."""
        return len(self._clients)


class _Client:
    """One connected page: its pending events, and what its map was sent."""

    def __init__(self, websocket: WebSocket, limits: Limits):
        self.websocket = websocket
        self.view = MapView()
        self.frame_version = -1
        self.pending: deque = deque()
        self.wake = asyncio.Event()
        self.wake.set()  # a new page gets the scene as it stands at once
        self.overflowed = False
        self.correcting: Optional[asyncio.Task] = None  # the correction being made, if any
        self.commands = RateLimit(limits.commands_per_minute / 60.0, limits.command_burst)
        self.audio = RateLimit(limits.audio_seconds_per_second * 32000.0,
                               limits.max_message_bytes * 4)

    def push(self, message: dict) -> None:
        if len(self.pending) >= MAX_PENDING:
            self.overflowed = True
        else:
            self.pending.append(message)
        self.wake.set()


def token_of(connection: HTTPConnection) -> Optional[str]:
    """Return the token a request carries: ``?token=``, else the cookie."""
    return connection.query_params.get('token') or connection.cookies.get(TOKEN_COOKIE)


class Guard:
    """ASGI middleware: the Host, token and Origin checks before any route runs."""

    def __init__(self, app, policy: AccessPolicy):
        self.app = app
        self.policy = policy

    async def __call__(self, scope, receive, send):
        if scope['type'] not in ('http', 'websocket'):
            return await self.app(scope, receive, send)
        connection = HTTPConnection(scope)
        host = connection.headers.get('host', '')
        problem = None
        if not self.policy.host_allowed(host):
            problem = (400, f'this server does not answer for host {host!r}: open it as '
                       f'http://127.0.0.1:{self.policy.port}/')
        elif not self.policy.authorised(token_of(connection)):
            problem = (403, 'a token is needed: open the URL with ?token=... that web_node '
                       'printed when it started')
        elif scope['type'] == 'websocket' and \
                not self.policy.origin_allowed(connection.headers.get('origin'), host):
            problem = (403, f'WebSocket from origin {connection.headers.get("origin")!r} '
                       'refused: only the page of this server may connect (or one listed '
                       'in the allowed_origins parameter)')
        if problem is None:
            return await self.app(scope, receive, _with_headers(send))
        status, text = problem
        if scope['type'] == 'websocket':
            # Refusing before accept() answers the handshake with HTTP 403.
            await send({'type': 'websocket.close', 'code': 1008, 'reason': text[:120]})
            return
        await PlainTextResponse(text + '\n', status_code=status)(scope, receive, send)


# Sent with every HTTP answer: no other site may frame the page (clickjacking past the
# Origin check), scripts and styles only from the page's own files, no type sniffing.
SECURITY_HEADERS = [
    (b'content-security-policy', b"default-src 'self'; script-src 'self'; style-src 'self'; "
     b"img-src 'self' data:; connect-src 'self'; frame-ancestors 'none'"),
    (b'x-frame-options', b'DENY'),
    (b'x-content-type-options', b'nosniff'),
    (b'referrer-policy', b'no-referrer'),
]


def _with_headers(send):
    async def sending(message):
        if message['type'] == 'http.response.start':
            message = {**message, 'headers': list(message.get('headers', []))
                       + SECURITY_HEADERS}
        await send(message)
    return sending


def create_app(backend: Backend, hub: Hub, policy: AccessPolicy, static_dir: pathlib.Path,
               limits: Limits = Limits()) -> Starlette:
    """Return the ASGI app of the page."""
    static_dir = pathlib.Path(static_dir).resolve()

    async def index(request: Request) -> Response:
        response = FileResponse(static_dir / 'index.html', media_type='text/html')
        response.headers['Cache-Control'] = 'no-store'
        given = request.query_params.get('token')
        if given and policy.needs_token and policy.authorised(given):
            response.set_cookie(TOKEN_COOKIE, given, httponly=True, samesite='strict')
        return response

    async def map_png(request: Request) -> Response:
        try:
            png = await run_in_threadpool(backend.render_png)
        except LookupError as error:
            return PlainTextResponse(f'no picture yet: {error}\n', status_code=404)
        return Response(png, media_type='image/png', headers={
            'Content-Disposition': 'attachment; filename="esni-map.png"',
            'Cache-Control': 'no-store'})

    async def socket(websocket: WebSocket) -> None:
        # Accepted first, so that a page refused for the number of pages learns why (a close
        # before accept() is an HTTP 403 without a reason); counted and attached with no
        # await in between, so that pages connecting at once cannot pass the bound together.
        await websocket.accept()
        if hub.client_count >= limits.max_clients:
            await websocket.close(code=1013, reason='too many pages are open')
            return
        client = _Client(websocket, limits)
        hub.attach(client)
        sender = asyncio.create_task(_send_loop(client, hub, limits))
        try:
            await client.websocket.send_json(
                {'type': 'hello', 'limits': limits.as_dict(), 'palette': palette(),
                 'tasks': list(hub.tasks.values()),
                 'replies': list(hub.replies)})
            await _receive_loop(client, backend, limits)
        except WebSocketDisconnect:
            pass
        finally:
            hub.detach(client)
            if client.correcting is not None:
                client.correcting.cancel()
            sender.cancel()
            try:
                await sender
            except (asyncio.CancelledError, WebSocketDisconnect, RuntimeError):
                pass

    @contextlib.asynccontextmanager
    async def lifespan(app):
        hub.bind(asyncio.get_running_loop())
        yield

    routes = [
        Route('/', index),
        Route('/map.png', map_png),
        WebSocketRoute('/ws', socket),
        # StaticFiles serves nothing outside static_dir (it resolves the path and refuses
        # anything that leaves the folder, `..` and symbolic links included).
        Mount('/static', StaticFiles(directory=str(static_dir)), name='static'),
    ]
    app = Starlette(routes=routes, lifespan=lifespan)
    app.add_middleware(Guard, policy=policy)
    return app


async def _send_loop(client: _Client, hub: Hub, limits: Limits) -> None:
    """Push events as they come and map updates at most ``update_rate`` times a second."""
    period = 1.0 / limits.update_rate
    loop = asyncio.get_running_loop()
    while True:
        await client.wake.wait()
        client.wake.clear()
        started = loop.time()
        if client.overflowed:
            await client.websocket.close(code=1013, reason='the page fell too far behind')
            return
        while client.pending:
            await client.websocket.send_json(client.pending.popleft())
        if hub.frame is not None and hub.frame_version != client.frame_version:
            client.frame_version = hub.frame_version
            for message in client.view.updates(hub.frame):
                await client.websocket.send_json(message)
        await asyncio.sleep(max(0.0, period - (loop.time() - started)))


async def _receive_loop(client: _Client, backend: Backend, limits: Limits) -> None:
    websocket = client.websocket
    while True:
        event = await websocket.receive()
        if event['type'] == 'websocket.disconnect':
            raise WebSocketDisconnect(event.get('code', 1000))
        data = event.get('bytes')
        text = event.get('text')
        size = len(data) if data is not None else len((text or '').encode())
        if size > limits.max_message_bytes:
            await _error(client, f'message of {size} bytes refused: at most '
                         f'{limits.max_message_bytes} bytes a message')
            continue
        if data is not None:
            if not client.audio.allow(len(data)):
                await _error(client, 'audio refused: it comes faster than real time')
                continue
            await run_in_threadpool(backend.audio, data)
            continue
        reply = await _handle(client, backend, limits, text or '')
        if reply is not None:
            client.push(reply)


async def _handle(client: _Client, backend: Backend, limits: Limits,
                  text: str) -> Optional[dict]:
    """Act on one JSON message from the page; return what to answer, if anything."""
    try:
        message = json.loads(text, parse_constant=_no_constant)
    except (ValueError, RecursionError) as error:
        return _error_message(f'not JSON ({str(error)[:100]}); send {{"type": ..., ...}}')
    if not isinstance(message, dict) or not isinstance(message.get('type'), str):
        return _error_message('a message must be a JSON object with a "type" string')
    kind = message['type']
    if kind == 'command':
        command = message.get('text')
        if not isinstance(command, str) or not command.strip():
            return _error_message('a command needs a non-empty "text" string')
        if len(command) > limits.max_command_chars:
            return _error_message(f'a command of {len(command)} characters is too long: '
                                  f'at most {limits.max_command_chars}')
        if not client.commands.allow():
            return _error_message(f'too many commands: wait '
                                  f'{client.commands.wait_time():.0f} s (at most '
                                  f'{limits.commands_per_minute:g} a minute)')
        problem = await run_in_threadpool(backend.send_command, command.strip())
        return _error_message(problem) if problem else None
    if kind == 'cancel':
        problem = await run_in_threadpool(backend.cancel)
        return _error_message(problem) if problem else None
    if kind == 'audio_start':
        problem = await run_in_threadpool(backend.listening)
        return _error_message(problem) if problem else None
    if kind == 'audio_end':
        return None  # the speech node ends an utterance on silence or a pause in the stream
    if kind == 'correct':
        return _start_correction(client, backend, message)
    return _error_message(f'unknown message type {kind!r}: expected command, cancel, '
                          'audio_start, audio_end or correct')


def _no_constant(name: str):
    raise ValueError(f'{name} is not a number JSON has')


def _start_correction(client: _Client, backend: Backend, message: dict) -> Optional[dict]:
    """
    Check a correction and start it on its own task; return an error, or None.

    The service call can take seconds: on its own task, the page's other messages (Stop
    above all) are not kept waiting behind it. One correction at a time a page.
    """
    action = message.get('action')
    if action not in CORRECTIONS:
        return _error_message(f'unknown correction {action!r}: expected one of '
                              f'{", ".join(CORRECTIONS)}')
    points = message.get('points', [])
    if not isinstance(points, list) or len(points) > 8 or not all(
            isinstance(p, list) and len(p) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                    and math.isfinite(v) for v in p)
            for p in points):
        return _error_message('"points" must be a list of at most 8 [x, y] pairs of finite '
                              'numbers (metres, frame map)')
    name = message.get('name', '')
    if not isinstance(name, str) or len(name) > MAX_NAME_CHARS:
        return _error_message(f'"name" must be a string of at most {MAX_NAME_CHARS} '
                              'characters')
    if client.correcting is not None and not client.correcting.done():
        return _error_message('the last correction is still being made: wait for its answer')
    if action != 'list' and not client.commands.allow():
        return _error_message(f'too many changes: wait {client.commands.wait_time():.0f} s')

    async def correct() -> None:
        result = await run_in_threadpool(backend.correct, action,
                                         [(float(x), float(y)) for x, y in points],
                                         name.strip())
        client.push({'type': 'corrected', **result})

    client.correcting = asyncio.create_task(correct())
    return None


def _error_message(text: str) -> dict:
    return {'type': 'error', 'message': text}


async def _error(client: _Client, text: str) -> None:
    client.push(_error_message(text))
