"""
The segmentation node: sections and the section graph of the agent's map.

``ros2 run esni_segmentation segmentation_node --ros-args --params-file config/segmentation.yaml``

Subscribes ``map`` (nav_msgs/OccupancyGrid) and ``esni/objects`` (esni_interfaces/ObjectArray),
both latched; publishes ``esni/sections`` (esni_interfaces/SectionMap, with the method's
confidence per section when it gives one) and ``esni/section_graph``
(esni_interfaces/SectionGraph), both latched. A new map, new objects
or a parameter change marks the result dirty; a timer at ``max_rate`` Hz recomputes only
when dirty, so a burst of map updates costs at most ``max_rate`` segmentations a second.
"""

import sys
import threading
import time
from typing import Any, Optional

from esni_core.agent_view import KnownObject
from esni_core.knowledge import load_knowledge_base
from esni_core.room_geometry import DEFAULT_MIN_CORE, DEFAULT_MIN_ROOM_SIZE
from esni_interfaces.msg import ObjectArray, SectionGraph, SectionMap
from esni_ros.conversions import (graph_to_msg, labels_to_section_map, object_from_msg,
                                  occupancy_to_grid)
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import LATCHED
from esni_segmentation.graph import section_graph
from esni_segmentation.joint import DEFAULT_MIN_PART_M2
from esni_segmentation.rooms import EMPTY_ROOMS
from esni_segmentation.segmentation import METHODS, segment, Segmentation
from nav_msgs.msg import OccupancyGrid
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

PARAMETERS = [
    Param('method', 'joint', 'segmentation method: joint (rooms split where open-plan and '
          'named for the whole home at once), rooms (geometric rooms, each named on its own) '
          "or voting (the paper's histogram voting)", choices=METHODS),
    Param('voting.discount', 10.0, 'N: an object whose straight line to a cell crosses a wall '
          'votes weight / (N d^2) instead of weight / d^2 [1]', bounds=(1.0, 1.0e6)),
    Param('voting.sight_range', 64.0, 'longest line of sight for the discount and key objects '
          '[cells]; 0 = unlimited', bounds=(0.0, 1.0e5)),
    Param('rooms.min_room_size', DEFAULT_MIN_ROOM_SIZE, 'rooms smaller than this merge into '
          'the neighbour they share the longest border with [cells]', bounds=(1, 10 ** 7)),
    Param('rooms.min_core', DEFAULT_MIN_CORE, 'a distance-transform part smaller than this '
          'is not a room of its own [cells]', bounds=(1, 10 ** 7)),
    Param('rooms.empty_rooms', 'vote', 'rooms method: a room without objects: vote (the '
          'voting majority inside it) or none (unlabelled)', choices=EMPTY_ROOMS),
    Param('joint.split', True, 'joint method: split a room that holds two sections with no '
          'wall between them (an open-plan kitchen and living room)'),
    Param('joint.min_part_m2', DEFAULT_MIN_PART_M2, 'joint method: the smallest part a room '
          'is split into [m^2]', bounds=(0.01, 1.0e4)),
    Param('max_rate', 2.0, 'most recomputations per second [Hz]', bounds=(0.01, 100.0)),
]


