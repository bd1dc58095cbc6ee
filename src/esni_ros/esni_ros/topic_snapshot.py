"""
The latest map, sections, graph, objects, pose and plan, from live topics or a recording.

``SceneState`` keeps the last message of each latched ESNI topic, converted through
``esni_ros.conversions``, the trajectory of poses seen and the doors that the sim's events
(``/esni/sim/events``, a viewer's ground truth) say are closed; it takes messages from
anything (``ingest(topic, msg)``), so ``esni replay`` feeds it from an MCAP file.
``TopicSnapshot`` subscribes the topics on a node with ``esni_ros.qos.LATCHED`` (the events
with ``WORLD_EVENTS``) and feeds a ``SceneState``.
"""

import signal
import threading
import time
from typing import Any, Callable, Optional

from esni_core.room_names import person_names, Rooms
from esni_interfaces.msg import ObjectArray, SectionGraph, SectionMap, WorldEvent
from esni_ros.conversions import (from_cell_msg, map_origin, occupancy_to_grid, pose_to_cell,
                                  section_map_to_labels)
from esni_ros.qos import LATCHED, WORLD_EVENTS
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

Cell = tuple[int, int]

MAP = '/map'
TRUTH_MAP = '/esni/sim/map'
SECTIONS = '/esni/sections'
GRAPH = '/esni/section_graph'
OBJECTS = '/esni/objects'
POSE = '/esni/pose'
PLAN = '/esni/plan'
EVENTS = '/esni/sim/events'

# Every topic a snapshot follows, with its message type (latched in the contract, but the
# events: a history of the last ones, and none at all until the home changes).
SNAPSHOT_TOPICS = {
    MAP: OccupancyGrid,
    TRUTH_MAP: OccupancyGrid,
    SECTIONS: SectionMap,
    GRAPH: SectionGraph,
    OBJECTS: ObjectArray,
    POSE: PoseStamped,
    PLAN: Path,
    EVENTS: WorldEvent,
}
QOS = {EVENTS: WORLD_EVENTS}  # the topics not subscribed with LATCHED
MAX_TRAJECTORY_POINTS = 20000  # poses of the way the robot went kept, at most


def age_phrase(seconds: float) -> str:
    """Return how long ago, as a map label says it: ``just now``, ``40 s``, ``3 min``, ``2 h``."""
    if seconds < 2:
        return 'just now'
    if seconds < 90:
        return f'{int(round(seconds))} s ago'
    if seconds < 90 * 60:
        return f'{int(round(seconds / 60))} min ago'
    return f'{int(round(seconds / 3600))} h ago'


def _stamp_ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


class Geometry:
    """Where the grid lies: size, resolution [m/cell] and origin [m] of a map."""

    def __init__(self, info):
        self.width = int(info.width)
        self.height = int(info.height)
        self.resolution = float(info.resolution)
        self.origin = map_origin(info)

    def cell(self, x: float, y: float) -> Cell:
        """Return the cell containing a point in frame ``map`` [m]."""
        pose = PoseStamped()
        pose.pose.position.x, pose.pose.position.y = float(x), float(y)
        return pose_to_cell(pose, self.resolution, self.origin)


