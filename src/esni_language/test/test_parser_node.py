"""The parser node's esni/parse_command service, called from a second process."""

import sys

from esni_interfaces.msg import BasicTask
from esni_interfaces.srv import ParseCommand
from esni_ros.testing import call_service, ClientNode, NodeProcess
import pytest

TIMEOUT = 30.0


@pytest.fixture(scope='module')
def call():
    with NodeProcess([sys.executable, '-m', 'esni_language.parser_node']) as process, \
            ClientNode('parser_test_client') as user:
        client = user.node.create_client(ParseCommand, 'esni/parse_command')
        if not client.wait_for_service(timeout_sec=TIMEOUT):
            raise AssertionError(f'esni/parse_command never appeared:\n{process.output()}')

        def call(text: str) -> ParseCommand.Response:
            reply = call_service(client, ParseCommand.Request(text=text), TIMEOUT, user.spin)
            assert process.alive(), process.output()
            return reply

        yield call


def test_a_command_becomes_a_plan(call):
    response = call('Hey, I want to take a shower. Can you swap my cloth and toothbrush?')
    assert response.success, response.message
    plan = response.plan
    assert (plan.query, list(plan.args)) == ('Swap', ['cloth', 'toothbrush'])
    assert [step.text for step in plan.steps][7] == 'navigate(cloth origin)'
    assert plan.steps[7].target_type == BasicTask.TARGET_ORIGIN
    assert plan.command.startswith('Hey, I want')
    assert plan.header.stamp.sec > 0


def test_a_refusal_says_why(call):
    response = call('bring me the bed')
    assert not response.success
    assert "can't be moved" in response.message
    assert response.plan.query == '' and not response.plan.steps


def test_statements_and_cancel(call):
    response = call('I am in the bedroom')
    assert response.success and response.plan.query == 'Statement'
    assert list(response.plan.args) == ['bedroom']
    assert call('never mind').plan.query == 'Cancel'


def test_garbage_does_not_stop_the_node(call):
    assert not call('\x00' * 5000 + '\u4f60').success
    assert call('go to the kitchen').plan.query == 'Navigate'


def test_bad_knowledge_base_parameter_stops_the_node_with_a_fatal_line(tmp_path):
    command = [sys.executable, '-m', 'esni_language.parser_node', '--ros-args', '-p',
               f'knowledge_base:={tmp_path / "missing.yaml"}']
    with NodeProcess(command) as process:
        code = process.process.wait(TIMEOUT)
        output = process.output()
    assert code == 1, output
    assert 'cannot start' in output and 'missing.yaml' in output
    assert 'Traceback' not in output
