"""What the page draws: cell codes, rooms, and the messages a MapView sends per frame."""

import base64
import dataclasses

from esni_core.render import section_colour
from esni_web.map_view import (cell_codes, CLOSED_DOOR, Frame, FREE, FURNITURE, MapView,
                               MAX_SECTIONS, palette, Room, rooms_of, SECTION_BASE, UNKNOWN,
                               WALL)
from hypothesis import given, settings, strategies as st
from hypothesis.extra import numpy as hnp
from matplotlib import colors
import numpy as np
import pytest

RESOLUTION = 0.05  # [m/cell]
ORIGIN = (-1.5, 2.0)  # [m]


def frame(codes: np.ndarray, **fields) -> Frame:
    """Return a frame of ``codes`` (a copy: the node hands MapView copies too)."""
    codes = np.array(codes, dtype=np.uint8)
    height, width = codes.shape
    return Frame(width=width, height=height, resolution=fields.pop('resolution', RESOLUTION),
                 origin=fields.pop('origin', ORIGIN), codes=codes, **fields)


def decode(text: str, dtype: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(text), dtype=dtype)


class Page:
    """What a page holds after applying the messages, as app.js applies them."""

    def __init__(self):
        self.codes = None
        self.geometry = None
        self.rooms = None
        self.scene = None
        self.trajectory: list = []

    def apply(self, messages: list[dict]) -> None:
        for message in messages:
            kind = message['type']
            if kind == 'grid':
                self.geometry = {k: message[k] for k in ('width', 'height', 'resolution',
                                                         'origin')}
                self.codes = decode(message['codes'], 'u1').copy()
                assert self.codes.size == message['width'] * message['height']
                self.trajectory = []
            elif kind == 'grid_diff':
                indices = decode(message['indices'], '<u4')
                values = decode(message['codes'], 'u1')
                assert len(indices) == len(values) > 0
                self.codes[indices] = values
            elif kind == 'rooms':
                self.rooms = message
            elif kind == 'scene':
                self.scene = message
            elif kind == 'trajectory':
                if message['start'] == 0:
                    self.trajectory = []
                assert message['start'] == len(self.trajectory), 'a gap in the trajectory'
                self.trajectory += [tuple(c) for c in message['cells']]
            else:
                raise AssertionError(f'unknown message {kind}')

    def grid(self) -> np.ndarray:
        return self.codes.reshape(self.geometry['height'], self.geometry['width'])


def types(messages: list[dict]) -> list[str]:
    return [m['type'] for m in messages]


# --- cell_codes ---------------------------------------------------------------------------

def test_cell_codes_of_each_kind_of_cell():
    occupancy = np.array([[-1, 0, 100, 100],
                          [0, 0, 0, 50],
                          [0, 0, 100, -1]], dtype=np.int8)
    labels = np.array([[-1, 0, 0, 1],
                       [0, 0, 1, 1],
                       [2, MAX_SECTIONS, 1, 1]], dtype=np.int16)
    codes = cell_codes(occupancy, labels, furniture=[(3, 0), (0, 1), (9, 9)],
                       closed_doors=[(1, 1), (-1, 0), (4, 2)])
    assert codes.dtype == np.uint8 and codes.shape == occupancy.shape
    assert codes.tolist() == [
        # unknown; section 0 (free); a wall under a section label stays a wall; furniture on
        # an occupied cell
        [UNKNOWN, SECTION_BASE, WALL, FURNITURE],
        # free furniture is no furniture (free, section 0); a closed door wins over its
        # section; section 1; 50 is occupied
        [SECTION_BASE, CLOSED_DOOR, SECTION_BASE + 1, WALL],
        # section 2; an index beyond the codes is plain free; a wall; unknown in section 1
        # is coloured (the robot may stand there, as esni render has it)
        [SECTION_BASE + 2, FREE, WALL, SECTION_BASE + 1]]


def test_cell_codes_without_sections():
    occupancy = np.array([[-1, 0], [100, 0]], dtype=np.int8)
    assert cell_codes(occupancy).tolist() == [[UNKNOWN, FREE], [WALL, FREE]]


def test_cell_codes_refuse_labels_of_another_shape():
    with pytest.raises(ValueError, match=r'labels shape \(2, 3\) differs from the map shape '
                       r'\(3, 2\)'):
        cell_codes(np.zeros((3, 2), dtype=np.int8), np.zeros((2, 3), dtype=np.int16))


