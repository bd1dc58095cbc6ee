"""The agent's memory on disk: what is saved comes back, and only for its own world."""

from dataclasses import replace

from esni_explorer.exploration import explore
from esni_explorer.memory import AgentMemory
from esni_explorer.memory_file import (load_memory, MemoryFileError, save_memory,
                                       world_identity)
from esni_explorer.strategies import make_strategy
from grids import rooms_world
import numpy as np
import pytest

WORLD = world_identity((12, 20), 1_797_000_000_000_000_000)


def explored(steps: int = 40) -> AgentMemory:
    world = rooms_world()
    return explore(world, make_strategy('nearest_unvisited', 0), steps).memory


def test_a_saved_memory_comes_back_whole(tmp_path):
    memory = explored()
    assert memory.objects, 'the test world should show objects within 40 steps'
    save_memory(memory, tmp_path / 'memory.npz', WORLD)
    loaded = load_memory(tmp_path / 'memory.npz', WORLD)
    assert (loaded.occupancy == memory.occupancy).all()
    assert loaded.occupancy.dtype == np.int8 and loaded.visits.dtype == np.int32
    assert (loaded.visits == memory.visits).all()
    assert loaded.objects == memory.objects
    assert (loaded.robot, loaded.last_step, loaded.observations) == \
        (memory.robot, memory.last_step, memory.observations)
    assert loaded.seen_step.dtype == np.int32 and (loaded.seen_step == memory.seen_step).all()


def test_the_memory_of_change_comes_back(tmp_path):
    memory = explored()
    first = min(memory.objects)
    memory.objects[first] = replace(memory.objects[first], gone=True, last_seen_step=17,
                                    last_seen_ns=1_797_000_000_123_456_789)
    save_memory(memory, tmp_path / 'memory.npz', WORLD)
    loaded = load_memory(tmp_path / 'memory.npz', WORLD)
    assert loaded.objects == memory.objects
    assert loaded.objects[first].gone and loaded.objects[first].last_seen_step == 17
    assert loaded.objects[first].last_seen_ns == 1_797_000_000_123_456_789


def test_a_file_written_before_the_memory_of_change_still_loads(tmp_path):
    path = tmp_path / 'memory.npz'
    memory = explored()
    save_memory(memory, path, WORLD)
    with np.load(path) as data:
        fields = {name: data[name] for name in data.files
                  if name not in ('seen_step', 'object_last_seen_steps', 'object_last_seen_ns',
                                  'object_gone')}
    np.savez(path, **fields)
    loaded = load_memory(path, WORLD)
    assert (loaded.occupancy == memory.occupancy).all()
    assert {o.id: (o.name, o.cell) for o in loaded.objects.values()} == \
        {o.id: (o.name, o.cell) for o in memory.objects.values()}
    assert not any(o.gone or o.last_seen_step or o.last_seen_ns
                   for o in loaded.objects.values())
    # Known cells were seen at some step before: 0; unknown ones never.
    assert ((loaded.seen_step == 0) == memory.known()).all()
    assert ((loaded.seen_step == -1) == ~memory.known()).all()


def test_a_loaded_memory_explores_on_exactly_as_the_one_kept_in_memory(tmp_path):
    world_a, world_b = rooms_world(), rooms_world()
    strategy = make_strategy('nearest_unvisited', 0)
    first = explore(world_a, strategy, 30).memory
    explore(world_b, make_strategy('nearest_unvisited', 0), 30)
    save_memory(first, tmp_path / 'memory.npz', WORLD)
    kept = explore(world_a, make_strategy('nearest_unvisited', 0), 200, memory=first)
    restored = explore(world_b, make_strategy('nearest_unvisited', 0), 200,
                       memory=load_memory(tmp_path / 'memory.npz', WORLD))
    assert restored.trajectory == kept.trajectory
    assert (restored.memory.visits == kept.memory.visits).all()


def test_an_empty_memory_round_trips(tmp_path):
    memory = AgentMemory((3, 4))
    save_memory(memory, tmp_path / 'sub' / 'memory.npz', WORLD)
    loaded = load_memory(tmp_path / 'sub' / 'memory.npz', WORLD)
    assert loaded.shape == (3, 4) and loaded.robot is None and loaded.last_step is None
    assert not loaded.objects


def test_a_file_of_another_world_is_refused_naming_both(tmp_path):
    save_memory(explored(), tmp_path / 'memory.npz', WORLD)
    other = world_identity((12, 20), 1_797_000_000_000_000_001)
    with pytest.raises(MemoryFileError) as raised:
        load_memory(tmp_path / 'memory.npz', other)
    message = str(raised.value)
    assert 'another world' in message and WORLD in message and other in message


def test_a_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        load_memory(tmp_path / 'none.npz', WORLD)


@pytest.mark.parametrize('content', [b'', b'not a memory', b'PK\x03\x04broken zip'])
def test_a_garbage_file_is_refused_naming_it(tmp_path, content):
    path = tmp_path / 'memory.npz'
    path.write_bytes(content)
    with pytest.raises(MemoryFileError, match='memory.npz is not a memory file'):
        load_memory(path, WORLD)


def test_an_npz_without_the_fields_is_refused_naming_the_missing_one(tmp_path):
    path = tmp_path / 'memory.npz'
    np.savez(path, format=1, world=WORLD)
    with pytest.raises(MemoryFileError, match="lacks the field 'occupancy'"):
        load_memory(path, WORLD)


def test_a_file_of_another_format_is_refused(tmp_path):
    path = tmp_path / 'memory.npz'
    np.savez(path, format=99, world=WORLD)
    with pytest.raises(MemoryFileError, match='format 99; this explorer reads format 1'):
        load_memory(path, WORLD)


def test_saving_leaves_no_temporary_file_and_replaces_the_old_one(tmp_path):
    save_memory(AgentMemory((3, 4)), tmp_path / 'memory.npz', WORLD)
    save_memory(explored(), tmp_path / 'memory.npz', WORLD)
    assert [p.name for p in tmp_path.iterdir()] == ['memory.npz']
    assert load_memory(tmp_path / 'memory.npz', WORLD).shape == rooms_world().shape


@pytest.mark.parametrize('field, value, words', [
    ('format', np.array('one'), 'malformed field'),
    ('object_names', np.array(['apple', 'pear', 'plum']), 'object fields differ in length'),
    ('visits', np.zeros((2, 2), dtype=np.int32), 'differ in shape'),
    ('seen_step', np.zeros((2, 2), dtype=np.int32), 'seen_step .* differ in shape'),
    ('object_gone', np.zeros(99, dtype=bool), 'object fields differ in length'),
    ('occupancy', np.zeros(5, dtype=np.int8), 'is not a grid'),
])
def test_a_malformed_field_is_a_memory_file_error_naming_it(tmp_path, field, value, words):
    path = tmp_path / 'memory.npz'
    save_memory(explored(), path, WORLD)
    with np.load(path) as data:
        fields = {name: data[name] for name in data.files}
    fields[field] = value
    np.savez(path, **fields)
    with pytest.raises(MemoryFileError, match=words):
        load_memory(path, WORLD)


def test_the_world_start_comes_back_with_the_memory(tmp_path):
    memory = explored()
    memory.world_began = 1_797_000_000_000_000_000
    save_memory(memory, tmp_path / 'memory.npz', WORLD)
    assert load_memory(tmp_path / 'memory.npz', WORLD).world_began == memory.world_began
