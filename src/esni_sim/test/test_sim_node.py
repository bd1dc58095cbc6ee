"""The sim node's topics and services, exercised from a second process, as a user would."""

import pathlib
import sys
import tempfile

from esni_core.home_io import save_home
from esni_interfaces.msg import Cell, Object as ObjectMsg, Observation
from esni_interfaces.srv import Drop, GetGroundTruth, Move, Pickup, Reset
from esni_ros.conversions import occupancy_to_grid, section_map_to_labels
from esni_ros.qos import EVENTS, LATCHED
from esni_ros.testing import (assert_start_refused, call_service, ClientNode, NodeProcess,
                              wait_for)
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
from sim_test_homes import rooms_home

TIMEOUT = 20.0


class Client(ClientNode):
    """A client node in the test process, with helpers to call and to wait."""

    def __init__(self):
        super().__init__('sim_test_client')
        self.clients = {name: self.node.create_client(kind, f'esni/sim/{name}')
                        for name, kind in (('move', Move), ('pickup', Pickup), ('drop', Drop),
                                           ('reset', Reset), ('ground_truth', GetGroundTruth))}

    def wait(self, predicate, what: str) -> None:
        wait_for(predicate, TIMEOUT, self.spin, what)

    def call(self, name: str, request):
        return call_service(self.clients[name], request, TIMEOUT, self.spin)

    def subscribe(self, kind, topic: str, qos) -> list:
        received = []
        self.node.create_subscription(kind, topic, received.append, qos)
        return received


@pytest.fixture(scope='module')
def home_file():
    with tempfile.TemporaryDirectory() as directory:
        path = pathlib.Path(directory) / 'rooms.yaml'
        save_home(rooms_home(), path)
        yield path


def serve(command: list[str], make_client=None):
    """Start the sim node, wait for its services; yield ``(client, process)``."""
    with NodeProcess(command) as process:
        client = (make_client or Client)()
        try:
            for name, service in client.clients.items():
                if not service.wait_for_service(timeout_sec=TIMEOUT):
                    raise AssertionError(f'esni/sim/{name} never appeared:\n{process.output()}')
            yield client, process
        finally:
            client.close()


@pytest.fixture(scope='module')
def sim(home_file):
    yield from serve([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p',
                      f'home:={home_file}', '-p', 'sensor_radius:=3.0'])


def fresh(sim, home_file):
    """Reset the sim to ``home_file``; yield its client; then check the node still runs."""
    client, process = sim
    reply = client.call('reset', Reset.Request(home=str(home_file), seed=-1))
    assert reply.success, reply.message
    yield client
    assert process.alive(), process.output()


@pytest.fixture
def client(sim, home_file):
    yield from fresh(sim, home_file)


def move(client: Client, direction: int) -> Move.Response:
    return client.call('move', Move.Request(direction=direction))


def test_move_returns_the_observation_and_publishes_it(client):
    observations = client.subscribe(Observation, 'esni/observation', EVENTS)
    poses = client.subscribe(PoseStamped, 'esni/pose', LATCHED)
    client.wait(lambda: poses, 'the latched pose')
    assert poses[-1].pose.position.x == pytest.approx(8.5 * 0.25)
    reply = move(client, Move.Request.LEFT)
    assert reply.success and reply.message == '' and reply.error_code == Move.Response.NONE
    assert (reply.cell.x, reply.cell.y) == (7, 1)
    seen = {(c.x, c.y) for c in reply.observation.free_cells}
    assert (7, 2) in seen and reply.observation.step == 1
    assert reply.observation.sensor_radius == pytest.approx(3.0)
    assert (reply.observation.info.width, reply.observation.info.height) == (10, 9)
    assert 'banana' in [o.name for o in reply.observation.objects]
    client.wait(lambda: any(o.step == 1 for o in observations), 'the observation of step 1')
    step1 = next(o for o in observations if o.step == 1)
    assert (step1.robot.x, step1.robot.y) == (7, 1)
    client.wait(lambda: poses[-1].pose.position.x == pytest.approx(7.5 * 0.25),
                'the pose after the move')
    assert poses[-1].header.frame_id == 'map'


def test_refused_moves(client):
    reply = move(client, Move.Request.RIGHT)
    assert not reply.success and reply.error_code == Move.Response.WALL
    assert reply.message == 'cannot move RIGHT from (8, 1): (9, 1) is a wall'
    assert (reply.cell.x, reply.cell.y) == (8, 1) and reply.observation.step == 0
    reply = move(client, 7)
    assert not reply.success and reply.error_code == Move.Response.INVALID_DIRECTION
    assert reply.message == 'unknown direction 7: use UP=0, DOWN=1, LEFT=2, RIGHT=3 or STAY=4'


