"""
The reliability harness: the whole graph as processes, a user node, and the load cases.

``bench/reliability.py`` (the command line) and the reliability tests
(``test/test_reliability_*.py``) share it:

- ``ReliabilityGraph``: the real ``esni_bringup.supervisor.Supervisor`` starting each node of
  ``config/graph.yaml`` as ``python -m PKG.EXE`` (so it runs from the sources as well as
  from install/), with per-node parameter overrides, SIGKILL, restart and a clean stop of
  one node;
- ``User``: a test node that says commands through ``esni_ros.task_client.TaskClient``,
  follows their statuses, the robot's moves (``/esni/pose``) and the gripper's report
  (``esni/held``), sends goals and asks the sim for the truth;
- the load cases ``case_burst``, ``case_moves``, ``case_pipeline`` and ``soak``, each
  returning a ``Row`` (case, expected, observed, ok); ``bench/reliability.py`` documents them.
"""

import collections
import contextlib
from dataclasses import dataclass, field
import pathlib
import random
import signal
import statistics
import sys
import tempfile
import threading
import time
from typing import Callable, Iterator, Optional

from esni_core.codes import FINAL_STATES, TaskState

NODE_NAMES = ('sim', 'explorer', 'segmentation', 'navigator', 'commander')
# A topic each node publishes: a restarted node is back once a publisher of it with a new
# endpoint id appears (a SIGKILLed node's endpoints stay in the ROS graph until their DDS
# lease runs out, so the names alone say nothing).
SIGN_OF_LIFE = {'sim': '/esni/pose', 'explorer': '/map', 'segmentation': '/esni/sections',
                'navigator': '/esni/plan', 'commander': '/esni/task_status'}
SETTLE = 1.0  # after a restart, time for the other nodes to match the new endpoints [s]
# The Fast DDS participant profile of ``ReliabilityGraph(lease=...)``: a lease [s] and the
# period its participants announce themselves with (Fast DDS's defaults: 20 s and 3 s).
LEASE_PROFILE = """<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="esni_reliability_lease" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>{lease_s}</sec><nanosec>{lease_ns}</nanosec></leaseDuration>
          <leaseAnnouncement><sec>{period_s}</sec><nanosec>{period_ns}</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
"""
LEASE_ANNOUNCEMENTS = 8  # announcements per lease: a live node misses 7 before it expires
RSS_BOUND_MB = 64.0     # largest RSS growth of one node over a soak, after warm-up [MB]
PING = 'I am in the living room'  # a statement: answered at once, no robot action
# How long a ping is given before the next is said [s]: the commander answers a statement
# at once, and an answer to any ping counts, also one that comes after the next was said.
PING_PERIOD = 1.0
COMMAND_TIMEOUT = 120.0  # longest a soak command may take before it counts as stuck [s]
BURST = 200             # commands in the burst
MOVES = 10_000          # move calls
PIPELINE_SIZE = 400     # side of the pipeline home [cells]


# --- the graph ---------------------------------------------------------------------------------

def share_dir(package: str) -> pathlib.Path:
    """Return the installed share directory of a package (its ``config/`` is there)."""
    from ament_index_python.packages import get_package_share_directory
    return pathlib.Path(get_package_share_directory(package))


def rss_mb(pid: int) -> Optional[float]:
    """Return the resident set size of process ``pid`` [MB], or None if it is gone."""
    try:
        for line in pathlib.Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError):
        return None
    return None


def lease_profile(directory: pathlib.Path, lease: float) -> pathlib.Path:
    """
    Write a Fast DDS profile file whose participants have a ``lease`` [s]; return its path.

    A participant announces itself ``LEASE_ANNOUNCEMENTS`` times per lease; the others drop
    it, and all its endpoints, once a lease passed without one (SIGKILL: no goodbye).
    """
    def split(seconds: float) -> dict:
        whole = int(seconds)
        return {'s': whole, 'ns': int(round((seconds - whole) * 1e9))}

    period = lease / LEASE_ANNOUNCEMENTS
    values = {f'{key}_{unit}': value for key, seconds in (('lease', lease), ('period', period))
              for unit, value in split(seconds).items()}
    path = pathlib.Path(directory) / 'fastdds_lease.xml'
    path.write_text(LEASE_PROFILE.format(**values))
    return path


