"""The Jazzy ``main()`` idiom shared by every ESNI node executable."""

import re
import sys
from typing import Callable, Optional

from esni_ros.executors import SingleQueueExecutor
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node


# Logged once the node is built and about to spin. esni_bringup's supervisor waits for it:
# a restarted node's names are in the ROS graph at once (the killed process's endpoints
# stay there until their DDS lease runs out), so only the process itself can say it is up.
READY_MESSAGE = 'spinning: ready for requests'


def run_node(make_node: Callable[[], Node], args: Optional[list[str]] = None,
             threads: int = 4) -> int:
    """
    Init rclpy, build the node, spin a multithreaded executor until Ctrl-C or shutdown.

    A node that cannot start (bad parameters, unreadable home file, a missing or malformed
    params file) logs why and the process exits with code 1 instead of a traceback.

    :returns: the process exit code.
    """
    try:
        rclpy.init(args=args if args is not None else sys.argv)
    except _rclpy.RCLError as error:
        # A missing or malformed --params-file (or other bad --ros-args): rcl names the file
        # and the line; its own source locations (", at .../parser.c:271") are dropped.
        reason = re.sub(r', at \S+:\d+', '', str(error))
        rclpy.logging.get_logger('esni').fatal(f'cannot start: {reason}')
        return 1
    node = None
    try:
        node = make_node()
        executor = SingleQueueExecutor(num_threads=threads)
        executor.add_node(node)
        node.get_logger().info(READY_MESSAGE)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as error:
        # Bad configuration: the constructor raises ValueError with a precise message.
        rclpy.logging.get_logger('esni').fatal(f'cannot start: {error}')
        return 1
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