def test_a_move_into_furniture_says_so(client):
    up, left, right = Move.Request.UP, Move.Request.LEFT, Move.Request.RIGHT
    for direction in (left, up, up, up, up, up, right):  # (8, 1) to (8, 6)
        assert move(client, direction).success
    reply = move(client, up)  # the sofa (id 2) at (8, 7)
    assert not reply.success and reply.error_code == Move.Response.FURNITURE
    assert reply.message == 'cannot move UP from (8, 6): (8, 7) is occupied by the sofa (id 2)'


def test_stay_answers_with_the_current_view_and_takes_no_step(client):
    observations = client.subscribe(Observation, 'esni/observation', EVENTS)
    assert move(client, Move.Request.LEFT).success
    client.wait(lambda: any(o.step == 1 for o in observations), 'the observation of step 1')
    reply = move(client, Move.Request.STAY)
    assert reply.success and reply.message == '' and reply.error_code == Move.Response.NONE
    assert (reply.cell.x, reply.cell.y) == (7, 1) and reply.observation.step == 1
    assert 'banana' in [o.name for o in reply.observation.objects]
    assert client.call('ground_truth', GetGroundTruth.Request()).step == 1
    reply = move(client, Move.Request.DOWN)  # (7, 0) is a wall: a refusal, still step 1
    assert not reply.success and reply.observation.step == 1
    # A STAY is no step: nothing new is published for it.
    for _ in range(10):
        client.spin()
    assert [o.step for o in observations] == [1]


def test_pickup_and_drop(client):
    held = client.subscribe(ObjectMsg, 'esni/held', LATCHED)
    client.wait(lambda: held, 'the latched gripper report')
    assert held[-1].id == 0
    reply = client.call('drop', Drop.Request())
    assert reply.message == 'cannot drop: not holding anything'
    assert not reply.success and reply.error_code == Drop.Response.EMPTY_HANDS
    assert move(client, Move.Request.LEFT).success  # (7, 1), the banana (id 6) at (7, 2)
    reply = client.call('pickup', Pickup.Request(id=3))
    assert not reply.success and reply.message == 'the bed (id 3) cannot be moved'
    assert reply.error_code == Pickup.Response.IMMOVABLE
    reply = client.call('pickup', Pickup.Request(id=42))
    assert not reply.success and reply.message == 'no object with id 42: ids are 1..8'
    assert reply.error_code == Pickup.Response.NOT_FOUND
    reply = client.call('pickup', Pickup.Request())
    assert not reply.success and 'give an object id or name' in reply.message
    assert reply.error_code == Pickup.Response.INVALID_REQUEST
    reply = client.call('pickup', Pickup.Request(id=7))  # the book at (6, 6)
    assert not reply.success and reply.error_code == Pickup.Response.NOT_ADJACENT
    reply = client.call('pickup', Pickup.Request(name='banana'))
    assert reply.success and reply.error_code == Pickup.Response.NONE, reply.message
    assert reply.object.id == 6 and (reply.object.cell.x, reply.object.cell.y) == (7, 1)
    assert reply.object.movable and reply.object.category == 'fruit'
    client.wait(lambda: held[-1].id == 6, 'the gripper report of the banana')
    assert held[-1].name == 'banana'
    reply = client.call('pickup', Pickup.Request(name='cup'))
    assert not reply.success and 'already holding the banana (id 6)' in reply.message
    assert reply.error_code == Pickup.Response.HANDS_FULL
    reply = client.call('pickup', Pickup.Request(id=6))
    assert not reply.success and reply.error_code == Pickup.Response.ALREADY_HELD
    assert reply.object.id == 6
    truth = client.call('ground_truth', GetGroundTruth.Request())
    assert truth.success and truth.held_id == 6
    reply = client.call('drop', Drop.Request(use_cell=True, cell=Cell(x=7, y=0)))
    assert not reply.success and reply.message == \
        'cannot drop the banana (id 6) on (7, 0): it is a wall'
    assert reply.error_code == Drop.Response.WALL
    reply = client.call('drop', Drop.Request(use_cell=True, cell=Cell(x=5, y=1)))
    assert not reply.success and reply.error_code == Drop.Response.NOT_ADJACENT
    reply = client.call('drop', Drop.Request(use_cell=True, cell=Cell(x=6, y=1)))
    assert reply.success and (reply.object.cell.x, reply.object.cell.y) == (6, 1)
    assert reply.error_code == Drop.Response.NONE
    truth = client.call('ground_truth', GetGroundTruth.Request())
    assert truth.held_id == 0
    banana = next(o for o in truth.objects.objects if o.id == 6)
    assert (banana.cell.x, banana.cell.y) == (6, 1)
    client.wait(lambda: held[-1].id == 0, 'the gripper report of empty hands')


