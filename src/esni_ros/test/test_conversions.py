"""Message conversions keep OccupancyGrid's row-major layout and cell-centre convention."""

from esni_core.agent_view import KnownObject
from esni_interfaces.msg import Object, SectionMap
from esni_ros.conversions import (cell_to_pose, from_cell_msg, graph_from_msg, graph_to_msg,
                                  grid_to_occupancy, labels_to_section_map, map_info,
                                  object_from_msg, object_to_msg, occupancy_to_grid, pose_to_cell,
                                  section_map_to_labels, section_map_to_rooms, to_cell_msg,
                                  to_cell_msgs, to_object_msg)
from nav_msgs.msg import OccupancyGrid
import networkx as nx
import numpy as np
import pytest


def test_grid_round_trip_keeps_row_major_order():
    grid = np.array([[0, 100, -1], [100, 0, 0]], dtype=np.int8)  # row 0 is the bottom
    msg = grid_to_occupancy(grid, resolution=0.5, origin=(1.0, 2.0))
    assert (msg.info.width, msg.info.height) == (3, 2)
    assert msg.header.frame_id == 'map'
    assert list(msg.data) == [0, 100, -1, 100, 0, 0]
    assert msg.data[1 * 3 + 0] == grid[1, 0]  # data[y * width + x]
    assert np.array_equal(occupancy_to_grid(msg), grid)
    assert msg.info.origin.position.x == 1.0 and msg.info.origin.position.y == 2.0


def test_occupancy_with_wrong_size_is_refused_with_both_numbers():
    msg = OccupancyGrid()
    msg.info.width, msg.info.height = 4, 3
    msg.data = [0] * 5
    with pytest.raises(ValueError, match=r'5 values, expected width \* height = 4 \* 3 = 12'):
        occupancy_to_grid(msg)


def test_section_map_round_trip():
    labels = np.array([[-1, 0], [1, 1]], dtype=np.int16)
    msg = labels_to_section_map(labels, ['kitchen', 'studio'], map_info(labels.shape, 0.25),
                                'rooms')
    assert msg.method == 'rooms' and list(msg.names) == ['kitchen', 'studio']
    assert list(msg.data) == [SectionMap.NO_SECTION, 0, 1, 1]
    assert np.array_equal(section_map_to_labels(msg), labels)


def test_section_map_confidence_round_trip_and_rooms():
    labels = np.array([[0, 0, 1], [0, 2, 1]], dtype=np.int16)
    names = ['kitchen', 'studio', 'bedroom']
    msg = labels_to_section_map(labels, names, map_info(labels.shape, 0.25), 'rooms',
                                confidence=[0.9, 0.25, 1.0])
    assert list(msg.confidence) == pytest.approx([0.9, 0.25, 1.0])
    rooms = section_map_to_rooms(msg)
    assert rooms.names == tuple(names)
    assert rooms.sizes == {'kitchen': 3, 'studio': 2, 'bedroom': 1}
    assert rooms.confidence['studio'] == pytest.approx(0.25)
    assert rooms.neighbours['bedroom'] == {'kitchen', 'studio'}
    # A method that does not say sends none; a list that is not parallel is refused.
    unsure = labels_to_section_map(labels, names, map_info(labels.shape, 0.25), 'voting')
    assert list(unsure.confidence) == [] and section_map_to_rooms(unsure).confidence == {}
    with pytest.raises(ValueError, match='2 confidences for 3 section names'):
        labels_to_section_map(labels, names, map_info(labels.shape, 0.25), 'rooms',
                              confidence=[0.5, 0.5])


def test_section_map_given_names_round_trip_and_rooms():
    labels = np.array([[0, 0, 1], [0, 2, 1]], dtype=np.int16)
    names = ['kitchen', 'bedroom', 'bedroom_2']
    msg = labels_to_section_map(labels, names, map_info(labels.shape, 0.25), 'joint',
                                given_names=['', '', "Anna's room"])
    assert list(msg.given_names) == ['', '', "Anna's room"]
    assert section_map_to_rooms(msg).given == {'bedroom_2': "Anna's room"}
    # none given: sent empty, as confidence is
    assert list(labels_to_section_map(labels, names, map_info(labels.shape, 0.25), 'joint',
                                      given_names=['', '', '']).given_names) == []
    with pytest.raises(ValueError, match='2 given names for 3 section names'):
        labels_to_section_map(labels, names, map_info(labels.shape, 0.25), 'joint',
                              given_names=['a', 'b'])


def test_section_map_with_wrong_size_is_refused():
    msg = SectionMap()
    msg.info.width, msg.info.height = 2, 2
    msg.data = [0]
    with pytest.raises(ValueError, match='1 values'):
        section_map_to_labels(msg)


def test_cells_and_objects():
    assert from_cell_msg(to_cell_msg((3, 4))) == (3, 4)
    assert [from_cell_msg(c) for c in to_cell_msgs(np.array([[1, 2], [3, 4]]))] == [(1, 2), (3, 4)]
    obj = to_object_msg(7, 'banana', (2, 5), True, 'fruit')
    assert (obj.id, obj.name, obj.cell.x, obj.cell.y, obj.movable, obj.category) == \
        (7, 'banana', 2, 5, True, 'fruit')


def test_object_round_trip_and_none_is_an_empty_message():
    known = KnownObject('sofa', (4, 1), False, 3, 'furniture')
    msg = object_to_msg(known)
    assert (msg.id, msg.name, msg.cell.x, msg.cell.y, msg.movable, msg.category) == \
        (3, 'sofa', 4, 1, False, 'furniture')
    back = object_from_msg(msg)
    assert back == known and isinstance(back.cell, tuple)
    assert object_to_msg(None) == Object()


def test_section_graph_round_trip_lists_edges_in_section_order():
    graph = nx.Graph()
    graph.add_nodes_from(['kitchen', 'studio', 'bedroom', 'balcony'])
    graph.add_edge('bedroom', 'kitchen', boundary={'kitchen': [(2, 3)], 'bedroom': [(2, 4)]})
    graph.add_edge('studio', 'kitchen',
                   boundary={'kitchen': [(4, 1), (4, 2)], 'studio': [(5, 1), (5, 2)]})
    sections = ['kitchen', 'studio', 'bedroom', 'balcony']
    msg = graph_to_msg(graph, sections)
    assert msg.header.frame_id == 'map' and list(msg.sections) == sections
    pairs = [(e.section_a, e.section_b) for e in msg.edges]
    assert pairs == [('kitchen', 'studio'), ('kitchen', 'bedroom')]
    assert [from_cell_msg(c) for c in msg.edges[0].boundary_b] == [(5, 1), (5, 2)]
    back = graph_from_msg(msg)
    assert list(back.nodes) == sections  # the section without a neighbour is kept
    assert {frozenset(e) for e in back.edges} == {frozenset(e) for e in graph.edges}
    for a, b, data in graph.edges(data=True):
        assert back.edges[a, b]['boundary'] == data['boundary']


@pytest.mark.parametrize('cell', [(0, 0), (3, 7), (39, 0)])
def test_pose_is_the_cell_centre_and_maps_back(cell):
    pose = cell_to_pose(cell, resolution=0.25, origin=(-1.0, 0.5))
    assert pose.pose.position.x == pytest.approx(-1.0 + (cell[0] + 0.5) * 0.25)
    assert pose.pose.position.y == pytest.approx(0.5 + (cell[1] + 0.5) * 0.25)
    assert pose.header.frame_id == 'map'
    assert pose_to_cell(pose, 0.25, (-1.0, 0.5)) == cell