class SceneState:
    """The latest of each snapshot topic, converted to arrays and cells, plus a trajectory."""

    def __init__(self):
        self.occupancy: Optional[np.ndarray] = None
        self.truth: Optional[np.ndarray] = None
        self.labels: Optional[np.ndarray] = None
        self.section_names: list[str] = []
        self.given_names: list[str] = []  # the person's names of the sections, or empty
        self.section_method = ''
        self._room_names: Optional[dict[str, str]] = None  # of the last section map
        self.boundary_points: Optional[list[Cell]] = None
        self.section_edges: list[tuple[str, str]] = []
        self.objects: Optional[list[tuple[str, Cell, bool]]] = None
        self._last_seen: list[tuple[int, bool]] = []  # (stamp [ns], gone) of each object
        self.closed_doors: dict[str, list[Cell]] = {}  # door name -> its cells, now closed
        self.latest_ns = 0  # the newest stamp of any message taken in [ns]
        self.pose: Optional[tuple[float, float]] = None  # [m], frame map
        self.plan_points: Optional[list[tuple[float, float]]] = None  # [m]
        self.trajectory_points: list[tuple[float, float]] = []  # [m], one per pose message
        self.geometry: Optional[Geometry] = None
        self.counts: dict[str, int] = {}
        self.errors: list[str] = []

    def ingest(self, topic: str, msg: Any) -> bool:
        """
        Take one message of a snapshot topic; return whether the topic is one of them.

        A message that cannot be converted (wrong data length) is recorded in ``errors``
        and leaves the state as it was.
        """
        handler = {MAP: self._on_map, TRUTH_MAP: self._on_truth, SECTIONS: self._on_sections,
                   GRAPH: self._on_graph, OBJECTS: self._on_objects, POSE: self._on_pose,
                   PLAN: self._on_plan, EVENTS: self._on_event}.get(topic)
        if handler is None:
            return False
        try:
            handler(msg)
        except ValueError as error:
            self.errors.append(f'{topic}: {error}')
            return True
        self.counts[topic] = self.counts.get(topic, 0) + 1
        header = getattr(msg, 'header', None)
        if header is not None:
            self.latest_ns = max(self.latest_ns, _stamp_ns(header.stamp))
        return True

    def _on_map(self, msg: OccupancyGrid) -> None:
        self.occupancy = occupancy_to_grid(msg)
        self.geometry = Geometry(msg.info)

    def _on_truth(self, msg: OccupancyGrid) -> None:
        self.truth = occupancy_to_grid(msg)
        # A door whose cells the truth shows free is open (a reset opens every door, and
        # says so on no event).
        height, width = self.truth.shape
        self.closed_doors = {
            name: cells for name, cells in self.closed_doors.items()
            if not all(0 <= x < width and 0 <= y < height and self.truth[y, x] == 0
                       for x, y in cells)}
        if self.geometry is None:
            self.geometry = Geometry(msg.info)

    def _on_sections(self, msg: SectionMap) -> None:
        self.labels = section_map_to_labels(msg)
        self.section_names = list(msg.names)
        self.given_names = list(msg.given_names)
        self.section_method = msg.method
        self._room_names = None
        if self.geometry is None:
            self.geometry = Geometry(msg.info)

    def _on_graph(self, msg: SectionGraph) -> None:
        points = set()
        for edge in msg.edges:
            points.update(from_cell_msg(cell) for cell in edge.boundary_a)
            points.update(from_cell_msg(cell) for cell in edge.boundary_b)
        self.boundary_points = sorted(points)
        self.section_edges = [(edge.section_a, edge.section_b) for edge in msg.edges]

    def _on_objects(self, msg: ObjectArray) -> None:
        self.objects = [(o.name, from_cell_msg(o.cell), bool(o.movable)) for o in msg.objects]
        self._last_seen = [(_stamp_ns(o.last_seen), bool(o.gone)) for o in msg.objects]

    def _on_event(self, msg: WorldEvent) -> None:
        if msg.kind == WorldEvent.CLOSED:
            self.closed_doors[msg.door] = [from_cell_msg(cell) for cell in msg.door_cells]
        elif msg.kind == WorldEvent.OPENED:
            self.closed_doors.pop(msg.door, None)

    def object_notes(self, now_ns: Optional[int] = None) -> list[tuple[str, Cell, bool, str]]:
        """
        Return the objects with their notes: ``gone``, or how long ago each was last seen.

        :param now_ns: the time to count from [ns]; default the newest stamp taken in.
        """
        now = self.latest_ns if now_ns is None else int(now_ns)
        notes = []
        for (name, cell, movable), (seen, gone) in zip(self.objects or (), self._last_seen):
            if gone:
                note = 'gone'
            elif movable and seen:
                note = age_phrase(max(now - seen, 0) / 1e9)
            else:
                note = ''
            notes.append((name, cell, movable, note))
        return notes

    def _on_pose(self, msg: PoseStamped) -> None:
        self.pose = (msg.pose.position.x, msg.pose.position.y)
        self.trajectory_points.append(self.pose)
        if len(self.trajectory_points) > MAX_TRAJECTORY_POINTS:
            # A viewer that runs for days keeps the newer half of the way: bounded memory.
            del self.trajectory_points[:MAX_TRAJECTORY_POINTS // 2]

    def _on_plan(self, msg: Path) -> None:
        self.plan_points = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]

    # Views -----------------------------------------------------------------------------

    def robot_cell(self) -> Optional[Cell]:
        """Return the robot's cell, or None if no pose or no grid geometry is known."""
        if self.pose is None or self.geometry is None:
            return None
        return self.geometry.cell(*self.pose)

    def section_at(self, cell: Cell) -> Optional[str]:
        """Return the section name of a cell, or None if unknown."""
        if self.labels is None:
            return None
        height, width = self.labels.shape
        if not (0 <= cell[0] < width and 0 <= cell[1] < height):
            return None
        index = int(self.labels[cell[1], cell[0]])
        return self.section_names[index] if 0 <= index < len(self.section_names) else None

    def room_at(self, cell: Cell) -> Optional[str]:
        """Return what a person calls the section of a cell (``the second bedroom``), or None."""
        section = self.section_at(cell)
        if section is None:
            return None
        if self._room_names is None:
            self._room_names = person_names(Rooms.from_labels(self.labels, self.section_names,
                                                              given_names=self.given_names))
        return self._room_names[section]

    def trajectory(self) -> list[Cell]:
        """Return the cells the robot went through, repeated cells merged."""
        if self.geometry is None:
            return []
        cells: list[Cell] = []
        for point in self.trajectory_points:
            cell = self.geometry.cell(*point)
            if not cells or cells[-1] != cell:
                cells.append(cell)
        return cells

    def plan(self) -> Optional[list[Cell]]:
        """Return the planned path as cells, or None."""
        if self.plan_points is None or self.geometry is None:
            return None
        return [self.geometry.cell(*point) for point in self.plan_points]

    def has_grid(self, truth: bool = False) -> bool:
        """Return whether a picture can be drawn (a grid geometry is known)."""
        return self.geometry is not None and (not truth or self.truth is not None)

    def grid_and_labels(self, truth: bool = False) -> tuple[np.ndarray, Optional[np.ndarray]]:
        """
        Return the grid to draw and the section labels that fit it (None if they do not).

        Without a map, the grid is all unknown (the geometry of the section map is used).

        :param truth: the ground truth ``/esni/sim/map`` instead of ``/map``.
        :raises LookupError: if no map (or, with ``truth``, no true map) was received.
        """
        if not self.has_grid(truth):
            raise LookupError('no true map received' if truth else 'no map received')
        grid = self.truth if truth else self.occupancy
        if grid is None:
            grid = np.full((self.geometry.height, self.geometry.width), -1, dtype=np.int8)
        labels = self.labels if self.labels is not None and \
            self.labels.shape == grid.shape else None
        return grid, labels

    def closed_door_cells(self) -> list[Cell]:
        """Return the cells of every door that is closed now."""
        return [cell for cells in self.closed_doors.values() for cell in cells]

    def scene(self, truth: bool = False, title: str = '', now_ns: Optional[int] = None) -> dict:
        """
        Return keyword arguments for ``render.render_scene`` (all but ``path``).

        Without a map, the grid is all unknown (the geometry of the section map is used).

        :param truth: draw the ground truth ``/esni/sim/map`` instead of ``/map``.
        :param now_ns: the time the objects' ages count from [ns]; default the newest stamp.
        :raises LookupError: if no map (or, with ``truth``, no true map) was received.
        """
        grid, labels = self.grid_and_labels(truth)
        trajectory = self.trajectory()
        return {
            'occupancy': grid,
            'labels': labels,
            'section_names': tuple(self.section_names) if labels is not None else (),
            'boundary_points': self.boundary_points,
            'objects': self.object_notes(now_ns),
            'closed_doors': self.closed_door_cells(),
            'robot': self.robot_cell(),
            'plan': self.plan(),
            'trajectory': trajectory if len(trajectory) > 1 else None,
            'title': title,
        }

    def describe(self) -> str:
        """Return a one-line summary of what is known."""
        parts = []
        if self.occupancy is not None:
            known = int((self.occupancy >= 0).sum())
            parts.append(f'map {self.occupancy.shape[1]}x{self.occupancy.shape[0]} '
                         f'({known} cells known)')
        if self.truth is not None:
            parts.append('true map')
        if self.labels is not None:
            parts.append(f'{len(self.section_names)} sections')
        if self.boundary_points is not None:
            parts.append(f'{len(self.boundary_points)} boundary points')
        if self.objects is not None:
            parts.append(f'{len(self.objects)} objects')
        if self.closed_doors:
            parts.append(f'{len(self.closed_doors)} closed doors')
        robot = self.robot_cell()
        if robot is not None:
            parts.append(f'robot at {robot}')
        plan = self.plan()
        if plan:
            parts.append(f'plan of {len(plan)} cells')
        return ', '.join(parts) or 'nothing'


