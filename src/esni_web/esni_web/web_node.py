"""
The web node: the page for the person and the caregiver, and optionally the Foxglove bridge.

``ros2 run esni_web web_node --ros-args --params-file config/web.yaml``

Serves http://127.0.0.1:8080/ (``host``, ``port``) with uvicorn on the main thread, while
rclpy spins on its own executor thread. Follows ``map``, ``esni/sections``,
``esni/section_graph``, ``esni/objects``, ``esni/pose``, ``esni/plan`` and
``esni/sim/events`` (as ``esni render`` does: ``esni_ros.topic_snapshot``), and
``esni/task_status``, ``esni/reply`` and ``esni/heard``; publishes what the page asks on
``esni/command`` (std_msgs/String; Cancel is the command "stop", as a person would say it)
and the page's microphone on ``esni/audio`` (std_msgs/UInt8MultiArray, 16 kHz mono s16le),
which the speech node hears; corrects the room map through the segmentation node's
``esni/correct_sections`` service. The page, the protocol and the safety rules are in
:mod:`esni_web.server` and :mod:`esni_web.security`.
"""

import pathlib
import socket
import sys
import tempfile
import threading
import time
from typing import Any, Optional

from esni_core.codes import TaskState
from esni_core.render import render_scene
from esni_interfaces.msg import TaskStatus, Utterance
from esni_ros.executors import SingleQueueExecutor
from esni_ros.node_main import READY_MESSAGE
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import AUDIO, EVENTS, LATCHED
from esni_ros.topic_snapshot import MAP, POSE, QOS, SceneState, SECTIONS, SNAPSHOT_TOPICS
from esni_web.map_view import cell_codes, Frame, rooms_of
from esni_web.page_url import logged_line, page_url
from esni_web.security import AccessPolicy, is_loopback, make_token
from esni_web.server import create_app, Hub, Limits
import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import String, UInt8MultiArray

PARAMETERS = [
    Param('host', '127.0.0.1', 'address the page is served on; any address but a loopback '
          'one needs a token (made and printed at start when `token` is empty)',
          read_only=True),
    Param('port', 8080, 'port of the page (0: any free port, printed at start)',
          bounds=(0, 65535), read_only=True),
    Param('token', '', 'token the page needs (?token=...); empty: none on a loopback '
          'address, a new one printed at start on any other', read_only=True),
    Param('allowed_origins', '', 'comma-separated origins besides the page itself whose '
          'pages may open the WebSocket (e.g. https://care.example.org)', read_only=True),
    Param('static_dir', '', "folder of the page's files; empty: the package's static/",
          read_only=True),
    Param('update_rate', 10.0, 'map updates a page gets at most [Hz]', bounds=(0.5, 30.0),
          read_only=True),
    Param('max_message_bytes', 65536, 'largest message a page may send [bytes]',
          bounds=(1024, 4 * 1024 * 1024), read_only=True),
    Param('commands_per_minute', 20.0, 'commands a page may send a minute on average '
          '(bursts of 5)', bounds=(1.0, 600.0), read_only=True),
    Param('foxglove.enabled', False, 'also serve the ESNI topics to Foxglove / Lichtblick on '
          'the Foxglove WebSocket protocol', read_only=True),
    Param('foxglove.port', 8765, 'port of the Foxglove server (0: any free port, printed)',
          bounds=(0, 65535), read_only=True),
    Param('foxglove.host', '127.0.0.1', 'address of the Foxglove server; the Foxglove '
          'protocol has no token, so anything but a loopback address lets the network see '
          'the home', read_only=True),
]

CORRECT_SERVICE = 'esni/correct_sections'
MAX_TRAJECTORY = 20000  # cells of the way the robot went that pages are sent, at most
SERVICE_TIMEOUT = 10.0  # [s]