class ReliabilityGraph:
    """
    The ESNI graph of config/graph.yaml as processes, with kill and restart per node.

    :param lease: when given, the DDS participant lease of the graph's nodes [s] (Fast DDS
        profile, ``lease_profile``), instead of Fast DDS's 20 s: a SIGKILLed node's servers
        look available to the others until it ends, so a shorter lease makes its peers see
        the death sooner, through the same path. The bench keeps the default.
    """

    def __init__(self, home: str = 'paper', overrides: Optional[dict] = None,
                 log_dir: Optional[pathlib.Path] = None, lease: Optional[float] = None):
        from esni_bringup.graph import load_graph, ros_arguments
        from esni_bringup.supervisor import ManagedNode, Supervisor
        self._ros_arguments = ros_arguments
        self._managed_node = ManagedNode
        self.graph = load_graph(share_dir('esni_bringup') / 'config' / 'graph.yaml')
        self.overrides = {name: dict(values) for name, values in (overrides or {}).items()}
        self.overrides.setdefault('sim', {}).setdefault('home', home)
        self.logs: dict[str, collections.deque] = collections.defaultdict(
            lambda: collections.deque(maxlen=3000))
        self.log_dir = log_dir
        self._files = {}
        self._profile_dir = None
        env = {}
        if lease is not None:
            self._profile_dir = tempfile.TemporaryDirectory(prefix='esni-lease-')
            env['FASTRTPS_DEFAULT_PROFILES_FILE'] = str(
                lease_profile(pathlib.Path(self._profile_dir.name), lease))
        self.supervisor = Supervisor(self.graph, self._sink, env=env, state_dir=log_dir)
        self.supervisor.command = self.command  # python -m PKG.EXE: sources or install
        self._probe = None
        self._old_gids: dict[str, set] = {}

    def _probe_node(self):
        if self._probe is None:
            from esni_ros.testing import ClientNode
            self._probe = ClientNode('reliability_probe', start_parameter_services=False)
        return self._probe.node

    def _gids(self, name: str) -> set:
        """Return the endpoint ids of the node's publishers of its sign-of-life topic."""
        infos = self._probe_node().get_publishers_info_by_topic(SIGN_OF_LIFE[name])
        return {bytes(info.endpoint_gid) for info in infos if info.node_name == name}

    def _sink(self, name: str, line: str) -> None:
        self.logs[name].append(line)
        if self.log_dir is not None:
            if name not in self._files:
                self._files[name] = open(self.log_dir / f'{name}.log', 'a')
            self._files[name].write(line + '\n')
            self._files[name].flush()

    def command(self, spec) -> list[str]:
        """Return the command line of a node: its module, params file and overrides."""
        overrides = {**self.supervisor.overrides(spec), **self.overrides.get(spec.name, {})}
        return [sys.executable, '-m', f'{spec.package}.{spec.executable}',
                *self._ros_arguments(spec, share_dir(spec.package), (), overrides)]

    def start(self, *names: str, timeout: float = 90.0) -> None:
        """Start the named nodes (all when none is named) and wait until they are ready."""
        names = names or NODE_NAMES
        for name in names:
            spec = self.graph.node(name)
            self.supervisor._reported_dead.discard(name)
            self.supervisor.nodes[name] = self._managed_node(spec, self.command(spec),
                                                             self.supervisor.env, self._sink)
        started = time.monotonic()
        self.supervisor.wait_ready(timeout, lambda spec, seconds: self._sink(
            spec.name, f'[reliability] ready after {seconds:.1f} s'))
        restarted = [name for name in names if name in self._old_gids]
        if restarted:
            # The supervisor knows the new process is spinning; wait until this process's
            # graph also shows its endpoints (the killed one's linger until their lease ends).
            left = max(timeout - (time.monotonic() - started), 1.0)
            wait(lambda: all(self._gids(n) - self._old_gids[n] for n in restarted), left,
                 f'new endpoints of {", ".join(restarted)}')
            time.sleep(SETTLE)
            for name in restarted:
                self._sink(name, f'[reliability] back after {time.monotonic() - started:.1f} s')

    def kill(self, name: str) -> None:
        """SIGKILL one node and wait for it to be gone."""
        managed = self.supervisor.nodes[name]
        self._old_gids[name] = self._gids(name) | self._old_gids.get(name, set())
        managed.signal(signal.SIGKILL)
        managed.wait(10.0)

    def restart(self, name: str, timeout: float = 90.0) -> None:
        """Kill the node if it runs, start it again, wait until it is ready."""
        if self.alive(name):
            self.kill(name)
        self.start(name, timeout=timeout)

    def stop_node(self, name: str, grace: float = 10.0, timeout: float = 60.0) -> None:
        """
        Stop one node as Ctrl-C does and forget it, as if it had never been started.

        SIGINT first (SIGKILL after ``grace`` s), then a wait until its endpoints have left
        this process's ROS graph: a cleanly stopped node's leave at once, a SIGKILLed one's
        only when their DDS lease runs out, and until then its servers still look available.
        """
        managed = self.supervisor.nodes.pop(name, None)
        if managed is None:
            return
        self._old_gids[name] = self._gids(name) | self._old_gids.get(name, set())
        managed.signal(signal.SIGINT)
        if not managed.wait(grace):
            managed.signal(signal.SIGKILL)
            managed.wait(5.0)
        wait(lambda: not self._gids(name), timeout, f'the endpoints of {name} to leave the graph')

    def started(self, name: str) -> float:
        """Return when the node's current process was started [s, ``time.monotonic()``]."""
        return self.supervisor.nodes[name].started

    def alive(self, name: str) -> bool:
        """Return whether the node's process runs."""
        managed = self.supervisor.nodes.get(name)
        return managed is not None and managed.returncode is None

    def pid(self, name: str) -> int:
        """Return the node's process id."""
        return self.supervisor.nodes[name].process.pid

    def rss(self) -> dict[str, Optional[float]]:
        """Return the RSS of every running node [MB]."""
        return {name: rss_mb(managed.process.pid) for name, managed in
                self.supervisor.nodes.items() if managed.returncode is None}

    def output(self, name: Optional[str] = None, lines: int = 40) -> str:
        """Return the last lines each node printed (for assertion messages)."""
        names = [name] if name else list(self.supervisor.nodes)
        return '\n'.join(f'--- {n} ---\n' + '\n'.join(list(self.logs[n])[-lines:])
                         for n in names)

    def stop(self) -> dict[str, int]:
        """Stop every node (SIGINT, then SIGKILL); return the exit codes."""
        codes = self.supervisor.stop(grace=10.0)
        if self._probe is not None:
            self._probe.close()
            self._probe = None
        for handle in self._files.values():
            handle.close()
        self._files.clear()
        if self._profile_dir is not None:
            self._profile_dir.cleanup()
            self._profile_dir = None
        return codes


