"""
A client of the running ESNI graph for scripts: explore, wait for sections, follow the robot.

``esni demo`` drives the robot with it through the public interfaces only (the Explore
action, the latched topics), so what it does a ROS user can do from any node.
"""

import threading
import time
from typing import Callable, Optional

from esni_core.grid import Cell
from esni_interfaces.action import Explore
from esni_interfaces.msg import ObjectArray, Observation, SectionGraph, SectionMap
from esni_ros.actions import ActionClient
from esni_ros.conversions import from_cell_msg, occupancy_to_grid, section_map_to_labels
from esni_ros.qos import LATCHED, OBSERVATIONS
from nav_msgs.msg import OccupancyGrid
import numpy as np
from rclpy.node import Node


class RobotClient:
    """Keeps the latest map, sections, graph, objects and the robot's trajectory."""

    def __init__(self, node: Node):
        self.node = node
        self._lock = threading.Lock()
        self.map: Optional[OccupancyGrid] = None
        self.sections: Optional[SectionMap] = None
        self.graph: Optional[SectionGraph] = None
        self.objects: Optional[ObjectArray] = None
        self._trajectory: list[Cell] = []
        self._explore = ActionClient(node, Explore, 'esni/explore')
        node.create_subscription(OccupancyGrid, 'map', self._on_map, LATCHED)
        node.create_subscription(SectionMap, 'esni/sections', self._on_sections, LATCHED)
        node.create_subscription(SectionGraph, 'esni/section_graph', self._on_graph, LATCHED)
        node.create_subscription(ObjectArray, 'esni/objects', self._on_objects, LATCHED)
        # Every step's observation names the robot's cell: the latched pose (depth 1) can skip.
        node.create_subscription(Observation, 'esni/observation', self._on_observation,
                                 OBSERVATIONS)

    def explore(self, max_steps: int, strategy: str,
                on_feedback: Callable[[Explore.Feedback], None],
                timeout: float = 600.0) -> Explore.Result:
        """
        Run one Explore goal to its end; the node must be spinning in another thread.

        :raises RuntimeError: if the explorer is not there, rejects the goal or times out.
        """
        if not self._explore.wait_for_server(timeout_sec=30.0):
            raise RuntimeError('no /esni/explore action server (is explorer_node running?)')
        goal = Explore.Goal(max_steps=max_steps, strategy=strategy)
        handle = _wait(self._explore.send_goal_async(
            goal, feedback_callback=lambda msg: on_feedback(msg.feedback)), 30.0, 'goal answer')
        if not handle.accepted:
            raise RuntimeError(f'the explorer rejected the goal (max_steps {max_steps}, '
                               f'strategy {strategy})')
        return _wait(handle.get_result_async(), timeout, 'exploration result').result

    def wait_for_sections(self, timeout: float) -> SectionMap:
        """
        Wait for a section map computed from the current /map (same stamp).

        :raises RuntimeError: naming what is missing after ``timeout`` s.
        """
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self._lock:
                if self.map is not None and self.sections is not None and \
                        self.sections.header.stamp == self.map.header.stamp and \
                        self.graph is not None and \
                        self.graph.header.stamp == self.map.header.stamp:
                    return self.sections
            time.sleep(0.1)
        raise RuntimeError(f'no /esni/sections and /esni/section_graph for the current /map '
                           f'within {timeout:.0f} s (is segmentation_node running?)')

    def occupancy(self) -> np.ndarray:
        """Return the current /map as an int8 array (``[y, x]``)."""
        with self._lock:
            return occupancy_to_grid(self.map)

    def labels(self) -> np.ndarray:
        """Return the current section labels as an int16 array (``[y, x]``)."""
        with self._lock:
            return section_map_to_labels(self.sections)

    def remembered_objects(self) -> list[tuple[str, Cell, bool]]:
        """Return ``(name, cell, movable)`` of every remembered object."""
        with self._lock:
            objects = self.objects.objects if self.objects else []
            return [(o.name, from_cell_msg(o.cell), o.movable) for o in objects]

    def boundary_points(self) -> list[Cell]:
        """Return every boundary point of the current section graph."""
        with self._lock:
            edges = self.graph.edges if self.graph else []
            return [from_cell_msg(c) for e in edges for c in (*e.boundary_a, *e.boundary_b)]

    def take_trajectory(self) -> list[Cell]:
        """Return the cells visited since the last call and start a new trajectory."""
        with self._lock:
            cells, self._trajectory = self._trajectory, self._trajectory[-1:]
            return cells

    def _on_map(self, msg: OccupancyGrid) -> None:
        with self._lock:
            self.map = msg

    def _on_sections(self, msg: SectionMap) -> None:
        with self._lock:
            self.sections = msg

    def _on_graph(self, msg: SectionGraph) -> None:
        with self._lock:
            self.graph = msg

    def _on_objects(self, msg: ObjectArray) -> None:
        with self._lock:
            self.objects = msg

    def _on_observation(self, msg: Observation) -> None:
        cell = from_cell_msg(msg.robot)
        with self._lock:
            if not self._trajectory or self._trajectory[-1] != cell:
                self._trajectory.append(cell)


def _wait(future, timeout: float, what: str):
    deadline = time.monotonic() + timeout
    while not future.done():
        if time.monotonic() > deadline:
            raise RuntimeError(f'no {what} within {timeout:.0f} s')
        time.sleep(0.02)
    return future.result()
