"""
The navigator's own message: its plan as a nav_msgs/Path.

ROS glue (message types, no rclpy node code). What it reads (section graph, objects) comes
from ``esni_ros.conversions`` (``graph_from_msg``, ``object_from_msg``).
"""

from esni_core.grid import Cell
from esni_ros.conversions import cell_to_pose, header
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import MapMetaData, Path


def path_to_msg(cells: list[Cell], info: MapMetaData, stamp=None) -> Path:
    """Return a nav_msgs/Path in frame ``map`` through the centres of ``cells``."""
    origin = (info.origin.position.x, info.origin.position.y)
    msg = Path(header=header(stamp))
    poses = []
    for cell in cells:
        pose: PoseStamped = cell_to_pose(cell, info.resolution, origin, stamp)
        poses.append(pose)
    msg.poses = poses
    return msg
