"""Tests of the ROS 2 message schemas read from the ament index (``esni_ros.schemas``)."""

from esni_interfaces.msg import SectionMap
from esni_ros.schemas import (DEFINITION_SEPARATOR, DefinitionNotFoundError,
                              message_definition, package_share, type_name)
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
import pytest


@pytest.mark.parametrize('msg_type, name', [
    (OccupancyGrid, 'nav_msgs/msg/OccupancyGrid'),
    (PoseStamped, 'geometry_msgs/msg/PoseStamped'),
    (SectionMap, 'esni_interfaces/msg/SectionMap'),
])
def test_type_name_of_a_message_class(msg_type, name):
    assert type_name(msg_type) == name


def test_type_name_refuses_other_classes():
    with pytest.raises(ValueError, match='not a generated message class'):
        type_name(dict)


def test_occupancy_grid_definition_nests_each_type_once_depth_first():
    encoding, text = message_definition('nav_msgs/msg/OccupancyGrid')
    assert encoding == 'ros2msg'
    assert 'int8[] data' in text.split(DEFINITION_SEPARATOR)[0]
    assert [line for line in text.splitlines() if line.startswith('MSG: ')] == [
        'MSG: nav_msgs/MapMetaData', 'MSG: builtin_interfaces/Time', 'MSG: geometry_msgs/Pose',
        'MSG: geometry_msgs/Point', 'MSG: geometry_msgs/Quaternion', 'MSG: std_msgs/Header']
    # "pkg/Type" is the same type as "pkg/msg/Type".
    assert message_definition('nav_msgs/OccupancyGrid') == (encoding, text)


def test_unknown_package_and_type_and_bad_names_fail():
    with pytest.raises(DefinitionNotFoundError, match="package 'no_such_pkg'"):
        message_definition('no_such_pkg/msg/Thing')
    with pytest.raises(DefinitionNotFoundError, match='no .idl file for nav_msgs/msg/Nothing'):
        message_definition('nav_msgs/msg/Nothing')
    with pytest.raises(ValueError, match='not pkg/Type or pkg/msg/Type'):
        message_definition('OccupancyGrid')
    with pytest.raises(DefinitionNotFoundError, match='not in the ament index'):
        package_share('nav_msgs', prefixes=[])
