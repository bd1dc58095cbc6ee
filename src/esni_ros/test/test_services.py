"""Calls with a deadline, and waiting for a first answer, against a real server over DDS."""

import threading
import time

from esni_interfaces.srv import Move
from esni_ros.executors import SingleQueueExecutor
from esni_ros.services import call_with_timeout, wait_for_answer, wait_for_sim
import pytest
import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from std_srvs.srv import Trigger

TIMEOUT = 20.0


class Graph:
    """A server node and a client node on one multithreaded executor, spun on a thread."""

    def __init__(self, service: str, slow_calls: int = 0):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.server = rclpy.create_node('services_test_server', context=self.context)
        self.client_node = rclpy.create_node('services_test_client', context=self.context)
        self.calls = 0
        self.answered = 0
        self._slow_calls = slow_calls
        self.server.create_service(Trigger, service, self._answer,
                                   callback_group=ReentrantCallbackGroup())
        self.client = self.client_node.create_client(Trigger, service,
                                                     callback_group=ReentrantCallbackGroup())
        self.executor = SingleQueueExecutor(num_threads=4, context=self.context)
        self.executor.add_node(self.server)
        self.executor.add_node(self.client_node)
        self._thread = threading.Thread(target=self.executor.spin, daemon=True)
        self._thread.start()

    def _answer(self, request, response):
        self.calls += 1
        response.success = True
        response.message = f'call {self.calls}'
        if self.calls <= self._slow_calls:
            time.sleep(1.5)  # answered too late: as good as lost for the caller
        self.answered += 1
        return response

    def close(self) -> None:
        deadline = time.monotonic() + 5.0  # let late answers go before the nodes do
        while self.answered < self.calls and time.monotonic() < deadline:
            time.sleep(0.05)
        self.executor.shutdown()
        self._thread.join(5.0)
        self.server.destroy_node()
        self.client_node.destroy_node()
        rclpy.shutdown(context=self.context)


@pytest.fixture
def graph(request):
    graph = Graph('services_test/trigger', slow_calls=getattr(request, 'param', 0))
    yield graph
    graph.close()


def test_call_with_timeout_returns_the_answer(graph):
    assert graph.client.wait_for_service(timeout_sec=TIMEOUT)
    answer = call_with_timeout(graph.client, Trigger.Request(), TIMEOUT)
    assert answer is not None and answer.success and answer.message == 'call 1'


@pytest.mark.parametrize('graph', [1], indirect=True)
def test_call_with_timeout_gives_none_for_a_late_answer_and_forgets_the_request(graph):
    assert graph.client.wait_for_service(timeout_sec=TIMEOUT)
    assert call_with_timeout(graph.client, Trigger.Request(), 0.3) is None
    assert graph.client._pending_requests == {}


@pytest.mark.parametrize('graph', [2], indirect=True)
def test_wait_for_answer_asks_again_until_answered(graph):
    answer = wait_for_answer(graph.client, Trigger.Request, TIMEOUT, attempt_timeout=0.5)
    assert answer is not None and answer.message == 'call 3'
    assert graph.calls == 3


def test_wait_for_answer_gives_none_without_a_server(graph):
    lonely = graph.client_node.create_client(Trigger, 'services_test/nobody')
    started = time.monotonic()
    assert wait_for_answer(lonely, Trigger.Request, 0.5, attempt_timeout=0.2) is None
    assert time.monotonic() - started < 10.0


def test_wait_for_sim_asks_with_a_stay_and_returns_the_answer(graph):
    directions = []

    def answer(request, response):
        directions.append(request.direction)
        response.success = True
        return response

    graph.server.create_service(Move, 'services_test/move', answer,
                                callback_group=ReentrantCallbackGroup())
    client = graph.client_node.create_client(Move, 'services_test/move',
                                             callback_group=ReentrantCallbackGroup())
    response = wait_for_sim(client, TIMEOUT)
    assert response is not None and response.success
    assert directions == [Move.Request.STAY]
