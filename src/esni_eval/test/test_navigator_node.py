"""
The Navigate action over real DDS: sim_node and navigator_node run as their own processes.

This test process plays the explorer and the segmentation: it publishes a latched /map,
/esni/sections, /esni/section_graph and /esni/objects built from the paper home's ground
truth, and it is the action client. For the replan case it publishes a map that claims a
wall cell is free, so the sim refuses the move and the navigator replans. For a home that
changes it plays the explorer seeing it change: a map with a door closed (the cells of the
doorway occupied), and objects that memory moves or marks gone while the robot drives.
"""

import contextlib
import sys
import time

from action_msgs.msg import GoalStatus
from esni_core.grid import bfs_distances
from esni_core.home_io import load_home
from esni_core.knowledge import load_knowledge_base
from esni_eval.navigation_evaluation import known_home
from esni_interfaces.action import Navigate
from esni_interfaces.msg import Cell, ObjectArray
from esni_ros.actions import ActionClient
from esni_ros.conversions import (cell_to_pose, graph_to_msg, grid_to_occupancy, header,
                                  labels_to_section_map, map_info, pose_to_cell, to_object_msg)
from esni_ros.qos import LATCHED
from esni_ros.testing import ClientNode, NodeProcess, wait_for
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
import pytest
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

TIMEOUT = 20.0
STEP_DELAY = 0.03  # [s] per move: long goals last about a second, so cancel can catch them
KB = load_knowledge_base()
MAP_SETTLE = 1.0  # [s] for the navigator to take in a new map (loaded 2-core machines)


class Client(ClientNode):
    """The test's node: map publishers, the action client, the robot's pose and the plans."""

    def __init__(self, namespace: str = ''):
        super().__init__('navigator_test', namespace=namespace)
        self.action = ActionClient(self.node, Navigate, 'esni/navigate')
        self.map_pub = self.node.create_publisher(OccupancyGrid, 'map', LATCHED)
        self.poses: list = []
        self.plans: list = []
        self.node.create_subscription(PoseStamped, 'esni/pose', self.poses.append, LATCHED)
        # Deeper than LATCHED's one message: a replan follows its plan within milliseconds.
        history = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node.create_subscription(Path, 'esni/plan', self.plans.append, history)

    def wait(self, predicate, what: str, timeout: float = TIMEOUT) -> None:
        wait_for(predicate, timeout, self.spin, what)

    def settle(self, seconds: float) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.spin()

    def robot(self):
        self.wait(lambda: self.poses, 'a pose on esni/pose')
        return pose_to_cell(self.poses[-1], 0.25)

    def send(self, goal: Navigate.Goal, feedback: list):
        future = self.action.send_goal_async(goal, feedback_callback=lambda m: feedback.append(
            m.feedback))
        self.wait(future.done, 'the goal to be accepted')
        handle = future.result()
        assert handle.accepted
        return handle

    def result(self, handle):
        future = handle.get_result_async()
        self.wait(future.done, 'the result of the goal')
        return future.result().status, future.result().result

    def navigate(self, goal: Navigate.Goal):
        feedback: list = []
        status, result = self.result(self.send(goal, feedback))
        return status, result, feedback

    def set_parameter(self, node: str, name: str, value) -> None:
        """Set a parameter of another node through its parameter services."""
        parameters = AsyncParameterClient(self.node, node)  # its clients live with the node
        self.wait(parameters.services_are_ready, f'the parameter services of {node}')
        future = parameters.set_parameters([Parameter(name, value=value)])
        self.wait(future.done, f'{node} to set {name}')
        answer = future.result().results[0]
        assert answer.successful, answer.reason

    def close(self) -> None:
        self.action.destroy()
        super().close()


def objects_msg(obj, changed: dict):
    """Return the Object message of ``obj``; ``changed``: id -> a cell, or 'gone'."""
    change = changed.get(obj.id)
    cell = obj.cell if change in (None, 'gone') else change
    return to_object_msg(obj.id, obj.name, cell, obj.movable, obj.category,
                         gone=change == 'gone')


def section_goal(name: str, planner: str = '') -> Navigate.Goal:
    return Navigate.Goal(target_type=Navigate.Goal.TARGET_SECTION, target_name=name,
                         planner=planner)


