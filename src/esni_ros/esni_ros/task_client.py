"""
Send a command on /esni/command and follow it through /esni/task_status to its end.

``hear`` sends it as the speech node does instead, an ``Utterance`` on /esni/heard with how
sure the hearing is; the commander may then ask back first (``ASKING``, the question in
the status message and on /esni/reply), and the command ends only once the user answered
with another command ("yes", "no", a correction) or the question timed out.

Used by ``esni say``, ``esni demo``, the reliability harness and every test that gives the
commander commands; it speaks only the public topics, as any ROS user could. A command's
statuses carry its text and task id; the final status's message is the sentence the
commander also publishes on /esni/reply.

The first status of a text goes to the oldest outcome of that text still waiting for one
(commands are taken in arrival order). A command published just after a commander started
can be lost, before its subscription matched: whoever resends must ``forget`` the lost
outcome, or it takes the statuses of the resent one.
"""

import threading
import time
from typing import Callable, Optional, Sequence

from esni_core.codes import FINAL_STATES, TaskState
from esni_interfaces.msg import TaskPlan, TaskStatus, Utterance
from esni_ros.qos import EVENTS
from rclpy.node import Node
from std_msgs.msg import String


class TaskOutcome:
    """Everything seen of one command: its statuses, plan and reply."""

    def __init__(self, command: str):
        self.command = command
        self.task_id: Optional[int] = None
        self.statuses: list[TaskStatus] = []
        self.plan: Optional[TaskPlan] = None

    @property
    def final(self) -> Optional[TaskStatus]:
        """Return the final status, or None while the task runs."""
        if self.statuses and self.statuses[-1].state in FINAL_STATES:
            return self.statuses[-1]
        return None

    @property
    def reply(self) -> str:
        """Return the commander's closing sentence ('' while the task runs)."""
        return self.final.message if self.final is not None else ''

    @property
    def succeeded(self) -> bool:
        """Return whether the task ended in SUCCEEDED."""
        return self.final is not None and self.final.state == TaskState.SUCCEEDED

    @property
    def question(self) -> str:
        """Return the commander's question while the task is ASKING, else ''."""
        if self.statuses and self.statuses[-1].state == TaskState.ASKING:
            return self.statuses[-1].message
        return ''


class TaskClient:
    """Publishes commands and collects what the commander says about them."""

    def __init__(self, node: Node):
        self.node = node
        self._lock = threading.Lock()
        self._outcomes: list[TaskOutcome] = []
        self._plans: list[TaskPlan] = []
        self._statuses: list[TaskStatus] = []
        self.on_status: Optional[Callable[[TaskOutcome, TaskStatus], None]] = None
        self._publisher = node.create_publisher(String, 'esni/command', EVENTS)
        self._heard = node.create_publisher(Utterance, 'esni/heard', EVENTS)
        node.create_subscription(TaskStatus, 'esni/task_status', self._on_status, EVENTS)
        node.create_subscription(TaskPlan, 'esni/task_plan', self._on_plan, EVENTS)

    def commander_count(self) -> int:
        """Return how many subscriptions of /esni/command are matched (a killed one's too)."""
        return self._publisher.get_subscription_count()

    def wait_for_commander(self, timeout: float, heard: bool = False) -> bool:
        """
        Wait until something subscribes /esni/command; return whether it did.

        :param heard: wait for a subscription of /esni/heard as well (before :meth:`hear`).
        """
        deadline = time.monotonic() + timeout
        while self.commander_count() == 0 or (heard and self.heard_count() == 0):
            if time.monotonic() > deadline:
                return False
            time.sleep(0.05)
        return True

    @property
    def outcomes(self) -> list[TaskOutcome]:
        """Return every outcome sent and not forgotten, oldest first."""
        with self._lock:
            return list(self._outcomes)

    @property
    def statuses(self) -> list[TaskStatus]:
        """
        Return every status heard, in arrival order, also those that went to no outcome.

        The order across tasks (which ended before which started), and the tasks that others
        started (the ``esni/execute`` action's, another client's), show only here.
        """
        with self._lock:
            return list(self._statuses)

    def forget(self, outcomes: list[TaskOutcome]) -> None:
        """
        Stop following ``outcomes``: later statuses never go to them.

        For commands that were lost, and for those a killed commander was running (a
        restarted one numbers its tasks from 1 again and will never end them).
        """
        forgotten = {id(outcome) for outcome in outcomes}
        with self._lock:
            self._outcomes = [o for o in self._outcomes if id(o) not in forgotten]

    def send(self, text: str) -> TaskOutcome:
        """Publish ``text`` on /esni/command and return the outcome that will fill in."""
        outcome = TaskOutcome(text)
        with self._lock:
            self._outcomes.append(outcome)
        self._publisher.publish(String(data=text))
        return outcome

    def hear(self, text: str, confidence: float, alternatives: Sequence[str] = (),
             source: str = 'topic') -> TaskOutcome:
        """
        Publish ``text`` on /esni/heard as the speech node would; return its outcome.

        :param confidence: how sure the hearing is of the text's meaning, 0 to 1.
        :param alternatives: the n-best transcripts (``text`` among them or not).
        """
        outcome = TaskOutcome(text)
        with self._lock:
            self._outcomes.append(outcome)
        msg = Utterance(text=text, confidence=float(confidence),
                        alternatives=list(alternatives), source=source)
        msg.header.stamp = self.node.get_clock().now().to_msg()
        self._heard.publish(msg)
        return outcome

    def heard_count(self) -> int:
        """Return how many subscriptions of /esni/heard are matched."""
        return self._heard.get_subscription_count()

    def wait(self, outcome: TaskOutcome, timeout: float) -> bool:
        """
        Wait until ``outcome`` has a final status.

        The caller's executor must be spinning the node in another thread.

        :returns: whether a final status arrived within ``timeout`` s.
        """
        deadline = time.monotonic() + timeout
        while outcome.final is None:
            if time.monotonic() > deadline:
                return False
            time.sleep(0.05)
        return True

    def _outcome_for(self, task_id: int, command: str) -> Optional[TaskOutcome]:
        for outcome in self._outcomes:
            if outcome.task_id == task_id and outcome.command == command and \
                    outcome.final is None:
                return outcome
        for outcome in self._outcomes:  # the first status of a command gives its id
            if outcome.task_id is None and outcome.command == command:
                outcome.task_id = task_id
                for plan in self._plans:
                    if plan.command == command and outcome.plan is None:
                        outcome.plan = plan
                return outcome
        return None

    def _on_status(self, status: TaskStatus) -> None:
        with self._lock:
            self._statuses.append(status)
            outcome = self._outcome_for(status.task_id, status.command)
            if outcome is None:
                return
            outcome.statuses.append(status)
        if self.on_status:
            self.on_status(outcome, status)

    def _on_plan(self, plan: TaskPlan) -> None:
        with self._lock:
            for outcome in self._outcomes:
                if outcome.command == plan.command and outcome.plan is None:
                    outcome.plan = plan
                    return
            self._plans.append(plan)
