"""
The simulator node: the true world behind topics and services.

``ros2 run esni_sim sim_node --ros-args --params-file config/sim.yaml``

Publishes ``esni/sim/map`` (true occupancy, latched; again when a door closes or opens),
``esni/pose`` (robot cell centre, latched), ``esni/held`` (what the gripper holds, id 0 for
nothing; latched, after start, each pickup, drop and reset), ``esni/observation`` (after
every step, pickup, drop and change, and once after start and each reset) and
``esni/sim/events`` (what the household changed: ground truth, for viewers and evaluation).
Serves ``esni/sim/move``, ``esni/sim/pickup``, ``esni/sim/drop``, ``esni/sim/reset``,
``esni/sim/change`` (one household event now) and ``esni/sim/ground_truth`` (viewers and
evaluation only). The household (``esni_sim.household``, ``changes.*`` parameters) acts
after every successful move, before the move's observation is taken: the robot sees a
change in view at once. A refused move, pickup or drop answers ``success = false`` with the
world's error code (``esni_core.codes``) and message; an unexpected exception in a service
answers ``INTERNAL`` (ground truth: ``success = false``), never an empty response.
"""

import sys
import threading
from typing import Any, Optional, Union

from esni_core.codes import DropError, MoveError, PickupError
from esni_core.home_io import load_home_cached
from esni_core.knowledge import load_knowledge_base
from esni_interfaces.msg import Object as ObjectMsg, Observation as ObservationMsg
from esni_interfaces.msg import WorldEvent
from esni_interfaces.srv import Change, Drop, GetGroundTruth, Move, Pickup, Reset
from esni_ros.conversions import (cell_to_pose, grid_to_occupancy, map_info, object_to_msg,
                                  to_cell_msg)
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import LATCHED, OBSERVATIONS, WORLD_EVENTS
from esni_sim.conversions import change_to_msg, ground_truth_to_response, observation_to_msg
from esni_sim.household import ChangeConfig, Household
from esni_sim.world import OBJECT_MODES, World, WorldChange
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.parameter import Parameter

PARAMETERS = [
    Param('home', 'paper', 'built-in home name (paper, flat, house) or the path of a home '
          'YAML file', read_only=True),
    Param('seed', 0, 'seed for sampled objects; also used by esni/sim/reset when its seed is -1',
          bounds=(0, 2 ** 31 - 1)),
    Param('sensor_radius', 3.0, 'Euclidean sensing radius [cells], > 0; walls block sight, '
          'furniture does not', bounds=(0.0, 1000.0), read_only=True),
    Param('spawn', Parameter.Type.INTEGER_ARRAY, 'robot start cell [x, y] [cells]; empty: the '
          "home's spawn", read_only=True),
    Param('objects', 'home', 'object placement: from the home file, or sampled from the '
          'knowledge base with `seed`', read_only=True, choices=OBJECT_MODES),
    Param('changes.enabled', False, 'the random household: people move objects and open and '
          'close doors (a changes.script runs whenever given)', read_only=True),
    Param('changes.seed', 0, 'seed of the random household (per step: the same seed and '
          'steps give the same changes)', bounds=(0, 2 ** 31 - 1), read_only=True),
    Param('changes.move_rate', 0.002, 'probability per step that a person moves one random '
          'movable object the robot does not hold', bounds=(0.0, 1.0), read_only=True),
    Param('changes.door_rate', 0.001, 'probability per step that a random door closes or '
          'opens', bounds=(0.0, 1.0), read_only=True),
    Param('changes.reopen_rate', 0.0, 'probability per step that a door the household closed '
          'opens again (0: it toggles only by door_rate)', bounds=(0.0, 1.0), read_only=True),
    Param('changes.tick_period', 0.5, 'while the robot stands still the household goes on: '
          'one random step per this many seconds without a move [s]; 0: only after moves',
          bounds=(0.0, 3600.0), read_only=True),
    Param('changes.anywhere', 0.1, 'probability that a moved object goes to a uniformly '
          'drawn room instead of one drawn by the knowledge-base weights', bounds=(0.0, 1.0),
          read_only=True),
    Param('changes.doors', Parameter.Type.STRING_ARRAY, 'the doors that may change at random '
          '(names as on esni/sim/events, e.g. bedroom|kitchen); empty: all', read_only=True),
    Param('changes.script', Parameter.Type.STRING_ARRAY, "scripted events: 'at step S: move "
          "cup to bedroom', 'at step S: move 4 to 12 7', 'at step S: close door "
          "bedroom|kitchen', 'at step S: open door bedroom|kitchen'", read_only=True),
]