class TopicSnapshot:
    """
    Subscribe the latched ESNI topics on a node and keep the latest of each in ``state``.

    The subscriptions are transient local (``esni_ros.qos.LATCHED``), so the last message of
    every latched publisher arrives as soon as discovery matches.
    """

    def __init__(self, node, topics: Optional[dict] = None,
                 on_message: Optional[Callable[[str, Any], None]] = None):
        """
        Subscribe ``topics`` (name -> message type; default ``SNAPSHOT_TOPICS``) on ``node``.

        :param on_message: called with ``(topic, msg)`` after each message is taken in.
        """
        self.node = node
        self.state = SceneState()
        self.topics = dict(SNAPSHOT_TOPICS if topics is None else topics)
        self.received: dict[str, float] = {}  # topic -> monotonic time of its last message
        self._on_message = on_message
        self._subscriptions = [
            node.create_subscription(msg_type, topic, self._callback(topic),
                                     QOS.get(topic, LATCHED))
            for topic, msg_type in self.topics.items()]

    def _callback(self, topic: str) -> Callable[[Any], None]:
        def _on_topic(msg):
            self.state.ingest(topic, msg)
            self.received[topic] = time.monotonic()
            if self._on_message is not None:
                self._on_message(topic, msg)
        return _on_topic

    def published(self) -> set[str]:
        """
        Return the latched snapshot topics that have at least one publisher now.

        The events are left out: a sim publishes none until the home changes, so there is
        nothing to wait for.
        """
        return {topic for topic in self.topics
                if topic not in QOS and self.node.count_publishers(topic) > 0}

    def wait(self, spin: Callable[[], None], timeout: float, settle: float = 0.5) -> bool:
        """
        Spin until every snapshot topic that has a publisher has delivered a message.

        Waits at least ``settle`` seconds (publishers are discovered one by one) and at most
        ``timeout`` seconds.

        :param spin: spins the node's executor once (briefly).
        :returns: whether anything was received at all.
        """
        start = time.monotonic()
        changed = start
        known: set[str] = set()
        while True:
            now = time.monotonic()
            if now - start > timeout:
                break
            published = self.published()
            if published - known:
                known |= published
                changed = now
            if now - changed >= settle and known and known <= set(self.received):
                break
            spin()
        return bool(self.received)

    def destroy(self) -> None:
        """Destroy the subscriptions."""
        for subscription in self._subscriptions:
            self.node.destroy_subscription(subscription)
        self._subscriptions = []