def cell_goal(x: int, y: int, planner: str = '') -> Navigate.Goal:
    return Navigate.Goal(target_type=Navigate.Goal.TARGET_CELL, target_cell=Cell(x=x, y=y),
                         planner=planner)


@pytest.fixture(scope='module')
def paper():
    home = load_home('paper', KB)
    return home, known_home(home, KB)


@pytest.fixture(scope='module')
def system(paper):
    home, known = paper
    sim = NodeProcess([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p',
                       'home:=paper'])
    # input_wait 10 s: on a loaded machine the latched pose can reach the navigator more
    # than the default 2 s after the first goal (CI saw "no robot pose on /esni/pose yet").
    navigator = NodeProcess([sys.executable, '-m', 'esni_navigator.navigator_node',
                             '--ros-args', '-p', f'step_delay:={STEP_DELAY}', '-p',
                             'max_replans:=3', '-p', 'input_wait:=10.0'])
    client = Client()
    try:
        info = map_info(home.shape, home.resolution, home.origin)
        client.publish_map = lambda grid: client.map_pub.publish(
            grid_to_occupancy(grid, home.resolution, home.origin))
        client.publish_map(known.occupancy)
        sections_pub = client.node.create_publisher(
            type(labels_to_section_map(known.labels, known.names, info, 'x')), 'esni/sections',
            LATCHED)
        sections_pub.publish(labels_to_section_map(known.labels, known.names, info,
                                                   'ground_truth'))
        graph_msg = graph_to_msg(known.graph, known.names)  # section_graph(labels, names)
        graph_pub = client.node.create_publisher(type(graph_msg), 'esni/section_graph',
                                                 LATCHED)
        graph_pub.publish(graph_msg)
        objects_pub = client.node.create_publisher(ObjectArray, 'esni/objects', LATCHED)
        client.publish_objects = lambda changed={}: objects_pub.publish(ObjectArray(
            header=header(), objects=[objects_msg(obj, changed) for obj in known.objects]))
        client.publish_objects()
        if not client.action.wait_for_server(timeout_sec=TIMEOUT):
            raise AssertionError(f'esni/navigate never appeared:\n{navigator.output()}')
        client.wait(lambda: client.poses, 'the latched pose of the sim')
        # The navigator gets the latched inputs once it has matched each publisher.
        publishers = (client.map_pub, sections_pub, graph_pub, objects_pub)
        client.wait(lambda: all(p.get_subscription_count() for p in publishers)
                    and client.node.count_subscribers('esni/pose') >= 2,
                    'the navigator to subscribe to every input')
        client.settle(0.5)
        yield client, known, (sim, navigator)
    finally:
        client.close()
        navigator.stop()
        sim.stop()


@pytest.fixture
def client(system):
    client, _, processes = system
    yield client
    for process in processes:
        assert process.alive(), process.output()


def test_section_goal_succeeds_with_feedback_plan_and_pose_in_sync(system, client):
    _, known, _ = system
    status, result, feedback = client.navigate(section_goal('kitchen'))
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    assert result.success and result.error_code == Navigate.Result.NONE
    assert result.section_path[-1] == 'kitchen'
    assert result.steps == int(result.path_length) > 0
    final = (result.final_cell.x, result.final_cell.y)
    assert known.layout.section_of(final) == 'kitchen'
    client.wait(lambda: client.robot() == final, 'the sim pose at the final cell')
    assert feedback and feedback[-1].section_path[-1] == 'kitchen'
    assert any(len(path.poses) == result.steps + 1 for path in client.plans)
    assert client.plans[0].header.frame_id == 'map'


