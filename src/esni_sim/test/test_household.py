"""The household: scripted and random changes, seeded, by the knowledge base, never the held."""

from collections import Counter

from esni_core.codes import MoveError
from esni_core.knowledge import load_knowledge_base
from esni_sim.household import ChangeConfig, Household, parse_script_line, RETRY_STEPS
from esni_sim.world import World
from hypothesis import given, HealthCheck, settings, strategies as st
import pytest
from sim_test_homes import rooms_home

KB = load_knowledge_base()
FUZZ = settings(max_examples=150, derandomize=True, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def rooms(spawn=(3, 2), **config) -> tuple[World, Household]:
    world = World(rooms_home(), KB, spawn=spawn)
    return world, Household(world, KB, ChangeConfig(**config))


def walk(world: World, household: Household, steps: int) -> list:
    """Walk LEFT and RIGHT in the bedroom (y = 2), calling after_step after each move."""
    changes = []
    for step in range(steps):
        result = world.move('LEFT' if step % 2 else 'RIGHT')
        assert result.success, result.message
        changes.extend(household.after_step())
    return changes


def test_a_scripted_door_closes_at_its_step_and_blocks_the_way():
    world, household = rooms(script=['at step 2: close door kitchen|bedroom'])
    assert world.move('RIGHT').success and household.after_step() == []
    assert world.move('LEFT').success
    [change] = household.after_step()
    assert (change.kind, change.step, change.scripted) == ('closed', 2, True)
    assert change.door.name == 'bedroom|kitchen'
    assert change.text == 'the door between the bedroom and the kitchen closed'
    assert household.after_step() == []  # each step once
    result = world.move('UP')
    assert not result.success and result.code is MoveError.WALL


def test_scripted_moves_to_a_section_and_to_a_cell():
    world, household = rooms(script=['at step 1: move cup to kitchen',
                                     'at step 1: move 4 to 6 1'])
    world.move('RIGHT')
    cup, apple = household.after_step()
    assert cup.kind == 'moved' and cup.object.name == 'cup' and cup.from_cell == (2, 1)
    assert world.section_of(cup.to_cell) == 'kitchen' and world.door_at(cup.to_cell) is None
    assert cup.text == 'the cup (id 8) was moved from the bedroom to the kitchen'
    assert (apple.object.id, apple.to_cell) == (4, (6, 1)) and apple.scripted


def test_a_refused_scripted_event_waits_and_happens_when_it_can():
    world, household = rooms(spawn=(3, 2), script=['at step 1: close door bedroom|kitchen'])
    world.move('UP')  # into the doorway (3, 3)
    assert household.after_step() == []
    [note] = household.take_notes()
    assert 'waits' in note and 'the robot stands in it' in note
    world.move('DOWN')
    [change] = household.after_step()
    assert change.kind == 'closed' and change.step == 2


def test_a_scripted_event_that_never_can_happen_is_given_up():
    world, household = rooms(spawn=(7, 2), script=['at step 1: move 6 to kitchen'])
    assert world.pickup(6).success
    assert walk(world, household, RETRY_STEPS + 2) == []
    notes = household.take_notes()
    assert 'waits' in notes[0] and 'holds it' in notes[0]
    assert 'given up' in notes[-1]


def test_bad_script_lines_are_named_with_what_was_wrong():
    with pytest.raises(ValueError) as error:
        rooms(script=['at step 3: move piano to kitchen',
                      'at step 0: close door bedroom|kitchen',
                      'close door bedroom|kitchen',
                      'at step 4: move 2 to kitchen',
                      'at step 5: move cup to 0 0',
                      'at step 6: close door hall|kitchen',
                      'at step 7: move cup to garage',
                      'at step 8: dance'],
              doors=['no|door'])
    message = str(error.value)
    for words in ("changes doors: no door 'no|door'; the doors are bedroom|kitchen",
                  "line 1 'at step 3: move piano to kitchen': 'move piano to kitchen': no "
                  "movable object 'piano' in this home; give an id or one of apple, banana",
                  "line 2 'at step 0: close door bedroom|kitchen': step '0' is not accepted",
                  "line 3 'close door bedroom|kitchen': it does not start with 'at step S:'",
                  'line 4', 'the sofa (id 2) is furniture',
                  'line 5', 'cell (0, 0) is a wall',
                  'line 6', "no door 'hall|kitchen'",
                  'line 7', "'garage' is neither a cell \"x y\" nor a room of this home "
                  '(bedroom, corridor, kitchen, living_room)',
                  "line 8 'at step 8: dance': 'dance' is not an event: give one of 'move"):
        assert words in message, (words, message)
    with pytest.raises(ValueError, match='changes move_rate 1.5 is not accepted'):
        ChangeConfig(move_rate=1.5)


def test_the_same_seed_and_steps_give_the_same_changes():
    def run(seed):
        world, household = rooms(enabled=True, seed=seed, move_rate=0.2, door_rate=0.05)
        return [(c.step, c.kind, c.object and c.object.id, c.to_cell, c.door and c.door.name)
                for c in walk(world, household, 300)]

    first = run(1)
    assert first == run(1)
    assert first != run(2)
    kinds = Counter(kind for _, kind, *_ in first)
    assert kinds['moved'] > 20 and kinds['closed'] > 3


def test_the_random_household_never_moves_the_held_object_nor_onto_the_robot():
    world, household = rooms(spawn=(7, 2), enabled=True, seed=3, move_rate=1.0, door_rate=0.0)
    assert world.pickup(6).success
    changes = walk(world, household, 400)
    assert len(changes) == 400
    assert all(c.object.id != 6 for c in changes)
    assert world.held.id == 6
    for change in changes:
        assert world.door_at(change.to_cell) is None
    # Every object still lies on a cell of its own (no two on one cell).
    cells = [o.cell for o in world.objects.values() if o.id != 6]
    assert len(cells) == len(set(cells))


def test_destinations_follow_the_knowledge_base_weights():
    world = World.load('paper', KB)
    household = Household(world, KB, ChangeConfig(enabled=True, seed=5, move_rate=1.0,
                                                  door_rate=0.0, anywhere=0.1))
    changes = walk_paper(world, household, 1500)
    weighted = [KB.object(c.object.name).sections.get(world.section_of(c.to_cell), 0.0) > 0
                for c in changes]
    assert sum(weighted) / len(weighted) > 0.85
    household = Household(world, KB, ChangeConfig(enabled=True, seed=6, move_rate=1.0,
                                                  door_rate=0.0, anywhere=0.0))
    for change in walk_paper(world, household, 500):
        assert KB.object(change.object.name).sections.get(world.section_of(change.to_cell), 0) > 0
    household = Household(world, KB, ChangeConfig(enabled=True, seed=7, move_rate=1.0,
                                                  door_rate=0.0, anywhere=1.0))
    sections = Counter(world.section_of(c.to_cell) for c in walk_paper(world, household, 600))
    assert len(sections) == 6 and min(sections.values()) > 50  # uniform over the six rooms


def walk_paper(world: World, household: Household, steps: int) -> list:
    changes = []
    for step in range(steps):
        assert world.move('LEFT' if step % 2 else 'RIGHT').success or \
            world.move('RIGHT' if step % 2 else 'LEFT').success
        changes.extend(household.after_step())
    return changes


def test_random_doors_toggle_only_the_allowed_ones_and_block_sight():
    world, household = rooms(enabled=True, seed=2, move_rate=0.0, door_rate=0.5,
                             doors=['kitchen|bedroom'])
    changes = walk(world, household, 40)
    assert changes and {c.door.name for c in changes} == {'bedroom|kitchen'}
    assert [c.kind for c in changes][:2] == ['closed', 'opened']
    if 'bedroom|kitchen' not in world.closed_doors:
        world.set_door('bedroom|kitchen', True)
    assert (3, 4) not in {tuple(c) for c in world.visible_cells((3, 2)).tolist()}


def test_apply_makes_one_event_now():
    world, household = rooms()
    change = household.apply('move the apple to the bedroom')
    assert change.kind == 'moved' and world.section_of(change.to_cell) == 'bedroom'
    assert change.scripted and change.step == 0
    assert household.apply('close door kitchen|bedroom').kind == 'closed'
    assert household.apply('close door kitchen|bedroom') is None  # already closed
    result = household.apply_result('close door kitchen|bedroom')
    assert result.success and 'already closed' in result.message
    with pytest.raises(ValueError, match="no door 'hall'; the doors are bedroom|kitchen"):
        household.apply('open door hall')
    with pytest.raises(ValueError, match='it already holds the banana'):
        household.apply('move 4 to 4 6')
    assert household.apply('open door bedroom|kitchen').kind == 'opened'


def test_a_reset_world_restarts_the_script():
    world, household = rooms(script=['at step 1: close door bedroom|kitchen'])
    world.move('RIGHT')
    assert len(household.after_step()) == 1
    world.reset()
    assert world.closed_doors == set()
    world.move('RIGHT')
    assert [c.kind for c in household.after_step()] == ['closed']


EVENTS = st.sampled_from(['move cup to kitchen', 'move 4 to 6 1', 'move banana to (2, 2)',
                          'close door bedroom|kitchen', 'open door living_room|kitchen',
                          'move the book to the living room'])


@FUZZ
@given(st.integers(1, 10 ** 6), EVENTS, st.sampled_from(['', ' ', '  ']))
def test_valid_script_lines_parse(step, event, space):
    world = World(rooms_home(), KB)
    parsed_step, parsed = parse_script_line(f'{space}AT Step {step}:{space}{event}', world, KB)
    assert parsed_step == step
    assert parsed.kind in ('move', 'close', 'open')


@FUZZ
@given(st.text(max_size=60))
def test_any_text_parses_or_raises_a_value_error_that_says_why(text):
    world = World(rooms_home(), KB)
    try:
        parse_script_line(text, world, KB)
    except ValueError as error:
        assert str(error) and len(str(error)) < 600


def test_time_goes_on_while_the_robot_stands_still_and_doors_reopen():
    world, household = rooms(enabled=True, seed=4, move_rate=0.0, door_rate=0.2,
                             reopen_rate=0.1)
    steps_before = world.step_count
    changes = [change for _ in range(400) for change in household.tick()]
    assert world.step_count == steps_before  # nobody moved the robot
    kinds = Counter(change.kind for change in changes)
    assert kinds['closed'] > 5 and kinds['opened'] > 5
    # The same seed gives the same idle changes; the robot's steps draw other numbers.
    again_world, again = rooms(enabled=True, seed=4, move_rate=0.0, door_rate=0.2,
                               reopen_rate=0.1)
    assert [(c.kind, c.door.name) for _ in range(400) for c in again.tick()] == \
        [(c.kind, c.door.name) for c in changes]
    off_world, off = rooms(enabled=False, seed=4, door_rate=0.2)
    assert all(off.tick() == [] for _ in range(50))


def test_a_door_closed_by_chance_stays_shut_for_about_one_over_the_reopen_rate():
    world, household = rooms(enabled=True, seed=8, move_rate=0.0, door_rate=0.02,
                             reopen_rate=0.05)
    shut, closed_at = [], {}
    for tick in range(20000):
        for change in household.tick():
            if change.kind == 'closed':
                closed_at[change.door.name] = tick
            elif change.door.name in closed_at:
                shut.append(tick - closed_at.pop(change.door.name))
    assert len(shut) > 30
    assert 10 < sum(shut) / len(shut) < 40  # 1 / 0.05 = 20 ticks, a door toggled meanwhile


def test_a_tick_after_a_reset_restarts_the_household_like_a_step():
    world, household = rooms(enabled=True, seed=4, move_rate=0.0, door_rate=1.0,
                             script=['at step 1: move apple to bedroom'])
    walk(world, household, 2)
    for _ in range(3):
        household.tick()
    world.reset()
    assert world.closed_doors == set() and household.tick()  # the doors go on at once
    moved = walk(world, household, 1)
    assert [c.kind for c in moved if c.scripted] == ['moved']  # the script began again
