"""
Conversions between ESNI messages and esni_core's numpy arrays and tuples.

Occupancy grids are numpy arrays indexed ``[y, x]`` whose ``ravel()`` is the row-major order
of ``nav_msgs/OccupancyGrid`` (index ``y * width + x``). Cell centres are at
``origin + (i + 0.5) * resolution``. Section graphs are networkx graphs whose edges carry
``boundary``: section name -> its boundary cells.
"""

import array
from typing import Any, Iterable, Optional, Sequence

from builtin_interfaces.msg import Time
from esni_core.agent_view import KnownObject
from esni_core.grid import Cell
from esni_core.room_names import checked_confidence, checked_given_names, Rooms
from esni_interfaces.msg import Cell as CellMsg
from esni_interfaces.msg import Object as ObjectMsg
from esni_interfaces.msg import SectionEdge, SectionGraph, SectionMap
from geometry_msgs.msg import Pose, PoseStamped
from nav_msgs.msg import MapMetaData, OccupancyGrid
import numpy as np
from std_msgs.msg import Header

MAP_FRAME = 'map'


def to_cell_msg(cell: Cell) -> CellMsg:
    """Return an esni_interfaces/Cell for an ``(x, y)`` tuple."""
    return CellMsg(x=int(cell[0]), y=int(cell[1]))


def from_cell_msg(msg: CellMsg) -> Cell:
    """Return the ``(x, y)`` tuple of an esni_interfaces/Cell."""
    return (int(msg.x), int(msg.y))


def to_cell_msgs(cells: Iterable[Cell]) -> list[CellMsg]:
    """Return Cell messages for ``(x, y)`` pairs (tuples or rows of an (N, 2) array)."""
    return [CellMsg(x=int(x), y=int(y)) for x, y in cells]


def to_object_msg(object_id: int, name: str, cell: Cell, movable: bool,
                  category: str = '', last_seen_step: int = 0, gone: bool = False,
                  last_seen: Optional[Time] = None) -> ObjectMsg:
    """Return an esni_interfaces/Object (the memory fields zero unless given)."""
    msg = ObjectMsg(name=name, id=int(object_id), cell=to_cell_msg(cell), movable=bool(movable),
                    category=category, last_seen_step=int(last_seen_step), gone=bool(gone))
    if last_seen is not None:
        msg.last_seen = last_seen
    return msg


def object_to_msg(obj: Optional[Any]) -> ObjectMsg:
    """
    Return the esni_interfaces/Object of an object (an empty message for None).

    :param obj: anything with ``id``, ``name``, ``cell``, ``movable`` and ``category``
        (``esni_sim.world.WorldObject``, ``esni_core.agent_view.KnownObject``, …).
    """
    if obj is None:
        return ObjectMsg()
    return to_object_msg(obj.id, obj.name, obj.cell, obj.movable, obj.category)


def object_from_msg(msg: ObjectMsg) -> KnownObject:
    """Return the remembered object (``esni_core.agent_view.KnownObject``) of an Object."""
    return KnownObject(msg.name, from_cell_msg(msg.cell), bool(msg.movable), int(msg.id),
                       msg.category, int(msg.last_seen_step), bool(msg.gone))


def header(stamp: Optional[Time] = None, frame_id: str = MAP_FRAME) -> Header:
    """Return a Header in frame ``map`` (stamp zero when not given)."""
    return Header(stamp=stamp or Time(), frame_id=frame_id)


def map_info(shape: tuple[int, int], resolution: float,
             origin: tuple[float, float] = (0.0, 0.0)) -> MapMetaData:
    """Return MapMetaData for a grid of ``shape`` = ``(height, width)``."""
    info = MapMetaData()
    info.height, info.width = int(shape[0]), int(shape[1])
    info.resolution = float(resolution)
    info.origin.position.x, info.origin.position.y = float(origin[0]), float(origin[1])
    info.origin.orientation.w = 1.0
    return info


def grid_to_occupancy(grid: np.ndarray, resolution: float,
                      origin: tuple[float, float] = (0.0, 0.0),
                      stamp: Optional[Time] = None) -> OccupancyGrid:
    """
    Return an OccupancyGrid for an int8-compatible array of -1/0/100 values.

    ``data`` is assigned from a typed array: the list path checks every element in Python.
    """
    msg = OccupancyGrid()
    msg.header = header(stamp)
    msg.info = map_info(grid.shape, resolution, origin)
    msg.data = array.array('b', np.ascontiguousarray(grid, dtype=np.int8).tobytes())
    return msg


def occupancy_to_grid(msg: OccupancyGrid) -> np.ndarray:
    """
    Return the ``(height, width)`` int8 array of an OccupancyGrid.

    :raises ValueError: if ``data`` does not hold width * height values.
    """
    height, width = msg.info.height, msg.info.width
    data = np.frombuffer(memoryview(msg.data), dtype=np.int8) if len(msg.data) else \
        np.zeros(0, dtype=np.int8)
    if data.size != width * height:
        raise ValueError(f'OccupancyGrid data has {data.size} values, expected width * height = '
                         f'{width} * {height} = {width * height}')
    return data.reshape(height, width).copy()


