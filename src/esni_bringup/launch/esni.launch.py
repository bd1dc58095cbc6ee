"""
Launch the whole ESNI graph on a machine with ROS 2 Jazzy installed.

    ros2 launch esni_bringup esni.launch.py [home:=paper] [params_file:=FILE]

It starts the nodes listed in config/graph.yaml, the same description ``./esni up`` reads.
"""

import pathlib

from ament_index_python.packages import get_package_share_directory
from esni_bringup.graph import load_graph
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    """Return one Node action per node of the graph description."""
    home = LaunchConfiguration('home')
    params_file = LaunchConfiguration('params_file')
    actions = [
        DeclareLaunchArgument('home', default_value='paper',
                              description='built-in home name or home file for the sim'),
        DeclareLaunchArgument('params_file', default_value='',
                              description='extra params file for every node (keys: node names)'),
    ]
    for spec in load_graph().nodes:
        share = pathlib.Path(get_package_share_directory(spec.package))
        parameters = [str(share / spec.params)] if spec.params else []
        parameters.append(params_file)
        if spec.name == 'sim':
            parameters.append({'home': home})
        actions.append(Node(package=spec.package, executable=spec.executable, name=spec.name,
                            namespace=spec.namespace, parameters=parameters, output='screen',
                            emulate_tty=True))
    return LaunchDescription(actions)
