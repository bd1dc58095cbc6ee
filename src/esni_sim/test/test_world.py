"""Tests of the pure World: perception, refusals, conservation, reset, ground truth."""

import math
import random

from esni_core.grid import Direction, line_of_sight
from esni_core.home import Home, PlacedObject
from esni_core.home_io import load_home
from esni_core.homes import BUILTIN_HOMES
from esni_core.knowledge import load_knowledge_base
from esni_core.placement import sample_objects
from esni_sim.world import World
from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest
from sim_test_homes import random_home, rooms_home

KB = load_knowledge_base()


def _builtin_homes() -> list[str]:
    return list(BUILTIN_HOMES)


def _load_builtin(name: str) -> Home:
    return load_home(name, KB)


def brute_force_visible(walls: np.ndarray, robot, radius: float) -> set:
    """Return every cell within ``radius`` of ``robot`` with a clear line of sight."""
    height, width = walls.shape
    seen = set()
    for y in range(height):
        for x in range(width):
            if (x - robot[0]) ** 2 + (y - robot[1]) ** 2 <= radius * radius \
                    and line_of_sight(walls, robot, (x, y)):
                seen.add((x, y))
    return seen


def check_perception(home: Home, radius: float, cells=None) -> None:
    world = World(home, KB, sensor_radius=radius)
    walkable = world.walkable
    r = int(math.floor(radius))
    candidates = cells or [(int(x), int(y)) for y, x in zip(*np.nonzero(walkable))]
    for robot in candidates:
        seen = {tuple(c) for c in world.visible_cells(robot).tolist()}
        # A window around the robot keeps the brute force cheap; it covers the whole disc.
        x0, y0 = max(robot[0] - r, 0), max(robot[1] - r, 0)
        window = home.walls[y0:robot[1] + r + 1, x0:robot[0] + r + 1]
        expected = {(x + x0, y + y0) for x, y in
                    brute_force_visible(window, (robot[0] - x0, robot[1] - y0), radius)}
        assert seen == expected, f'robot at {robot}, radius {radius}'


@pytest.mark.parametrize('radius', [1.0, 1.5, 2.5, 3.0, 4.0])
@pytest.mark.parametrize('seed', [0, 1, 2])
def test_perception_matches_brute_force_on_random_homes(seed, radius):
    check_perception(random_home(seed), radius)


def test_perception_matches_brute_force_on_rooms():
    check_perception(rooms_home(), 3.0)
    check_perception(rooms_home(), 7.0)


@pytest.mark.parametrize('name', _builtin_homes())
@pytest.mark.parametrize('radius', [3.0])  # the default; other radii on the random homes
def test_perception_matches_brute_force_on_builtin_homes(name, radius):
    check_perception(_load_builtin(name), radius)


def test_observation_splits_cells_and_reports_objects_on_seen_cells():
    home = random_home(3)
    world = World(home, KB, sensor_radius=3.0)
    rng = random.Random(3)
    for _ in range(300):
        world.move(rng.randrange(4))
        obs = world.observe()
        assert obs.robot == world.robot and obs.step == world.step_count
        assert obs.shape == home.walls.shape
        free = {tuple(c) for c in obs.free_cells.tolist()}
        occupied = {tuple(c) for c in obs.occupied_cells.tolist()}
        assert not free & occupied
        assert all(world.walkable[y, x] for x, y in free)
        assert not any(world.walkable[y, x] for x, y in occupied)
        seen = free | occupied
        expected = {o.id for o in world.objects.values() if o.cell in seen}
        assert [o.id for o in obs.objects] == sorted(
            expected, key=lambda i: [o.id for o in obs.objects].index(i))
        assert {o.id for o in obs.objects} == expected
        assert len(obs.objects) == len(expected)


def test_observation_arrays_are_copies():
    world = World(rooms_home(), KB)
    first = world.observe()
    first.free_cells[:] = -7
    first.occupied_cells[:] = -7
    second = world.observe()
    assert (second.free_cells >= 0).all() and (second.occupied_cells >= 0).all()


def test_furniture_blocks_movement_not_sight():
    walls = np.zeros((1, 6), dtype=bool)
    walls[0, 5] = True
    home = Home('corridor', walls, np.zeros((1, 6), dtype=np.int16), ['kitchen'],
                [PlacedObject('sofa', (2, 0)), PlacedObject('cup', (4, 0))], (0, 0))
    world = World(home, KB, sensor_radius=5.0)
    obs = world.observe()
    assert {tuple(c) for c in obs.free_cells.tolist()} == {(0, 0), (1, 0), (3, 0), (4, 0)}
    assert {tuple(c) for c in obs.occupied_cells.tolist()} == {(2, 0), (5, 0)}
    assert [o.name for o in obs.objects] == ['sofa', 'cup']
    world.move('RIGHT')
    assert world.move('RIGHT').message == \
        'cannot move RIGHT from (1, 0): (2, 0) is occupied by the sofa (id 1)'