# --- the user ----------------------------------------------------------------------------------

class User:
    """
    A node in this process that speaks to the graph only through its public interfaces.

    Commands go through ``esni_ros.task_client.TaskClient``, as ``esni say`` sends them.
    """

    def __init__(self, name: str = 'reliability_user'):
        from esni_ros.actions import ActionClient
        from esni_ros.task_client import TaskClient
        from esni_ros.testing import ClientNode
        from action_msgs.msg import GoalStatusArray
        from esni_interfaces.action import Explore, Navigate
        from esni_interfaces.msg import Object, SectionMap
        from esni_interfaces.srv import Change, Drop, GetGroundTruth, Move, Pickup, Reset
        from esni_ros.qos import EVENTS, LATCHED
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import OccupancyGrid
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import String
        self._session = ClientNode(name, num_threads=3)
        self.context, self.node = self._session.context, self._session.node
        self.lock = threading.Lock()
        self.tasks = TaskClient(self.node)
        self.replies: list[str] = []
        self.sections: list = []
        self.section_names: set = set()  # of the latest section map
        self.map = None  # the latest /map (nav_msgs/OccupancyGrid)
        self.map_count = 0  # how many /map messages arrived
        self.position = None  # the robot's latest position on /esni/pose, (x, y) [m]
        self.moves = 0  # how many times that position changed (a move, or a new world)
        self.held_id: Optional[int] = None  # the gripper's latest report (esni/held; 0: none)
        self.held_since: Optional[float] = None  # when that report changed [time.monotonic()]
        self.goal_status: dict[str, object] = {}
        self.node.create_subscription(String, 'esni/reply', self._on_reply, EVENTS)
        self.node.create_subscription(SectionMap, 'esni/sections', self._on_sections, LATCHED)
        self.node.create_subscription(OccupancyGrid, 'map', self._on_map, LATCHED)
        self.node.create_subscription(PoseStamped, 'esni/pose', self._on_pose, LATCHED)
        self.node.create_subscription(Object, 'esni/held', self._on_held, LATCHED)
        status_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for action in ('navigate', 'explore'):
            self.node.create_subscription(
                GoalStatusArray, f'esni/{action}/_action/status',
                lambda msg, action=action: self.goal_status.__setitem__(action, msg),
                status_qos)
        self.clients = {name: self.node.create_client(kind, f'esni/sim/{name}') for name, kind
                        in (('move', Move), ('pickup', Pickup), ('drop', Drop),
                            ('reset', Reset), ('ground_truth', GetGroundTruth),
                            ('change', Change))}
        self.navigate_client = ActionClient(self.node, Navigate, 'esni/navigate')
        self.explore_client = ActionClient(self.node, Explore, 'esni/explore')
        self._session.spin_in_background()

    # commands

    def _on_reply(self, msg) -> None:
        with self.lock:
            self.replies.append(msg.data)

    @property
    def statuses(self) -> list:
        """Return every TaskStatus heard, matched to a command or not (duplicates show)."""
        return self.tasks.statuses

    def _on_sections(self, msg) -> None:
        with self.lock:
            self.sections.append(time.monotonic())
            self.section_names = set(msg.names)

    def _on_map(self, msg) -> None:
        with self.lock:
            self.map = msg
            self.map_count += 1

    def _on_pose(self, msg) -> None:
        position = (msg.pose.position.x, msg.pose.position.y)
        with self.lock:
            if position != self.position:
                self.position = position
                self.moves += 1

    def _on_held(self, msg) -> None:
        with self.lock:
            if int(msg.id) != self.held_id:
                self.held_id, self.held_since = int(msg.id), time.monotonic()

    def wait_moved(self, moves: int, timeout: float = 60.0,
                   unless: Callable[[], bool] = lambda: False) -> bool:
        """
        Wait for a move: the position on /esni/pose changed since ``self.moves`` was ``moves``.

        :param unless: stop waiting when this becomes true (e.g. the task ended first).
        :returns: whether the robot moved.
        :raises TimeoutError: if neither happened within ``timeout`` s.
        """
        wait(lambda: self.moves > moves or unless(), timeout, 'a move on /esni/pose')
        return self.moves > moves

    def known_mask(self):
        """Return the bool ``[y, x]`` mask of the cells the latest /map knows (None: no map)."""
        from esni_ros.conversions import occupancy_to_grid
        with self.lock:
            msg = self.map
        return None if msg is None else occupancy_to_grid(msg) != -1

    def new_commander(self) -> None:
        """Forget the tasks a killed commander ran: the restarted one never ends them."""
        self.tasks.forget([outcome for outcome in self.tasks.outcomes if outcome.final is None])

    def wait_commander(self, timeout: float = 30.0) -> None:
        """Wait until a commander subscribes /esni/command."""
        if not self.tasks.wait_for_commander(timeout):
            raise TimeoutError(f'a commander not reached within {timeout:.0f} s')

    def ping_commander(self, timeout: float = 120.0) -> None:
        """
        Say a statement until the commander answers one of them: it hears this node now.

        After a commander restart the subscription count alone says nothing: the killed
        process's subscription stays in the graph until its DDS lease runs out, and a ping
        published before the new subscription matched is lost. Statuses carry the command
        text, not which publication they answer, so the answer to the second ping goes to
        the first; any answered ping counts, and then all the pings are forgotten so that
        none takes a later status.
        """
        deadline = time.monotonic() + timeout
        self.wait_commander(timeout)
        pings = []
        try:
            while True:
                pings.append(self.say(PING))
                try:
                    wait(lambda: any(ping.final is not None for ping in pings), PING_PERIOD,
                         'an answer to a ping')
                    return
                except TimeoutError:
                    if time.monotonic() > deadline:
                        raise TimeoutError(
                            f'no commander answered any of {len(pings)} pings '
                            f'({PING!r}) within {timeout:g} s; esni/command has '
                            f'{self.tasks.commander_count()} subscription(s)'
                        ) from None
        finally:
            self.tasks.forget(pings)

    def empty_hands(self) -> None:
        """Put down what the robot holds (sim services), on its cell or a free neighbour."""
        from esni_interfaces.msg import Cell
        from esni_interfaces.srv import Drop
        truth = self.truth()
        if not truth['held']:
            return
        x, y = truth['robot']
        reasons = []
        for cell in ((x, y), (x, y + 1), (x, y - 1), (x - 1, y), (x + 1, y)):
            request = Drop.Request(use_cell=True, cell=Cell(x=cell[0], y=cell[1]))
            reply = self.call('drop', request)
            if reply.success:
                return
            reasons.append(reply.message)
        raise RuntimeError(f'cannot empty the hands: {reasons}')

    def say(self, text: str):
        """Publish a command; return its ``TaskOutcome``, filled in as statuses arrive."""
        return self.tasks.send(text)

    def wait_final(self, outcome, timeout: float = 60.0):
        """Wait for the command's final status and return it."""
        if not self.tasks.wait(outcome, timeout):
            raise TimeoutError(f'the end of {outcome.command!r} not reached within '
                               f'{timeout:.0f} s')
        return outcome.final

    def run(self, text: str, timeout: float = 60.0):
        """Say a command and return its final status."""
        return self.wait_final(self.say(text), timeout)

    # services and goals

    def call(self, name: str, request, timeout: float = 20.0):
        """
        Call an esni/sim/ service and return the response.

        A request sent just after the server restarted can be lost (sent before the new
        server matched this client): it is sent again every 5 s until ``timeout``.
        """
        client = self.clients[name]
        deadline = time.monotonic() + timeout
        wait(client.service_is_ready, timeout, f'esni/sim/{name}')
        while True:
            future = client.call_async(request)
            try:
                wait(future.done, min(5.0, max(deadline - time.monotonic(), 0.1)),
                     f'the answer of esni/sim/{name}')
                return future.result()
            except TimeoutError:
                client.remove_pending_request(future)
                if time.monotonic() > deadline:
                    raise

    def truth(self, timeout: float = 20.0) -> dict:
        """
        Return the sim's truth: robot cell, held id, objects {id: (name, cell, movable)}.

        Also the true section map: ``labels`` (int16 ``[y, x]``, -1 for none) indexing
        ``section_names``, and ``sections``, the names that have cells (``true_section``
        reads a cell's).
        """
        from esni_interfaces.srv import GetGroundTruth
        from esni_ros.conversions import section_map_to_labels
        import numpy as np
        response = self.call('ground_truth', GetGroundTruth.Request(), timeout)
        if not response.success:
            raise RuntimeError(f'esni/sim/ground_truth failed: {response.message}')
        labels = section_map_to_labels(response.sections)
        names = list(response.sections.names)
        return {'robot': (response.robot.x, response.robot.y), 'held': int(response.held_id),
                'step': int(response.step), 'labels': labels, 'section_names': names,
                'sections': {names[label] for label in np.unique(labels) if label >= 0},
                'objects': {int(o.id): (o.name, (o.cell.x, o.cell.y), bool(o.movable))
                            for o in response.objects.objects}}

    def send_goal(self, client, goal, timeout: float = 20.0, feedback=None):
        """Send an action goal; return its handle (accepted or not)."""
        wait(lambda: client.server_is_ready(), timeout, 'the action server')
        future = client.send_goal_async(goal, feedback_callback=feedback)
        wait(future.done, timeout, 'the goal response')
        return future.result()

    def result(self, handle, timeout: float = 60.0):
        """Wait for a goal's result; return (status, result)."""
        future = handle.get_result_async()
        wait(future.done, timeout, 'the goal result')
        return future.result().status, future.result().result

    def navigate(self, goal, timeout: float = 60.0):
        """Run a Navigate goal to its end; return (status, result)."""
        handle = self.send_goal(self.navigate_client, goal)
        assert handle.accepted, 'the navigator rejected the goal'
        return self.result(handle, timeout)

    def explore(self, goal, timeout: float = 120.0):
        """Run an Explore goal to its end; return (status, result)."""
        handle = self.send_goal(self.explore_client, goal)
        assert handle.accepted, 'the explorer rejected the goal'
        return self.result(handle, timeout)

    def active_goals(self) -> dict[str, int]:
        """Return how many goals each action server says are accepted or executing."""
        active = {}
        for action, msg in self.goal_status.items():
            active[action] = sum(1 for s in msg.status_list if s.status in (1, 2, 3))
        return active

    def close(self) -> None:
        """Shut the node down."""
        self._session.close()