class WebNode(Node):
    """The ROS side of the page: what it shows comes from topics, what it asks goes to them."""

    def __init__(self, **kwargs: Any):
        super().__init__('web', **kwargs)
        self.params = declare_parameters(self, PARAMETERS)
        self.hub = Hub()
        self._lock = threading.Lock()
        self._dirty = False
        self._trajectory: list = []
        self._trajectory_generation = 0
        self._sections_seen = -1
        self._rooms = ()
        self._grid_key = None
        self._period = 1.0 / self.params['update_rate']
        self._posted_at = 0.0
        # The scene is written by its subscriptions and read by the frame timer and the PNG
        # download: under one lock, and its callbacks one at a time.
        self.state = SceneState()
        group = MutuallyExclusiveCallbackGroup()
        for topic, msg_type in SNAPSHOT_TOPICS.items():
            self.create_subscription(msg_type, topic, self._scene_callback(topic),
                                     QOS.get(topic, LATCHED), callback_group=group)
        self._command_pub = self.create_publisher(String, 'esni/command', EVENTS)
        self._audio_pub = self.create_publisher(UInt8MultiArray, 'esni/audio', AUDIO)
        self.create_subscription(TaskStatus, 'esni/task_status', self._on_status, EVENTS)
        self.create_subscription(String, 'esni/reply', self._on_reply, EVENTS)
        self.create_subscription(Utterance, 'esni/heard', self._on_heard, EVENTS)
        self.create_timer(1.0 / self.params['update_rate'], self._post_frame,
                          callback_group=group)
        self._correct_client = None
        self._foxglove = None
        if self.params['foxglove.enabled']:
            from esni_web.foxglove_bridge import FoxgloveBridge
            self._foxglove = FoxgloveBridge(self, host=self.params['foxglove.host'],
                                            port=self.params['foxglove.port'])
            try:
                self._foxglove.start()
            except OSError as error:  # the port is taken: the message says what to do
                raise ValueError(str(error)) from None
            self.get_logger().info(f'Foxglove: connect Foxglove or Lichtblick to '
                                   f'{self._foxglove.url} ({len(self._foxglove.topics)} '
                                   'topics)')
            self.get_logger().warning(
                'the Foxglove protocol has no token and its server checks no Origin: any '
                'program, and any web page in a browser, on '
                + ('this machine' if is_loopback(self.params['foxglove.host']) else
                   'the network') + ' can read the topics while it runs')

    # --- what the robot does ------------------------------------------------------------

    def _scene_callback(self, topic: str):
        def on_message(msg: Any) -> None:
            with self._lock:
                self.state.ingest(topic, msg)
                self._dirty = True
                if topic == POSE:
                    cell = self.state.robot_cell()
                    if cell is not None and self._trajectory[-1:] != [cell]:
                        self._trajectory.append(cell)
                        if len(self._trajectory) > MAX_TRAJECTORY:
                            # Pages start over with the newer half: memory stays bounded
                            # however long the robot drives.
                            self._trajectory = self._trajectory[-MAX_TRAJECTORY // 2:]
                            self._trajectory_generation += 1
                elif topic == MAP:
                    geometry = self.state.geometry
                    key = (geometry.width, geometry.height, geometry.resolution,
                           tuple(geometry.origin))
                    if key != self._grid_key:  # another home, or a reset: start over
                        self._grid_key = key
                        self._trajectory_generation += 1
                        # The pose may have come first (both are latched): start from it.
                        cell = self.state.robot_cell()
                        self._trajectory = [cell] if cell is not None else []
            self._post_frame(due_only=True)
        return on_message

    def _post_frame(self, due_only: bool = False) -> None:
        """
        Hand the pages a new frame if the scene changed.

        At once when none went out for a period (a lone change shows without waiting), else
        on the timer: at most ``update_rate`` frames a second.
        """
        now = time.monotonic()
        with self._lock:
            if not self._dirty or (due_only and now - self._posted_at < self._period):
                return
            frame = self._frame()
            self._dirty = False
            self._posted_at = now
        if frame is not None:
            self.hub.post_frame(frame)

    def _frame(self) -> Optional[Frame]:
        """Return the scene now as a frame (with the lock held), or None without a grid."""
        state = self.state
        if not state.has_grid():
            return None
        geometry = state.geometry
        grid, labels = state.grid_and_labels()
        if state.counts.get(SECTIONS, 0) != self._sections_seen or labels is None:
            self._sections_seen = state.counts.get(SECTIONS, 0)
            given = {section: name for section, name in
                     zip(state.section_names, state.given_names) if name}
            self._rooms = rooms_of(labels, state.section_names, given)
        objects = tuple(state.object_notes())
        codes = cell_codes(grid, labels, [cell for _, cell, movable, _ in objects
                                          if not movable], state.closed_door_cells())
        return Frame(width=geometry.width, height=geometry.height,
                     resolution=geometry.resolution, origin=tuple(geometry.origin),
                     codes=codes, rooms=self._rooms,
                     boundary_points=tuple(state.boundary_points or ()),
                     objects=objects, robot=state.robot_cell(),
                     plan=tuple(state.plan() or ()), trajectory=self._trajectory,
                     trajectory_length=len(self._trajectory),
                     trajectory_generation=self._trajectory_generation)

    def _on_status(self, msg: TaskStatus) -> None:
        try:
            state = TaskState(msg.state).name
        except ValueError:
            state = f'state {msg.state}'
        self.hub.post({'type': 'task', 'task_id': int(msg.task_id), 'command': msg.command,
                       'state': state, 'final': state in _FINAL_STATES,
                       'step_index': int(msg.step_index), 'step_count': int(msg.step_count),
                       'current_step': msg.current_step, 'message': msg.message})

    def _on_reply(self, msg: String) -> None:
        self.hub.post({'type': 'reply', 'text': msg.data})

    def _on_heard(self, msg: Utterance) -> None:
        self.hub.post({'type': 'heard', 'text': msg.text,
                       'confidence': round(float(msg.confidence), 3)})

    # --- what the page asks (called on the server's threads) ----------------------------

    def send_command(self, text: str) -> Optional[str]:
        """Publish a typed command on esni/command; say so if no commander would get it."""
        if self._command_pub.get_subscription_count() == 0:
            return (f'The robot cannot take "{text}" now: its commander is not running. '
                    'Nothing was done.')
        self.get_logger().info(f'command from the page: {text!r}')
        self._command_pub.publish(String(data=text))
        return None

    def cancel(self) -> Optional[str]:
        """Ask the commander to stop, as the words "stop" do."""
        if self._command_pub.get_subscription_count() == 0:
            return 'The robot cannot be asked to stop: its commander is not running.'
        self.get_logger().info('cancel from the page')
        self._command_pub.publish(String(data='stop'))
        return None

    def listening(self) -> Optional[str]:
        """Say so when no speech node would hear the page's microphone."""
        if self._audio_pub.get_subscription_count() == 0:
            return 'Nobody is listening: the speech node is not running. Please type instead.'
        return None

    def audio(self, pcm: bytes) -> None:
        """Pass a block of microphone audio on to esni/audio."""
        self._audio_pub.publish(UInt8MultiArray(data=pcm))

    def correct(self, action: str, points: list, name: str) -> dict:
        """Ask the segmentation node for a correction of the room map; wait for its answer."""
        from esni_interfaces.srv import CorrectSections
        from geometry_msgs.msg import Point
        if self._correct_client is None:
            self._correct_client = self.create_client(CorrectSections, CORRECT_SERVICE)
        client = self._correct_client
        if not client.wait_for_service(timeout_sec=SERVICE_TIMEOUT):
            return {'success': False, 'corrections': [],
                    'message': 'The room map cannot be corrected now: the segmentation node '
                               f'does not answer on {CORRECT_SERVICE}.'}
        request = CorrectSections.Request()
        request.action = getattr(CorrectSections.Request, action.upper())
        if action == 'split':  # the drawn line; the room is the one under its middle
            if len(points) != 2:
                return {'success': False, 'corrections': [],
                        'message': 'A split needs the two ends of a line.'}
            request.line_start, request.line_end = (Point(x=x, y=y) for x, y in points)
        else:
            request.points = [Point(x=x, y=y) for x, y in points]
        request.new_name = name
        # A LIST changes nothing, so it may be sent again: a request sent just as a restarted
        # segmentation node appears can go unanswered (its answer leaves before it has
        # discovered this client). A correction is sent once: twice could split twice.
        attempts = 3 if action == 'list' else 1
        for _ in range(attempts):
            done = threading.Event()
            future = client.call_async(request)
            future.add_done_callback(lambda _: done.set())
            if done.wait(SERVICE_TIMEOUT / attempts):
                break
            client.remove_pending_request(future)
        else:
            return {'success': False, 'corrections': [],
                    'message': 'The segmentation node did not answer in time, so I do not '
                               'know whether the room map changed. Open the corrections '
                               'again to see the ones in force.'}
        response = future.result()
        self.get_logger().info(f'correction {action} from the page: {response.message}')
        return {'success': bool(response.success), 'message': response.message,
                'corrections': list(response.corrections)}

    def render_png(self) -> bytes:
        """Return the map drawn by esni render's renderer; raise LookupError without a map."""
        with self._lock:
            scene = self.state.scene(title='ESNI: the map as the robot knows it')
        with tempfile.TemporaryDirectory() as folder:
            path = pathlib.Path(folder) / 'map.png'
            render_scene(str(path), **scene)
            return path.read_bytes()

    def destroy_node(self) -> None:
        """Stop the Foxglove server with the node."""
        if self._foxglove is not None:
            self._foxglove.stop()
        super().destroy_node()


_FINAL_STATES = {state.name for state in TaskState if state.final}


def static_folder(configured: str) -> pathlib.Path:
    """Return the folder of the page's files: the parameter, or the package's static/."""
    if configured:
        return pathlib.Path(configured)
    try:
        from ament_index_python.packages import get_package_share_directory
        return pathlib.Path(get_package_share_directory('esni_web')) / 'static'
    except (ImportError, LookupError):
        return pathlib.Path(__file__).resolve().parent.parent / 'static'


def bind_socket(host: str, port: int) -> socket.socket:
    """
    Return a listening socket on ``host:port``.

    :raises ValueError: saying what is wrong (the port is taken, the address is not ours).
    """
    family = socket.AF_INET6 if ':' in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as error:
        sock.close()
        raise ValueError(f'cannot serve the page on {host}:{port}: {error.strerror}; '
                         'choose another port (-p port:=8081, or 0 for any free one) or '
                         'stop what uses it') from None
    sock.listen(64)
    return sock


def main(args: Optional[list[str]] = None) -> int:
    """Serve the page until Ctrl-C (uvicorn on this thread, rclpy on its own)."""
    import uvicorn
    rclpy.init(args=args if args is not None else sys.argv,
               signal_handler_options=SignalHandlerOptions.NO)
    logger = rclpy.logging.get_logger('web')
    node = None
    executor = None
    spinner = None
    try:
        node = WebNode()
        params = node.params
        host, token = params['host'], params['token']
        if not token and not is_loopback(host):
            token = make_token()
        sock = bind_socket(host, params['port'])
        port = sock.getsockname()[1]
        policy = AccessPolicy(host, port, token,
                              [o.strip() for o in params['allowed_origins'].split(',')
                               if o.strip()])
        limits = Limits(max_message_bytes=params['max_message_bytes'],
                        commands_per_minute=params['commands_per_minute'],
                        update_rate=params['update_rate'])
        app = create_app(node, node.hub, policy, static_folder(params['static_dir']), limits)
        config = uvicorn.Config(app, log_level='warning', ws_max_size=4 * limits.max_message_bytes,
                                ws_ping_interval=20.0, lifespan='on')
        server = uvicorn.Server(config)
        executor = SingleQueueExecutor(num_threads=4)
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, name='esni-web-ros', daemon=True)
        spinner.start()
        node.get_logger().info(logged_line(page_url(host, port, token)))
        if token:
            node.get_logger().info('the page needs the token in that URL: anyone with it can '
                                   'drive the robot')
        if host in ('0.0.0.0', '::'):
            node.get_logger().info('from a tablet or phone on this network: '
                                   f'{page_url(socket.gethostname(), port, token)}')
        node.get_logger().info(READY_MESSAGE)
        server.run(sockets=[sock])
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as error:
        logger.fatal(f'cannot start: {error}')
        return 1
    finally:
        if executor is not None:
            executor.shutdown(timeout_sec=2.0)
        if spinner is not None:
            # The spin thread must be out of the executor before the interpreter exits, or
            # rclpy's C++ side aborts the process.
            spinner.join(timeout=5.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