class SegmentationNode(Node):
    """Segment the agent's map into sections whenever the map or the objects change."""

    def __init__(self, **kwargs: Any):
        super().__init__('segmentation', **kwargs)
        self._values = declare_parameters(self, PARAMETERS, on_change=self._on_parameters)
        self._knowledge_base = load_knowledge_base()
        # Inputs arrive on the subscription group while the timer group computes: one lock
        # for the inputs and the dirty flag.
        self._lock = threading.Lock()
        self._map: Optional[OccupancyGrid] = None
        self._objects: list[KnownObject] = []
        self._dirty = False
        self.recomputes = 0       # number of segmentations published (tests, diagnostics)
        # The last result: joint keeps the rooms' names unless the evidence changes them.
        self._last: Optional[Segmentation] = None
        self.last_error = ''
        inputs = MutuallyExclusiveCallbackGroup()
        self._compute_group = MutuallyExclusiveCallbackGroup()
        self._sections_pub = self.create_publisher(SectionMap, 'esni/sections', LATCHED)
        self._graph_pub = self.create_publisher(SectionGraph, 'esni/section_graph', LATCHED)
        self.create_subscription(OccupancyGrid, 'map', self._on_map, LATCHED,
                                 callback_group=inputs)
        self.create_subscription(ObjectArray, 'esni/objects', self._on_objects, LATCHED,
                                 callback_group=inputs)
        self._timer = self._make_timer()
        self.get_logger().info(f'started: method {self._values["method"]}, at most '
                               f'{self._values["max_rate"]:g} recomputations/s')

    # --- parameters -----------------------------------------------------------------------

    def _on_parameters(self, values: dict[str, Any]) -> None:
        """Take changed values (esni_ros.parameters has checked them) and recompute."""
        with self._lock:
            rate_changed = values.get('max_rate', self._values['max_rate']) != \
                self._values['max_rate']
            self._values.update(values)
            self._dirty = self._map is not None
        if rate_changed:
            self._timer.timer_period_ns = int(1e9 / self._values['max_rate'])

    def _make_timer(self):
        return self.create_timer(1.0 / self._values['max_rate'], self._on_timer,
                                 callback_group=self._compute_group)

    def params(self) -> dict[str, Any]:
        """Return the keyword parameters of the current method for ``segment``."""
        values = self._values
        geometry = {'min_room_size': values['rooms.min_room_size'],
                    'min_core': values['rooms.min_core']}
        if values['method'] == 'joint':
            return {**geometry, 'split': values['joint.split'],
                    'min_part_m2': values['joint.min_part_m2'], 'previous': self._last}
        params = {'discount': values['voting.discount'],
                  'sight_range': values['voting.sight_range']}
        if values['method'] == 'rooms':
            params.update(geometry, empty_rooms=values['rooms.empty_rooms'])
        return params

    # --- inputs ---------------------------------------------------------------------------

    def _on_map(self, msg: OccupancyGrid) -> None:
        with self._lock:
            if self._map is not None and not _same_grid(self._map.info, msg.info):
                self._last = None   # another map (a reset, a new home): nothing to keep
            self._map = msg
            self._dirty = True

    def _on_objects(self, msg: ObjectArray) -> None:
        objects = [object_from_msg(obj) for obj in msg.objects]
        with self._lock:
            self._objects = objects
            self._dirty = self._map is not None or self._dirty

    # --- computing ------------------------------------------------------------------------

    def _on_timer(self) -> None:
        with self._lock:
            if not self._dirty or self._map is None:
                return
            self._dirty = False
            map_msg, objects = self._map, list(self._objects)
            method, params = self._values['method'], self.params()
        start = time.perf_counter()
        try:
            occupancy = occupancy_to_grid(map_msg)
            # Objects off this map belong to another one (a reset in flight): left out.
            height, width = occupancy.shape
            kept = [o for o in objects if 0 <= o.cell[0] < width and 0 <= o.cell[1] < height]
            result = segment(method, occupancy, kept, self._knowledge_base,
                             resolution=map_msg.info.resolution, **params)
        except ValueError as error:
            self.last_error = str(error)
            self.get_logger().error(f'cannot segment: {error}', throttle_duration_sec=5.0)
            return
        with self._lock:
            if self._map is not None and _same_grid(self._map.info, map_msg.info):
                self._last = result if result.method == 'joint' else None
        stamp = map_msg.header.stamp
        self._sections_pub.publish(labels_to_section_map(result.labels, result.names,
                                                         map_msg.info, method, stamp,
                                                         result.confidence))
        self._graph_pub.publish(graph_to_msg(section_graph(result.labels, result.names),
                                             result.names, stamp))
        seconds = time.perf_counter() - start
        self.recomputes += 1
        self.get_logger().info(
            f'{method}: {len(result.names)} sections ({", ".join(result.names) or "none"}) '
            f'from {len(kept)} objects on {width}x{height} in {1000 * seconds:.1f} ms',
            throttle_duration_sec=2.0)


def _same_grid(a, b) -> bool:
    """Return whether two nav_msgs/MapMetaData describe the same grid (size, cell, origin)."""
    return (a.width, a.height, a.resolution, a.origin.position.x, a.origin.position.y) == \
        (b.width, b.height, b.resolution, b.origin.position.x, b.origin.position.y)


def main(args: Optional[list[str]] = None) -> int:
    """Run the segmentation node until Ctrl-C."""
    return run_node(lambda: SegmentationNode(), args)


if __name__ == '__main__':
    sys.exit(main())
