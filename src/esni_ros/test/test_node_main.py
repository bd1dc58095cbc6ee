"""run_node: a node that cannot start exits 1 with its reason; Ctrl-C exits 0."""

import subprocess
import sys
import time

from esni_ros.testing import NodeProcess, wait_for

BAD_NODE = """
import sys
from esni_ros.node_main import run_node
def make():
    raise ValueError("parameter home: no such file 'nowhere.yaml'")
sys.exit(run_node(make))
"""

GOOD_NODE = """
import sys
from rclpy.node import Node
from esni_ros.node_main import run_node
class Talker(Node):
    def __init__(self):
        super().__init__('talker')
        self.get_logger().info('up')
sys.exit(run_node(Talker))
"""


def test_bad_configuration_exits_1_with_the_reason():
    completed = subprocess.run([sys.executable, '-c', BAD_NODE], capture_output=True, text=True,
                               timeout=60)
    assert completed.returncode == 1
    assert "cannot start: parameter home: no such file 'nowhere.yaml'" in completed.stderr
    assert 'Traceback' not in completed.stderr


def test_sigint_shuts_down_cleanly():
    with NodeProcess([sys.executable, '-c', GOOD_NODE]) as process:
        wait_for(lambda: 'up' in process.output(), 30, lambda: time.sleep(0.1), 'node start')
        assert process.stop() == 0, process.output()
