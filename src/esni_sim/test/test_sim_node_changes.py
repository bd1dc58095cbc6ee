"""The sim node's changing home over DDS: scripted doors, esni/sim/change, esni/sim/events."""

import pathlib
import sys
import tempfile

from esni_core.home_io import save_home
from esni_interfaces.msg import Observation, WorldEvent
from esni_interfaces.srv import Change, Move
from esni_ros.conversions import occupancy_to_grid
from esni_ros.qos import LATCHED, OBSERVATIONS, WORLD_EVENTS
from esni_ros.testing import assert_start_refused
from nav_msgs.msg import OccupancyGrid
import pytest
from sim_test_homes import rooms_home
from test_sim_node import Client, fresh, move, serve, TIMEOUT

SCRIPT = ['at step 2: close door bedroom|kitchen']


class ChangeClient(Client):
    """The sim test client with the change service too."""

    def __init__(self):
        super().__init__()
        self.clients['change'] = self.node.create_client(Change, 'esni/sim/change')


@pytest.fixture(scope='module')
def home_file():
    with tempfile.TemporaryDirectory() as directory:
        path = pathlib.Path(directory) / 'rooms.yaml'
        save_home(rooms_home(), path)
        params = pathlib.Path(directory) / 'sim.yaml'
        lines = ''.join(f"        - '{line}'\n" for line in SCRIPT)
        params.write_text('sim:\n  ros__parameters:\n    changes:\n      script:\n' + lines)
        yield path, params


@pytest.fixture(scope='module')
def sim(home_file):
    path, params = home_file
    yield from serve([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p',
                      f'home:={path}', '--params-file', str(params)], ChangeClient)


@pytest.fixture
def client(sim, home_file):
    yield from fresh(sim, home_file[0])


def test_a_scripted_door_closes_at_its_step_blocks_the_way_and_is_an_event(client):
    events = client.subscribe(WorldEvent, 'esni/sim/events', WORLD_EVENTS)
    maps = client.subscribe(OccupancyGrid, 'esni/sim/map', LATCHED)
    left, up = Move.Request.LEFT, Move.Request.UP
    for _ in range(5):  # (8, 1) to (3, 1); the door closes after step 2
        assert move(client, left).success
    assert move(client, up).success  # (3, 2), below the bedroom|kitchen doorway (3, 3)
    reply = move(client, up)
    assert not reply.success and reply.error_code == Move.Response.WALL
    assert reply.message == 'cannot move UP from (3, 2): (3, 3) is in the door between the ' \
        'bedroom and the kitchen, which is closed'
    assert (3, 3) in {(c.x, c.y) for c in reply.observation.occupied_cells}
    client.wait(lambda: any(e.kind == WorldEvent.CLOSED for e in events), 'the closed event')
    event = next(e for e in events if e.kind == WorldEvent.CLOSED)
    assert (event.step, event.door, event.scripted) == (2, 'bedroom|kitchen', True)
    assert [(c.x, c.y) for c in event.door_cells] == [(3, 3)]
    assert event.text == 'the door between the bedroom and the kitchen closed'
    assert event.header.frame_id == 'map'
    client.wait(lambda: maps and occupancy_to_grid(maps[-1])[3, 3] == 100,
                'the map with the door closed')


def test_the_change_service_moves_an_object_into_view(client):
    events = client.subscribe(WorldEvent, 'esni/sim/events', WORLD_EVENTS)
    observations = client.subscribe(Observation, 'esni/observation', OBSERVATIONS)
    reply = client.call('change', Change.Request(event='move 4 to 7 1'))  # the apple
    assert reply.success, reply.message
    assert reply.message == 'the apple (id 4) was moved from the kitchen to the bedroom'

    def apple_seen() -> bool:
        return any((o.id, o.cell.x, o.cell.y) == (4, 7, 1)
                   for msg in observations for o in msg.objects)

    client.wait(apple_seen, 'an observation with the apple at (7, 1)')

    def moved() -> list:  # the latched events of earlier tests may come too
        return [e for e in events if e.kind == WorldEvent.MOVED and e.to_cell.x == 7]

    client.wait(moved, 'the moved event')
    event = moved()[-1]
    assert (event.object.id, event.object.name) == (4, 'apple')
    assert (event.from_cell.x, event.from_cell.y, event.to_cell.x, event.to_cell.y) == \
        (3, 6, 7, 1)
    assert event.scripted and event.step == 0


def test_a_bad_event_is_refused_with_the_reason_and_the_node_keeps_serving(client):
    reply = client.call('change', Change.Request(event='move piano to kitchen'))
    assert not reply.success
    assert "no movable object 'piano' in this home; give an id or one of apple" in reply.message
    reply = client.call('change', Change.Request(event='close door hall|kitchen'))
    assert not reply.success and 'the doors are bedroom|kitchen' in reply.message
    reply = client.call('change', Change.Request(event='move 4 to 8 1'))  # the robot's cell
    assert not reply.success and "it is the robot's cell" in reply.message
    reply = client.call('change', Change.Request(event='open door bedroom|kitchen'))
    assert reply.success and 'already open' in reply.message
    reply = client.call('change', Change.Request(event='close door kitchen|bedroom'))
    assert reply.success and reply.message.endswith('closed')
    assert move(client, Move.Request.LEFT).success


def test_a_bad_script_line_stops_the_node_naming_it():
    command = [sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p',
               'changes.script:=["at step 3: move piano to kitchen"]']
    assert_start_refused(command, ['changes script line 1', 'piano'], TIMEOUT)


def test_the_household_goes_on_while_the_robot_stands_still(home_file):
    path, _ = home_file
    with_ticks = serve([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p',
                        f'home:={path}', '-p', 'changes.enabled:=true', '-p',
                        'changes.move_rate:=0.0', '-p', 'changes.door_rate:=1.0', '-p',
                        'changes.tick_period:=0.05'], ChangeClient)
    client, process = next(with_ticks)
    try:
        events = client.subscribe(WorldEvent, 'esni/sim/events', WORLD_EVENTS)

        def idle_kinds() -> set:
            # The module's other sim may be heard too: its events are scripted or later.
            return {e.kind for e in events if e.step == 0 and not e.scripted}

        # No move at all: the doors still close and open, a household step per tick.
        client.wait(lambda: idle_kinds() >= {WorldEvent.CLOSED, WorldEvent.OPENED},
                    'doors closing and opening with the robot standing still')
        assert process.alive(), process.output()
    finally:
        with_ticks.close()