def test_unknown_and_unreachable_targets_abort_naming_them(system, client):
    _, known, _ = system
    # An unknown target is final once input_wait has passed without news of it.
    client.set_parameter('navigator', 'input_wait', 0.5)
    try:
        started = time.monotonic()
        status, result, _ = client.navigate(section_goal('attic'))
        assert time.monotonic() - started >= 0.5
        assert status == GoalStatus.STATUS_ABORTED
        assert result.error_code == Navigate.Result.UNKNOWN_TARGET
        assert "'attic'" in result.error_msg and 'kitchen' in result.error_msg
        status, result, _ = client.navigate(Navigate.Goal(
            target_type=Navigate.Goal.TARGET_OBJECT, target_name='unicorn'))
        assert result.error_code == Navigate.Result.UNKNOWN_TARGET
        assert 'unicorn' in result.error_msg
    finally:
        client.set_parameter('navigator', 'input_wait', 10.0)
    status, result, _ = client.navigate(cell_goal(0, 0))
    assert result.error_code == Navigate.Result.INVALID_GOAL and '(0, 0)' in result.error_msg
    status, result, _ = client.navigate(section_goal('kitchen', planner='dijkstra'))
    assert result.error_code == Navigate.Result.UNKNOWN_PLANNER
    # A map that shows the corner (0, 39) free: known, free, but no path to it, and no cell
    # around it was ever free (that would be a closed door: DOOR_CLOSED).
    grid = known.occupancy.copy()
    grid[39, 0] = 0
    client.publish_map(grid)
    client.settle(MAP_SETTLE)
    try:
        status, result, _ = client.navigate(cell_goal(0, 39))
        assert status == GoalStatus.STATUS_ABORTED
        assert result.error_code == Navigate.Result.UNREACHABLE
        assert '(0, 39)' in result.error_msg
        assert result.steps == 0
    finally:
        client.publish_map(known.occupancy)
        client.settle(MAP_SETTLE)


def plan_cells(path) -> list:
    return [pose_to_cell(pose, 0.25) for pose in path.poses]


BATHROOM_DOOR = [(6, 12)]               # the bathroom's only doorway, from the bedroom
KITCHEN_BEDROOM_DOOR = [(12, 20), (12, 21)]


def doors_closed(known, *doors):
    """Return the known map with these doorways closed (their cells occupied)."""
    grid = known.occupancy.copy()
    for door in doors:
        for x, y in door:
            assert grid[y, x] == 0
            grid[y, x] = 100
    return grid


def test_a_closed_door_that_is_the_only_way_ends_door_closed_naming_the_rooms(system, client):
    _, known, _ = system
    status, result, _ = client.navigate(section_goal('kitchen'))
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    client.publish_map(doors_closed(known, BATHROOM_DOOR))
    client.settle(MAP_SETTLE)
    try:
        status, result, _ = client.navigate(section_goal('bathroom'))
        assert status == GoalStatus.STATUS_ABORTED
        assert result.error_code == Navigate.Result.DOOR_CLOSED, result.error_msg
        assert result.error_msg == 'the door between the bathroom and the bedroom is closed'
        # It went to look first (the door might have opened out of sight): it stands next
        # to the door, and that door is still shut on its map.
        final = (result.final_cell.x, result.final_cell.y)
        assert result.steps > 0
        assert any(abs(final[0] - x) + abs(final[1] - y) == 1 for x, y in BATHROOM_DOOR), final
    finally:
        client.publish_map(known.occupancy)  # the door opens again
        client.settle(MAP_SETTLE)
    status, result, _ = client.navigate(section_goal('bathroom'))
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg


def test_a_map_that_closes_the_door_on_the_way_makes_the_navigator_go_round(system, client):
    _, known, _ = system
    status, result, _ = client.navigate(cell_goal(17, 12, planner='astar'))  # in the kitchen
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    client.set_parameter('navigator', 'step_delay', 0.1)  # the door is 1 s away, not 0.3 s
    plans_before = len(client.plans)
    try:
        feedback: list = []
        handle = client.send(section_goal('bedroom'), feedback)
        client.wait(lambda: feedback and len(client.plans) > plans_before, 'the first plan')
        first = plan_cells(client.plans[plans_before])
        assert set(first) & set(KITCHEN_BEDROOM_DOOR), first  # straight through that door
        client.publish_map(doors_closed(known, KITCHEN_BEDROOM_DOOR))
        status, result = client.result(handle)
        assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
        # Round through the studio and the balcony, the other way into the bedroom.
        assert result.section_path[-3:] == ['studio', 'balcony', 'bedroom']
        later = [plan_cells(p) for p in client.plans[plans_before + 1:] if p.poses]
        assert later and not set(later[0]) & set(KITCHEN_BEDROOM_DOOR)
    finally:
        client.set_parameter('navigator', 'step_delay', STEP_DELAY)
        client.publish_map(known.occupancy)
        client.settle(MAP_SETTLE)


