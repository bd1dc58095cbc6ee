"""
The explorer node: the `/esni/explore` action, and the agent's map and object memory.

It drives the robot through `/esni/sim/move` with a strategy of ``esni_explorer.strategies``
and publishes what the robot has seen on `/map` and `/esni/objects` (latched). It also
follows every observation the sim publishes, so moves made by others (the navigator) keep
the map and the object memory current. The memory persists across goals; a sim reset
(an observation of a new world, or of step 0 after later ones) clears it. With
``memory_file`` set, the memory is also kept on disk (when it changed: every
``memory_save_period`` and after ``SAVE_EVERY`` observations, after each goal and at
shutdown), and a restarted explorer takes it back if it is of the world the sim still runs
(``esni_explorer.memory_file``); the sim's latched history gives it the views since.
"""

import math
import threading
import time
from typing import Any, Optional

from builtin_interfaces.msg import Time
from esni_core.knowledge import load_knowledge_base
from esni_explorer.exploration import explore, stop_when_seen
from esni_explorer.memory import AgentMemory
from esni_explorer.memory_file import (load_memory, MemoryFileError, save_memory,
                                       saved_world_began, world_identity)
from esni_explorer.ros_world import observation_from_msg, PerceivedObservation, RosWorld, \
    SimUnavailable
from esni_explorer.search import SEARCH_STRATEGIES
from esni_explorer.strategies import DEFAULT_STRATEGY, make_strategy, STRATEGIES
from esni_interfaces.action import Explore
from esni_interfaces.msg import ObjectArray, SectionMap
from esni_interfaces.msg import Observation as ObservationMsg
from esni_ros.conversions import grid_to_occupancy, header, section_map_to_labels, \
    to_object_msg
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import LATCHED, OBSERVATIONS
from nav_msgs.msg import OccupancyGrid
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node

SAVE_EVERY = OBSERVATIONS.depth // 2
"""Observations merged between two saves of ``memory_file`` at most: fewer than the sim's
latched history holds, so a restarted explorer finds every view the file lacks there (with
room for the views it had not yet merged when it died). The time alone is no bound: a fast
exploration makes more than a hundred moves in one ``memory_save_period``."""

PARAMETERS = [
    Param('default_strategy', DEFAULT_STRATEGY, 'strategy for goals that name none',
          choices=STRATEGIES),
    Param('seed', 0, "seed of the strategies' random tie-breaks (per goal)",
          bounds=(0, 2**31 - 1)),
    Param('feedback_rate', 10.0, 'maximum rate of action feedback [Hz]', bounds=(0.1, 1000.0)),
    Param('publish_rate', 5.0, 'maximum rate of /map and /esni/objects while exploring [Hz]',
          bounds=(0.1, 1000.0)),
    Param('move_timeout', 5.0, 'time allowed for one /esni/sim/move call [s]',
          bounds=(0.1, 600.0)),
    Param('sim_wait', 10.0, 'time a goal waits for the sim to appear [s]', bounds=(0.0, 600.0)),
    Param('move_service', 'esni/sim/move', 'the Move service that drives the robot',
          read_only=True),
    Param('memory_file', '', 'where the memory is kept across restarts (.npz, taken back '
          'only for the same sim world); empty: not kept', read_only=True),
    Param('knowledge_base', '', 'knowledge base YAML file for the semantic search; empty: the '
          'one shipped with esni_core', read_only=True),
    Param('memory_save_period', 1.0, 'time between two timed saves of memory_file [s] '
          f'(also saved after {SAVE_EVERY} observations)',
          bounds=(0.01, 3600.0), read_only=True),
]