def wait(predicate: Callable[[], bool], timeout: float, what: str) -> None:
    """Poll ``predicate`` until true; raise TimeoutError naming ``what``."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError(f'{what} not reached within {timeout:.0f} s')
        time.sleep(0.02)


def true_section(truth: dict, cell: tuple[int, int]) -> str:
    """Return the true section name of ``cell`` in a ``User.truth()``, '' for none or outside."""
    labels = truth['labels']
    x, y = cell
    if not (0 <= y < labels.shape[0] and 0 <= x < labels.shape[1]) or labels[y, x] < 0:
        return ''
    return truth['section_names'][int(labels[y, x])]


def wait_for_every_section(user: User, timeout: float = 60.0) -> None:
    """Wait until the segmentation's latest section map names every true section."""
    true_names = user.truth()['sections']
    wait(lambda: user.section_names >= true_names, timeout,
         f'a section map with {", ".join(sorted(true_names))}')


def wait_sections_settled(user: User, quiet: float = 2.0, timeout: float = 60.0) -> None:
    """
    Wait until a section map arrived and none for ``quiet`` s: the segmentation caught up.

    The segmentation recomputes at most ``max_rate`` times a second after each map change,
    so the last map of an exploration is segmented a moment after the exploration ends.
    """
    def settled() -> bool:
        with user.lock:
            last = user.sections[-1] if user.sections else None
        return last is not None and time.monotonic() - last >= quiet
    wait(settled, timeout, f'no new section map for {quiet:g} s')


