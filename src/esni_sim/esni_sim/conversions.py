"""
Simulator-specific conversions between esni_sim.world types and ESNI messages.

Generic pieces (cells, objects, occupancy grids, section maps, poses) come from
``esni_ros.conversions``; this module only assembles the simulator's messages from them.
"""

from typing import Optional

from builtin_interfaces.msg import Time
from esni_interfaces.msg import ObjectArray
from esni_interfaces.msg import Observation as ObservationMsg
from esni_interfaces.srv import GetGroundTruth
from esni_ros.conversions import (grid_to_occupancy, header, labels_to_section_map,
                                  object_to_msg, to_cell_msg, to_cell_msgs)
from esni_sim.world import GroundTruth, Observation
from nav_msgs.msg import MapMetaData

GROUND_TRUTH_METHOD = 'ground_truth'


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