def object_goal(object_id: int = 0, name: str = '') -> Navigate.Goal:
    return Navigate.Goal(target_type=Navigate.Goal.TARGET_OBJECT, object_id=object_id,
                         target_name=name)


def test_an_object_moved_on_the_way_is_followed_and_one_gone_ends_object_gone(system, client):
    _, known, _ = system
    keys = next(obj for obj in known.objects if obj.name == 'keys')
    book = next(obj for obj in known.objects if obj.name == 'book')
    status, result, _ = client.navigate(cell_goal(17, 12, planner='astar'))  # in the kitchen
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    client.set_parameter('navigator', 'step_delay', 0.1)
    try:
        # The keys are moved (memory saw them elsewhere) while the robot drives to them.
        plans_before = len(client.plans)
        feedback: list = []
        handle = client.send(object_goal(keys.id), feedback)
        client.wait(lambda: feedback and len(client.plans) > plans_before, 'the first plan')
        assert plan_cells(client.plans[plans_before])[-1] == keys.cell
        client.publish_objects({keys.id: (30, 10)})
        status, result = client.result(handle)
        assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
        assert (result.final_cell.x, result.final_cell.y) == (30, 10)
        # The book is gone from its shelf (memory saw the cell without it) on the way there.
        feedback = []
        handle = client.send(object_goal(book.id), feedback)
        client.wait(lambda: len(feedback) >= 2, 'feedback on the way to the book')
        client.publish_objects({keys.id: (30, 10), book.id: 'gone'})
        status, result = client.result(handle)
        assert status == GoalStatus.STATUS_ABORTED
        assert result.error_code == Navigate.Result.OBJECT_GONE, result.error_msg
        assert result.error_msg == 'the book is not where I last saw it, in the studio'
        assert 0 < result.steps
        # Asked for again, by id or by name, it is gone at once.
        for goal in (object_goal(book.id), object_goal(name='book')):
            status, result, _ = client.navigate(goal)
            assert result.error_code == Navigate.Result.OBJECT_GONE, result.error_msg
            assert result.steps == 0
    finally:
        client.set_parameter('navigator', 'step_delay', STEP_DELAY)
        client.publish_objects()
        client.settle(MAP_SETTLE)


def test_cancel_stops_between_moves(client):
    start = client.robot()
    feedback: list = []
    handle = client.send(section_goal('balcony'), feedback)
    client.wait(lambda: len(feedback) >= 3, 'three feedback messages')
    cancel = handle.cancel_goal_async()
    client.wait(cancel.done, 'the cancel response')
    status, result = client.result(handle)
    assert status == GoalStatus.STATUS_CANCELED
    assert not result.success and result.error_code == Navigate.Result.CANCELED
    assert 0 < result.steps < result.path_length
    final = (result.final_cell.x, result.final_cell.y)
    assert final != start
    client.settle(0.3)  # no move after the cancel
    assert client.robot() == final


def test_new_goal_preempts_the_running_one(system, client):
    _, known, _ = system
    first_feedback: list = []
    first = client.send(section_goal('bathroom'), first_feedback)
    client.wait(lambda: len(first_feedback) >= 2, 'feedback of the first goal')
    second_feedback: list = []
    second = client.send(cell_goal(25, 30), second_feedback)
    status, result = client.result(first)
    assert status == GoalStatus.STATUS_ABORTED
    assert result.error_code == Navigate.Result.PREEMPTED and not result.success
    status, result = client.result(second)
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    assert (result.final_cell.x, result.final_cell.y) == (25, 30)
    client.wait(lambda: client.robot() == (25, 30), 'the pose at (25, 30)')


