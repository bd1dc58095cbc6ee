"""
Bad commands, through the parser (pure) and through the commander over DDS.

``test_parser.py`` already tests each refusal code with one example and that the parser
never raises (hypothesis, incl. 10 kB, control characters and non-ASCII). This file adds, for
each kind of bad command a user can send: that the refusal *names the value* and says what
is accepted, and that the next good command works, first on the pure parser, then on
``esni/command`` to a ``commander_node`` process (statuses ``REFUSED`` with the reason, one
reply each, ids counting on, then a statement that succeeds; said and followed with
``esni_ros.task_client.TaskClient``), on ``esni/parse_command`` and
on the ``esni/execute`` action (``NOT_UNDERSTOOD``). The commander runs without its peers:
refusing needs none.

Hypothesis (derandomized) adds two properties: noise between the words of a good command
keeps its query; any text gets the same answer twice and a short reason.

Refusals of text with no English word in it say what was heard (non-English text, control
characters), an unknown place after "go to the" is named, and a hesitation ("...") does not
split a command.
"""

import sys
import threading
import time

from action_msgs.msg import GoalStatus
from esni_core.knowledge import load_knowledge_base
from esni_interfaces.action import ExecuteTask
from esni_interfaces.msg import TaskStatus
from esni_interfaces.srv import ParseCommand
from esni_language import parser as language
from esni_language.corpus import load_corpus
from esni_language.parser import Parser, Refusal
from esni_ros.actions import ActionClient
from esni_ros.qos import EVENTS
from esni_ros.task_client import TaskClient, TaskOutcome
from esni_ros.testing import ClientNode, NodeProcess, wait_for
from hypothesis import given, HealthCheck, settings, strategies as st
import pytest
from std_msgs.msg import String

TIMEOUT = 30.0  # [s]
GOOD = 'I am in the bedroom'  # a command that succeeds without any other node
TEN_KB = 'bring me a banana ' * 600  # 10 800 characters

# (id, command, refusal code, words the reason must contain)
BAD = [
    ('empty', '', language.EMPTY, ['empty']),
    ('whitespace', ' \t\r\n  ', language.EMPTY, ['empty']),
    ('10kB', TEN_KB, language.TOO_LONG, ['10800 characters', 'at most 2000']),
    ('10kB-one-word', 'x' * 10240, language.TOO_LONG, ['10240 characters', 'at most 2000']),
    ('non-ascii-words', '\u00bfme traes un pl\u00e1tano?', language.UNKNOWN_WORD,
     ["'traes'", 'closest things I know are']),
    ('accented-unknown', 'bring me a \u00e7afe', language.UNKNOWN_WORD,
     ["'cafe'", 'closest things I know are']),
    ('unknown-words', 'qwzx plork', language.NOT_UNDERSTOOD, ["'qwzx plork'"]),
    ('unknown-object', 'bring me the piano', language.UNKNOWN_WORD,
     ["'piano'", 'closest things I know are']),
    ('immovable', 'bring me the fridge', language.IMMOVABLE,
     ["fridge can't be moved", 'small things']),
    ('immovable-swap', 'swap the bed and the book', language.IMMOVABLE, ["bed can't be moved"]),
    ('no-such-place', 'bring the apple to the garage', language.UNKNOWN_WORD,
     ["place called 'garage'", 'closest places I know are']),
    ('no-such-room-to-go', 'go to the cellar', language.UNKNOWN_WORD,
     ["'cellar'", 'closest places I know are']),
    ('not-a-task', 'sing me a song', language.OUTSIDE, ["'sing me a song'", 'bring']),
]

HEARD = [  # refusals say what was heard: not English, control characters, an unknown place
    ('\u4f60\u597d \U0001f34c', ['English words', '\u4f60\u597d']),
    ('\x00\x01\x07', ['control characters (3)']),
    ('go to the moon', ["place called 'moon'", 'closest places I know are']),
]


@pytest.fixture(scope='module')
def parser():
    return Parser(load_knowledge_base(), load_corpus())


@pytest.mark.parametrize('name, text, code, words', BAD, ids=[case[0] for case in BAD])
def test_the_parser_refuses_naming_the_value_then_parses_a_good_command(
        parser, name, text, code, words):
    result = parser.parse(text)
    assert isinstance(result.outcome, Refusal), result
    assert result.refusal.code == code, result.refusal
    for word in words:
        assert word in result.refusal.reason, result.refusal.reason
    assert len(result.refusal.reason) < 400, 'a refusal is a sentence or two, not an echo'
    assert parser.parse('bring me a banana').expect == 'Bring[banana, user]'


@pytest.mark.parametrize('text, words', HEARD)
def test_refusals_name_what_was_heard(parser, text, words):
    reason = parser.parse(text).refusal.reason
    for word in words:
        assert word in reason, reason


def test_a_hesitation_does_not_change_the_command(parser):
    assert parser.parse('bring me a ... banana').expect == 'Bring[banana, user]'
    assert parser.parse('go to the\u2026 kitchen').expect == 'Navigate[kitchen]'


def test_control_characters_inside_a_command_do_not_hide_it(parser):
    assert parser.parse('go\x00 to\x1b[0m the\x7f kitchen\x07').expect == 'Navigate[kitchen]'


_NOISE = st.sampled_from([' ', '  ', '\t', '\x00', '\x07', '\x1b[0m', '\u00e9', '\U0001f600',
                          '\u200b', '\r\n', ','])
_GOOD = ['bring me a banana', 'go to the kitchen', 'where is my computer',
         'swap my cloth and toothbrush', 'bring the book to the bedroom']
PROPERTY = settings(max_examples=150, derandomize=True, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])


@PROPERTY
@given(st.sampled_from(_GOOD), st.lists(st.tuples(st.integers(0, 60), _NOISE), max_size=4),
       st.booleans())
