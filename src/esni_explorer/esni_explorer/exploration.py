"""
Run a strategy against a world until it is done, out of steps or told to stop.

Pure Python, no rclpy. ``world`` is anything with ``observe() -> Observation`` and
``move(direction) -> MoveResult`` (``esni_sim.world.World``, or the explorer node's client of
``/esni/sim/move``).
"""

from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Optional

from esni_core.grid import Cell, step as step_cell
from esni_explorer.memory import AgentMemory
from esni_explorer.strategies import Strategy


@dataclass
class ExplorationResult:
    """
    The outcome of one exploration run.

    ``steps`` counts the moves asked of the world (with a sensing radius >= 1 no strategy asks
    for a refused move, so it equals the world's successful steps). ``trajectory`` holds the
    robot's cell before the first move and after every move (``steps + 1`` cells). The
    fractions are the agent's view (``AgentMemory.visited_fraction()`` / ``seen_fraction()``).
    """

    steps: int
    visited_fraction: float
    seen_fraction: float
    objects_found: int
    complete: bool
    target_seen: bool
    trajectory: list[Cell]
    memory: AgentMemory
    stopped: bool = False          # ended because ``stop`` returned True
    refused: int = 0               # moves the world refused
    messages: list[str] = field(default_factory=list)  # the refusals' messages


def stop_when_seen(names: Iterable[str]) -> Optional[Callable[[AgentMemory], bool]]:
    """
    Return a stop test: true once an object of one of these names or categories is known.

    An object marked gone (seen missing from where it was) does not count: the robot does
    not know where it is.

    :returns: None when ``names`` holds no name (no early stop).
    """
    wanted = [n for n in names if str(n).strip()]
    if not wanted:
        return None
    return lambda memory: bool(memory.objects_named(wanted, include_gone=False))


def explore(world: Any, strategy: Strategy, max_steps: int,
            memory: Optional[AgentMemory] = None,
            on_step: Optional[Callable[[int, AgentMemory, Any], Any]] = None,
            stop: Optional[Callable[[AgentMemory], bool]] = None) -> ExplorationResult:
    """
    Explore ``world`` with ``strategy`` for at most ``max_steps`` moves.

    :param world: has ``observe()`` and ``move(direction)`` (see the module docstring).
    :param strategy: from ``make_strategy``; it keeps its random state across calls.
    :param max_steps: the maximum allowed steps, MAS [steps], >= 0.
    :param memory: the agent's memory to extend (kept across runs); None for a new one.
    :param on_step: called as ``on_step(step, memory, move_result)`` after every move (and
        once with ``step`` 0 and ``move_result`` None after the first observation); a true
        return value stops the run like ``stop``.
    :param stop: called before every move; a true return value ends the run early.
    :returns: the result; ``complete`` is the strategy's own test at the end.
    :raises ValueError: if ``max_steps`` is negative.
    """
    if max_steps < 0:
        raise ValueError(f'max_steps must be >= 0, got {max_steps}')
    observation = world.observe()
    if memory is None:
        memory = AgentMemory(observation.shape)
    memory.update(observation)
    robot = (int(observation.robot[0]), int(observation.robot[1]))
    trajectory = [robot]
    steps = refused = 0
    messages: list[str] = []
    stopped = False
    if on_step is not None and on_step(0, memory, None):
        stopped = True
    while not stopped and steps < max_steps:
        if stop is not None and stop(memory):
            stopped = True
            break
        direction = strategy.next_move(memory, robot)
        if direction is None:
            break
        result = world.move(direction)
        steps += 1
        memory.update(result.observation)
        if not result.success:
            refused += 1
            messages.append(result.message)
            memory.mark_blocked(step_cell(robot, direction))
        robot = (int(result.cell[0]), int(result.cell[1]))
        trajectory.append(robot)
        if on_step is not None and on_step(steps, memory, result):
            stopped = True
    target_seen = bool(stop(memory)) if stop is not None else False
    return ExplorationResult(
        steps=steps, visited_fraction=memory.visited_fraction(),
        seen_fraction=memory.seen_fraction(), objects_found=len(memory.objects),
        complete=strategy.is_complete(memory, robot), target_seen=target_seen,
        trajectory=trajectory, memory=memory, stopped=stopped, refused=refused,
        messages=messages)