def test_refused_move_marks_the_cell_blocked_and_replans(system, client):
    _, known, _ = system
    status, result, _ = client.navigate(cell_goal(23, 5, planner='astar'))
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    # The map now claims the wall cell (22, 5) between living room and kitchen is free: the
    # plan goes straight through it, the sim refuses, the navigator replans via a door.
    grid = known.occupancy.copy()
    assert grid[5, 22] == 100
    grid[5, 22] = 0
    client.publish_map(grid)
    client.settle(MAP_SETTLE)
    plans_before = len(client.plans)
    try:
        status, result, _ = client.navigate(cell_goal(21, 5, planner='astar'))
        assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
        assert (result.final_cell.x, result.final_cell.y) == (21, 5)
        optimum = int(bfs_distances(known.walkable, (23, 5))[5, 21])
        assert result.steps == optimum > 2
        assert result.path_length == result.steps
        new_plans = [p for p in client.plans[plans_before:] if p.poses]
        assert len(new_plans) >= 2 and len(new_plans[0].poses) == 3  # (23,5) (22,5) (21,5)
    finally:
        client.publish_map(known.occupancy)
        client.settle(MAP_SETTLE)


def test_moves_that_keep_failing_end_blocked(system, client):
    _, known, _ = system
    status, result, _ = client.navigate(cell_goal(23, 8, planner='astar'))
    assert status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    grid = known.occupancy.copy()
    grid[1:13, 22] = 0  # a whole stretch of wall claimed free: every shortcut is refused
    client.publish_map(grid)
    client.settle(MAP_SETTLE)
    try:
        status, result, _ = client.navigate(cell_goal(21, 8, planner='astar'))
        assert status == GoalStatus.STATUS_ABORTED
        assert result.error_code == Navigate.Result.BLOCKED
        assert 'gave up after 3 replans' in result.error_msg and '(21, 8)' in result.error_msg
    finally:
        client.publish_map(known.occupancy)
        client.settle(MAP_SETTLE)


# The namespace of each test's lonely navigator, and its input_wait [s].
LONELY = {'/lonely': 0.5, '/late': 20.0, '/reset': 20.0}


@pytest.fixture(scope='module')
def lonely_navigators():
    """
    Start every lonely navigator of the tests below at once; stop those left at the end.

    Their Python start-ups overlap; each runs in its own namespace, where nothing but its
    test publishes, so one started early has heard nothing when its test begins.
    """
    processes = {namespace: NodeProcess([
        sys.executable, '-m', 'esni_navigator.navigator_node', '--ros-args', '-r',
        f'__ns:={namespace}', '-p', 'move_timeout:=0.5', '-p', f'input_wait:={input_wait}'])
        for namespace, input_wait in LONELY.items()}
    yield processes
    for process in processes.values():
        process.stop()


@contextlib.contextmanager
def lonely_navigator(processes: dict, namespace: str):
    """
    Give a test the second navigator of its namespace (``LONELY``), with its own client.

    Only the test publishes its inputs there, and no sim serves its esni/sim/move. The
    navigator is stopped when the test ends.
    """
    navigator = processes[namespace]
    client = Client(namespace=namespace)
    try:
        assert client.action.wait_for_server(timeout_sec=TIMEOUT), navigator.output()
        yield client
    finally:
        client.close()
        navigator.stop()


def test_no_map_no_sections_and_no_sim(lonely_navigators):
    with lonely_navigator(lonely_navigators, '/lonely') as client:
        status, result, _ = client.navigate(section_goal('kitchen'))
        assert status == GoalStatus.STATUS_ABORTED
        assert result.error_code == Navigate.Result.NO_MAP and '/map' in result.error_msg
        home = load_home('paper', KB)
        client.map_pub.publish(grid_to_occupancy(known_home(home, KB).occupancy, 0.25))
        client.settle(MAP_SETTLE)
        status, result, _ = client.navigate(section_goal('kitchen'))
        assert result.error_code == Navigate.Result.SIM_UNAVAILABLE  # no pose: no sim
        assert 'pose' in result.error_msg
        pose_pub = client.node.create_publisher(PoseStamped, 'esni/pose', LATCHED)
        pose_pub.publish(cell_to_pose((37, 1), 0.25))
        client.settle(MAP_SETTLE)
        # The esni planner needs a section map; astar plans on /map alone (then finds no sim).
        status, result, _ = client.navigate(cell_goal(30, 5))
        assert result.error_code == Navigate.Result.NO_MAP
        assert 'section map' in result.error_msg and 'astar' in result.error_msg
        status, result, _ = client.navigate(cell_goal(30, 5, planner='astar'))
        assert result.error_code == Navigate.Result.SIM_UNAVAILABLE
        assert 'esni/sim/move' in result.error_msg
        assert client.plans and len(client.plans[0].poses) == 7 + 4 + 1  # (37,1) -> (30,5)