def test_walls_block_sight():
    walls = np.zeros((1, 6), dtype=bool)
    walls[0, 2] = True
    home = Home('corridor', walls, np.zeros((1, 6), dtype=np.int16), ['kitchen'],
                [PlacedObject('cup', (4, 0))], (0, 0))
    obs = World(home, KB, sensor_radius=5.0).observe()
    assert {tuple(c) for c in obs.free_cells.tolist()} == {(0, 0), (1, 0)}
    assert {tuple(c) for c in obs.occupied_cells.tolist()} == {(2, 0)}
    assert obs.objects == []


# --- refusals ------------------------------------------------------------------------------

def test_move_refusals_name_the_cell():
    world = World(rooms_home(), KB)  # robot at (8, 1)
    result = world.move('RIGHT')
    assert not result.success and result.cell == (8, 1)
    assert result.message == 'cannot move RIGHT from (8, 1): (9, 1) is a wall'
    assert world.move(Direction.DOWN).message == 'cannot move DOWN from (8, 1): (8, 0) is a wall'
    assert world.step_count == 0
    world = World(rooms_home(), KB, spawn=(8, 6))
    assert world.move('UP').message == \
        'cannot move UP from (8, 6): (8, 7) is occupied by the sofa (id 2)'
    assert world.robot == (8, 6)
    result = world.move('sideways')
    assert not result.success and 'unknown direction' in result.message \
        and "'sideways'" in result.message
    assert not world.move(7).success


def test_move_outside_the_map():
    walls = np.zeros((3, 4), dtype=bool)
    home = Home('open', walls, np.zeros((3, 4), dtype=np.int16), ['kitchen'], [], (3, 2))
    world = World(home, KB)
    assert world.move('UP').message == 'cannot move UP from (3, 2): (3, 3) is outside the 4x3 map'
    assert world.move('RIGHT').message == \
        'cannot move RIGHT from (3, 2): (4, 2) is outside the 4x3 map'
    assert world.move('LEFT').success and world.robot == (2, 2) and world.step_count == 1


def test_pickup_refusals():
    world = World(rooms_home(), KB, spawn=(3, 5))  # the doorway below the kitchen
    assert world.pickup('bed').message == 'the bed (id 3) cannot be moved'
    assert world.pickup(1).message == 'the gas_cooker (id 1) cannot be moved'
    assert world.pickup('book').message == \
        'the book (id 7) at (6, 6) is not on or next to the robot at (3, 5)'
    assert world.pickup(99).message == 'no object with id 99: ids are 1..8'
    assert world.pickup(0).message == 'no object with id 0: ids are 1..8'
    assert world.pickup('piano').message == \
        ("no object named 'piano' in this world; on or next to the robot at (3, 5): "
         'apple (id 4) at (3, 6)')
    world = World(rooms_home(), KB, spawn=(8, 4))
    assert world.pickup('piano').message == \
        "no object named 'piano' in this world; nothing is on or next to the robot at (8, 4)"
    assert not world.pickup('').success and not world.pickup(3.5).success


def test_pickup_then_holding_refusal_and_carry():
    world = World(rooms_home(), KB, spawn=(3, 5))
    result = world.pickup('apple')
    assert result.success and result.message == '' and result.object.id == 4
    assert result.object.cell == (3, 5) and world.held.id == 4
    assert world.pickup(4).message == 'already holding the apple (id 4)'
    world.move('UP')
    world.move('RIGHT')  # (4, 6) has the banana (id 5)
    assert world.pickup('banana').message == \
        'cannot pick up the banana (id 5): already holding the apple (id 4); drop it first'
    assert world.held.cell == (4, 6) == world.objects[4].cell
    assert 4 in {o.id for o in world.observe().objects}


def test_pickup_by_name_prefers_adjacent_and_understands_synonyms():
    home = rooms_home()
    home.objects.append(PlacedObject('apple', (2, 6)))  # id 9
    world = World(home, KB, spawn=(2, 6))
    assert world.pickup('apple').object.id == 9  # own cell first
    world = World(home, KB, spawn=(3, 5))
    result = world.pickup('gas cooker')
    assert result.message == 'the gas_cooker (id 1) cannot be moved'
    result = world.pickup('stove')
    assert result.message == 'the gas_cooker (id 1) cannot be moved'


