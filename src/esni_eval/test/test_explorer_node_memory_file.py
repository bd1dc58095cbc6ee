"""
explorer_node's ``memory_file`` over real DDS: a killed explorer comes back with its map.

Without the file a restarted explorer knows only what the sim's latched history still holds
(its last 100 observations). Here the robot paces between two cells for longer than that
before the kill, so only the file can give the whole map back, and a sim reset in between
(a new world) must not. And the file and that history together miss nothing: more than 100
moves between two timed saves (a fast exploration) leave no hole in the map.
"""

import sys

from esni_core.grid import direction_between
from esni_explorer.exploration import explore
from esni_explorer.strategies import make_strategy
from esni_interfaces.action import Explore
from esni_interfaces.msg import ObjectArray
from esni_interfaces.srv import Move, Reset
from esni_ros.actions import ActionClient
from esni_ros.conversions import from_cell_msg, occupancy_to_grid
from esni_ros.qos import LATCHED
from esni_ros.testing import call_service, ClientNode, NodeProcess, wait_for
from esni_sim.world import World
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest

HISTORY = 100  # the sim's latched observations (esni_ros.qos.OBSERVATIONS depth)
VIEW = 7 * 7  # most cells one view can show: within the sim's sensing radius of 3 cells


class Client(ClientNode):
    """This test's node: Explore goals, Move and Reset calls, the latest /map and objects."""

    def __init__(self):
        super().__init__('memory_file_client')
        self.explore = ActionClient(self.node, Explore, 'esni/explore')
        self.move = self.node.create_client(Move, 'esni/sim/move')
        self.reset = self.node.create_client(Reset, 'esni/sim/reset')
        self.maps: list[OccupancyGrid] = []
        self.objects: list[ObjectArray] = []
        self._subscriptions = []

    def call(self, client, request, timeout: float = 30.0):
        wait_for(client.service_is_ready, timeout, self.spin, client.srv_name)
        return call_service(client, request, timeout, self.spin)

    def run_goal(self, goal: Explore.Goal, timeout: float = 120.0):
        wait_for(self.explore.server_is_ready, 60.0, self.spin, 'the Explore server')
        sent = self.explore.send_goal_async(goal)
        wait_for(sent.done, 30.0, self.spin, 'the goal response')
        result = sent.result().get_result_async()
        wait_for(result.done, timeout, self.spin, 'the goal result')
        return result.result()

    def follow_map(self) -> None:
        """Subscribe /map and /esni/objects afresh: a new explorer's latched ones arrive."""
        for subscription in self._subscriptions:
            self.node.destroy_subscription(subscription)
        self.maps, self.objects = [], []
        self._subscriptions = [
            self.node.create_subscription(OccupancyGrid, 'map', self.maps.append, LATCHED),
            self.node.create_subscription(ObjectArray, 'esni/objects', self.objects.append,
                                          LATCHED)]

    def known_cells(self) -> int:
        return int((self.grid() != -1).sum())

    def grid(self) -> np.ndarray:
        """Return the occupancy ``[y, x]`` of the latest /map (waiting for one)."""
        wait_for(lambda: self.maps and self.objects, 60.0, self.spin, 'a latched /map')
        return occupancy_to_grid(self.maps[-1])


def start_explorer(memory_file, save_period: float = 0.2) -> NodeProcess:
    return NodeProcess([sys.executable, '-m', 'esni_explorer.explorer_node', '--ros-args',
                        '-p', f'memory_file:={memory_file}',
                        '-p', f'memory_save_period:={save_period}'])


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    memory_file = tmp_path_factory.mktemp('explorer') / 'memory.npz'
    sim = NodeProcess([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args',
                       '-r', '__node:=sim', '-p', 'home:=flat'])
    explorers = [start_explorer(memory_file)]
    client = Client()
    try:
        yield client, sim, explorers, memory_file
    finally:
        client.close()
        for process in explorers + [sim]:
            process.stop()


def pace(client: Client, moves: int) -> None:
    """Step back and forth between two cells: the latched history then holds only their views."""
    request = Move.Request
    for there, back in ((request.LEFT, request.RIGHT), (request.RIGHT, request.LEFT),
                        (request.UP, request.DOWN), (request.DOWN, request.UP)):
        if client.call(client.move, request(direction=there)).success:
            break
    for index in range(moves):
        answer = client.call(client.move, request(direction=(back, there)[index % 2]))
        assert answer.success, answer.message


def restart_explorer(client: Client, explorers: list, memory_file,
                     save_period: float = 0.2) -> NodeProcess:
    explorers[-1].kill()
    explorers.append(start_explorer(memory_file, save_period))
    client.follow_map()
    return explorers[-1]


