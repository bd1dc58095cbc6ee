"""esni_ros.actions.ActionClient: an answer handled while its request is sent is not lost."""

import asyncio
import threading

from esni_interfaces.action import Navigate
from esni_ros.actions import ActionClient
import pytest
import rclpy
from rclpy.action import ActionClient as RclpyActionClient


class AnsweredWhileSending:
    """
    A client handle whose answer is handled on another thread during the send itself.

    The race of rclpy's client, made certain: the server answers and an executor thread
    handles the answer before ``send_goal_async`` has recorded the request.
    """

    def __init__(self, client, handle, hold: float):
        self._client, self._handle, self._hold = client, handle, hold
        self.handled = threading.Event()

    def __getattr__(self, name):
        return getattr(self._handle, name)

    def __enter__(self):
        return self._handle.__enter__()

    def __exit__(self, *exc):
        return self._handle.__exit__(*exc)

    def send_goal_request(self, request):
        sequence = self._handle.send_goal_request(request)
        answer = Navigate.Impl.SendGoalService.Response(accepted=True)

        def handle_the_answer():
            asyncio.run(self._client.execute({'goal': (sequence, answer)}))
            self.handled.set()

        threading.Thread(target=handle_the_answer, daemon=True).start()
        # Hold the send until the answer is handled, or for ``hold`` s (ours makes the answer
        # wait for the request: it cannot be handled while the send goes on).
        self.handled.wait(self._hold)
        return sequence


@pytest.fixture
def node():
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('actions_test', context=context)
    yield node
    node.destroy_node()
    rclpy.shutdown(context=context)


@pytest.mark.parametrize('kind, kept, hold', [(ActionClient, True, 0.2),
                                              (RclpyActionClient, False, 30.0)])
def test_a_goal_answer_that_overtakes_its_request(node, kind, kept, hold):
    client = kind(node, Navigate, 'esni/navigate_race_test')
    racing = AnsweredWhileSending(client, client._client_handle, hold)
    client._client_handle = racing
    future = client.send_goal_async(Navigate.Goal())
    assert racing.handled.wait(30.0)
    # Ours waited for the request to be recorded, then took the answer; rclpy's lost it.
    assert future.done() is kept
    if kept:
        assert future.result().accepted
    client._client_handle = racing._handle
    client.destroy()
