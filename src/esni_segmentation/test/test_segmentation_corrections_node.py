"""The segmentation node's esni/correct_sections: real nodes in one context, over real DDS."""

from esni_core.agent_view import full_view
from esni_core.codes import CorrectAction, CorrectError
from esni_core.home_io import load_home
from esni_interfaces.srv import CorrectSections
from esni_ros.testing import call_service, wait_for
from esni_segmentation.segmentation_node import SegmentationNode
from geometry_msgs.msg import Point
from handmade import KB
import pytest
from rclpy.parameter import Parameter
from test_segmentation_node import map_msg, objects_msg, Peer, TIMEOUT

ANNA = "Anna's room"


@pytest.fixture(scope='module')
def house():
    home = load_home('house', KB)
    occupancy, objects = full_view(home, KB)
    return home, occupancy, objects


class Running:
    """A segmentation node and its peer in one context, and how to talk to the node."""

    def __init__(self, graph: 'Graph', **overrides):
        self.graph = graph
        self.peer = Peer()
        self.node = self.peer.add_node(SegmentationNode(
            context=self.peer.context, parameter_overrides=[
                Parameter(name, value=value) for name, value in overrides.items()]))
        self.client = self.peer.node.create_client(CorrectSections, 'esni/correct_sections')

    def call(self, action, **fields) -> CorrectSections.Response:
        """Call the service; after a change, wait for the section map it publishes."""
        self.graph.until(self.client.service_is_ready, 'the esni/correct_sections service')
        count = len(self.peer.sections)
        response = call_service(self.client, CorrectSections.Request(action=action, **fields),
                                TIMEOUT, self.graph.spin)
        if response.success and action != CorrectAction.LIST:
            self.graph.until(lambda: len(self.peer.sections) > count,
                             'the corrected section map')
        return response


class Graph:
    """The running nodes of a test, spun together (one at a time: a peer hears its own)."""

    def __init__(self):
        self.running: list[Running] = []

    def start(self, house=None, **overrides) -> Running:
        running = Running(self, **overrides)
        self.running.append(running)
        if house is not None:
            home, occupancy, objects = house
            running.peer.objects_pub.publish(objects_msg(objects))
            self.until(lambda: len(running.node._objects) == len(objects),
                       'the objects at the node')
            running.peer.map_pub.publish(map_msg(occupancy, home))
            self.until(lambda: running.node.recomputes >= 1 and running.peer.sections,
                       'a first section map')
        return running

    def stop(self, running: Running) -> None:
        self.running.remove(running)
        running.peer.close()

    def spin(self) -> None:
        for running in self.running:
            running.peer.executor.spin_once(timeout_sec=0.02)

    def until(self, predicate, what: str) -> None:
        wait_for(predicate, TIMEOUT, self.spin, what)

    def close(self) -> None:
        for running in list(self.running):
            self.stop(running)


@pytest.fixture
def graph():
    graph = Graph()
    try:
        yield graph
    finally:
        graph.close()


def given(section_map) -> dict[str, str]:
    return {name: text for name, text in zip(section_map.names, section_map.given_names)
            if text}


def test_a_rename_is_published_at_once_kept_in_the_file_and_back_after_a_restart(
        graph, house, tmp_path):
    path = tmp_path / 'state' / 'section_corrections.yaml'
    first = graph.start(house, corrections_file=str(path))
    node, peer, call = first.node, first.peer, first.call
    assert list(peer.sections[-1].given_names) == []
    response = call(CorrectAction.RENAME, rooms=['bedroom_2'], new_name=ANNA)
    assert response.success and response.error_code == CorrectError.NONE, response.message
    assert response.message.startswith('Done: ') and ANNA in response.message
    assert given(peer.sections[-1]) == {'bedroom_2': ANNA}
    assert dict(zip(response.names, response.given_names))['bedroom_2'] == ANNA
    assert len(response.corrections) == 1 and ANNA in response.corrections[0]
    assert ANNA in path.read_text()
    # a page's click: a point inside the kitchen, in the map frame
    home = house[0]
    kitchen = Point(x=home.origin[0] + 10.5 * home.resolution,
                    y=home.origin[1] + 10.5 * home.resolution)
    assert call(CorrectAction.RENAME, points=[kitchen], new_name='the pantry').success
    assert given(peer.sections[-1]) == {'bedroom_2': ANNA, 'kitchen': 'the pantry'}
    assert node.recomputes == 1  # a correction is published without segmenting again
    graph.stop(first)
    # a new node with the same file: the names are back with its first result
    second = graph.start(house, corrections_file=str(path))
    peer2, call2 = second.peer, second.call
    assert given(peer2.sections[-1]) == {'bedroom_2': ANNA, 'kitchen': 'the pantry'}
    listed = call2(CorrectAction.LIST)
    assert listed.success and len(listed.corrections) == 2
    undone = call2(CorrectAction.UNDO)
    assert undone.success and undone.message.startswith('Undone: ')
    assert given(peer2.sections[-1]) == {'bedroom_2': ANNA}
    assert call2(CorrectAction.CLEAR).success
    assert given(peer2.sections[-1]) == {}
    assert 'corrections: []' in path.read_text()


