"""
Simulator-specific conversions between esni_sim.world types and ESNI messages.

Generic pieces (cells, objects, occupancy grids, section maps, poses) come from
``esni_ros.conversions``; this module only assembles the simulator's messages from them.
"""

from typing import Optional

from builtin_interfaces.msg import Time
from esni_interfaces.msg import ObjectArray
from esni_interfaces.msg import Observation as ObservationMsg
from esni_interfaces.msg import WorldEvent
from esni_interfaces.srv import GetGroundTruth
from esni_ros.conversions import (grid_to_occupancy, header, labels_to_section_map,
                                  object_to_msg, to_cell_msg, to_cell_msgs)
from esni_sim.world import GroundTruth, Observation, WorldChange
from nav_msgs.msg import MapMetaData

GROUND_TRUTH_METHOD = 'ground_truth'
EVENT_KINDS = {'moved': WorldEvent.MOVED, 'closed': WorldEvent.CLOSED,
               'opened': WorldEvent.OPENED}


def observation_to_msg(observation: Observation, info: MapMetaData, sensor_radius: float,
                       stamp: Optional[Time] = None) -> ObservationMsg:
    """
    Return the esni_interfaces/Observation of a world observation.

    :param info: the grid geometry (no map values), from ``esni_ros.conversions.map_info``.
    :param sensor_radius: the sensing radius [cells].
    """
    return ObservationMsg(
        header=header(stamp), info=info, step=int(observation.step),
        robot=to_cell_msg(observation.robot), sensor_radius=float(sensor_radius),
        free_cells=to_cell_msgs(observation.free_cells),
        occupied_cells=to_cell_msgs(observation.occupied_cells),
        objects=[object_to_msg(obj) for obj in observation.objects])


def ground_truth_to_response(truth: GroundTruth, response: GetGroundTruth.Response,
                             stamp: Optional[Time] = None) -> GetGroundTruth.Response:
    """Fill a successful GetGroundTruth response: map, sections, objects, robot, held, step."""
    response.success = True
    response.message = ''
    response.map = grid_to_occupancy(truth.occupancy, truth.resolution, truth.origin, stamp)
    response.sections = labels_to_section_map(truth.sections, truth.section_names,
                                              response.map.info, GROUND_TRUTH_METHOD, stamp)
    response.objects = ObjectArray(header=header(stamp),
                                   objects=[object_to_msg(o) for o in truth.objects])
    response.robot = to_cell_msg(truth.robot)
    response.held_id = int(truth.held_id)
    response.step = int(truth.step)
    return response


def change_to_msg(change: WorldChange, stamp: Optional[Time] = None) -> WorldEvent:
    """Return the esni_interfaces/WorldEvent of a household change (frame ``map``)."""
    msg = WorldEvent(header=header(stamp), step=int(change.step), kind=EVENT_KINDS[change.kind],
                     scripted=bool(change.scripted), text=change.text)
    if change.object is not None:
        msg.object = object_to_msg(change.object)
    if change.from_cell is not None:
        msg.from_cell = to_cell_msg(change.from_cell)
    if change.to_cell is not None:
        msg.to_cell = to_cell_msg(change.to_cell)
    if change.door is not None:
        msg.door = change.door.name
        msg.door_cells = to_cell_msgs(change.door.cells)
    return msg
