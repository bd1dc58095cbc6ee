"""explorer_node's search goals over real DDS: strategy semantic / rescan with esni/sections."""

import sys

from esni_interfaces.action import Explore
from esni_interfaces.msg import ObjectArray, SectionMap
from esni_interfaces.srv import GetGroundTruth
from esni_ros.qos import LATCHED
from esni_ros.testing import NodeProcess, wait_for
import pytest
import test_explorer_node
from test_explorer_node import call, reset, run_goal


client = test_explorer_node.client  # the client of this module's graph


@pytest.fixture(scope='module')
def graph():
    """sim_node on the flat home and explorer_node, shared by the module's tests."""
    sim = NodeProcess([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args',
                       '-r', '__node:=sim', '-p', 'home:=flat'])
    explorer = NodeProcess([sys.executable, '-m', 'esni_explorer.explorer_node'])
    yield sim, explorer
    for process in (explorer, sim):
        process.stop()


def publish_true_sections(node, spin):
    """Publish the sim's true sections on esni/sections (latched), as segmentation would."""
    truth = call(node, spin, GetGroundTruth, 'esni/sim/ground_truth', GetGroundTruth.Request())
    assert truth.success, truth.message
    publisher = node.create_publisher(SectionMap, 'esni/sections', LATCHED)
    publisher.publish(truth.sections)
    wait_for(lambda: publisher.get_subscription_count() >= 1, 30, spin,
             'the explorer subscribed to esni/sections')
    return truth


def test_a_semantic_goal_finds_the_object_in_its_likely_room(client, graph):
    node, action, spin = client
    explorer = graph[1]
    truth = publish_true_sections(node, spin)
    reset(node, spin)
    handle, response, _ = run_goal(action, spin, Explore.Goal(
        max_steps=3000, strategy='semantic', stop_when_seen=['toothbrush']))
    result = response.result
    assert result.error_code == Explore.Result.NONE, result.error_msg
    assert result.target_seen and not result.complete and result.steps > 0
    objects = []
    node.create_subscription(ObjectArray, 'esni/objects', objects.append, LATCHED)
    wait_for(lambda: objects and any(o.name == 'toothbrush' for o in objects[-1].objects), 30,
             spin, 'a toothbrush in /esni/objects')
    toothbrush = next(o for o in objects[-1].objects if o.name == 'toothbrush')
    assert not toothbrush.gone and toothbrush.last_seen_step > 0
    names = list(truth.sections.names)
    width = truth.sections.info.width
    label = truth.sections.data[toothbrush.cell.y * width + toothbrush.cell.x]
    assert names[label].startswith('bathroom')
    assert 'without sections' not in explorer.output()  # it searched by the section map


def test_a_rescan_goal_finds_it_too(client):
    node, action, spin = client
    reset(node, spin)
    handle, response, _ = run_goal(action, spin, Explore.Goal(
        max_steps=3000, strategy='rescan', stop_when_seen=['toothbrush']))
    assert response.result.target_seen, response.result.error_msg


@pytest.mark.parametrize('strategy', ['semantic', 'rescan'])
def test_a_search_without_names_is_an_invalid_goal(client, strategy):
    node, action, spin = client
    handle, response, _ = run_goal(action, spin, Explore.Goal(max_steps=10, strategy=strategy))
    assert response.result.error_code == Explore.Result.INVALID_GOAL
    assert 'stop_when_seen' in response.result.error_msg
