"""TaskClient over real DDS, against a stand-in commander that numbers tasks its own way."""

import time

from esni_interfaces.msg import TaskStatus
from esni_ros.qos import EVENTS
from esni_ros.task_client import TaskClient
from esni_ros.testing import ClientNode, wait_for
from std_msgs.msg import String

TIMEOUT = 30.0  # [s]


class StandInCommander(ClientNode):
    """
    Answers each command ACCEPTED then SUCCEEDED, its ids counting from 7.

    Before each answer it reports a task that no client sent (as the execute action's are).
    """

    def __init__(self):
        super().__init__('task_client_stand_in')
        self.next_id = 7
        self.publisher = self.node.create_publisher(TaskStatus, 'esni/task_status', EVENTS)
        self.node.create_subscription(String, 'esni/command', self._on_command, EVENTS)
        self.spin_in_background()

    def _on_command(self, msg: String) -> None:
        self.publisher.publish(TaskStatus(task_id=100, command='from the action',
                                          state=TaskStatus.RUNNING))
        for state in (TaskStatus.ACCEPTED, TaskStatus.SUCCEEDED):
            self.publisher.publish(TaskStatus(task_id=self.next_id, command=msg.data,
                                              state=state, message=f'done: {msg.data}'))
        self.next_id += 1


def test_ids_come_from_the_statuses_and_every_status_is_kept_in_order():
    with StandInCommander() as commander, ClientNode('task_client_user') as user:
        tasks = TaskClient(user.node)
        user.spin_in_background()
        assert tasks.wait_for_commander(TIMEOUT)
        wait_for(lambda: commander.publisher.get_subscription_count() > 0, TIMEOUT,
                 lambda: time.sleep(0.05), 'the status subscription')
        first = tasks.send('one')
        assert tasks.wait(first, TIMEOUT)
        second = tasks.send('two')
        assert tasks.wait(second, TIMEOUT)
        assert (first.task_id, second.task_id) == (7, 8)
        assert [s.state for s in second.statuses] == [TaskStatus.ACCEPTED, TaskStatus.SUCCEEDED]
        assert second.succeeded and second.reply == 'done: two'
        assert [(s.task_id, s.state) for s in tasks.statuses] == [
            (100, TaskStatus.RUNNING), (7, TaskStatus.ACCEPTED), (7, TaskStatus.SUCCEEDED),
            (100, TaskStatus.RUNNING), (8, TaskStatus.ACCEPTED), (8, TaskStatus.SUCCEEDED)]
        assert tasks.outcomes == [first, second]
