"""explorer_node over real DDS: sim_node and explorer_node as processes, this test the client."""

import sys
import time

from action_msgs.msg import GoalStatus
from esni_interfaces.action import Explore
from esni_interfaces.msg import ObjectArray
from esni_interfaces.srv import GetGroundTruth, Reset
from esni_ros.actions import ActionClient
from esni_ros.conversions import occupancy_to_grid
from esni_ros.qos import LATCHED
from esni_ros.testing import ClientNode, NodeProcess, wait_for
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest

FREE, OCCUPIED, UNKNOWN = 0, 100, -1


@pytest.fixture(scope='module')
def graph():
    """sim_node on the flat home and explorer_node, shared by the module's tests."""
    sim = NodeProcess([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args',
                       '-r', '__node:=sim', '-p', 'home:=flat'])
    explorer = NodeProcess([sys.executable, '-m', 'esni_explorer.explorer_node', '--ros-args',
                            '-p', 'feedback_rate:=50.0'])
    yield sim, explorer
    for process in (explorer, sim):
        process.stop()


@pytest.fixture
def client(graph):
    with ClientNode('explore_client') as client:
        action = ActionClient(client.node, Explore, 'esni/explore')

        def spin():
            client.spin()
            for process in graph:
                assert process.alive(), process.output()

        wait_for(lambda: action.server_is_ready(), 60, spin, 'the Explore action server')
        yield client.node, action, spin


def call(node, spin, srv_type, name, request, timeout=30.0):
    client = node.create_client(srv_type, name)
    wait_for(client.service_is_ready, timeout, spin, name)
    future = client.call_async(request)
    wait_for(future.done, timeout, spin, f'{name} answer')
    return future.result()


def run_goal(action, spin, goal, cancel_after=None, timeout=120.0):
    feedback = []
    sent = action.send_goal_async(goal, feedback_callback=lambda m: feedback.append(m.feedback))
    wait_for(sent.done, 30, spin, 'goal response')
    handle = sent.result()
    if not handle.accepted:
        return handle, None, feedback
    if cancel_after is not None:
        wait_for(lambda: len(feedback) >= cancel_after, timeout, spin, 'feedback')
        canceled = handle.cancel_goal_async()
        wait_for(canceled.done, 30, spin, 'cancel response')
    result = handle.get_result_async()
    wait_for(result.done, timeout, spin, 'result')
    return handle, result.result(), feedback


def reset(node, spin):
    response = call(node, spin, Reset, 'esni/sim/reset', Reset.Request(home='', seed=-1))
    assert response.success, response.message
    time.sleep(0.5)  # the step-0 observation reaches the explorer, which clears its memory


def test_exploration_to_the_end_with_feedback_and_a_true_map(client):
    node, action, spin = client
    reset(node, spin)
    handle, response, feedback = run_goal(action, spin, Explore.Goal(max_steps=5000))
    result = response.result
    assert response.status == GoalStatus.STATUS_SUCCEEDED, result.error_msg
    assert result.error_code == Explore.Result.NONE and result.complete
    assert result.visited_fraction == pytest.approx(1.0)
    assert feedback and all(b.step >= a.step for a, b in zip(feedback, feedback[1:]))
    assert feedback[-1].step <= result.steps
    truth = call(node, spin, GetGroundTruth, 'esni/sim/ground_truth', GetGroundTruth.Request())
    assert truth.success, truth.message
    assert result.objects_found == len(truth.objects.objects)

    maps, objects = [], []  # a late subscriber gets the current map and objects at once
    node.create_subscription(OccupancyGrid, 'map', maps.append, LATCHED)
    node.create_subscription(ObjectArray, 'esni/objects', objects.append, LATCHED)
    wait_for(lambda: maps and objects, 30, spin, 'latched /map and /esni/objects')
    agent = occupancy_to_grid(maps[-1])
    true_map = occupancy_to_grid(truth.map)
    known = agent != UNKNOWN
    assert np.array_equal(agent[known], true_map[known])  # never a cell it could not know
    assert maps[-1].header.frame_id == 'map'
    assert {o.id for o in objects[-1].objects} == {o.id for o in truth.objects.objects}


def test_cancel_stops_early_and_reports_canceled(client):
    node, action, spin = client
    reset(node, spin)
    handle, response, feedback = run_goal(action, spin, Explore.Goal(max_steps=5000),
                                          cancel_after=3)
    assert response.status == GoalStatus.STATUS_CANCELED
    assert response.result.error_code == Explore.Result.CANCELED
    assert 0 < response.result.steps < 150
    assert not response.result.complete


def test_stop_when_seen_ends_once_the_object_is_remembered(client):
    node, action, spin = client
    reset(node, spin)
    handle, response, feedback = run_goal(action, spin, Explore.Goal(
        max_steps=5000, stop_when_seen=['toothbrush']))
    result = response.result
    assert result.target_seen and not result.complete
    objects = []
    node.create_subscription(ObjectArray, 'esni/objects', objects.append, LATCHED)
    wait_for(lambda: objects and any(o.name == 'toothbrush' for o in objects[-1].objects), 30,
             spin, 'a toothbrush in /esni/objects')