def test_a_killed_explorer_comes_back_with_the_whole_map(graph):
    client, sim, explorers, memory_file = graph
    response = client.run_goal(Explore.Goal(max_steps=5000))
    assert response.result.complete, response.result
    client.follow_map()
    explored = client.known_cells()
    found = len(client.objects[-1].objects)
    geometry = client.maps[-1].info
    pace(client, HISTORY + 20)
    wait_for(lambda: memory_file.exists(), 10.0, client.spin, 'the memory file')

    explorer = restart_explorer(client, explorers, memory_file)
    wait_for(lambda: 'restored the memory of this world' in explorer.output(), 60.0,
             client.spin, 'the restored memory')
    # The restored memory is not undone by the sim's latched history, which is older.
    wait_for(lambda: client.known_cells() == explored, 30.0, client.spin,
             f'a map of {explored} known cells')
    assert len(client.objects[-1].objects) == found
    info = client.maps[-1].info
    assert (info.resolution, info.origin.position.x, info.origin.position.y) == \
        (geometry.resolution, geometry.origin.position.x, geometry.origin.position.y)
    assert 'memory cleared' not in explorer.output(), explorer.output()

    # And it explores on from there: the home is already complete.
    response = client.run_goal(Explore.Goal(max_steps=5000))
    assert response.result.complete and response.result.steps == 0, response.result


def test_the_memory_of_another_world_is_not_taken_back(graph):
    client, sim, explorers, memory_file = graph
    assert memory_file.exists()
    explorers[-1].kill()
    answer = client.call(client.reset, Reset.Request(home='', seed=-1))
    assert answer.success, answer.message
    explorers.append(start_explorer(memory_file))
    client.follow_map()
    explorer = explorers[-1]
    # The sim's latched history may still start in the old world: then the old memory comes
    # back first and the new world's first observation clears it.
    wait_for(lambda: 'is of another world' in explorer.output() or
             'the sim was reset: memory cleared' in explorer.output(), 60.0, client.spin,
             'the old memory refused or cleared')
    wait_for(lambda: client.known_cells() <= VIEW, 30.0, client.spin,
             f'a map of at most the {VIEW} cells around the spawn cell')
    response = client.run_goal(Explore.Goal(max_steps=5000))
    assert response.result.complete and response.result.steps > 0, response.result


def test_a_history_that_begins_in_an_older_world_still_gives_this_worlds_memory_back(graph):
    client, sim, explorers, memory_file = graph
    answer = client.call(client.reset, Reset.Request(home='', seed=-1))
    assert answer.success, answer.message
    saved = memory_file.stat().st_mtime_ns
    pace(client, 6)  # a few steps in the new world: the latched history is mostly the old one
    wait_for(lambda: memory_file.stat().st_mtime_ns > saved, 10.0, client.spin,
             "the new world's memory saved")
    client.follow_map()
    known = client.known_cells()
    explorer = restart_explorer(client, explorers, memory_file)
    wait_for(lambda: 'restored the memory of this world' in explorer.output(), 60.0,
             client.spin, 'the memory of the new world')
    wait_for(lambda: client.known_cells() == known, 30.0, client.spin,
             f'a map of {known} known cells')


def test_the_latched_history_holds_every_view_the_file_has_not(graph):
    client, sim, explorers, memory_file = graph
    hour = 3600.0  # no timed save within this test: only the count of observations saves
    explorers[-1].kill()
    answer = client.call(client.reset, Reset.Request(home='', seed=-1))
    assert answer.success, answer.message
    explorers.append(start_explorer(memory_file, hour))
    client.follow_map()
    # The same world without ROS gives the moves of an exploration and the map they make.
    start = explore(World.load('flat'), make_strategy('nearest_unvisited', 0), 0)
    wait_for(lambda: np.array_equal(client.grid(), start.memory.occupancy), 60.0, client.spin,
             "the new world's first view on /map (the history replayed)")
    offline = explore(World.load('flat'), make_strategy('nearest_unvisited', 0), 2 * HISTORY)
    path = offline.trajectory
    assert len(path) - 1 == 2 * HISTORY, 'the moves outnumber what the latched history holds'
    for here, there in zip(path, path[1:]):
        request = Move.Request(direction=int(direction_between(here, there)))
        answer = client.call(client.move, request)
        assert answer.success and from_cell_msg(answer.cell) == there, answer.message
    expected = offline.memory.occupancy
    wait_for(lambda: np.array_equal(client.grid(), expected), 30.0, client.spin,
             'the map of the whole path')

    explorer = restart_explorer(client, explorers, memory_file, hour)
    try:
        wait_for(lambda: np.array_equal(client.grid(), expected), 60.0, client.spin,
                 'the map of the whole path')
    except TimeoutError:
        missing = int(((expected != -1) & (client.grid() == -1)).sum())
        raise AssertionError(f'{missing} cells seen on the path are unknown after the '
                             f'restart; the explorer said:\n{explorer.output()}') from None
    assert 'restored the memory of this world' in explorer.output(), explorer.output()
