"""
Check the experiment's direct runs against the real nodes, step for step.

``./esni experiment exploration --through-ros N`` starts ``sim_node`` and ``explorer_node``
as processes on a private ROS domain, and for N trials of every strategy and a few MAS
values: sets the explorer's ``seed`` to the trial's, resets the sim, sends an Explore goal
with ``max_steps = MAS`` and records the robot's cell after every step from
``/esni/observation``. The trajectory must equal the first MAS steps of the direct run.
"""

import os
import sys
import time
from typing import Callable, Sequence

from esni_core.grid import Cell
from esni_ros.testing import claim_domain_id, ClientNode, NodeProcess


def _known_cells(msg) -> int:
    cells = {(c.x, c.y) for c in msg.free_cells} | {(c.x, c.y) for c in msg.occupied_cells}
    return len(cells | {(msg.robot.x, msg.robot.y)})


class _Session(ClientNode):
    """A client node in its own context: action, reset, parameters, observations, /map."""

    def __init__(self):
        from esni_ros.actions import ActionClient
        from esni_interfaces.action import Explore
        from esni_interfaces.msg import Observation
        from esni_interfaces.srv import Reset
        from esni_ros.qos import LATCHED, OBSERVATIONS
        from nav_msgs.msg import OccupancyGrid
        from rcl_interfaces.srv import SetParameters
        super().__init__('exploration_ros_check')
        self.action = ActionClient(self.node, Explore, 'esni/explore')
        self.reset_client = self.node.create_client(Reset, 'esni/sim/reset')
        self.param_client = self.node.create_client(SetParameters, 'explorer/set_parameters')
        self.observations = []
        self.maps = []
        self.node.create_subscription(Observation, 'esni/observation', self.observations.append,
                                      OBSERVATIONS)
        self.node.create_subscription(OccupancyGrid, 'map', self.maps.append, LATCHED)

    def spin_until(self, predicate: Callable[[], bool], timeout: float, what: str,
                   processes=()) -> None:
        deadline = time.monotonic() + timeout
        while not predicate():
            for process in processes:
                if not process.alive():
                    raise RuntimeError(f'{process.command[2]} exited:\n{process.output()}')
            if time.monotonic() > deadline:
                raise TimeoutError(f'{what} not reached within {timeout:.0f} s')
            self.spin()

    def call(self, client, request, what: str, processes=()):
        self.spin_until(client.service_is_ready, 60, what, processes)
        future = client.call_async(request)
        self.spin_until(future.done, 30, f'{what} answer', processes)
        return future.result()


def ros_trajectory(session: _Session, processes, strategy: str, seed: int,
                   max_steps: int) -> tuple[list[Cell], object]:
    """Run one Explore goal from a fresh sim; return the robot's cells and the result."""
    from esni_interfaces.action import Explore
    from esni_interfaces.srv import Reset
    from esni_ros.conversions import occupancy_to_grid
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    value = ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=int(seed))
    answer = session.call(session.param_client, SetParameters.Request(
        parameters=[Parameter(name='seed', value=value)]), 'explorer/set_parameters', processes)
    if not answer.results[0].successful:
        raise RuntimeError(f'explorer refused seed {seed}: {answer.results[0].reason}')
    count = len(session.observations)
    answer = session.call(session.reset_client, Reset.Request(home='', seed=-1),
                          'esni/sim/reset', processes)
    if not answer.success:
        raise RuntimeError(f'sim reset failed: {answer.message}')
    session.spin_until(lambda: any(o.step == 0 for o in session.observations[count:]), 30,
                       'the step-0 observation after the reset', processes)
    first = next(i for i in range(count, len(session.observations))
                 if session.observations[i].step == 0)
    expected = _known_cells(session.observations[first])
    # The explorer has cleared its memory once its latched map shows just the first view.
    session.spin_until(lambda: session.maps and int(
        (occupancy_to_grid(session.maps[-1]) != -1).sum()) == expected, 30,
        "the explorer's map after the reset", processes)
    session.spin_until(session.action.server_is_ready, 60, 'the Explore action', processes)
    sent = session.action.send_goal_async(Explore.Goal(max_steps=max_steps, strategy=strategy))
    session.spin_until(sent.done, 30, 'the goal response', processes)
    handle = sent.result()
    if not handle.accepted:
        raise RuntimeError('the Explore goal was rejected')
    result_future = handle.get_result_async()
    session.spin_until(result_future.done, 600, 'the Explore result', processes)
    result = result_future.result().result
    if result.error_code:
        raise RuntimeError(f'the Explore goal failed: {result.error_msg}')
    session.spin_until(lambda: any(o.step == result.steps
                                   for o in session.observations[first:]),
                       30, 'the last observation', processes)
    by_step = {}
    for observation in session.observations[first:]:
        by_step.setdefault(int(observation.step), (observation.robot.x, observation.robot.y))
    cells = [by_step[step] for step in range(result.steps + 1) if step in by_step]
    return cells, result


def check_through_ros(home: str, strategies: Sequence[str], trials: int,
                      mas_values: Sequence[int], sensor_radius: float, runs: dict,
                      log: Callable[[str], None] = print) -> bool:
    """Return whether every ROS run matched its direct run (printing one line per run)."""
    claim_domain_id()
    log(f'through ROS: sim_node + explorer_node on ROS_DOMAIN_ID {os.environ["ROS_DOMAIN_ID"]}'
        f', {trials} trial(s) x MAS {", ".join(map(str, mas_values))} per strategy')
    sim = NodeProcess([sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p',
                       f'home:={home}', '-p', f'sensor_radius:={float(sensor_radius)}'])
    # A correctness check, not a timing one: a loaded machine may stall a move for seconds.
    explorer = NodeProcess([sys.executable, '-m', 'esni_explorer.explorer_node', '--ros-args',
                            '-p', 'feedback_rate:=1.0', '-p', 'move_timeout:=60.0'])
    processes = (sim, explorer)
    session = None
    ok = True
    try:
        session = _Session()
        for name in strategies:
            for trial in range(trials):
                direct = runs[name][trial].result.trajectory
                for mas in mas_values:
                    started = time.monotonic()
                    cells, result = ros_trajectory(session, processes, name, trial, mas)
                    want = direct[:mas + 1]
                    same = cells == want and result.steps == len(want) - 1
                    ok &= same
                    where = ''
                    if not same:
                        first = next((i for i, (a, b) in enumerate(zip(cells, want)) if a != b),
                                     min(len(cells), len(want)))
                        where = (f' - first difference at step {first}: ROS '
                                 f'{cells[first] if first < len(cells) else None}, direct '
                                 f'{want[first] if first < len(want) else None}')
                    log(f'  {name:<18} trial {trial:>2} MAS {mas:>5}: {result.steps:>5} steps '
                        f'{"match" if same else "MISMATCH"} ({time.monotonic() - started:.1f} s)'
                        + where)
    except (RuntimeError, TimeoutError) as error:
        log(f'through ROS: failed: {error}')
        ok = False
    finally:
        if session is not None:
            session.close()
        for process in (explorer, sim):
            process.stop()
    log('through ROS: every run matches the direct run step for step' if ok
        else 'through ROS: MISMATCH (see above)')
    return ok
