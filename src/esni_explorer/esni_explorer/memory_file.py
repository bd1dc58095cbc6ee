"""
The agent's memory on disk, so that a restarted explorer keeps what the robot has seen.

Pure Python (numpy), no rclpy. One ``.npz`` file holds the occupancy, the walking values,
the remembered objects (with their last sighting and ``gone``), ``seen_step`` and the last
step, with the identity of the world they belong to
(``world``: the grid's size and the time that world began, ``AgentMemory.world_began``). A
file of another world is never loaded: after a sim reset or restart the robot starts from
nothing, as it must.
Files written before ``seen_step`` and the objects' memory fields existed still load: a
missing one takes its default (never seen, last seen at step 0, not gone).
Files are written to a temporary name and renamed, so a crash mid-write leaves the last
complete file.
"""

import os
import pathlib
from typing import Union
import zipfile

from esni_explorer.memory import AgentMemory, RememberedObject
import numpy as np

FORMAT = 1  # bumped when the fields change; an older file is refused, not misread
PathLike = Union[str, os.PathLike]


class MemoryFileError(ValueError):
    """A memory file that cannot be used: unreadable, malformed or of another world."""


def world_identity(shape: tuple[int, int], began_ns: int) -> str:
    """
    Return the name of one world: its grid size and when it began [ns since the epoch].

    The sim stamps ``began_ns`` on every observation (``info.map_load_time``) at its start
    and at each reset, so two runs of the same home are two worlds.
    """
    return f'{shape[1]}x{shape[0]} cells, begun at {began_ns} ns'


def save_memory(memory: AgentMemory, path: PathLike, world: str) -> None:
    """Write ``memory`` of ``world`` to ``path`` (atomically; parent directories made)."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    objects = sorted(memory.objects.values(), key=lambda obj: obj.id)
    robot = memory.robot if memory.robot is not None else (-1, -1)
    temporary = path.with_name(f'.{path.name}.{os.getpid()}.tmp')
    with open(temporary, 'wb') as handle:
        np.savez(handle, format=FORMAT, world=world, world_began=memory.world_began,
                 occupancy=memory.occupancy,
                 visits=memory.visits, robot=np.array(robot, dtype=np.int64),
                 last_step=-1 if memory.last_step is None else memory.last_step,
                 observations=memory.observations,
                 object_ids=np.array([obj.id for obj in objects], dtype=np.int64),
                 object_names=np.array([obj.name for obj in objects], dtype=str),
                 object_cells=np.array([obj.cell for obj in objects],
                                       dtype=np.int64).reshape(-1, 2),
                 object_movable=np.array([obj.movable for obj in objects], dtype=bool),
                 object_categories=np.array([obj.category for obj in objects], dtype=str),
                 object_last_seen_steps=np.array([obj.last_seen_step for obj in objects],
                                                 dtype=np.int64),
                 object_last_seen_ns=np.array([obj.last_seen_ns for obj in objects],
                                              dtype=np.int64),
                 object_gone=np.array([obj.gone for obj in objects], dtype=bool),
                 seen_step=memory.seen_step)
    os.replace(temporary, path)


def saved_world_began(path: PathLike) -> int:
    """Return when the world of the memory in ``path`` began [ns]; 0 if none can be read."""
    try:
        with np.load(path, allow_pickle=False) as data:
            return int(data['world_began'])
    except Exception:  # noqa: B902 - any unreadable file: load_memory says why
        return 0


def load_memory(path: PathLike, world: str) -> AgentMemory:
    """
    Return the memory saved in ``path`` for ``world``.

    :raises FileNotFoundError: if there is no file.
    :raises MemoryFileError: naming the file and why it cannot be used (never another error).
    """
    path = pathlib.Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            fields = {name: data[name] for name in data.files}
    except FileNotFoundError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise MemoryFileError(f'{path} is not a memory file ({error})') from None
    try:
        if int(fields['format']) != FORMAT:
            raise MemoryFileError(f'{path} has format {int(fields["format"])}; this explorer '
                                  f'reads format {FORMAT}')
        if str(fields['world']) != world:
            raise MemoryFileError(f'{path} is of another world ({fields["world"]}), not this '
                                  f'one ({world})')
        occupancy = fields['occupancy'].astype(np.int8)
        if occupancy.ndim != 2 or 0 in occupancy.shape:
            raise MemoryFileError(f'{path}: occupancy of shape {occupancy.shape} is not a grid')
        memory = AgentMemory(occupancy.shape)
        visits = fields['visits'].astype(np.int32)
        if visits.shape != occupancy.shape:
            raise MemoryFileError(f'{path}: visits {visits.shape} and occupancy '
                                  f'{occupancy.shape} differ in shape')
        memory.occupancy = occupancy
        memory.visits = visits
        robot = tuple(int(v) for v in fields['robot'])
        memory.robot = robot if robot != (-1, -1) else None
        last_step = int(fields['last_step'])
        memory.last_step = last_step if last_step >= 0 else None
        memory.observations = int(fields['observations'])
        memory.world_began = int(fields['world_began'])
        count = len(fields['object_ids'])
        optional = {'object_last_seen_steps': np.zeros(count, dtype=np.int64),
                    'object_last_seen_ns': np.zeros(count, dtype=np.int64),
                    'object_gone': np.zeros(count, dtype=bool)}
        columns = [fields[name] if name in fields else optional[name]
                   for name in ('object_ids', 'object_names', 'object_cells', 'object_movable',
                                'object_categories', *optional)]
        if len({len(column) for column in columns}) != 1:
            raise MemoryFileError(f'{path}: the object fields differ in length '
                                  f'({", ".join(str(len(column)) for column in columns)})')
        for object_id, name, cell, movable, category, step, stamp, gone in zip(*columns):
            memory.objects[int(object_id)] = RememberedObject(
                int(object_id), str(name), (int(cell[0]), int(cell[1])), bool(movable),
                str(category), int(step), int(stamp), bool(gone))
        if 'seen_step' in fields:
            seen_step = fields['seen_step'].astype(np.int32)
            if seen_step.shape != occupancy.shape:
                raise MemoryFileError(f'{path}: seen_step {seen_step.shape} and occupancy '
                                      f'{occupancy.shape} differ in shape')
            memory.seen_step = seen_step
        else:  # a file written before seen_step: known cells were seen, at an unknown step
            memory.seen_step = np.where(occupancy != -1, 0, -1).astype(np.int32)
    except MemoryFileError:
        raise
    except KeyError as error:
        raise MemoryFileError(f'{path} lacks the field {error}') from None
    except (ValueError, TypeError, IndexError) as error:
        raise MemoryFileError(f'{path} holds a malformed field ({error})') from None
    return memory  # its map_version is new (AgentMemory's are unique): nothing cached is reused