class RosSession:
    """
    A private rclpy context with one node and a single-threaded executor, for CLI commands.

    rclpy's own signal handlers are not installed: SIGINT and SIGTERM (in the main thread)
    set ``stop`` instead, so a command ends its loop and closes its files cleanly.
    """

    def __init__(self, node_name: str):
        """Prepare a session whose node is called ``node_name``."""
        self.node_name = node_name
        self.context = rclpy.Context()
        self.stop = threading.Event()
        self.node = None
        self.executor = None
        self._previous_handlers: dict = {}

    def __enter__(self) -> 'RosSession':
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        try:
            self.node = rclpy.create_node(self.node_name, context=self.context,
                                          start_parameter_services=False)
            self.executor = SingleThreadedExecutor(context=self.context)
            self.executor.add_node(self.node)
        except Exception:
            rclpy.try_shutdown(context=self.context)
            raise
        if threading.current_thread() is threading.main_thread():
            for number in (signal.SIGINT, signal.SIGTERM):
                self._previous_handlers[number] = signal.signal(
                    number, lambda *_: self.stop.set())
        return self

    def spin_once(self, timeout: float = 0.05) -> None:
        """Run at most one callback, waiting up to ``timeout`` seconds."""
        self.executor.spin_once(timeout_sec=timeout)

    def spin_until(self, deadline: Optional[float] = None) -> None:
        """Spin until ``stop`` is set or ``time.monotonic()`` passes ``deadline``."""
        while not self.stop.is_set() and (deadline is None or time.monotonic() < deadline):
            self.spin_once()

    def drain(self, rounds: int = 20) -> None:
        """Run the callbacks already ready (messages delivered but not yet taken)."""
        for _ in range(rounds):
            self.executor.spin_once(timeout_sec=0.0)

    def __exit__(self, *exc) -> None:
        for number, handler in self._previous_handlers.items():
            signal.signal(number, handler)
        self._previous_handlers = {}
        try:
            if self.executor is not None:
                self.executor.shutdown()
            if self.node is not None:
                self.node.destroy_node()
        finally:
            rclpy.try_shutdown(context=self.context)
