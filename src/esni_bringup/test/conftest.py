from esni_ros.testing import isolate_test_process
import pytest

isolate_test_process()


@pytest.fixture(autouse=True, scope='session')
def _stop_the_ros2_daemon():
    """Stop the ros2 daemon the stand-in's tests started in this process's domain."""
    yield
    from esni_bringup.ros2cli.strategy import shutdown_daemon
    shutdown_daemon()
