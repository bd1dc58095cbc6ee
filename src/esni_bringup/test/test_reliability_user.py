"""
The reliability harness's ``User`` and its ``TaskClient``, against a stand-in commander.

Over real DDS; ``User`` sends commands through ``esni_ros.task_client.TaskClient``.

After a commander restart, a ping published before the new commander's subscription matched
is lost. Statuses name the command's text, not the publication they answer, so the answer
to the second ping went to the first one, every later answer to the ping before it, and
no ping was ever answered (CI: test_5 "no commander answered within 120 s" while the
commander's log showed it answering every ping). The stand-in loses the first pings on
purpose. And a restarted commander numbers its tasks from 1 again: its statuses must not go
to the old commander's tasks of the same id.
"""

from esni_bringup import reliability
from esni_interfaces.msg import TaskStatus
from esni_ros.qos import EVENTS
from esni_ros.testing import ClientNode
import pytest
from std_msgs.msg import String


class StandInCommander(ClientNode):
    """Answers every command with one SUCCEEDED status, except the first ``lose`` it hears."""

    def __init__(self, lose: int):
        super().__init__('stand_in_commander')
        self.lose = lose
        self.heard: list[str] = []
        self.next_id = 1
        self.publisher = self.node.create_publisher(TaskStatus, 'esni/task_status', EVENTS)
        self.node.create_subscription(String, 'esni/command', self._on_command, EVENTS)
        self.spin_in_background()

    def _on_command(self, msg: String) -> None:
        self.heard.append(msg.data)
        if len(self.heard) <= self.lose:
            return
        self.publisher.publish(TaskStatus(task_id=self.next_id, command=msg.data,
                                          state=TaskStatus.SUCCEEDED,
                                          message=f'done: {msg.data}'))
        self.next_id += 1


@pytest.fixture
def user():
    user = reliability.User('ping_user')
    yield user
    user.close()


def unanswered_pings(user) -> list:
    return [outcome for outcome in user.tasks.outcomes if outcome.command == reliability.PING]


def test_a_lost_first_ping_does_not_hide_the_answers_to_the_next(user):
    with StandInCommander(lose=1) as commander:
        user.ping_commander(timeout=30.0)
        assert commander.heard[:2] == [reliability.PING] * 2
        # The pings are forgotten: the next command's status is its own, not a ping's.
        assert unanswered_pings(user) == []
        final = user.run('come to the kitchen', 10.0)
        assert final.message == 'done: come to the kitchen'
        assert final.task_id == commander.next_id - 1


def test_a_second_ping_is_answered_by_its_own_status(user):
    with StandInCommander(lose=2):
        user.ping_commander(timeout=30.0)
        user.ping_commander(timeout=30.0)
        assert unanswered_pings(user) == []
        assert user.run('go to the balcony', 10.0).message == 'done: go to the balcony'


def test_a_commander_that_never_answers_is_reported_with_the_pings_sent(user):
    with StandInCommander(lose=1_000) as commander:
        expected = (r'no commander answered any of \d+ pings \(.I am in the living room.\) '
                    r'within 4 s; esni/command has 1 subscription')
        with pytest.raises(TimeoutError, match=expected):
            user.ping_commander(timeout=4.0)
        assert len(commander.heard) >= 2
        assert unanswered_pings(user) == []


def test_a_restarted_commanders_ids_go_to_new_commands_not_to_old_ones(user):
    with StandInCommander(lose=0):
        user.ping_commander(timeout=30.0)
        old = user.say('come to the kitchen')
        user.wait_final(old, 10.0)
    with StandInCommander(lose=0) as second:  # numbers its tasks from 1 again
        user.new_commander()
        user.ping_commander(timeout=30.0)
        new = user.say('come to the kitchen')
        assert user.wait_final(new, 10.0).task_id == second.next_id - 1
        assert len(old.statuses) == 1, 'a status of the new commander went to the old task'
