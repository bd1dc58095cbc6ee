"""The segmentation node: in-process with a real context, and from another process over DDS."""

import sys
import time

from esni_core.agent_view import full_view
from esni_core.home_io import load_home
from esni_interfaces.msg import ObjectArray, SectionGraph, SectionMap
from esni_ros.conversions import (from_cell_msg, grid_to_occupancy, header,
                                  section_map_to_labels, to_object_msg)
from esni_ros.qos import LATCHED
from esni_ros.testing import assert_start_refused, ClientNode, NodeProcess, wait_for
from esni_segmentation.graph import section_graph
from esni_segmentation.segmentation import segment
from esni_segmentation.segmentation_node import SegmentationNode
from handmade import KB
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
from rclpy.parameter import Parameter

TIMEOUT = 20.0


@pytest.fixture(scope='module')
def paper():
    home = load_home('paper', KB)
    occupancy, objects = full_view(home, KB)
    return home, occupancy, objects


def map_msg(occupancy, home) -> OccupancyGrid:
    return grid_to_occupancy(occupancy, home.resolution, home.origin)


def objects_msg(objects) -> ObjectArray:
    return ObjectArray(header=header(), objects=[
        to_object_msg(o.id or i + 1, o.name, o.cell, o.movable, o.category)
        for i, o in enumerate(objects)])


class Peer(ClientNode):
    """A test node that publishes the inputs (latched) and records the outputs."""

    def __init__(self):
        super().__init__('segmentation_test_peer')
        self.map_pub = self.node.create_publisher(OccupancyGrid, 'map', LATCHED)
        self.objects_pub = self.node.create_publisher(ObjectArray, 'esni/objects', LATCHED)
        self.sections, self.graphs = [], []
        self.node.create_subscription(SectionMap, 'esni/sections', self.sections.append, LATCHED)
        self.node.create_subscription(SectionGraph, 'esni/section_graph', self.graphs.append,
                                      LATCHED)


def check_outputs(section_msg, graph_msg, expected, method):
    assert section_msg.method == method
    assert list(section_msg.names) == expected.names
    assert list(section_msg.confidence) == pytest.approx(expected.confidence or [])
    assert np.array_equal(section_map_to_labels(section_msg), expected.labels)
    assert list(graph_msg.sections) == expected.names
    graph = section_graph(expected.labels, expected.names)
    edges = {frozenset((e.section_a, e.section_b)): e for e in graph_msg.edges}
    assert set(edges) == {frozenset(edge) for edge in graph.edges}
    for a, b, data in graph.edges(data=True):
        edge = edges[frozenset((a, b))]
        assert [from_cell_msg(c) for c in edge.boundary_a] == data['boundary'][edge.section_a]
        assert [from_cell_msg(c) for c in edge.boundary_b] == data['boundary'][edge.section_b]


def settled(spin_until, node, peer, at_least):
    """Spin until the node published ``at_least`` results and the peer got all of both."""
    spin_until(lambda: node.recomputes >= at_least
               and len(peer.sections) == len(peer.graphs) == node.recomputes,
               f'{at_least} section maps and graphs')


