import os

from esni_ros.testing import isolate_test_process
import pytest

isolate_test_process()
# A daemon the stand-in's tests start stops by itself if this session dies before its end.
os.environ.setdefault('ESNI_ROS2_DAEMON_TIMEOUT', '600')


@pytest.fixture(autouse=True, scope='session')
def _stop_the_ros2_daemon():
    """Stop the ros2 daemon the stand-in's tests started in this process's domain."""
    yield
    from esni_bringup.ros2cli.strategy import shutdown_daemon
    shutdown_daemon()