def test_a_goal_waits_for_a_section_map_and_a_target_it_has_not_heard_of(lonely_navigators):
    # Memory reaches each node on its own: the commander may send a goal for an object or a
    # section that the navigator's esni/objects or esni/sections does not name yet.
    with lonely_navigator(lonely_navigators, '/late') as client:
        home = load_home('paper', KB)
        known = known_home(home, KB)
        info = map_info(home.shape, home.resolution, home.origin)
        client.map_pub.publish(grid_to_occupancy(known.occupancy, home.resolution, home.origin))
        pose_pub = client.node.create_publisher(PoseStamped, 'esni/pose', LATCHED)
        pose_pub.publish(cell_to_pose((37, 1), home.resolution, home.origin))
        objects_pub = client.node.create_publisher(ObjectArray, 'esni/objects', LATCHED)
        client.settle(MAP_SETTLE)
        banana = next(obj for obj in known.objects if obj.name == 'banana')
        handle = client.send(Navigate.Goal(target_type=Navigate.Goal.TARGET_OBJECT,
                                           object_id=banana.id, planner='astar'), [])
        client.settle(1.0)
        assert not client.plans  # still waiting for the object
        objects_pub.publish(ObjectArray(header=header(), objects=[
            to_object_msg(banana.id, banana.name, banana.cell, banana.movable)]))
        status, result = client.result(handle)
        # It planned to the banana; then no sim answered its first move.
        assert result.error_code == Navigate.Result.SIM_UNAVAILABLE, result.error_msg
        assert any(plan.poses for plan in client.plans)
        plans = len(client.plans)
        handle = client.send(section_goal('kitchen', planner='astar'), [])
        client.settle(1.0)
        assert len(client.plans) == plans  # still waiting for a section map
        sections = labels_to_section_map(known.labels, known.names, info, 'ground_truth')
        sections_pub = client.node.create_publisher(type(sections), 'esni/sections', LATCHED)
        sections_pub.publish(sections)
        graph = graph_to_msg(known.graph, known.names)
        graph_pub = client.node.create_publisher(type(graph), 'esni/section_graph', LATCHED)
        graph_pub.publish(graph)
        status, result = client.result(handle)
        assert result.error_code == Navigate.Result.SIM_UNAVAILABLE, result.error_msg
        assert any(plan.poses for plan in client.plans[plans:])


def test_a_goal_waits_for_the_robot_to_be_on_the_map_after_a_reset(lonely_navigators):
    # Right after a sim reset to another home the pose and the map arrive one after the
    # other: a goal sent meanwhile waits (input_wait) instead of failing on a cell off the map.
    with lonely_navigator(lonely_navigators, '/reset') as client:
        home = load_home('paper', KB)
        client.map_pub.publish(grid_to_occupancy(known_home(home, KB).occupancy, 0.25))
        pose_pub = client.node.create_publisher(PoseStamped, 'esni/pose', LATCHED)
        pose_pub.publish(cell_to_pose((60, 70), 0.25))  # off the 40 x 40 map
        client.settle(MAP_SETTLE)
        handle = client.send(cell_goal(30, 5, planner='astar'), [])
        client.settle(1.0)
        pose_pub.publish(cell_to_pose((37, 1), 0.25))  # the new world's pose arrives
        status, result = client.result(handle)
        # It planned from (37, 1); then no sim answered its first move.
        assert result.error_code == Navigate.Result.SIM_UNAVAILABLE, result.error_msg
        assert 'esni/sim/move' in result.error_msg
        assert any(len(plan.poses) == 7 + 4 + 1 for plan in client.plans)  # from (37, 1)