def _time_msg(stamp_ns: int) -> Time:
    """Return a builtin_interfaces/Time of a stamp [ns] (zero for 0: not said)."""
    return Time(sec=int(stamp_ns) // 10**9, nanosec=int(stamp_ns) % 10**9)


class ExplorerNode(Node):
    """Explores on request and keeps the agent's map and object memory published."""

    def __init__(self, **kwargs: Any):
        super().__init__('explorer', **kwargs)
        self._params = declare_parameters(self, PARAMETERS, on_change=self._on_parameters)
        self._lock = threading.Lock()
        self._memory: Optional[AgentMemory] = None
        self._geometry = (1.0, (0.0, 0.0))  # resolution [m], origin [m], from observations
        self._busy = False        # a goal is accepted or running: one at a time
        self._exploring = False   # the goal's loop owns the memory
        self._published = (None, None)  # (map_version, objects) last published
        self._published_at = -math.inf  # when [monotonic s]
        self._saved_state = None       # (map_version, objects, last step) last saved
        self._saved_at = -math.inf     # when [monotonic s]
        self._unsaved = 0              # observations merged since
        # The newest world known, of the file or of an observation: a memory of an older one
        # (the sim's latched history replayed at start) never replaces it in the file.
        self._newest_world = saved_world_began(self._params['memory_file']) \
            if self._params['memory_file'] else 0
        self._knowledge_base = load_knowledge_base(self._params['knowledge_base'] or None)
        self._sections_msg: Optional[SectionMap] = None  # the latest esni/sections
        self._sections: Optional[tuple[SectionMap, Any]] = None  # it, converted
        group = ReentrantCallbackGroup()
        self._world = RosWorld(self, self._params['move_service'], self._params['move_timeout'],
                               group)
        self._map_pub = self.create_publisher(OccupancyGrid, 'map', LATCHED)
        self._objects_pub = self.create_publisher(ObjectArray, 'esni/objects', LATCHED)
        if self._params['memory_file']:
            self.create_timer(self._params['memory_save_period'], self._on_save_timer,
                              callback_group=group)
        # Observations are merged one at a time, in arrival order: a restarted explorer gets
        # the sim's latched history in one burst, and two threads taking two of them at once
        # could merge the later first, so that the earlier one is dropped as late and its
        # cells are lost. Their own mutually exclusive group keeps the order.
        self.create_subscription(ObservationMsg, 'esni/observation', self._on_observation,
                                 OBSERVATIONS, callback_group=MutuallyExclusiveCallbackGroup())
        self.create_subscription(SectionMap, 'esni/sections', self._on_sections, LATCHED,
                                 callback_group=group)
        self._server = ActionServer(self, Explore, 'esni/explore',
                                    execute_callback=self._execute,
                                    goal_callback=self._on_goal,
                                    cancel_callback=self._on_cancel, callback_group=group)
        self.get_logger().info(f'ready: strategies {", ".join(STRATEGIES)} (default '
                               f'{self._params["default_strategy"]}), searches '
                               f'{", ".join(SEARCH_STRATEGIES)}')

    # --- memory ---------------------------------------------------------------------------

    def _is_stale(self, observation: PerceivedObservation) -> bool:
        """
        Return whether an observation is older than the memory (late topic delivery).

        Each step is counted once: the memory counts a visit only for a step it has not
        seen. An observation of the step already merged is merged again (it is the same
        view, or the view after a pickup or drop, which do not step). An earlier step of the
        memory's own world is stale; of another world it is a sim reset. A sim that does not
        say which world: a step-0 observation after later ones is a reset.
        """
        memory = self._memory
        if memory is None or memory.last_step is None or observation.step >= memory.last_step:
            return False
        if observation.world_began and memory.world_began:
            return observation.world_began == memory.world_began
        return observation.step > 0

    def _remember(self, observation: PerceivedObservation) -> None:
        """Merge an observation into the memory (call with the lock held)."""
        memory = self._memory
        new_shape = memory is None or memory.shape != observation.shape
        if new_shape or observation.world_began not in (0, memory.world_began):
            # A start, or a world the memory is not of: what was saved for it, if anything.
            restored = self._restored(observation)
            if restored is not None:
                self._memory = restored
            elif new_shape:
                self._memory = AgentMemory(observation.shape)
        self._geometry = (observation.resolution, observation.origin)
        if self._is_stale(observation):
            return  # e.g. the sim's latched history, older than a restored memory
        resets = self._memory.resets
        self._memory.update(observation)  # clears itself for another world
        self._unsaved += 1
        if self._memory.resets != resets:
            self.get_logger().info('the sim was reset: memory cleared')

    # --- the memory on disk -----------------------------------------------------------------

    def _restored(self, observation: PerceivedObservation) -> Optional[AgentMemory]:
        """Return the memory saved in ``memory_file`` for the observation's world, or None."""
        path = self._params['memory_file']
        if not path:
            return None
        if not observation.world_began:
            self.get_logger().warning(f'the sim does not say when its world began: {path} is '
                                      'not used', once=True)
            return None
        try:
            memory = load_memory(path, world_identity(observation.shape,
                                                      observation.world_began))
        except FileNotFoundError:
            self.get_logger().info(f'no memory in {path} yet: starting from nothing')
            return None
        except MemoryFileError as error:
            # Another world is the normal case at every new start of the sim: info, no alarm.
            log = self.get_logger().info if 'another world' in str(error) else \
                self.get_logger().warning
            log(f'{error}: starting from nothing')
            return None
        self.get_logger().info(
            f'restored the memory of this world from {path}: {int(memory.known().sum())} '
            f'cells known, {int(memory.visited().sum())} visited, {len(memory.objects)} '
            f'objects, up to step {memory.last_step}')
        return memory

    def _save(self, force: bool = False) -> None:
        """
        Write the memory to ``memory_file`` if it changed (call with the lock held).

        Unless ``force``, only once ``memory_save_period`` has passed or ``SAVE_EVERY``
        observations were merged since the last save; the timer saves what the last
        observations changed.
        """
        path = self._params['memory_file']
        memory = self._memory
        if not path or memory is None or not memory.world_began or \
                memory.world_began < self._newest_world:
            return
        now = time.monotonic()
        if not (force or self._unsaved >= SAVE_EVERY or
                now - self._saved_at >= self._params['memory_save_period']):
            return
        state = (memory.map_version, dict(memory.objects), memory.last_step)
        if state == self._saved_state:
            self._unsaved = 0  # the file is as new as the memory
            return
        try:
            save_memory(memory, path, world_identity(memory.shape, memory.world_began))
        except Exception as error:  # noqa: B902 - a failed save must not stop the explorer
            self.get_logger().error(f'cannot write the memory to {path}: {error}',
                                    throttle_duration_sec=10.0)
            return
        self._saved_state, self._saved_at, self._unsaved = state, now, 0

    def _on_save_timer(self) -> None:
        with self._lock:
            if not self._exploring:  # the goal's loop saves (on_step) while it owns the memory
                self._save()

    def _on_observation(self, msg: ObservationMsg) -> None:
        observation = observation_from_msg(msg)
        with self._lock:
            self._newest_world = max(self._newest_world, observation.world_began)
            if self._is_stale(observation):
                return
            self._world.last = observation
            if self._exploring:
                return  # the goal's loop merges the same observations from its moves
            self._remember(observation)
            self._publish()

    def _publish(self, force: bool = False) -> None:
        """Publish /map and /esni/objects if they changed (call with the lock held)."""
        self._save(force)
        memory = self._memory
        if memory is None:
            return
        state = (memory.map_version, dict(memory.objects))
        if not force and state == self._published:
            return
        now = time.monotonic()
        if not force and self._only_sightings(state) \
                and now - self._published_at < 1.0 / self._params['publish_rate']:
            return  # only sightings refreshed (last_seen): at most publish_rate Hz
        self._published, self._published_at = state, now
        stamp = self.get_clock().now().to_msg()
        resolution, origin = self._geometry
        self._map_pub.publish(grid_to_occupancy(memory.occupancy, resolution, origin, stamp))
        objects = [to_object_msg(o.id, o.name, o.cell, o.movable, o.category,
                                 last_seen_step=o.last_seen_step, gone=o.gone,
                                 last_seen=_time_msg(o.last_seen_ns))
                   for o in sorted(memory.objects.values(), key=lambda o: o.id)]
        self._objects_pub.publish(ObjectArray(header=header(stamp), objects=objects))

    def _only_sightings(self, state: tuple) -> bool:
        """Return whether ``state`` differs from the one published only in last sightings."""
        version, objects = state
        published_version, published = self._published
        return version == published_version and published is not None \
            and objects.keys() == published.keys() \
            and all(obj.same_place(published[key]) for key, obj in objects.items())

    def _on_sections(self, msg: SectionMap) -> None:
        with self._lock:
            self._sections_msg = msg  # converted when a search reads it

    def _current_sections(self) -> Optional[tuple[Any, list[str]]]:
        """Return the latest section map (labels, names), or None (for the semantic search)."""
        with self._lock:
            msg = self._sections_msg
            if msg is None or (self._sections is not None and self._sections[0] is msg):
                return None if msg is None else self._sections[1]
            try:
                value = (section_map_to_labels(msg), list(msg.names))
            except ValueError as error:
                self.get_logger().warning(f'ignored a section map: {error}')
                value = None
            self._sections = (msg, value)
            return value

    # --- the action -------------------------------------------------------------------------

    def _on_goal(self, goal: Explore.Goal) -> GoalResponse:
        with self._lock:
            if self._busy:
                self.get_logger().warning('rejected an Explore goal: another one is running')
                return GoalResponse.REJECT
            self._busy = True
        return GoalResponse.ACCEPT

    def _on_cancel(self, goal_handle) -> CancelResponse:
        self.get_logger().info('cancel requested')
        return CancelResponse.ACCEPT

    def _execute(self, goal_handle) -> Explore.Result:
        try:
            return self._run_goal(goal_handle)
        finally:
            with self._lock:
                self._busy = False

    def _run_goal(self, goal_handle) -> Explore.Result:
        goal = goal_handle.request
        name = goal.strategy.strip() or self._params['default_strategy']
        if goal.max_steps == 0:
            return self._abort(goal_handle, Explore.Result.INVALID_GOAL,
                               'max_steps is 0: give the maximum allowed steps (MAS), > 0')
        targets = [word for word in goal.stop_when_seen if word.strip()]
        if name in SEARCH_STRATEGIES and not targets:
            return self._abort(goal_handle, Explore.Result.INVALID_GOAL,
                               f'strategy {name} searches for objects: give their names or '
                               'categories in stop_when_seen')
        if name not in SEARCH_STRATEGIES:
            try:
                strategy = make_strategy(name, self._params['seed'])
            except ValueError as error:
                return self._abort(goal_handle, Explore.Result.UNKNOWN_STRATEGY, str(error))
        service = self._params['move_service']
        wait = self._params['sim_wait']
        if not self._world.wait_for_sim(wait):
            return self._abort(goal_handle, Explore.Result.SIM_UNAVAILABLE,
                               f'no answer from {service} within {wait:g} s: is sim_node '
                               'running?')
        if name in SEARCH_STRATEGIES:
            radius = self._world.last.sensor_radius or 3.0
            strategy = make_strategy(name, self._params['seed'], wanted=targets,
                                     knowledge_base=self._knowledge_base,
                                     sensor_radius=radius, sections=self._current_sections)
        self.get_logger().info(f'exploring with {name} for at most {goal.max_steps} steps'
                               + (f' or until a {", ".join(targets)} is seen' if targets else ''))
        with self._lock:
            self._exploring = True
            self._remember(self._world.last)
            memory = self._memory
        on_step = self._step_callback(goal_handle)
        started = time.monotonic()
        try:
            outcome = explore(self._world, strategy, goal.max_steps, memory=memory,
                              on_step=on_step, stop=stop_when_seen(targets))
        except SimUnavailable as error:
            return self._abort(goal_handle, Explore.Result.SIM_UNAVAILABLE, str(error))
        except Exception as error:  # noqa: B902 - reported in the result, never a crash
            return self._abort(goal_handle, Explore.Result.MOVE_FAILED,
                               f'exploration failed: {type(error).__name__}: {error}')
        finally:
            with self._lock:
                self._exploring = False
                self._publish(force=True)
        result = Explore.Result(steps=outcome.steps, visited_fraction=outcome.visited_fraction,
                                seen_fraction=outcome.seen_fraction,
                                objects_found=outcome.objects_found, complete=outcome.complete,
                                target_seen=outcome.target_seen)
        summary = (f'{outcome.steps} steps in {time.monotonic() - started:.1f} s, '
                   f'{100 * outcome.visited_fraction:.1f} % visited, '
                   f'{outcome.objects_found} objects')
        if goal_handle.is_cancel_requested:
            goal_handle.canceled()
            result.error_code = Explore.Result.CANCELED
            result.error_msg = f'canceled after {outcome.steps} steps'
            self.get_logger().info(f'canceled: {summary}')
            return result
        for note in getattr(strategy, 'notes', []):
            self.get_logger().info(note)
        goal_handle.succeed()
        self.get_logger().info(f'done: {summary}'
                               + (' (complete)' if outcome.complete else '')
                               + (' (target seen)' if outcome.target_seen else ''))
        return result

    def _step_callback(self, goal_handle):
        """Return explore()'s on_step: feedback and publishing at bounded rates, cancel."""
        last_feedback = last_publish = 0.0
        resets = self._memory.resets if self._memory is not None else 0

        def on_step(step: int, memory: AgentMemory, move_result) -> bool:
            nonlocal last_feedback, last_publish, resets
            if memory.resets != resets:
                resets = memory.resets
                self.get_logger().info('the sim was reset during the goal: memory cleared')
            now = time.monotonic()
            if now - last_feedback >= 1.0 / self._params['feedback_rate']:
                last_feedback = now
                goal_handle.publish_feedback(Explore.Feedback(
                    step=step, visited_fraction=memory.visited_fraction(),
                    seen_fraction=memory.seen_fraction(), objects_found=len(memory.objects)))
            with self._lock:
                self._unsaved += 1
                if now - last_publish >= 1.0 / self._params['publish_rate']:
                    last_publish = now
                    self._publish()  # and saves, when due
                else:
                    self._save()  # due after SAVE_EVERY moves, whatever the publish rate
            return goal_handle.is_cancel_requested
        return on_step

    def _abort(self, goal_handle, code: int, message: str) -> Explore.Result:
        self.get_logger().error(f'Explore goal aborted: {message}')
        goal_handle.abort()
        return Explore.Result(error_code=code, error_msg=message)

    # --- live parameters --------------------------------------------------------------------

    def _on_parameters(self, values: dict[str, Any]) -> None:
        """Take changed values (esni_ros.parameters has checked them)."""
        self._params.update(values)
        if 'move_timeout' in values:
            self._world.timeout = values['move_timeout']

    # --- shutdown -------------------------------------------------------------------------

    def destroy_node(self) -> None:
        """Save the memory a last time (unless a goal's loop still owns it), then destroy."""
        with self._lock:
            if not self._exploring:
                self._save(force=True)
        super().destroy_node()


def main(args: Optional[list[str]] = None) -> int:
    """Run the explorer node until Ctrl-C."""
    return run_node(ExplorerNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
