"""
An action client whose answers cannot overtake their requests.

rclpy's ``ActionClient`` (Jazzy) sends a goal, cancel or result request and only then
records the request's sequence number. When the server answers fast and another executor
thread takes the answer in between, the answer finds no request, is dropped ("Ignoring
unexpected goal response") and the caller waits in vain: the commander once reported "the
navigator did not accept the goal within 5 s" while the navigator drove the whole way.
``ActionClient`` here sends and records under one lock, and handles an answer only after any
request being sent has been recorded.
"""

import threading
from typing import Any

from rclpy.action import ActionClient as _RclpyActionClient


class ActionClient(_RclpyActionClient):
    """``rclpy.action.ActionClient`` without the race between a request and its answer."""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._requests_lock = threading.Lock()

    def send_goal_async(self, *args: Any, **kwargs: Any):
        """Send a goal, recording it before its answer can be handled."""
        with self._requests_lock:
            return super().send_goal_async(*args, **kwargs)

    def _cancel_goal_async(self, goal_handle):
        with self._requests_lock:
            return super()._cancel_goal_async(goal_handle)

    def _get_result_async(self, goal_handle):
        with self._requests_lock:
            return super()._get_result_async(goal_handle)

    async def execute(self, taken_data):
        """Handle taken answers once every request sent so far is recorded."""
        with self._requests_lock:
            pass
        return await super().execute(taken_data)
