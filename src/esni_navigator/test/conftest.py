from esni_navigator.navigator_node import NavigatorNode
from esni_ros.testing import isolate_test_process
import pytest
import rclpy

isolate_test_process()


@pytest.fixture
def node():
    """Return a navigator node in its own context, for in-process tests."""
    context = rclpy.Context()
    rclpy.init(context=context)
    navigator = NavigatorNode(context=context)
    try:
        yield navigator
    finally:
        navigator.destroy_node()
        rclpy.shutdown(context=context)