def map_origin(info: MapMetaData) -> tuple[float, float]:
    """Return the ``(x, y)`` origin of a map in metres."""
    return (info.origin.position.x, info.origin.position.y)


def labels_to_section_map(labels: np.ndarray, names: list[str], info: MapMetaData, method: str,
                          stamp: Optional[Time] = None,
                          confidence: Optional[Sequence[float]] = None,
                          given_names: Optional[Sequence[str]] = None) -> SectionMap:
    """
    Return a SectionMap for an int16 label array (-1 = no section).

    :param confidence: how sure the method is of each name, parallel to ``names``, in
        [0, 1]; None (sent empty) when the method does not say.
    :param given_names: the names the person gave the rooms ('' for none), parallel to
        ``names``; None (sent empty) when no room has one.
    :raises ValueError: if ``confidence`` or ``given_names`` is not parallel to ``names``.
    """
    msg = SectionMap(header=header(stamp), info=info, method=method, names=list(names),
                     given_names=checked_given_names(given_names, names))
    msg.confidence = array.array('f', checked_confidence(confidence, names))
    msg.data = array.array('h', np.ascontiguousarray(labels, dtype=np.int16).tobytes())
    return msg


def section_map_to_labels(msg: SectionMap) -> np.ndarray:
    """
    Return the ``(height, width)`` int16 label array of a SectionMap.

    :raises ValueError: if ``data`` does not hold width * height values.
    """
    height, width = msg.info.height, msg.info.width
    data = np.asarray(msg.data, dtype=np.int16)
    if data.size != width * height:
        raise ValueError(f'SectionMap data has {data.size} values, expected width * height = '
                         f'{width * height}')
    return data.reshape(height, width).copy()


def section_map_to_rooms(msg: SectionMap) -> Rooms:
    """
    Return the rooms of a SectionMap (ids, sizes, neighbours, confidence, given names).

    :raises ValueError: if ``data`` does not hold width * height values, or ``confidence``
        or ``given_names`` is neither empty nor parallel to ``names``.
    """
    return Rooms.from_labels(section_map_to_labels(msg), list(msg.names), list(msg.confidence),
                             list(msg.given_names))


def graph_to_msg(graph: Any, sections: list[str], stamp: Optional[Time] = None) -> SectionGraph:
    """
    Return the esni_interfaces/SectionGraph of a section graph.

    :param graph: a graph whose edges carry ``boundary`` (section -> its boundary cells), as
        ``esni_segmentation.graph.section_graph`` builds it.
    :param sections: every section name in label order; edges are listed in that order,
        each from its earlier section to its later one.
    """
    msg = SectionGraph(header=header(stamp), sections=list(sections))
    order = {name: i for i, name in enumerate(sections)}
    for a, b, data in sorted(graph.edges(data=True),
                             key=lambda e: tuple(sorted((order[e[0]], order[e[1]])))):
        if order[a] > order[b]:
            a, b = b, a
        msg.edges.append(SectionEdge(section_a=a, section_b=b,
                                     boundary_a=to_cell_msgs(data['boundary'][a]),
                                     boundary_b=to_cell_msgs(data['boundary'][b])))
    return msg


def graph_from_msg(msg: SectionGraph) -> Any:
    """Return the section graph (a ``networkx.Graph``, ``boundary`` on edges) of a message."""
    import networkx as nx  # imported here: only the nodes that read graphs pay its ~0.2 s
    graph = nx.Graph()
    graph.add_nodes_from(msg.sections)
    for edge in msg.edges:
        graph.add_edge(edge.section_a, edge.section_b, boundary={
            edge.section_a: [from_cell_msg(c) for c in edge.boundary_a],
            edge.section_b: [from_cell_msg(c) for c in edge.boundary_b]})
    return graph


def cell_to_pose(cell: Cell, resolution: float, origin: tuple[float, float] = (0.0, 0.0),
                 stamp: Optional[Time] = None) -> PoseStamped:
    """Return the PoseStamped of a cell centre in frame ``map``."""
    pose = Pose()
    pose.position.x = origin[0] + (cell[0] + 0.5) * resolution
    pose.position.y = origin[1] + (cell[1] + 0.5) * resolution
    pose.orientation.w = 1.0
    return PoseStamped(header=header(stamp), pose=pose)


def pose_to_cell(pose: PoseStamped, resolution: float,
                 origin: tuple[float, float] = (0.0, 0.0)) -> Cell:
    """Return the cell containing a pose's position."""
    return (int(np.floor((pose.pose.position.x - origin[0]) / resolution)),
            int(np.floor((pose.pose.position.y - origin[1]) / resolution)))