# --- rooms_of -----------------------------------------------------------------------------

@pytest.fixture
def labels() -> np.ndarray:
    """Return three rooms: a tall one, a wide one, and an L around the corner."""
    labels = np.full((7, 12), -1, dtype=np.int16)
    labels[0:7, 0:4] = 0      # bedroom: 4 wide, 7 high
    labels[0:3, 5:12] = 1     # bedroom_2: 7 wide, 3 high, touching the kitchen
    labels[3:7, 9:12] = 2     # kitchen: an L with its foot along the top
    labels[5:7, 5:9] = 2
    return labels


SECTIONS = ['bedroom', 'bedroom_2', 'kitchen', 'bathroom']  # no bathroom cell: left out


def test_rooms_of_names_colours_and_anchors(labels):
    rooms = rooms_of(labels, SECTIONS)
    assert [(r.index, r.section) for r in rooms] == [(0, 'bedroom'), (1, 'bedroom_2'),
                                                     (2, 'kitchen')]
    assert [r.name for r in rooms] == ['the largest bedroom', 'the bedroom next to the kitchen',
                                       'the kitchen']
    for room in rooms:
        assert room.colour == colors.to_hex(section_colour(room.section))
        x, y = room.anchor
        assert labels[y, x] == room.index, f'{room.section} anchor {room.anchor} outside'
        # its most interior cell: every neighbour within depth - 1 is the room's too
        assert all(labels[y + dy, x + dx] == room.index for dx in (-1, 0, 1)
                   for dy in (-1, 0, 1)), room
    assert rooms[0].colour != rooms[1].colour  # the second bedroom a shade of the first


def test_rooms_of_an_l_shaped_room_writes_its_name_inside():
    labels = np.full((9, 9), -1, dtype=np.int16)
    labels[0:3, 0:9] = 0
    labels[0:9, 0:3] = 0  # an L: its bounding box's centre (4, 4) is outside it
    [room] = rooms_of(labels, ['hallway'])
    x, y = room.anchor
    assert labels[y, x] == 0
    assert all(labels[y + dy, x + dx] == 0 for dx in (-1, 0, 1) for dy in (-1, 0, 1))
    assert room.name == 'the hallway'


def test_rooms_of_given_names_win(labels):
    rooms = rooms_of(labels, SECTIONS, given_names={'bedroom_2': "Anna's room", 'kitchen': ''})
    assert [r.name for r in rooms] == ['the largest bedroom', "Anna's room", 'the kitchen']


def test_rooms_of_nothing():
    assert rooms_of(None, ['bedroom']) == ()
    assert rooms_of(np.zeros((2, 2), dtype=np.int16), []) == ()


# --- MapView ------------------------------------------------------------------------------

def grid_of(width: int, height: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).choice(
        [UNKNOWN, FREE, WALL, SECTION_BASE], size=(height, width)).astype(np.uint8)


def test_the_first_frame_sends_the_grid_rooms_and_scene():
    codes = grid_of(20, 10, seed=1)
    room = Room(index=0, section='kitchen', name='the kitchen', colour='#f4a259', anchor=(3, 4))
    messages = MapView().updates(frame(
        codes, rooms=(room,), boundary_points=((5, 5),),
        objects=(('cup', (2, 3), True, '40 s ago'), ('table', (4, 4), False, '')),
        robot=(1, 2), plan=((1, 2), (2, 2))))
    assert types(messages) == ['grid', 'rooms', 'scene', 'trajectory']
    grid = messages[0]
    assert (grid['width'], grid['height'], grid['resolution'], grid['origin']) == \
        (20, 10, RESOLUTION, list(ORIGIN))
    # row-major from the bottom row: index = y * width + x
    assert decode(grid['codes'], 'u1').tolist() == codes.ravel().tolist()
    assert decode(grid['codes'], 'u1')[3 * 20 + 7] == codes[3, 7]
    assert messages[1] == {'type': 'rooms', 'rooms': [
        {'index': 0, 'section': 'kitchen', 'name': 'the kitchen', 'colour': '#f4a259',
         'anchor': [3, 4]}], 'boundary_points': [[5, 5]]}
    assert messages[2] == {'type': 'scene', 'objects': [
        {'name': 'cup', 'cell': [2, 3], 'movable': True, 'note': '40 s ago'},
        {'name': 'table', 'cell': [4, 4], 'movable': False, 'note': ''}],
        'robot': [1, 2], 'plan': [[1, 2], [2, 2]]}
    assert messages[3] == {'type': 'trajectory', 'start': 0, 'cells': []}