def explore_fully(user: User, max_steps: int = 2 ** 32 - 1, timeout: float = 240.0):
    """Explore the home to the end with the frontier strategy; return (status, result)."""
    from esni_interfaces.action import Explore
    return user.explore(Explore.Goal(max_steps=max_steps, strategy='frontier'), timeout)


@contextlib.contextmanager
def explored_graph(home: str, user_name: str, overrides: Optional[dict] = None,
                   log_dir: Optional[pathlib.Path] = None) -> Iterator[tuple]:
    """
    Run the whole graph on ``home``, explored to the end and segmented; yield (graph, user).

    For test modules that share one graph: the commander answers, the home is explored
    (frontier) and every true section is on the section map before the first test.
    """
    graph = ReliabilityGraph(home, overrides=overrides, log_dir=log_dir)
    user = None
    try:
        graph.start()
        user = User(user_name)
        user.ping_commander()
        _, result = explore_fully(user)
        assert result.complete, result
        wait_for_every_section(user)
        yield graph, user
    finally:
        if user is not None:
            user.close()
        graph.stop()


def objects_accounted(before: dict, after: dict) -> list[str]:
    """Return what is wrong between two truths: objects lost, renamed, furniture moved."""
    problems = []
    if set(before['objects']) != set(after['objects']):
        problems.append(f'object ids changed: {sorted(before["objects"])} -> '
                        f'{sorted(after["objects"])}')
    for object_id, (name, cell, movable) in after['objects'].items():
        if object_id in before['objects'] and before['objects'][object_id][0] != name:
            problems.append(f'object {object_id} was {before["objects"][object_id][0]}, '
                            f'now {name}')
        if not movable and object_id in before['objects'] and \
                before['objects'][object_id][1] != cell:
            problems.append(f'furniture {name} moved')
    held = after['held']
    if held and (held not in after['objects'] or after['objects'][held][1] != after['robot']):
        problems.append(f'held object {held} is not on the robot cell {after["robot"]}')
    return problems