def test_a_reset_empties_the_hands_and_says_so(client, home_file):
    held = client.subscribe(ObjectMsg, 'esni/held', LATCHED)
    assert move(client, Move.Request.LEFT).success
    assert client.call('pickup', Pickup.Request(name='banana')).success
    client.wait(lambda: held and held[-1].id == 6, 'the gripper report of the banana')
    assert client.call('reset', Reset.Request(home=str(home_file), seed=-1)).success
    client.wait(lambda: held[-1].id == 0, 'the gripper report after the reset')
    assert client.call('ground_truth', GetGroundTruth.Request()).held_id == 0


def test_ground_truth(client):
    assert move(client, Move.Request.LEFT).success
    truth = client.call('ground_truth', GetGroundTruth.Request())
    assert truth.success and truth.message == ''
    grid = occupancy_to_grid(truth.map)
    expected = np.where(rooms_home().walls, 100, 0)
    for obj in rooms_home().objects[:3]:  # the furniture
        expected[obj.cell[1], obj.cell[0]] = 100
    assert (grid == expected).all()
    assert truth.sections.method == 'ground_truth'
    labels = section_map_to_labels(truth.sections)
    home = rooms_home()
    for y, x in np.ndindex(labels.shape):
        name = truth.sections.names[labels[y, x]] if labels[y, x] >= 0 else ''
        assert name == home.section_at((x, y)), (x, y)
    assert [o.id for o in truth.objects.objects] == list(range(1, 9))
    assert (truth.robot.x, truth.robot.y) == (7, 1) and truth.step == 1


def test_a_failing_ground_truth_answers_success_false_with_the_reason(home_file):
    import rclpy
    from esni_sim.sim_node import SimNode
    from rclpy.parameter import Parameter
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = SimNode(context=context,
                       parameter_overrides=[Parameter('home', value=str(home_file))])

        def broken():
            raise RuntimeError('the truth is out there')

        node._world.ground_truth = broken
        reply = node._on_ground_truth(GetGroundTruth.Request(), GetGroundTruth.Response())
        assert not reply.success
        assert reply.message == 'internal error in ground_truth: RuntimeError: the truth is ' \
            'out there'
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


def test_latched_map_reaches_a_late_subscriber(client):
    maps = client.subscribe(OccupancyGrid, 'esni/sim/map', LATCHED)
    client.wait(lambda: maps, 'the latched map')
    assert (maps[-1].info.width, maps[-1].info.height) == (10, 9)
    assert set(np.unique(occupancy_to_grid(maps[-1]))) == {0, 100}


def test_reset_to_another_home(client):
    maps = client.subscribe(OccupancyGrid, 'esni/sim/map', LATCHED)
    observations = client.subscribe(Observation, 'esni/observation', EVENTS)
    reply = client.call('reset', Reset.Request(home='paper', seed=5))
    assert reply.success and 'paper' in reply.message and 'seed 5' in reply.message
    client.wait(lambda: maps and maps[-1].info.width == 40, 'the new map')
    client.wait(lambda: any(o.info.width == 40 and o.step == 0 for o in observations),
                'the observation after the reset')
    reply = client.call('reset', Reset.Request(home='no_such_home', seed=-1))
    assert not reply.success and 'no_such_home' in reply.message
    truth = client.call('ground_truth', GetGroundTruth.Request())
    assert truth.map.info.width == 40  # a failed reset keeps the world
    reply = client.call('reset', Reset.Request(home='', seed=-2))
    assert not reply.success and 'seed -2' in reply.message


@pytest.mark.parametrize('override, words', [
    ('sensor_radius:=-1', ['sensor_radius', '-1']),
    ('sensor_radius:=-2.5', ['sensor_radius', '-2.5']),
    ('home:=no_such_home', ['home', 'no_such_home']),
    ('objects:=scattered', ['objects', 'scattered']),
    ('spawn:=[0, 0]', ['spawn (0, 0) is a wall']),
    ('MALFORMED', ['broken.yaml']),
])
def test_bad_parameters_stop_the_node_with_a_fatal_line(override, words, tmp_path):
    if override == 'MALFORMED':
        broken = tmp_path / 'broken.yaml'
        broken.write_text('name: broken\nlayout: [unclosed\n')
        override = f'home:={broken}'
    command = [sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p', override]
    assert_start_refused(command, words, TIMEOUT)
