"""
Messages the navigator reads, as the plain types its pure modules take.

ROS glue (message types, no rclpy node code). The section graph comes from
``esni_ros.conversions.graph_from_msg``.
"""

from dataclasses import dataclass

from esni_core.grid import Cell
from esni_interfaces.msg import ObjectArray
from esni_ros.conversions import cell_to_pose, from_cell_msg, header
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import MapMetaData, Path


@dataclass(frozen=True)
class MemoryObject:
    """A remembered object from esni/objects (what ``targets`` needs, and its category)."""

    id: int  # noqa: A003 (the field name of esni_interfaces/Object)
    name: str
    cell: Cell
    movable: bool
    category: str = ''


def objects_from_msg(msg: ObjectArray) -> list[MemoryObject]:
    """Return the remembered objects of an esni_interfaces/ObjectArray."""
    return [MemoryObject(int(obj.id), obj.name, from_cell_msg(obj.cell), bool(obj.movable),
                         obj.category) for obj in msg.objects]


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