def test_drop_refusals():
    world = World(rooms_home(), KB, spawn=(3, 5))
    assert world.drop().message == 'cannot drop: not holding anything'
    world.pickup('apple')
    world.move('UP')
    world.move('UP')  # (3, 7), under the top wall
    assert world.drop((3, 8)).message == 'cannot drop the apple (id 4) on (3, 8): it is a wall'
    assert world.drop((5, 5)).message == \
        "cannot drop the apple (id 4) on (5, 5): it is not the robot's cell (3, 7) or one " \
        'of its 4-neighbours'
    world.move('LEFT')  # (2, 7), the gas cooker at (1, 7) on the left
    assert world.drop((1, 7)).message == \
        'cannot drop the apple (id 4) on (1, 7): it is occupied by the gas_cooker (id 1)'
    world.move('RIGHT')
    world.move('RIGHT')
    world.move('DOWN')  # (4, 6) holds the banana (id 5)
    assert world.drop().message == \
        'cannot drop the apple (id 4) on (4, 6): it already holds the banana (id 5)'
    assert world.held.id == 4
    result = world.drop((4, 7))
    assert result.success and result.object.cell == (4, 7) and world.held is None
    assert world.objects[4].cell == (4, 7)
    assert not world.drop('x').success
    walls = np.zeros((2, 2), dtype=bool)
    edge = Home('edge', walls, np.zeros((2, 2), dtype=np.int16), ['kitchen'],
                [PlacedObject('cup', (0, 0))], (0, 0))
    world = World(edge, KB)
    world.pickup('cup')
    assert world.drop((-1, 0)).message == \
        'cannot drop the cup (id 1) on (-1, 0): it is outside the 2x2 map'
    assert world.drop((1, 0)).success


# --- conservation --------------------------------------------------------------------------

ACTIONS = st.lists(st.one_of(
    st.tuples(st.just('move'), st.integers(0, 3)),
    st.tuples(st.just('pickup'), st.integers(0, 10)),
    st.tuples(st.just('pickup_name'), st.sampled_from(['apple', 'banana', 'cup', 'book',
                                                       'keys', 'bed', 'sofa', 'piano'])),
    st.tuples(st.just('drop'), st.integers(0, 5)),
), min_size=30, max_size=200)


def check_conservation(world: World, names: dict, furniture: dict, full: bool = True) -> None:
    objects = world.objects
    assert sorted(objects) == list(range(1, len(names) + 1))
    assert {i: o.name for i, o in objects.items()} == names
    if full:
        placed = []
        for y, x in np.ndindex(world.shape):
            placed.extend(o.id for o in world.objects_at((x, y)))
        assert sorted(placed) == sorted(objects)  # each object on exactly one cell
    for object_id, obj in objects.items():
        assert obj in world.objects_at(obj.cell)
        if obj.movable:
            assert world.walkable[obj.cell[1], obj.cell[0]]
    for object_id, cell in furniture.items():
        assert objects[object_id].cell == cell
    if world.held is not None:
        assert world.held.cell == world.robot and world.held.movable
    lying = [o.cell for o in objects.values() if o.movable and o != world.held]
    assert len(lying) == len(set(lying))  # drop never stacks objects (none start stacked)
    ids = [o.id for o in world.observe().objects]
    assert len(ids) == len(set(ids))


@settings(max_examples=40, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 5), actions=ACTIONS)
def test_objects_are_conserved(seed, actions):
    world = World(random_home(seed, 10, 8), KB, sensor_radius=2.0)
    names = {i: o.name for i, o in world.objects.items()}
    furniture = {i: o.cell for i, o in world.objects.items() if not o.movable}
    dirs = [(0, 0), (0, 1), (0, -1), (-1, 0), (1, 0), (2, 0)]
    for kind, value in actions:
        if kind == 'move':
            world.move(value)
        elif kind == 'pickup':
            world.pickup(value)
        elif kind == 'pickup_name':
            world.pickup(value)
        else:
            dx, dy = dirs[value]
            world.drop((world.robot[0] + dx, world.robot[1] + dy))
        check_conservation(world, names, furniture, full=False)
    check_conservation(world, names, furniture)


def test_long_seeded_walk_conserves_objects():
    world = World(random_home(7, 16, 12), KB)
    names = {i: o.name for i, o in world.objects.items()}
    furniture = {i: o.cell for i, o in world.objects.items() if not o.movable}
    rng = random.Random(7)
    picked = dropped = 0
    for _ in range(5000):
        action = rng.random()
        if action < 0.7:
            world.move(rng.randrange(4))
        elif action < 0.85:
            picked += world.pickup(rng.randrange(1, len(names) + 1)).success
        else:
            dropped += world.drop().success
    check_conservation(world, names, furniture)
    assert picked > 10 and dropped > 10


