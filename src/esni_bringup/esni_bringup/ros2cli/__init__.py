"""
ESNI's stand-in for ros2cli on machines where ROS 2 comes from PyPI wheels.

ros2cli (``ros2 run``, ``ros2 topic``, ``ros2 action``) is not published as wheels, so this
package reproduces the parts ESNI users need, with ros2cli's (Jazzy) syntax and output:
``ros2 run``, ``ros2 topic list|echo|pub`` and ``ros2 action send_goal``. ``env.sh`` puts it on
PATH only when no real ``ros2`` is found: a real ROS 2 install's ``ros2`` takes precedence.

``api`` holds the pure logic (package and executable lookup, interface type names, YAML to
message and message to YAML); ``run``, ``topic`` and ``action`` are the verbs; ``main`` parses
the command line.
"""

STANDIN_NOTE = (
    "This is ESNI's stand-in for ros2cli, for machines where ROS 2 Jazzy comes from\n"
    "PyPI wheels (which do not include ros2cli). It reproduces ros2cli's syntax and\n"
    "output for 'ros2 run', 'ros2 topic list|echo|pub' and 'ros2 action send_goal'.\n"
    "A real ROS 2 install's 'ros2' takes precedence: env.sh puts this one on PATH\n"
    "only when 'command -v ros2' finds nothing.")
