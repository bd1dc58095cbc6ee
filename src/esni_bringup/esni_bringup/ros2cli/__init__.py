"""
ESNI's stand-in for ros2cli on machines where ROS 2 comes from PyPI wheels.

ros2cli and rosbag2 are not published as wheels, so this package reproduces the parts ESNI
users need, with their (Jazzy) syntax, output and errors: ``ros2 run``, ``daemon``, ``node``,
``topic``, ``service``, ``action``, ``param``, ``interface`` and ``bag info``. ``env.sh`` puts
it on PATH only when no real ``ros2`` is found: a real ROS 2 install's ``ros2`` takes
precedence.

Layout, as ros2cli's: ``api`` (a package, no rclpy) holds the logic and the output text of
every command, unit-tested directly; one module per command (``run``, ``topic``, ...) parses
the arguments and talks to the graph; ``direct`` is the short-lived node the verbs run on;
``strategy`` decides where the graph comes from (the ``daemon_server``, started on first use
as ros2cli's daemon is, or a direct node that waits for discovery to settle); ``main`` is
the ``ros2`` entry point.
"""

STANDIN_NOTE = (
    "This is ESNI's stand-in for ros2cli, for machines where ROS 2 Jazzy comes from\n"
    "PyPI wheels (which do not include ros2cli). It reproduces ros2cli's syntax and\n"
    'output for run, daemon, node, topic, service, action, param, interface and\n'
    "bag info. A real ROS 2 install's 'ros2' takes precedence: env.sh puts this one\n"
    "on PATH only when 'command -v ros2' finds nothing.")