def test_an_unchanged_frame_sends_nothing():
    view = MapView()
    codes = grid_of(30, 20, seed=2)
    view.updates(frame(codes, robot=(1, 1)))
    assert view.updates(frame(codes, robot=(1, 1))) == []
    assert view.updates(frame(codes, robot=(1, 1))) == []


def test_a_few_changed_cells_send_a_diff_that_rebuilds_the_grid():
    view, page = MapView(), Page()
    before = grid_of(40, 30, seed=3)
    page.apply(view.updates(frame(before)))
    after = before.copy()
    after[0, 0] = WALL if before[0, 0] != WALL else FREE
    after[29, 39] = CLOSED_DOOR
    after[12, 17] = SECTION_BASE + 5
    messages = view.updates(frame(after))
    assert types(messages) == ['grid_diff']
    indices = decode(messages[0]['indices'], '<u4')
    assert indices.tolist() == sorted(np.flatnonzero(after.ravel() != before.ravel()).tolist())
    assert 12 * 40 + 17 in indices.tolist()
    page.apply(messages)
    assert np.array_equal(page.grid(), after)


def test_a_big_change_sends_the_grid_again_and_the_trajectory_with_it():
    view, page = MapView(), Page()
    before = np.zeros((10, 10), dtype=np.uint8)
    path = [(1, 1), (2, 1), (3, 1)]
    page.apply(view.updates(frame(before, trajectory=path, trajectory_length=3)))
    assert page.trajectory == path
    after = before.copy()
    after[:3, :] = FREE  # 30 % of the cells
    messages = view.updates(frame(after, trajectory=path, trajectory_length=3))
    assert types(messages) == ['grid', 'trajectory']
    page.apply(messages)
    assert np.array_equal(page.grid(), after)
    # a page drops its trajectory with a new grid: it gets all of it again
    assert page.trajectory == path
    quarter = after.copy()
    quarter.flat[:25] = WALL  # exactly a quarter: still a diff
    assert types(view.updates(frame(quarter, trajectory=path, trajectory_length=3))) == \
        ['grid_diff']


@pytest.mark.parametrize('change', [{'resolution': 0.1}, {'origin': (0.0, 0.0)}])
def test_a_new_geometry_sends_the_grid(change):
    view = MapView()
    codes = grid_of(10, 10, seed=4)
    view.updates(frame(codes))
    messages = view.updates(frame(codes, **change))
    assert types(messages) == ['grid', 'trajectory']
    assert messages[0]['resolution'] == change.get('resolution', RESOLUTION)
    assert messages[0]['origin'] == list(change.get('origin', ORIGIN))


def test_a_grown_map_sends_the_grid():
    view, page = MapView(), Page()
    codes = grid_of(10, 10, seed=5)
    page.apply(view.updates(frame(codes)))
    grown = np.pad(codes, ((0, 2), (0, 3)))  # same cells where they were, and more
    messages = view.updates(frame(grown))
    assert types(messages)[0] == 'grid'
    page.apply(messages)
    assert np.array_equal(page.grid(), grown)


def test_rooms_and_scene_only_when_they_change():
    view = MapView()
    codes = grid_of(8, 8, seed=6)
    room = Room(index=0, section='kitchen', name='the kitchen', colour='#f4a259', anchor=(3, 4))
    base = {'rooms': (room,), 'robot': (1, 1), 'objects': (('cup', (2, 2), True, ''),)}
    view.updates(frame(codes, **base))
    renamed = dataclasses.replace(room, name="Anna's kitchen")
    messages = view.updates(frame(codes, **{**base, 'rooms': (renamed,)}))
    assert types(messages) == ['rooms']
    assert messages[0]['rooms'][0]['name'] == "Anna's kitchen"
    base['rooms'] = (renamed,)
    messages = view.updates(frame(codes, **{**base, 'boundary_points': ((4, 4),)}))
    assert types(messages) == ['rooms']
    base['boundary_points'] = ((4, 4),)
    messages = view.updates(frame(codes, **{**base, 'robot': (2, 1)}))
    assert types(messages) == ['scene']
    assert messages[0]['robot'] == [2, 1]
    base['robot'] = (2, 1)
    messages = view.updates(frame(codes, **{**base, 'objects': (('cup', (2, 2), True, 'gone'),)}))
    assert types(messages) == ['scene']
    base['objects'] = (('cup', (2, 2), True, 'gone'),)
    messages = view.updates(frame(codes, **{**base, 'plan': ((2, 1), (3, 1))}))
    assert types(messages) == ['scene'] and messages[0]['plan'] == [[2, 1], [3, 1]]
    messages = view.updates(frame(codes, **{**base, 'robot': None}))
    assert messages[0]['robot'] is None