class SimNode(Node):
    """The simulated grid robot and its true world, behind topics and services."""

    def __init__(self, **kwargs: Any):
        super().__init__('sim', **kwargs)
        values = declare_parameters(self, PARAMETERS)
        spawn = values['spawn']
        if spawn is not None and len(spawn) not in (0, 2):
            raise ValueError(f'parameter spawn: {list(spawn)} must be [x, y] or empty')
        radius = values['sensor_radius']
        if isinstance(radius, bool) or not isinstance(radius, (int, float)) or radius <= 0:
            raise ValueError(f'parameter sensor_radius: {radius!r} must be a number of cells > 0')
        self._knowledge_base = load_knowledge_base()
        try:
            home = load_home_cached(values['home'], self._knowledge_base, values['seed'],
                                    values['objects'])
        except ValueError as error:
            raise ValueError(f'parameter home {values["home"]!r}: {error}') from None
        # World names a bad spawn itself ("spawn (0, 0) is a wall in home paper").
        self._world = World(home, self._knowledge_base, float(radius),
                            tuple(spawn) if spawn else None, objects=values['objects'],
                            seed=values['seed'], source=values['home'])
        self._changes = ChangeConfig(
            enabled=values['changes.enabled'], seed=values['changes.seed'],
            move_rate=values['changes.move_rate'], door_rate=values['changes.door_rate'],
            reopen_rate=values['changes.reopen_rate'],
            anywhere=values['changes.anywhere'], doors=tuple(values['changes.doors'] or ()),
            script=tuple(values['changes.script'] or ()))
        # A bad script line or door name stops the node here, naming it.
        self._household = Household(self._world, self._knowledge_base, self._changes)
        # Services may run on several executor threads at once: one lock for the world,
        # held while a call changes it and publishes the result, so topics stay in order.
        self._lock = threading.Lock()
        group = ReentrantCallbackGroup()
        self._map_pub = self.create_publisher(OccupancyGrid, 'esni/sim/map', LATCHED)
        # Latched so that a late subscriber (a viewer, the explorer) knows where the robot is.
        self._pose_pub = self.create_publisher(PoseStamped, 'esni/pose', LATCHED)
        self._observation_pub = self.create_publisher(ObservationMsg, 'esni/observation',
                                                      OBSERVATIONS)
        # The gripper's report: latched, so that a commander started (or restarted) while
        # the robot carries something knows it at once.
        self._held_pub = self.create_publisher(ObjectMsg, 'esni/held', LATCHED)
        # Ground truth of the household's changes: a late viewer still gets the recent ones.
        self._event_pub = self.create_publisher(WorldEvent, 'esni/sim/events', WORLD_EVENTS)
        self.create_service(Move, 'esni/sim/move', self._on_move, callback_group=group)
        self.create_service(Pickup, 'esni/sim/pickup', self._on_pickup, callback_group=group)
        self.create_service(Drop, 'esni/sim/drop', self._on_drop, callback_group=group)
        self.create_service(Reset, 'esni/sim/reset', self._on_reset, callback_group=group)
        self.create_service(GetGroundTruth, 'esni/sim/ground_truth', self._on_ground_truth,
                            callback_group=group)
        self.create_service(Change, 'esni/sim/change', self._on_change, callback_group=group)
        self._moved_since_tick = False
        if self._changes.enabled and values['changes.tick_period'] > 0:
            self.create_timer(values['changes.tick_period'], self._on_tick,
                              callback_group=group)
        with self._lock:
            self._publish_world()
        self.get_logger().info(f'started: {self._summary()}')

    def _on_tick(self) -> None:
        """Let the household go on while the robot stands still (people act in time)."""
        with self._lock:
            if self._moved_since_tick:
                self._moved_since_tick = False
                return
            changes = self._household.tick()
            if changes:
                self._observation_pub.publish(self._observation_msg(self._world.observe()))
                self._publish_changes(changes)

    # --- publishing -----------------------------------------------------------------------

    def _stamp(self):
        return self.get_clock().now().to_msg()

    def _info(self):
        return self._map_info

    def _observation_msg(self, observation) -> ObservationMsg:
        return observation_to_msg(observation, self._info(), self._world.sensor_radius,
                                  self._stamp())

    def _publish_pose(self) -> None:
        home = self._world.home
        self._pose_pub.publish(cell_to_pose(self._world.robot, home.resolution, home.origin,
                                            self._stamp()))

    def _publish_world(self) -> None:
        """Publish map, pose and observation of a new world (call with the lock held)."""
        home = self._world.home
        self._map_info = map_info(home.shape, home.resolution, home.origin)
        # When this world began: a restarted node tells its saved memory's world from a new one.
        self._map_info.map_load_time = self._stamp()
        self._publish_map()
        self._publish_pose()
        self._publish_held()
        self._observation_pub.publish(self._observation_msg(self._world.observe()))

    def _publish_held(self) -> None:
        self._held_pub.publish(object_to_msg(self._world.held))

    def _publish_map(self) -> None:
        truth = self._world.ground_truth()
        self._map_pub.publish(grid_to_occupancy(truth.occupancy, truth.resolution, truth.origin,
                                                self._stamp()))

    def _publish_changes(self, changes: list[WorldChange]) -> None:
        """Publish and log the household's changes (call with the lock held)."""
        for change in changes:
            self._event_pub.publish(change_to_msg(change, self._stamp()))
            how = 'scripted' if change.scripted else 'household'
            self.get_logger().info(f'step {change.step}: {change.text} ({how})')
        if any(change.door is not None for change in changes):
            self._publish_map()
        self._log_notes()

    def _log_notes(self) -> None:
        for note in self._household.take_notes():
            if 'given up' in note:
                self.get_logger().warning(note)
            else:
                self.get_logger().info(note)

    def _summary(self) -> str:
        world = self._world
        changes = self._changes
        household = (f'household on (seed {changes.seed}, move rate {changes.move_rate:g}, '
                     f'door rate {changes.door_rate:g})' if changes.enabled else 'household off')
        return (f'home {world.source or world.home.name} ({world.home.width}x'
                f'{world.home.height}, {len(world.objects)} objects {world.objects_mode}, '
                f'seed {world.seed}, {len(world.doors)} doors), sensor radius '
                f'{world.sensor_radius:g} cells, robot at ({world.robot[0]}, {world.robot[1]}), '
                f'{household}, {len(changes.script)} scripted events')

    def _refused(self, what: str, message: str) -> None:
        if what == 'move':
            # Throttled (rclpy throttles per call site): an agent probing walls can have many
            # moves refused per second.
            self.get_logger().info(f'move refused: {message}', throttle_duration_sec=1.0)
        else:
            self.get_logger().info(f'{what} refused: {message}')

    def _failed(self, what: str, error: Exception) -> str:
        # The node never crashes on input: anything unexpected becomes a refusal.
        self.get_logger().error(f'{what} failed: {type(error).__name__}: {error}')
        return f'internal error in {what}: {type(error).__name__}: {error}'

    # --- services -------------------------------------------------------------------------

    def _on_move(self, request: Move.Request, response: Move.Response) -> Move.Response:
        try:
            with self._lock:
                if request.direction == Move.Request.STAY:
                    response.success = True
                    response.cell = to_cell_msg(self._world.robot)
                    response.observation = self._observation_msg(self._world.observe())
                    return response
                if request.direction > Move.Request.STAY:
                    response.error_code = MoveError.INVALID_DIRECTION
                    response.message = f'unknown direction {request.direction}: use UP=0, ' \
                        'DOWN=1, LEFT=2, RIGHT=3 or STAY=4'
                    self._refused('move', response.message)
                    return response
                result = self._world.move(int(request.direction))
                changes = self._household.after_step() if result.success else []
                self._moved_since_tick |= result.success
                response.success = result.success
                response.error_code = result.code
                response.message = result.message
                response.cell = to_cell_msg(result.cell)
                # After the household's changes: the robot sees at once what changed in view.
                observation = self._world.observe() if changes else result.observation
                response.observation = self._observation_msg(observation)
                if result.success:
                    self._publish_pose()
                    self._observation_pub.publish(response.observation)
                    self._publish_changes(changes)
                    self.get_logger().debug(f'step {result.observation.step}: robot at '
                                            f'{result.cell}', throttle_duration_sec=1.0)
            if not result.success:
                self._refused('move', result.message)
        except Exception as error:  # noqa: B902 (the node must survive any request)
            response.success = False
            response.error_code = MoveError.INTERNAL
            response.message = self._failed('move', error)
        return response

    def _on_pickup(self, request: Pickup.Request, response: Pickup.Response) -> Pickup.Response:
        return self._act('pickup', lambda: self._world.pickup(
            int(request.id) if request.id else request.name), response, PickupError.INTERNAL)

    def _on_drop(self, request: Drop.Request, response: Drop.Response) -> Drop.Response:
        return self._act('drop', lambda: self._world.drop(
            (request.cell.x, request.cell.y) if request.use_cell else None), response,
            DropError.INTERNAL)

    def _act(self, what: str, action, response, internal: Union[PickupError, DropError]):
        """Run a pickup or drop under the lock and fill its response (publishing the view)."""
        try:
            with self._lock:
                result = action()
                response.success = result.success
                response.error_code = result.code
                response.message = result.message
                response.object = object_to_msg(result.object)
                if result.success:
                    self._publish_held()
                    self._observation_pub.publish(self._observation_msg(self._world.observe()))
            if not result.success:
                self._refused(what, result.message)
        except Exception as error:  # noqa: B902 (the node must survive any request)
            response.success = False
            response.error_code = internal
            response.message = self._failed(what, error)
        return response

    def _on_reset(self, request: Reset.Request, response: Reset.Response) -> Reset.Response:
        try:
            seed = int(request.seed)
            if seed == -1:
                seed = int(self.get_parameter('seed').value)
            elif seed < -1:
                response.success = False
                response.message = f'seed {seed} is not accepted: give a seed >= 0, or -1 ' \
                    'for the node parameter'
                self._refused('reset', response.message)
                return response
            home: Optional[str] = request.home.strip() or None
            with self._lock:
                self._world.reset(home, seed)
                response.message = f'reset: {self._summary()}'
                try:  # the script starts again (it may not fit another home)
                    self._household = Household(self._world, self._knowledge_base,
                                                self._changes)
                except ValueError as error:
                    self._household = Household(self._world, self._knowledge_base)
                    response.message += f'; the changes do not fit this home, none will ' \
                        f'happen: {error}'
                self._publish_world()
                response.success = True
            self.get_logger().info(response.message)
        except ValueError as error:
            response.success = False
            response.message = f'reset refused: {error}'
            self.get_logger().warning(response.message)
        except Exception as error:  # noqa: B902
            response.success = False
            response.message = self._failed('reset', error)
        return response

    def _on_change(self, request: Change.Request, response: Change.Response) -> Change.Response:
        try:
            with self._lock:
                result = self._household.apply_result(request.event)
                response.success = result.success
                response.message = result.change.text if result.change else result.message
                if result.change is not None:
                    self._observation_pub.publish(self._observation_msg(self._world.observe()))
                    self._publish_changes([result.change])
            if not result.success:
                self._refused('change', result.message)
        except ValueError as error:
            response.success = False
            response.message = f'change refused: {error}'
            self._refused('change', str(error))
        except Exception as error:  # noqa: B902 (the node must survive any request)
            response.success = False
            response.message = self._failed('change', error)
        return response

    def _on_ground_truth(self, request: GetGroundTruth.Request,
                         response: GetGroundTruth.Response) -> GetGroundTruth.Response:
        try:
            with self._lock:
                truth = self._world.ground_truth()
            return ground_truth_to_response(truth, response, self._stamp())
        except Exception as error:  # noqa: B902 (a refusal that says why, not a crash)
            return GetGroundTruth.Response(success=False,
                                           message=self._failed('ground_truth', error))


def main(args: Optional[list[str]] = None) -> int:
    """Run the simulator node until Ctrl-C; return the exit code."""
    return run_node(lambda: SimNode(), args)


if __name__ == '__main__':
    sys.exit(main())