@pytest.mark.parametrize('goal, code, words', [
    (Explore.Goal(max_steps=0), Explore.Result.INVALID_GOAL, 'max_steps is 0'),
    (Explore.Goal(max_steps=10, strategy='spiral'), Explore.Result.UNKNOWN_STRATEGY,
     "unknown strategy 'spiral': use one of walking_value"),
])
def test_bad_goals_abort_with_a_reason_and_the_node_keeps_serving(client, goal, code, words):
    node, action, spin = client
    handle, response, feedback = run_goal(action, spin, goal)
    assert response.status == GoalStatus.STATUS_ABORTED
    assert response.result.error_code == code
    assert words in response.result.error_msg
    handle, response, feedback = run_goal(action, spin, Explore.Goal(max_steps=3))
    assert response.status == GoalStatus.STATUS_SUCCEEDED and response.result.steps <= 3


def test_a_second_goal_while_one_runs_is_rejected(client):
    node, action, spin = client
    reset(node, spin)
    first = action.send_goal_async(Explore.Goal(max_steps=5000, strategy='walking_value'))
    wait_for(first.done, 30, spin, 'first goal response')
    assert first.result().accepted
    handle, response, feedback = run_goal(action, spin, Explore.Goal(max_steps=10))
    assert not handle.accepted
    canceled = first.result().cancel_goal_async()
    wait_for(canceled.done, 30, spin, 'cancel response')
    result = first.result().get_result_async()
    wait_for(result.done, 60, spin, 'first result')


def test_moves_made_by_others_and_resets_update_the_map(client):
    from esni_interfaces.srv import Move
    node, action, spin = client
    reset(node, spin)
    maps = []
    node.create_subscription(OccupancyGrid, 'map', maps.append, LATCHED)
    wait_for(lambda: maps, 30, spin, 'latched /map')
    start_known = int((occupancy_to_grid(maps[-1]) != UNKNOWN).sum())
    for _ in range(6):  # another node (the navigator) walks the robot left along the wall
        answer = call(node, spin, Move, 'esni/sim/move', Move.Request(direction=Move.Request.LEFT))
        assert answer.success, answer.message
    wait_for(lambda: int((occupancy_to_grid(maps[-1]) != UNKNOWN).sum()) > start_known, 30, spin,
             'a /map that includes what the robot saw on the way')
    reset(node, spin)
    wait_for(lambda: int((occupancy_to_grid(maps[-1]) != UNKNOWN).sum()) == start_known, 30,
             spin, 'the map cleared by the reset back to the first view')


def test_no_sim_aborts_with_sim_unavailable_naming_the_service(client):
    node, action, spin = client
    lonely = NodeProcess([sys.executable, '-m', 'esni_explorer.explorer_node', '--ros-args',
                          '-r', '__ns:=/alone', '-p', 'sim_wait:=0.5'])
    try:
        other = ActionClient(node, Explore, '/alone/esni/explore')  # no sim in /alone
        wait_for(other.server_is_ready, 60, spin, 'the second Explore server')
        # A goal response sent before the new server has discovered this client is dropped
        # (Fast DDS): send this harmless goal again until one is answered.
        for _ in range(3):
            sent = other.send_goal_async(Explore.Goal(max_steps=10))
            try:
                wait_for(sent.done, 10, spin, 'goal response')
                break
            except TimeoutError:
                continue
        result = sent.result().get_result_async()
        wait_for(result.done, 60, spin, 'result')
        response = result.result()
        assert response.status == GoalStatus.STATUS_ABORTED
        assert response.result.error_code == Explore.Result.SIM_UNAVAILABLE
        assert 'esni/sim/move' in response.result.error_msg, response.result.error_msg
    finally:
        lonely.stop()


def test_published_objects_say_when_they_were_last_seen(client):
    node, action, spin = client
    reset(node, spin)
    handle, response, feedback = run_goal(action, spin, Explore.Goal(max_steps=60))
    assert response.result.steps == 60
    objects = []
    node.create_subscription(ObjectArray, 'esni/objects', objects.append, LATCHED)
    wait_for(lambda: objects and objects[-1].objects, 30, spin, '/esni/objects')
    seen = objects[-1].objects
    assert all(0 <= o.last_seen_step <= 60 and not o.gone for o in seen)
    assert any(o.last_seen_step > 0 for o in seen)
    assert all(o.last_seen.sec > 0 for o in seen)  # the stamp of the observation
    latest = max(seen, key=lambda o: o.last_seen_step)
    earliest = min(seen, key=lambda o: o.last_seen_step)
    assert (latest.last_seen.sec, latest.last_seen.nanosec) >= \
        (earliest.last_seen.sec, earliest.last_seen.nanosec)
