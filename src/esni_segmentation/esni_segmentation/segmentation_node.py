"""
The segmentation node: sections and the section graph of the agent's map.

``ros2 run esni_segmentation segmentation_node --ros-args --params-file config/segmentation.yaml``

Subscribes ``map`` (nav_msgs/OccupancyGrid) and ``esni/objects`` (esni_interfaces/ObjectArray),
both latched; publishes ``esni/sections`` (esni_interfaces/SectionMap, with the method's
confidence per section when it gives one) and ``esni/section_graph``
(esni_interfaces/SectionGraph), both latched. A new map, new objects
or a parameter change marks the result dirty; a timer at ``max_rate`` Hz recomputes only
when dirty, so a burst of map updates costs at most ``max_rate`` segmentations a second.

Serves ``esni/correct_sections`` (esni_interfaces/CorrectSections): the person renames,
merges and splits rooms; the corrections (``esni_segmentation.corrections``) are applied to
every result published, kept in ``corrections_file`` and published again at once.
"""

import pathlib
import sys
import threading
import time
from typing import Any, Optional

from esni_core.agent_view import KnownObject
from esni_core.codes import CorrectAction, CorrectError
from esni_core.knowledge import load_knowledge_base
from esni_core.room_geometry import DEFAULT_MIN_CORE, DEFAULT_MIN_ROOM_SIZE
from esni_interfaces.msg import ObjectArray, SectionGraph, SectionMap
from esni_interfaces.srv import CorrectSections
from esni_ros.codes import to_code
from esni_ros.conversions import (graph_to_msg, labels_to_section_map, map_origin,
                                  object_from_msg, occupancy_to_grid)
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import LATCHED
from esni_segmentation import corrections as fixes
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
    Param('corrections_file', '', "the person's room map corrections (YAML), read at start "
          'and written after each change; empty: not kept', read_only=True),
]
# The action names of CorrectSections in esni_segmentation.corrections.
_ACTIONS = {CorrectAction.RENAME: fixes.RENAME, CorrectAction.MERGE: fixes.MERGE,
            CorrectAction.SPLIT: fixes.SPLIT}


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
        # The last result before corrections and the map it is of, so that a correction
        # is published at once, without segmenting again.
        self._raw: Optional[tuple[Segmentation, OccupancyGrid]] = None
        self._sections = list(self._knowledge_base.sections)
        self._file = pathlib.Path(self._values['corrections_file']) \
            if self._values['corrections_file'] else None
        self.corrections = self._load_corrections()
        self._waiting: list[str] = []  # why each correction waits ('' applied), as last logged
        inputs = MutuallyExclusiveCallbackGroup()
        self._compute_group = MutuallyExclusiveCallbackGroup()
        self._sections_pub = self.create_publisher(SectionMap, 'esni/sections', LATCHED)
        self._graph_pub = self.create_publisher(SectionGraph, 'esni/section_graph', LATCHED)
        self.create_subscription(OccupancyGrid, 'map', self._on_map, LATCHED,
                                 callback_group=inputs)
        self.create_subscription(ObjectArray, 'esni/objects', self._on_objects, LATCHED,
                                 callback_group=inputs)
        self._timer = self._make_timer()
        # The compute group: a correction never interleaves with a recomputation, so the
        # latched result is always of the corrections in force.
        self.create_service(CorrectSections, 'esni/correct_sections', self._on_correct,
                            callback_group=self._compute_group)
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
        self._raw = (result, map_msg)
        result = self._publish()
        seconds = time.perf_counter() - start
        self.recomputes += 1
        self.get_logger().info(
            f'{method}: {len(result.names)} sections ({", ".join(result.names) or "none"}) '
            f'from {len(kept)} objects on {width}x{height} in {1000 * seconds:.1f} ms',
            throttle_duration_sec=2.0)

    def _publish(self) -> Segmentation:
        """Publish the last result with the corrections applied; return what was published."""
        raw, map_msg = self._raw
        applied = self._corrected()
        result = applied.segmentation
        stamp = map_msg.header.stamp
        self._sections_pub.publish(labels_to_section_map(result.labels, result.names,
                                                         map_msg.info, raw.method, stamp,
                                                         result.confidence,
                                                         result.given_names))
        self._graph_pub.publish(graph_to_msg(section_graph(result.labels, result.names),
                                             result.names, stamp))
        waiting = [str(reason or '') for reason in applied.waiting]
        if waiting != self._waiting:  # said when it changes, not at every recomputation
            for correction, reason in zip(self.corrections, applied.waiting):
                said = correction.sentence(self._sections, reason)
                self.get_logger().info(f'correction: {said}')
            self._waiting = waiting
        return result

    # --- corrections ----------------------------------------------------------------------

    def _frame(self) -> fixes.MapFrame:
        info = self._raw[1].info
        return fixes.MapFrame(info.resolution, map_origin(info))

    def _corrected(self, corrections: Optional[list] = None) -> fixes.Applied:
        """Return the last result with ``corrections`` (those in force) applied."""
        return fixes.apply_corrections(self._raw[0], self.corrections if corrections is None
                                       else corrections, self._frame(), self._sections)

    def _load_corrections(self) -> list:
        """Return the corrections of the file; none (the bad file put aside) if it is bad."""
        if self._file is None:
            return []
        try:
            corrections = fixes.load_corrections(self._file)
        except fixes.CorrectionsFileError as error:
            aside = fixes.put_aside(self._file)
            self.get_logger().error(f'{error}; kept it aside as {aside} and starting with no '
                                    'corrections')
            return []
        if corrections:
            self.get_logger().info(f'{len(corrections)} room map corrections from {self._file}')
        return corrections

    def _on_correct(self, request: CorrectSections.Request,
                    response: CorrectSections.Response) -> CorrectSections.Response:
        try:
            self._correct(request, response)
        except fixes.NotApplied as refusal:
            response.success, response.error_code = False, refusal.code
            response.message = f'Not done: {refusal}.'
        except (ValueError, ArithmeticError) as error:
            # A request no check foresaw must not take the node down: refused, said.
            self.get_logger().error(f'correct_sections: request refused: {error!r}')
            response.success, response.error_code = False, CorrectError.INVALID_REQUEST
            response.message = f'Not done: the request could not be carried out ({error}).'
        # A list changes nothing (and clients ask for one before each change): debug only.
        log = self.get_logger().debug if request.action == CorrectAction.LIST and \
            response.success else self.get_logger().info
        log(f'correct_sections: {response.message}')
        if self._raw is not None:
            applied = self._corrected()
            result, waiting = applied.segmentation, applied.waiting
            response.names = list(result.names)
            response.given_names = list(result.given_names or [''] * len(result.names))
        else:
            waiting = [None] * len(self.corrections)
        response.corrections = [correction.sentence(self._sections, reason)
                                for correction, reason in zip(self.corrections, waiting)]
        return response

    def _correct(self, request: CorrectSections.Request,
                 response: CorrectSections.Response) -> None:
        """
        Make, take back or list corrections; fill ``response`` or raise why not.

        :raises fixes.NotApplied: with the code and message of a refusal.
        """
        try:
            action = to_code(CorrectAction, request.action)
        except ValueError as error:
            raise fixes.NotApplied(CorrectError.INVALID_REQUEST, str(error)) from None
        response.success, response.error_code = True, CorrectError.NONE
        if action == CorrectAction.LIST:
            count = len(self.corrections)
            response.message = f'{count} correction{"" if count == 1 else "s"} in force.'
            return
        if action == CorrectAction.UNDO:
            if not self.corrections:
                raise fixes.NotApplied(CorrectError.NOTHING_TO_UNDO, 'there is no correction '
                                       'to undo')
            undone = self.corrections[-1]
            self._change(self.corrections[:-1], response,
                         f'Undone: {undone.sentence(self._sections)}')
            return
        if action == CorrectAction.CLEAR:
            count = len(self.corrections)
            self._change([], response, f'Cleared {count} correction{"" if count == 1 else "s"}.')
            return
        if self._raw is None:
            raise fixes.NotApplied(CorrectError.NO_MAP, 'there is no room map yet to correct: '
                                   'explore first')
        if len(self.corrections) >= fixes.MAX_CORRECTIONS:
            raise fixes.NotApplied(CorrectError.INVALID_REQUEST, f'{len(self.corrections)} '
                                   f'corrections are in force, the most kept: undo or clear '
                                   'some first')
        line = ((request.line_start.x, request.line_start.y),
                (request.line_end.x, request.line_end.y))
        correction = fixes.make_correction(
            self._corrected().segmentation, self._frame(), _ACTIONS[action],
            points=[(p.x, p.y) for p in request.points], rooms=list(request.rooms),
            name=request.new_name, line=line if action == CorrectAction.SPLIT else None)
        reason = self._corrected(self.corrections + [correction]).waiting[-1]
        if reason is not None:
            raise reason
        self._change(self.corrections + [correction], response,
                     f'Done: {correction.sentence(self._sections)}')

    def _change(self, corrections: list, response: CorrectSections.Response,
                message: str) -> None:
        """Put ``corrections`` in force, keep them in the file and publish at once."""
        self.corrections = corrections
        response.message = message
        if self._file is not None:
            try:
                fixes.save_corrections(self._file, corrections)
            except OSError as error:
                response.success, response.error_code = False, CorrectError.NOT_SAVED
                response.message = f'{message} But it could not be saved ({error}): it ' \
                    'holds until the node stops.'
        if self._raw is not None:
            self._publish()


def _same_grid(a, b) -> bool:
    """Return whether two nav_msgs/MapMetaData describe the same grid (size, cell, origin)."""
    return (a.width, a.height, a.resolution, a.origin.position.x, a.origin.position.y) == \
        (b.width, b.height, b.resolution, b.origin.position.x, b.origin.position.y)


def main(args: Optional[list[str]] = None) -> int:
    """Run the segmentation node until Ctrl-C."""
    return run_node(lambda: SegmentationNode(), args)


if __name__ == '__main__':
    sys.exit(main())
