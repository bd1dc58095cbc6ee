"""SceneState: the objects' last-seen ages and gone marks, and the doors the events close."""

from builtin_interfaces.msg import Time
from esni_interfaces.msg import ObjectArray, WorldEvent
from esni_ros.conversions import to_cell_msgs, to_object_msg
from esni_ros.topic_snapshot import age_phrase, EVENTS, OBJECTS, SceneState
import pytest


def stamp(seconds: float) -> Time:
    return Time(sec=int(seconds), nanosec=int(round((seconds % 1) * 1e9)))


@pytest.mark.parametrize('seconds, said', [(0.5, 'just now'), (40, '40 s ago'),
                                           (180, '3 min ago'), (7200, '2 h ago')])
def test_age_phrase(seconds, said):
    assert age_phrase(seconds) == said


def test_objects_carry_their_age_and_gone_mark():
    state = SceneState()
    objects = ObjectArray(objects=[
        to_object_msg(1, 'cup', (3, 4), True, last_seen_step=10, last_seen=stamp(100.0)),
        to_object_msg(2, 'book', (5, 4), True, last_seen_step=12, gone=True,
                      last_seen=stamp(150.0)),
        to_object_msg(3, 'bed', (7, 7), False, last_seen=stamp(100.0)),
        to_object_msg(4, 'apple', (8, 2), True)])  # nothing said of when: no note
    objects.header.stamp = stamp(160.0)
    state.ingest(OBJECTS, objects)
    assert state.object_notes() == [('cup', (3, 4), True, '60 s ago'),
                                    ('book', (5, 4), True, 'gone'),
                                    ('bed', (7, 7), False, ''),
                                    ('apple', (8, 2), True, '')]
    assert state.object_notes(now_ns=400 * 10 ** 9)[0][3] == '5 min ago'


def test_events_keep_the_closed_doors():
    state = SceneState()
    closed = WorldEvent(kind=WorldEvent.CLOSED, door='kitchen|hall',
                        door_cells=to_cell_msgs([(4, 5), (4, 6)]))
    other = WorldEvent(kind=WorldEvent.CLOSED, door='bedroom|hall',
                       door_cells=to_cell_msgs([(9, 2)]))
    state.ingest(EVENTS, closed)
    state.ingest(EVENTS, other)
    state.ingest(EVENTS, WorldEvent(kind=WorldEvent.MOVED))  # a move closes nothing
    assert state.closed_doors == {'kitchen|hall': [(4, 5), (4, 6)], 'bedroom|hall': [(9, 2)]}
    state.ingest(EVENTS, WorldEvent(kind=WorldEvent.OPENED, door='kitchen|hall'))
    assert state.closed_doors == {'bedroom|hall': [(9, 2)]}
    assert 'closed doors' in state.describe()


def test_a_true_map_that_shows_a_door_free_opens_it():
    from esni_ros.topic_snapshot import TRUTH_MAP
    from esni_ros.conversions import grid_to_occupancy
    import numpy as np
    state = SceneState()
    state.ingest(EVENTS, WorldEvent(kind=WorldEvent.CLOSED, door='kitchen|hall',
                                    door_cells=to_cell_msgs([(4, 5)])))
    truth = np.zeros((8, 8), dtype=np.int8)
    truth[5, 4] = 100
    state.ingest(TRUTH_MAP, grid_to_occupancy(truth, 0.25))
    assert 'kitchen|hall' in state.closed_doors  # still shut on the truth
    truth[5, 4] = 0  # a reset opened it, with no event
    state.ingest(TRUTH_MAP, grid_to_occupancy(truth, 0.25))
    assert state.closed_doors == {}
