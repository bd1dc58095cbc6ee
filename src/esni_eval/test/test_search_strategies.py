"""The search strategies (esni_explorer.search): semantic and rescan on small homes."""

import dataclasses

from esni_core.agent_view import full_view
from esni_explorer.exploration import explore
from esni_explorer.memory import AgentMemory, RememberedObject
from esni_explorer.search import (NO_SECTION_PLACE, Rescan, Semantic, UNKNOWN_PLACE,
                                  wanted_kinds)
from esni_explorer.strategies import make_strategy
from esni_sim.world import World
from grids import home_from_ascii, KB
import numpy as np
import pytest

# A kitchen (x 1-8), a corridor (x 10-14) and a bathroom (x 16-23); the robot in the
# corridor, nearer the kitchen's door than the bathroom's.
HOME = """
#########################
#........#.....#........#
#........#.....#........#
#........#.....#........#
#..........R............#
#........#.....#........#
#........#.....#........#
#........#.....#........#
#########################
"""
TOOTHBRUSH = (22, 1)


def section_map(home):
    labels = np.full(home.shape, -1, dtype=np.int16)
    free = ~home.walls
    labels[:, 1:9][free[:, 1:9]] = 0
    labels[:, 16:24][free[:, 16:24]] = 1
    return labels, ['kitchen', 'bathroom']


class Later:
    """The World's observations, one step later: the search begins after the exploration."""

    def __init__(self, world):
        self.world = world

    def observe(self):
        observation = self.world.observe()
        return dataclasses.replace(observation, step=observation.step + 1)

    def move(self, direction):
        result = self.world.move(direction)
        return dataclasses.replace(result, observation=dataclasses.replace(
            result.observation, step=result.observation.step + 1))


def explored(home, remembered=()):
    """Return a memory that has seen all of ``home`` at step 0, with these objects."""
    occupancy, _ = full_view(home, KB)
    memory = AgentMemory(home.shape)
    memory.occupancy = occupancy
    memory.seen_step[:] = 0
    memory.last_step = 0
    for obj in remembered:
        memory.objects[obj.id] = obj
    return memory


def begun(memory):
    """Return ``memory`` as at step 1 with nothing seen since: a search beginning now."""
    memory.last_step = 1
    return memory


def setting(objects=((('toothbrush', TOOTHBRUSH),)), art=HOME):
    home = home_from_ascii(art, list(objects))
    return home, World(home, KB, 3.0)


def semantic(home, names=('toothbrush',), sections=True, seed=0):
    source = (lambda: section_map(home)) if sections else (lambda: None)
    return make_strategy('semantic', seed, wanted=list(names), knowledge_base=KB,
                         sensor_radius=3.0, sections=source)


def rescan(names=('toothbrush',)):
    return make_strategy('rescan', 0, wanted=list(names), knowledge_base=KB, sensor_radius=3.0)


def run(world, strategy, memory, budget=2000):
    """Search until the strategy has seen what it looks for (since the search began)."""
    return explore(Later(world), strategy, budget, memory=memory, stop=strategy.found)


def assert_moves_like_rescan(strategy, home, world, steps):
    """Assert that ``strategy`` makes the moves of rescan for ``steps`` steps."""
    memory, twin = explored(home), explored(home)
    blind = rescan()
    observation = Later(world).observe()
    for _ in range(steps):
        memory.update(observation)
        twin.update(observation)
        move = strategy.next_move(memory, world.robot)
        assert move is not None and move == blind.next_move(twin, world.robot)
        observation = Later(world).move(move).observation


def test_a_toothbrush_is_looked_for_in_the_bathroom_before_the_kitchen():
    home, world = setting()
    strategy = semantic(home)
    probabilities = strategy.probabilities(begun(explored(home)))
    assert probabilities['bathroom'] > 5 * probabilities['kitchen']
    result = run(world, strategy, explored(home))
    assert result.target_seen and strategy.visited[0] == 'bathroom'
    assert 'kitchen' not in strategy.visited  # found before the kitchen's turn
    home2, world2 = setting()
    blind = run(world2, rescan(), explored(home2))
    assert blind.target_seen and result.steps < blind.steps
    # It went right (to the bathroom), not left (to the nearer kitchen).
    assert result.trajectory[-1][0] > result.trajectory[0][0]


def test_the_search_stops_once_the_object_is_seen():
    home, world = setting()
    strategy = semantic(home)
    memory = explored(home)
    result = run(world, strategy, memory)
    assert result.target_seen
    assert result.steps < 100
    assert strategy.next_move(memory, world.robot) is None
    sighting = memory.objects_named(['toothbrush'])[0]
    assert sighting.cell == TOOTHBRUSH and sighting.last_seen_step == result.steps + 1
    # It sees the toothbrush on the last step, not before.
    seen = world.visible_cells(result.trajectory[-2])
    assert not ((seen[:, 0] == TOOTHBRUSH[0]) & (seen[:, 1] == TOOTHBRUSH[1])).any()