def test_noise_between_words_keeps_the_query(parser, text, noise, upper):
    """Separators, control and non-ASCII characters between words change nothing."""
    expected = parser.parse(text).expect
    words = text.split(' ')
    for position, piece in noise:
        index = position % (len(words) + 1)
        words.insert(index, piece if piece.strip() else '')
    noisy = ' '.join(words)
    noisy = noisy.upper() if upper else noisy
    assert parser.parse(noisy).expect == expected, repr(noisy)


@PROPERTY
@given(st.text(alphabet=st.characters(codec='utf-8'), max_size=200) |
       st.text(alphabet='abcdefghijklmnopqrstuvwxyz \x00\x1b.,?!', max_size=3000))
def test_any_text_gives_the_same_answer_twice_and_a_short_reason(parser, text):
    first, second = parser.parse(text), parser.parse(text)
    assert first.expect == second.expect
    if first.refusal is not None:
        assert first.refusal.code != language.INTERNAL, first.refusal
        assert 0 < len(first.refusal.reason) < 400, first.refusal.reason


# --- over DDS --------------------------------------------------------------------------------

class User(ClientNode):
    """The test's node: says commands (``TaskClient``), records replies, calls the services."""

    def __init__(self):
        super().__init__('bad_input_user', num_threads=2)
        self.lock = threading.Lock()
        self.replies: list[str] = []
        self.tasks = TaskClient(self.node)
        self.node.create_subscription(String, 'esni/reply', self._on_reply, EVENTS)
        self.parse = self.node.create_client(ParseCommand, 'esni/parse_command')
        self.execute = ActionClient(self.node, ExecuteTask, 'esni/execute')
        self.spin_in_background()

    def _on_reply(self, msg):
        with self.lock:
            self.replies.append(msg.data)

    def say(self, text: str) -> TaskOutcome:
        """Say ``text`` and wait for its final status; return its outcome."""
        outcome = self.tasks.send(text)
        if not self.tasks.wait(outcome, TIMEOUT):
            raise TimeoutError(f'the end of {text[:40]!r} not reached within {TIMEOUT:.0f} s')
        return outcome

    def of(self, task_id: int) -> list[TaskStatus]:
        """Return every status heard with ``task_id``, whatever its command."""
        return [s for s in self.tasks.statuses if s.task_id == task_id]

    def wait(self, future, what: str):
        wait_for(future.done, TIMEOUT, lambda: time.sleep(0.02), what)
        return future.result()


@pytest.fixture(scope='module')
def commander():
    command = [sys.executable, '-m', 'esni_commander.commander_node', '--ros-args',
               '-p', 'timeouts.server:=0.5']
    with NodeProcess(command) as process:
        user = User()
        try:
            wait_for(lambda: user.tasks.commander_count() > 0 and
                     user.parse.service_is_ready() and user.execute.server_is_ready(),
                     60.0, lambda: time.sleep(0.1), 'the commander')
            yield user, process
        finally:
            user.close()
        assert process.alive(), process.output()
        output = process.output()
    assert 'Traceback' not in output, output


def test_every_bad_command_is_refused_naming_it_and_the_next_one_works(commander):
    user, process = commander
    last_id = 0  # ids count on from 1, one per command said
    for name, text, code, words in BAD:
        refused = user.say(text)
        final = refused.final
        assert final.state == TaskStatus.REFUSED, (name, final)
        assert final.command == text, name
        assert refused.task_id == last_id + 1, (name, refused.task_id)
        for word in words:
            assert word in final.message, (name, final.message)
        assert [s.state for s in user.of(refused.task_id)] == [TaskStatus.REFUSED], name
        good = user.say(GOOD)
        final = good.final
        assert good.task_id == refused.task_id + 1, (name, good.task_id)
        assert final.state == TaskStatus.SUCCEEDED, (name, final.message)
        assert final.message == 'OK, you are in the bedroom.'
        last_id = good.task_id
    wait_for(lambda: len(user.replies) >= 2 * len(BAD), TIMEOUT, lambda: time.sleep(0.05),
             'one reply per command')
    assert len(user.replies) == 2 * len(BAD)
    assert process.alive(), process.output()


def test_parse_command_refuses_naming_the_value_and_keeps_serving(commander):
    user, _ = commander
    for name, text, code, words in BAD:
        response = user.wait(user.parse.call_async(ParseCommand.Request(text=text)),
                             f'esni/parse_command on {name}')
        assert not response.success and response.plan.query == '', name
        for word in words:
            assert word in response.message, (name, response.message)
    response = user.wait(user.parse.call_async(ParseCommand.Request(
        text='bring me a banana')), 'a good parse')
    assert response.success and response.plan.query == 'Bring'
    assert list(response.plan.args) == ['banana', 'user']


def test_the_execute_action_refuses_with_not_understood(commander):
    user, _ = commander
    for text, word in (('', 'empty'), (TEN_KB, '10800 characters'),
                       ('bring me the sofa', "sofa can't be moved")):
        handle = user.wait(user.execute.send_goal_async(ExecuteTask.Goal(command=text)),
                           'the goal response')
        assert handle.accepted
        response = user.wait(handle.get_result_async(), 'the result')
        assert response.status == GoalStatus.STATUS_ABORTED
        result = response.result
        assert not result.success and result.error_code == ExecuteTask.Result.NOT_UNDERSTOOD
        assert word in result.error_msg, result.error_msg
    handle = user.wait(user.execute.send_goal_async(ExecuteTask.Goal(command=GOOD)), 'goal')
    response = user.wait(handle.get_result_async(), 'the result of a good goal')
    assert response.status == GoalStatus.STATUS_SUCCEEDED and response.result.success