# --- load cases --------------------------------------------------------------------------------

@dataclass
class Row:
    """One line of the table."""

    case: str
    expected: str
    observed: str
    ok: bool


def case_burst(user: User, count: int = BURST, queue_size: int = 10,
               timeout: float = 240.0) -> Row:
    """Publish ``count`` commands at once; check the queue rule and one final status each."""
    texts = ['come to the kitchen', 'go to the bedroom']
    replies_before, statuses_before = len(user.replies), len(user.statuses)
    started = time.monotonic()
    outcomes = [user.say(texts[i % 2]) for i in range(count)]
    wait(lambda: all(o.final is not None for o in outcomes), timeout, 'a final status each')
    elapsed = time.monotonic() - started
    try:
        wait(lambda: len(user.replies) - replies_before >= count, 10.0, 'a reply each')
    except TimeoutError:
        pass
    replies = len(user.replies) - replies_before
    states = collections.Counter(o.final.state for o in outcomes)
    full = sum(1 for o in outcomes
               if o.final.state == TaskState.REFUSED and 'queue is full' in o.final.message)
    ids = sorted(o.task_id for o in outcomes)
    contiguous = ids == list(range(ids[0], ids[0] + count))
    # Counted on every status heard: an outcome never takes a second final, so a duplicate
    # final would not show in the outcomes.
    finals = collections.Counter(s.task_id for s in user.statuses[statuses_before:]
                                 if s.state in FINAL_STATES)
    finals_each = all(finals[o.task_id] == 1 for o in outcomes)
    succeeded, failed = states[TaskState.SUCCEEDED], states[TaskState.FAILED]
    ran = succeeded + failed
    failures = sorted({o.final.message for o in outcomes if o.final.state == TaskState.FAILED})
    ok = (contiguous and finals_each and full == count - ran and ran >= queue_size + 1
          and succeeded == ran and replies == count)
    return Row(f'burst of {count} commands', f'each one final status; {queue_size + 1}+ run, '
               'the rest REFUSED (queue full)',
               f'{sum(states.values())}/{count} final in {elapsed:.1f} s: {succeeded} '
               f'succeeded, {failed} failed, {full} refused (queue full); ids '
               f'{"contiguous" if contiguous else "NOT contiguous"}; {replies} replies'
               + ''.join(f'; failed: {message}' for message in failures), ok)