@pytest.mark.parametrize('fields, code, words', [
    ({'action': CorrectAction.RENAME, 'rooms': ['attic'], 'new_name': 'x'},
     CorrectError.UNKNOWN_ROOM, "no room 'attic' on the map (rooms: kitchen"),
    ({'action': CorrectAction.RENAME, 'points': [Point(x=-5.0, y=1.0)], 'new_name': 'x'},
     CorrectError.OFF_MAP, 'is off the map (x 0 to 20 m, y 0 to 15 m)'),
    # cell (5, 29), in the thick wall between the kitchen and the bedrooms
    ({'action': CorrectAction.RENAME, 'points': [Point(x=1.375, y=7.375)], 'new_name': 'x'},
     CorrectError.NO_ROOM_THERE, 'is in no room'),
    ({'action': CorrectAction.RENAME, 'rooms': ['kitchen'], 'new_name': ' '},
     CorrectError.BAD_NAME, 'the name is empty'),
    ({'action': CorrectAction.RENAME, 'rooms': ['kitchen'], 'new_name': 'n' * 60},
     CorrectError.BAD_NAME, '60 characters long'),
    ({'action': CorrectAction.MERGE, 'rooms': ['kitchen']},
     CorrectError.INVALID_REQUEST, 'a merge takes 2 rooms, got 1'),
    ({'action': CorrectAction.MERGE, 'rooms': ['kitchen', 'balcony']},
     CorrectError.NOT_TOUCHING, 'share no border'),
    ({'action': CorrectAction.SPLIT, 'rooms': ['kitchen'],
      'line_start': Point(x=14.0, y=3.0), 'line_end': Point(x=14.5, y=3.0)},
     CorrectError.BAD_LINE, 'does not cut the room in two'),
    ({'action': CorrectAction.RENAME, 'points': [Point(x=float('nan'), y=1.0)],
      'new_name': 'x'}, CorrectError.OFF_MAP, 'a point must be two finite numbers'),
    ({'action': CorrectAction.SPLIT, 'line_start': Point(x=float('inf'), y=3.0),
      'line_end': Point(x=14.5, y=3.0)}, CorrectError.OFF_MAP, 'two finite numbers'),
    ({'action': CorrectAction.UNDO}, CorrectError.NOTHING_TO_UNDO, 'no correction to undo'),
    ({'action': 42}, CorrectError.INVALID_REQUEST, '42 is not a CorrectAction'),
])
def test_bad_requests_are_refused_with_a_reason_and_the_node_keeps_serving(
        graph, house, fields, code, words):
    running = graph.start(house)
    peer, call = running.peer, running.call
    action = fields.pop('action')
    response = call(action, **fields)
    assert not response.success and response.error_code == code
    assert words in response.message and response.message.startswith('Not done: ')
    assert list(response.names) == list(peer.sections[-1].names)  # the map, unchanged
    assert call(CorrectAction.RENAME, rooms=['bedroom_2'], new_name=ANNA).success
    assert given(peer.sections[-1]) == {'bedroom_2': ANNA}


def test_a_split_and_a_merge_change_the_published_rooms(graph, house):
    running = graph.start(house)
    peer, call = running.peer, running.call
    before = list(peer.sections[-1].names)
    merged = call(CorrectAction.MERGE, rooms=['kitchen', 'living_room'])
    assert merged.success, merged.message
    assert list(peer.sections[-1].names) == [n for n in before if n != 'living_room']
    # the studio spans x 55..78 (13.75 to 19.75 m): a line across it at x = 17 m
    split = call(CorrectAction.SPLIT, rooms=['studio'], line_start=Point(x=17.0, y=8.5),
                 line_end=Point(x=17.0, y=14.0))
    assert split.success, split.message
    assert 'studio_2' in peer.sections[-1].names
    assert 'studio_2' in peer.graphs[-1].sections


def test_a_corrupt_file_is_put_aside_and_the_node_runs_without_corrections(
        graph, house, tmp_path):
    path = tmp_path / 'section_corrections.yaml'
    path.write_text('corrections: [{action: rename, points: [[1, 2]]')
    running = graph.start(house, corrections_file=str(path))
    peer, call = running.peer, running.call
    assert not path.exists() and (tmp_path / 'section_corrections.yaml.bad').exists()
    assert list(peer.sections[-1].given_names) == []
    assert call(CorrectAction.RENAME, rooms=['bedroom_2'], new_name=ANNA).success
    assert ANNA in path.read_text()
    assert 'corrections: [{action' in (tmp_path / 'section_corrections.yaml.bad').read_text()


def test_no_map_yet_is_said(graph):
    response = graph.start().call(CorrectAction.RENAME, rooms=['kitchen'], new_name='x')
    assert not response.success and response.error_code == CorrectError.NO_MAP
    assert 'no room map yet' in response.message