def test_a_category_combines_its_objects():
    assert set(wanted_kinds(['fruit'], KB)) == set(KB.objects_in_category('fruit'))
    assert wanted_kinds(['toothbrush', 'banana'], KB) == ['toothbrush', 'banana']
    home, world = setting(objects=[('banana', (2, 6))])
    result = run(world, semantic(home, ['fruit']), explored(home))
    assert result.target_seen


def test_on_a_partly_explored_map_the_unknown_is_a_candidate():
    home, world = setting()
    memory = AgentMemory(home.shape)
    memory.update(world.observe())  # only the corridor around the robot is known
    strategy = semantic(home)
    assert UNKNOWN_PLACE in strategy.probabilities(memory, world.robot)
    result = explore(world, strategy, 2000, memory=memory, stop=strategy.found)
    assert result.target_seen and UNKNOWN_PLACE in strategy.visited


def test_when_every_place_is_done_it_searches_like_rescan():
    home, world = setting()
    strategy = semantic(home)
    strategy.done |= {'kitchen', 'bathroom', NO_SECTION_PLACE}
    assert_moves_like_rescan(strategy, home, world, 15)
    assert strategy.visited == []


def test_gone_evidence_lowers_the_section_where_it_was_last_seen():
    home, _ = setting()
    there = RememberedObject(1, 'toothbrush', TOOTHBRUSH, True, '', 0, 0, False)
    none = semantic(home).probabilities(begun(explored(home)))['bathroom']
    remembered = semantic(home).probabilities(begun(explored(home, [there])))['bathroom']
    gone = semantic(home).probabilities(
        begun(explored(home, [dataclasses.replace(there, gone=True)])))['bathroom']
    assert gone < none < remembered


def test_looked_at_cells_lower_a_section():
    home, _ = setting()
    memory = begun(explored(home))
    strategy = semantic(home)
    full = strategy.probabilities(memory)['bathroom']
    memory.seen_step[:, 16:20] = 1  # half the bathroom seen since the search began
    assert strategy.probabilities(memory)['bathroom'] == pytest.approx(full / 2, rel=0.05)


def test_a_room_is_looked_at_from_few_viewpoints_not_walked():
    home, world = setting(objects=[])  # nothing to find: every place is done
    strategy = semantic(home)
    memory = explored(home)
    result = run(world, strategy, memory, budget=3000)
    assert not result.target_seen and result.complete
    visited = np.zeros(home.shape, dtype=bool)
    for x, y in result.trajectory:
        visited[y, x] = True
    bathroom = section_map(home)[0] == 1
    assert (memory.seen_step[bathroom] >= 1).all()  # every cell looked at
    assert visited[bathroom].sum() < 0.5 * bathroom.sum()  # but fewer than half walked


def test_semantic_without_sections_is_rescan_and_says_so():
    home, world = setting()
    strategy = semantic(home, sections=False)
    assert_moves_like_rescan(strategy, home, world, 10)
    assert strategy.notes and 'without sections' in strategy.notes[0]


def test_rescan_looks_at_every_reachable_cell_then_is_complete():
    home, world = setting(objects=[])
    strategy = rescan()
    memory = explored(home)
    result = run(world, strategy, memory, budget=3000)
    assert result.complete and not result.target_seen
    assert (memory.seen_step[memory.walkable()] >= 1).all()
    assert isinstance(strategy, Rescan)


def test_the_searches_are_deterministic_with_the_seed():
    trajectories = []
    for _ in range(2):
        home, world = setting(objects=[('cup', (5, 1))])
        trajectories.append(run(world, semantic(home, ['cup'], seed=3),
                                explored(home)).trajectory)
    assert trajectories[0] == trajectories[1]


@pytest.mark.parametrize('context, words', [
    ({'wanted': []}, 'needs the names of the objects'),
    ({'wanted': ['cup'], 'sensor_radius': 0}, 'sensor_radius must be > 0'),
])
def test_bad_search_arguments_are_value_errors(context, words):
    with pytest.raises(ValueError, match=words):
        make_strategy('rescan', 0, knowledge_base=KB, **context)


def test_unknown_strategy_names_the_searches_too():
    with pytest.raises(ValueError, match='semantic, rescan'):
        make_strategy('spiral')
    assert isinstance(make_strategy('semantic', wanted=['cup'], knowledge_base=KB), Semantic)