def test_the_trajectory_sends_only_new_cells_and_starts_over_on_a_new_generation():
    view, page = MapView(), Page()
    codes = grid_of(8, 8, seed=7)
    driven = [(0, 0), (1, 0), (2, 0)]  # the node's list: it only grows
    page.apply(view.updates(frame(codes, trajectory=driven, trajectory_length=2)))
    assert page.trajectory == [(0, 0), (1, 0)]  # only as far as the frame says
    messages = view.updates(frame(codes, trajectory=driven, trajectory_length=3))
    assert messages == [{'type': 'trajectory', 'start': 2, 'cells': [[2, 0]]}]
    page.apply(messages)
    assert view.updates(frame(codes, trajectory=driven, trajectory_length=3)) == []
    driven += [(3, 0), (3, 1)]
    messages = view.updates(frame(codes, trajectory=driven, trajectory_length=5))
    assert messages == [{'type': 'trajectory', 'start': 3, 'cells': [[3, 0], [3, 1]]}]
    page.apply(messages)
    assert page.trajectory == driven

    reset = [(5, 5)]  # a reset: a new list and a new generation
    messages = view.updates(frame(codes, trajectory=reset, trajectory_length=1,
                                  trajectory_generation=1))
    assert messages == [{'type': 'trajectory', 'start': 0, 'cells': [[5, 5]]}]
    page.apply(messages)
    messages = view.updates(frame(codes, trajectory=[], trajectory_length=0,
                                  trajectory_generation=2))
    assert messages == [{'type': 'trajectory', 'start': 0, 'cells': []}]
    page.apply(messages)
    assert page.trajectory == []


def test_a_new_view_gets_the_whole_trajectory():
    codes = grid_of(8, 8, seed=8)
    driven = [(0, 0), (1, 0), (1, 1)]
    messages = MapView().updates(frame(codes, trajectory=driven, trajectory_length=3,
                                       trajectory_generation=4))
    assert messages[-1] == {'type': 'trajectory', 'start': 0,
                            'cells': [[0, 0], [1, 0], [1, 1]]}


CODES = st.sampled_from([UNKNOWN, FREE, WALL, FURNITURE, CLOSED_DOOR, SECTION_BASE,
                         SECTION_BASE + 1, 255])


@settings(max_examples=150, deadline=None, derandomize=True)
@given(data=st.data(), shape=st.tuples(st.integers(1, 30), st.integers(1, 30)),
       frames=st.integers(1, 6))
def test_applying_the_messages_reproduces_every_frame(data, shape, frames):
    """Random grids, random changes (none, a few, most): the page ends with each frame."""
    height, width = shape
    view, page = MapView(), Page()
    codes = data.draw(hnp.arrays(np.uint8, shape, elements=CODES))
    driven: list = []
    for _ in range(frames):
        page.apply(view.updates(frame(codes, trajectory=driven,
                                      trajectory_length=len(driven))))
        assert np.array_equal(page.grid(), codes)
        assert page.trajectory == driven
        assert view.updates(frame(codes, trajectory=driven,
                                  trajectory_length=len(driven))) == []
        share = data.draw(st.sampled_from([0.0, 0.02, 0.2, 0.3, 1.0]))
        changed = data.draw(hnp.arrays(np.float64, shape, elements=st.floats(0, 1))) < share
        codes = np.where(changed, data.draw(hnp.arrays(np.uint8, shape, elements=CODES)),
                         codes)
        driven = driven + data.draw(st.lists(st.tuples(st.integers(0, width - 1),
                                                       st.integers(0, height - 1)),
                                             max_size=3))


def test_palette_names_every_colour_the_page_uses():
    colours = palette()
    assert set(colours) == {'unknown', 'free', 'wall', 'furniture', 'closed_door', 'robot',
                            'plan', 'trajectory', 'movable', 'furniture_marker', 'boundary'}
    assert all(colors.is_color_like(value) and value.startswith('#')
               for value in colours.values())
    assert len({colours[k] for k in ('unknown', 'free', 'wall', 'furniture',
                                     'closed_door')}) == 5