# --- construction, reset, ground truth -----------------------------------------------------

@pytest.mark.parametrize('radius', [0, -1.5, float('nan'), 'far'])
def test_bad_radius_is_refused(radius):
    with pytest.raises(ValueError, match='sensor_radius'):
        World(rooms_home(), KB, sensor_radius=radius)


@pytest.mark.parametrize('spawn, words', [((0, 0), 'spawn (0, 0) is a wall'),
                                          ((8, 7), 'spawn (8, 7) is occupied by the sofa'),
                                          ((20, 1), 'spawn (20, 1) is outside the 10x9 map')])
def test_bad_spawn_is_refused(spawn, words):
    with pytest.raises(ValueError, match=words.replace('(', r'\(').replace(')', r'\)')):
        World(rooms_home(), KB, spawn=spawn)


def test_bad_objects_are_refused():
    home = rooms_home()
    home.objects.append(PlacedObject('unicorn', (2, 2)))
    with pytest.raises(ValueError, match='unicorn'):
        World(home, KB)
    home = rooms_home()
    home.objects.append(PlacedObject('cup', (0, 0)))
    with pytest.raises(ValueError, match=r'the cup \(id 9\) at \(0, 0\) is on a wall'):
        World(home, KB)
    with pytest.raises(ValueError, match='objects'):
        World(rooms_home(), KB, objects='random')


def test_reset_restores_the_start():
    world = World(rooms_home(), KB, spawn=(3, 5))
    start = world.objects
    world.pickup('apple')
    world.move('UP')
    world.drop()
    world.reset()
    assert world.robot == (3, 5) and world.step_count == 0 and world.held is None
    assert world.objects == start
    world.reset(random_home(4))
    assert world.robot == random_home(4).spawn  # a new home drops the spawn override
    assert world.home.name == 'random4'


def test_reset_to_a_bad_home_keeps_the_world():
    world = World(rooms_home(), KB)
    world.move('LEFT')
    bad = rooms_home()
    bad.spawn = (0, 0)
    with pytest.raises(ValueError, match='wall'):
        world.reset(bad)
    assert world.robot == (7, 1) and world.step_count == 1 and world.home.name == 'rooms'
    world.reset()
    assert world.robot == (8, 1)


def test_visibility_table_is_reused_when_walls_stay():
    world = World(rooms_home(), KB)
    table = world._visibility
    world.reset()
    assert world._visibility is table
    moved = rooms_home()
    moved.objects.append(PlacedObject('desk', (7, 1)))  # same walls, other furniture
    world.reset(moved)
    assert world._visibility is not table and world._visibility._visible is table._visible
    obs = world.observe()  # from (8, 1): the desk is now occupied, still seen through
    assert (7, 1) in {tuple(c) for c in obs.occupied_cells.tolist()}
    assert (6, 1) in {tuple(c) for c in obs.free_cells.tolist()}
    assert world.move('LEFT').message == \
        'cannot move LEFT from (8, 1): (7, 1) is occupied by the desk (id 9)'
    world.reset(random_home(1))
    assert world._visibility._visible is not table._visible


def test_ground_truth():
    world = World(rooms_home(), KB, spawn=(3, 5))
    world.pickup('apple')
    world.move('UP')
    truth = world.ground_truth()
    assert truth.occupancy.dtype == np.int8
    assert truth.occupancy[0, 0] == 100 and truth.occupancy[7, 8] == 100  # wall, sofa
    assert truth.occupancy[6, 3] == 0
    assert set(np.unique(truth.occupancy)) == {0, 100}
    assert truth.section_names == ['kitchen', 'living_room', 'bedroom']
    assert truth.sections[6, 3] == 0 and truth.sections[0, 0] == -1
    assert [o.id for o in truth.objects] == list(range(1, 9))
    assert truth.robot == (3, 6) and truth.held_id == 4 and truth.step == 1
    assert truth.objects[3].cell == (3, 6)


def test_world_load_builtin():
    world = World.load('paper', KB, seed=0)
    assert world.home.shape == (40, 40)
    assert sorted(world.objects) == list(range(1, len(world.home.objects) + 1))
    with pytest.raises(ValueError):
        World.load('no_such_home', KB)


def test_reset_sampled_uses_the_seed():
    world = World(rooms_home(), KB, objects='sampled', seed=1)
    world.reset(seed=1)
    first = world.objects
    world.reset(seed=1)
    assert world.objects == first
    world.reset(seed=2)
    assert world.seed == 2
    placed = [(o.name, o.cell) for o in sample_objects(rooms_home(), KB, 2)]
    assert [(o.name, o.cell) for _, o in sorted(world.objects.items())] == placed