@pytest.fixture
def in_process():
    peers = []

    def make(**overrides):
        peer = Peer()  # the node under test runs in the peer's context, spun with it
        peers.append(peer)
        node = peer.add_node(SegmentationNode(context=peer.context, parameter_overrides=[
            Parameter(name, value=value) for name, value in overrides.items()]))
        return node, peer

    def spin_once(timeout):
        for peer in peers:
            peer.executor.spin_once(timeout_sec=timeout)

    def spin_until(predicate, what):
        wait_for(predicate, TIMEOUT, lambda: spin_once(0.05), what)

    def spin_for(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            spin_once(0.01)

    spin_until.spin_for = spin_for
    try:
        yield make, spin_until
    finally:
        for peer in peers:
            peer.close()


def first_result(in_process, paper, segmentation):
    """Start a node, give it the paper home, check its first result against ``segmentation``."""
    home, occupancy, objects = paper
    make, spin_until = in_process
    node, peer = make(max_rate=20.0)
    peer.objects_pub.publish(objects_msg(objects))
    # the map only once the objects are in: else the first result may be of the bare map
    spin_until(lambda: len(node._objects) == len(objects), 'the objects at the node')
    peer.map_pub.publish(map_msg(occupancy, home))
    settled(spin_until, node, peer, 1)
    check_outputs(peer.sections[-1], peer.graphs[-1],
                  segmentation('joint', occupancy, objects, KB, resolution=home.resolution),
                  'joint')
    return node, peer


def test_node_publishes_sections_and_graph_and_follows_parameters(in_process, paper):
    _, occupancy, objects = paper
    _, spin_until = in_process
    node, peer = first_result(in_process, paper, segment)

    # An unknown method is refused with a reason; the node keeps its method.
    result = node.set_parameters([Parameter('method', value='magic')])[0]
    assert not result.successful and "'magic' is not accepted" in result.reason
    assert 'voting' in result.reason and node.get_parameter('method').value == 'joint'
    result = node.set_parameters([Parameter('rooms.empty_rooms', value='maybe')])[0]
    assert not result.successful and 'vote, none' in result.reason
    result = node.set_parameters([Parameter('max_rate', value=0)])[0]  # an int: as 0.0
    assert not result.successful and 'max_rate out of range' in result.reason
    assert 'value: 0.0' in result.reason and node.get_parameter('max_rate').value == 20.0

    # A live change recomputes with the new method.
    count = len(peer.sections)
    assert node.set_parameters([Parameter('method', value='voting')])[0].successful
    settled(spin_until, node, peer, count + 1)
    check_outputs(peer.sections[-1], peer.graphs[-1],
                  segment('voting', occupancy, objects, KB), 'voting')
    assert node.set_parameters([Parameter('voting.discount', value=3)])[0].successful
    settled(spin_until, node, peer, count + 2)
    check_outputs(peer.sections[-1], peer.graphs[-1],
                  segment('voting', occupancy, objects, KB, discount=3.0), 'voting')


def test_joint_publishes_how_sure_it_is_and_follows_its_parameters(in_process, paper):
    home, occupancy, objects = paper
    _, spin_until = in_process
    node, peer = first_result(in_process, paper, segment)
    confidence = list(peer.sections[-1].confidence)
    assert len(confidence) == len(peer.sections[-1].names) > 1
    assert all(0.5 <= c <= 1.0 for c in confidence)
    count = len(peer.sections)
    assert node.set_parameters([Parameter('joint.split', value=False)])[0].successful
    settled(spin_until, node, peer, count + 1)
    # the node hands its last result to joint, which keeps the rooms' names unless the
    # evidence changes them
    first = segment('joint', occupancy, objects, KB, resolution=home.resolution)
    check_outputs(peer.sections[-1], peer.graphs[-1],
                  segment('joint', occupancy, objects, KB, resolution=home.resolution,
                          split=False, previous=first), 'joint')
    # the voting method does not say: no confidence
    assert node.set_parameters([Parameter('method', value='voting')])[0].successful
    settled(spin_until, node, peer, count + 2)
    assert list(peer.sections[-1].confidence) == []


def test_recomputes_at_most_at_max_rate(in_process, paper):
    home, occupancy, objects = paper
    make, spin_until = in_process
    node, peer = make(max_rate=2.0)
    peer.objects_pub.publish(objects_msg(objects))
    start = time.monotonic()
    deadline = start + 1.2
    while time.monotonic() < deadline:     # 20 map updates a second for 1.2 s
        peer.map_pub.publish(map_msg(occupancy, home))
        spin_until.spin_for(0.05)
    elapsed = time.monotonic() - start
    assert 1 <= node.recomputes <= int(elapsed * 2.0) + 1, (node.recomputes, elapsed)


def test_no_output_before_a_map(in_process):
    make, spin_until = in_process
    node, peer = make(max_rate=50.0)
    peer.objects_pub.publish(ObjectArray())
    spin_until.spin_for(0.5)
    assert node.recomputes == 0 and not peer.sections


def test_node_over_dds_from_another_process(paper):
    home, occupancy, objects = paper
    command = [sys.executable, '-m', 'esni_segmentation.segmentation_node', '--ros-args',
               '-p', 'method:=rooms', '-p', 'max_rate:=10.0']
    with NodeProcess(command) as process:
        peer = Peer()
        try:
            peer.map_pub.publish(map_msg(occupancy, home))
            peer.objects_pub.publish(objects_msg(objects))
            expected = segment('rooms', occupancy, objects, KB)

            def complete():
                return (peer.sections and peer.graphs
                        and list(peer.sections[-1].names) == expected.names
                        and len(peer.graphs[-1].edges) > 0)

            try:
                wait_for(complete, TIMEOUT, peer.spin,
                         'sections and graph from the node process')
            except TimeoutError:
                raise AssertionError(process.output()) from None
            check_outputs(peer.sections[-1], peer.graphs[-1], expected, 'rooms')
            assert peer.sections[-1].info.width == home.width
            assert peer.sections[-1].header.frame_id == 'map'
            # A late subscriber gets the latched results at once.
            late = []
            peer.node.create_subscription(SectionMap, 'esni/sections', late.append, LATCHED)
            wait_for(lambda: late, TIMEOUT, peer.spin, 'the latched section map')
            assert list(late[-1].names) == expected.names
            assert process.alive(), process.output()
        finally:
            peer.close()
        process.stop()
        output = process.output()
    assert 'Traceback' not in output, output
    assert 'rooms: 6 sections' in output, output


@pytest.mark.parametrize('override,words', [
    ('method:=magic', ["'magic' is not accepted", 'voting, rooms']),
    ('max_rate:=0.0', ['max_rate']),
    ('max_rate:=0', ['max_rate', 'out of range']),
])
def test_bad_parameters_stop_the_node_with_a_fatal_line(override, words):
    command = [sys.executable, '-m', 'esni_segmentation.segmentation_node', '--ros-args',
               '-p', override]
    assert_start_refused(command, words, TIMEOUT)