def case_moves(count: int = MOVES, inflight: int = 4, seed: int = 0,
               home: str = 'paper') -> Row:
    """Run a sim_node and make ``count`` move calls; compare its step count."""
    from esni_interfaces.srv import GetGroundTruth, Move
    from esni_ros.testing import NodeProcess
    process = NodeProcess([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p',
                           f'home:={home}'])
    user = None
    try:
        user = User('reliability_moves')
        client = user.clients['move']
        wait(client.service_is_ready, 60.0, 'esni/sim/move')
        wait(lambda: user.node.get_publishers_info_by_topic('/esni/pose'), 30.0, 'its pose')
        time.sleep(1.0)  # discovery: another sim in this ROS domain would answer too
        sims = len(user.node.get_publishers_info_by_topic('/esni/pose'))
        if sims != 1:
            raise RuntimeError(f'{sims} sims publish /esni/pose in this ROS domain: the move '
                               'case needs its own sim_node')
        rng = random.Random(seed)
        latencies, probes = [], []
        successes = answered = sent = 0
        # Each answer, taken in on one of the user's executor threads, sends the next call
        # there and then; this thread only probes and waits. (A loop polling the calls every
        # half millisecond held the GIL the executor threads needed to take the answers in.)
        arrived = threading.Condition()

        def send() -> None:  # with ``arrived`` held
            nonlocal sent
            begun = time.monotonic()
            future = client.call_async(Move.Request(direction=rng.randrange(4)))
            sent += 1
            future.add_done_callback(lambda done: on_answer(done, begun))

        def on_answer(future, begun: float) -> None:
            nonlocal answered, successes
            with arrived:
                latencies.append(time.monotonic() - begun)
                answered += 1
                successes += bool(future.result().success)
                if sent < count:
                    send()
                arrived.notify()

        started = time.monotonic()
        with arrived:
            while sent < min(count, inflight):
                send()
        while True:
            with arrived:
                arrived.wait_for(lambda: answered >= min(count, 1000 * (len(probes) + 1)), 1.0)
                done = answered
            if done >= count:
                break
            if done >= 1000 * (len(probes) + 1):  # a probe every 1000 answers
                begun = time.monotonic()
                user.call('ground_truth', GetGroundTruth.Request())
                probes.append(time.monotonic() - begun)
            if time.monotonic() - started > 1200:
                raise TimeoutError(f'{done}/{count} moves answered in 1200 s')
        elapsed = time.monotonic() - started
        truth = user.truth()
        latencies.sort()
        p50 = statistics.median(latencies) * 1000
        p95 = latencies[int(0.95 * (len(latencies) - 1))] * 1000
        ok = truth['step'] == successes and answered == count and process.alive() and \
            (max(probes) if probes else 0.0) < 5.0
        return Row(f'{count} move calls ({inflight} in flight)',
                   'all answered; sim step count = successful moves; stays responsive',
                   f'{answered} answered in {elapsed:.1f} s ({count / elapsed:.0f}/s), '
                   f'{successes} succeeded, sim step {truth["step"]}; round trip p50 '
                   f'{p50:.1f} ms p95 {p95:.1f} ms max {latencies[-1] * 1000:.0f} ms; '
                   f'ground truth during load max {max(probes or [0]) * 1000:.0f} ms', ok)
    finally:
        if user is not None:
            user.close()
        process.stop()


