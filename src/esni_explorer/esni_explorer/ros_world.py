"""
The explorer's view of the simulated robot over ROS: `/esni/sim/move` as a World.

``explore()`` drives anything with ``observe()`` and ``move(direction)``; this class gives
it exactly that on top of the Move service, whose response carries the observation made
after the move. Observation messages become plain data that ``AgentMemory`` reads.
"""

from dataclasses import dataclass
from typing import Optional

from esni_core.grid import Cell, Direction
from esni_explorer.memory import RememberedObject
from esni_interfaces.msg import Observation as ObservationMsg
from esni_interfaces.srv import Move
from esni_ros.conversions import from_cell_msg, map_origin
from esni_ros.services import call_with_timeout, wait_for_sim
import numpy as np
from rclpy.node import Node


class SimUnavailable(RuntimeError):
    """The Move service did not answer: the sim is not running or not responding."""


@dataclass
class PerceivedObservation:
    """An Observation message as the agent's memory reads it."""

    step: int
    robot: Cell
    shape: tuple[int, int]
    resolution: float
    origin: tuple[float, float]
    free_cells: np.ndarray       # (N, 2) of x, y
    occupied_cells: np.ndarray   # (M, 2) of x, y
    objects: list[RememberedObject]
    world_began: int = 0         # when the sim's world began [ns]; 0: the sim does not say
    stamp_ns: int = 0            # when the view was made (header.stamp) [ns]; 0: not said
    sensor_radius: float = 0.0   # the robot's sensing radius [cells]; 0: not said


@dataclass
class MoveOutcome:
    """What ``explore()`` needs of one move."""

    success: bool
    message: str
    cell: Cell
    observation: PerceivedObservation


def observation_from_msg(msg: ObservationMsg) -> PerceivedObservation:
    """Return the plain-data form of an Observation message."""
    def cells(cell_msgs) -> np.ndarray:
        return np.array([(c.x, c.y) for c in cell_msgs], dtype=np.int64).reshape(-1, 2)
    return PerceivedObservation(
        step=int(msg.step), robot=from_cell_msg(msg.robot),
        shape=(int(msg.info.height), int(msg.info.width)), resolution=msg.info.resolution,
        origin=map_origin(msg.info), free_cells=cells(msg.free_cells),
        occupied_cells=cells(msg.occupied_cells),
        objects=[RememberedObject(int(o.id), o.name, from_cell_msg(o.cell), bool(o.movable),
                                  o.category) for o in msg.objects],
        world_began=msg.info.map_load_time.sec * 10**9 + msg.info.map_load_time.nanosec,
        stamp_ns=msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec,
        sensor_radius=float(msg.sensor_radius))


class RosWorld:
    """``observe()`` / ``move()`` through the sim's Move service."""

    def __init__(self, node: Node, service: str, timeout: float, callback_group=None):
        self._client = node.create_client(Move, service, callback_group=callback_group)
        self._service = service
        self.timeout = timeout  # [s] per Move call; the node updates it live
        self.last: Optional[PerceivedObservation] = None

    def wait_for_sim(self, timeout: float) -> bool:
        """
        Return whether the sim answered a STAY (no step) within ``timeout`` s.

        An answered STAY shows that answers reach this client (see ``esni_ros.services``),
        and it gives the current view.
        """
        response = wait_for_sim(self._client, timeout, attempt_timeout=min(self.timeout, 1.0))
        if response is None:
            return False
        self.last = observation_from_msg(response.observation)
        return True

    def observe(self) -> PerceivedObservation:
        """
        Return what the robot sees now: the latest observation, from a move or the topic.

        :raises SimUnavailable: if no observation has arrived yet.
        """
        if self.last is None:
            raise SimUnavailable('no observation from the sim yet')
        return self.last

    def move(self, direction: Direction) -> MoveOutcome:
        """
        Ask the sim for one step.

        :raises SimUnavailable: if the service does not answer within the timeout.
        """
        response = call_with_timeout(self._client, Move.Request(direction=int(direction)),
                                     self.timeout)
        if response is None:
            raise SimUnavailable(f'{self._service} did not answer within {self.timeout:g} s')
        self.last = observation_from_msg(response.observation)
        return MoveOutcome(response.success, response.message, from_cell_msg(response.cell),
                           self.last)