def synthetic_home(size: int, seed: int, kb=None):
    """Return a seeded rooms Home of ``size`` x ``size`` with sampled objects."""
    from esni_core.home import Home, NO_SECTION
    from esni_core.knowledge import load_knowledge_base
    from esni_core.placement import sample_objects
    from esni_core.synthetic import rooms_home
    import numpy as np
    kb = kb or load_knowledge_base()
    rooms = rooms_home(size, size, seed, max_room=min(40, max(8, size // 3)))
    free = np.argwhere(~rooms.walls)
    y, x = max(free.tolist(), key=lambda c: (c[1] - c[0], -c[0]))  # bottom-right-most
    home = Home(f'rooms_{size}_{seed}', rooms.walls,
                np.full(rooms.walls.shape, NO_SECTION, dtype=np.int16), kb.section_names, [],
                (int(x), int(y)))
    home.objects = sample_objects(home, kb, seed)
    return home


def case_pipeline(size: int = PIPELINE_SIZE, seed: int = 0) -> Row:
    """Explore (pure World, frontier) and segment a synthetic ``size`` x ``size`` home."""
    from esni_core.knowledge import load_knowledge_base
    from esni_explorer.exploration import explore
    from esni_explorer.strategies import make_strategy
    from esni_segmentation.graph import section_graph
    from esni_segmentation.segmentation import segment
    from esni_sim.world import World
    kb = load_knowledge_base()
    started = time.perf_counter()
    home = synthetic_home(size, seed, kb)
    world = World(home, kb)
    built = time.perf_counter()
    outcome = explore(world, make_strategy('frontier', seed), 2 ** 32 - 1)
    explored = time.perf_counter()
    memory = outcome.memory
    result = segment('rooms', memory.occupancy, memory.objects, kb)
    graph = section_graph(result.labels, result.names)
    segmented = time.perf_counter()
    walkable = int(world.walkable.sum())
    known_free = int((memory.occupancy == 0).sum())
    labelled = int((result.labels >= 0).sum())
    ok = outcome.complete and known_free > 0 and labelled >= 0.95 * known_free and \
        graph.number_of_nodes() >= 1
    return Row(f'{size}x{size} home explored and segmented',
               'exploration completes; >= 95 % of known free cells labelled; a section graph',
               f'{walkable} walkable cells, {outcome.steps} steps '
               f'({100 * outcome.seen_fraction:.0f} % of the map seen, complete '
               f'{outcome.complete}); {labelled}/{known_free} labelled, '
               f'{graph.number_of_nodes()} sections, {graph.number_of_edges()} edges; build '
               f'{built - started:.1f} s, explore {explored - built:.1f} s, segment '
               f'{segmented - explored:.1f} s', ok)


SOAK_TEMPLATES = ['where is my {movable}', 'bring me the {movable}',
                  'bring the {movable} to the {section}', 'go to the {section}',
                  'can you swap my {movable} and {movable2}', 'I am in the {section}',
                  'come here', 'bring me a piano', 'stop']


@dataclass
class SoakReport:
    """What a soak saw."""

    iterations: int = 0
    commands: int = 0
    states: collections.Counter = field(default_factory=collections.Counter)
    stuck: list = field(default_factory=list)
    lost: list = field(default_factory=list)
    rss_first: dict = field(default_factory=dict)
    rss_last: dict = field(default_factory=dict)
    rss_max: dict = field(default_factory=dict)
    homes: list = field(default_factory=list)
    left_active: dict = field(default_factory=dict)

    def growth(self) -> dict:
        """Return the RSS growth of each node from the first to the last sample [MB]."""
        return {name: self.rss_last[name] - self.rss_first[name] for name in self.rss_first
                if name in self.rss_last}


def soak(graph: ReliabilityGraph, user: User, seconds: float, seed: int = 0,
         home_dir: Optional[pathlib.Path] = None,
         log: Callable[[str], None] = lambda line: None) -> SoakReport:
    """Say random commands on random homes for ``seconds``; see the module docstring."""
    from esni_core.home_io import save_home
    from esni_core.knowledge import load_knowledge_base
    from esni_interfaces.srv import Reset
    from esni_ros.codes import code_name
    kb = load_knowledge_base()
    rng = random.Random(seed)
    movable = sorted(kb.movable_objects()) if callable(getattr(kb, 'movable_objects', None)) \
        else sorted(n for n, o in kb.objects.items() if o.movable)
    movable = [m if isinstance(m, str) else m.name for m in movable]
    sections = list(kb.section_names)
    home_dir = home_dir or pathlib.Path(tempfile.mkdtemp(prefix='esni-soak-'))
    report = SoakReport()
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        report.iterations += 1
        choice = rng.random()
        if choice < 0.4 or report.iterations == 1:
            home = 'paper' if report.iterations == 1 else rng.choice(['paper', 'flat'])
        else:
            size = rng.choice([14, 18, 22])
            path = home_dir / f'soak_{report.iterations}.yaml'
            save_home(synthetic_home(size, rng.randrange(1000), kb), path)
            home = str(path)
        home_seed = rng.randrange(1000)
        reply = user.call('reset', Reset.Request(home=home, seed=home_seed))
        report.homes.append(f'{pathlib.Path(home).stem}:{home_seed}')
        if not reply.success:
            report.stuck.append(f'reset to {home} failed: {reply.message}')
            continue
        time.sleep(0.5)  # let the explorer see the step-0 observation of the new world
        before = user.truth()
        for _ in range(rng.randint(2, 4)):
            if time.monotonic() > deadline:
                break
            a, b = rng.sample(movable, 2)
            text = rng.choice(SOAK_TEMPLATES).format(movable=a, movable2=b,
                                                     section=rng.choice(sections))
            started = time.monotonic()
            outcome = user.say(text)
            report.commands += 1
            try:
                final = user.wait_final(outcome, COMMAND_TIMEOUT)
            except TimeoutError:
                report.stuck.append(f'{text!r} on {home}: no final status within '
                                    f'{COMMAND_TIMEOUT:g} s')
                break
            report.states[final.state] += 1
            log(f'  [{time.monotonic() - started:5.1f} s] {text!r} -> '
                f'{code_name(TaskState, final.state)}: '
                f'{final.message[:100]}')
            after = user.truth()
            report.lost += [f'{text!r}: {p}' for p in objects_accounted(before, after)]
            before = after
        sample = graph.rss()
        if report.iterations == 2 or not report.rss_first:
            report.rss_first = dict(sample)
        report.rss_last = dict(sample)
        for name, value in sample.items():
            report.rss_max[name] = max(report.rss_max.get(name, 0.0), value or 0.0)
    try:
        wait(lambda: not any(user.active_goals().values()), 15.0, 'no active goal')
    except TimeoutError:
        report.left_active = user.active_goals()
    return report


def soak_row(report: SoakReport, seconds: float) -> Row:
    """Return the table row of a soak."""
    growth = report.growth()
    worst = max(growth.values()) if growth else 0.0
    ok = not report.stuck and not report.lost and not report.left_active and \
        worst <= RSS_BOUND_MB and report.commands > 0
    from esni_ros.codes import code_name
    states = ', '.join(f'{code_name(TaskState, k).lower()} {v}'
                       for k, v in sorted(report.states.items()))
    rss = ', '.join(f'{name} {report.rss_first[name]:.0f}->{report.rss_last.get(name, 0):.0f}'
                    for name in report.rss_first)
    return Row(f'soak {seconds / 60:g} min (random commands, random homes)',
               f'no stuck goal, no object lost, RSS growth <= {RSS_BOUND_MB:g} MB per node',
               f'{report.iterations} homes, {report.commands} commands ({states}); stuck '
               f'{len(report.stuck)}, lost {len(report.lost)}, goals left active '
               f'{report.left_active or 0}; RSS MB {rss}; worst growth {worst:+.1f} MB', ok)
