"""
The commander node: commands to robot actions, one task at a time, with a status at every step.

``ros2 run esni_language commander_node --ros-args --params-file config/commander.yaml``

Subscribes ``esni/command`` (std_msgs/String: typed text, heard with confidence 1) and
``esni/heard`` (esni_interfaces/Utterance: what the speech node heard, with how sure it is),
both EVENTS QoS. Publishes ``esni/task_plan``
(TaskPlan, just before a task starts), ``esni/task_status`` (TaskStatus: ACCEPTED, STARTED,
RUNNING per basic task, then one of SUCCEEDED / FAILED / CANCELED / REFUSED: not
understood, queue full, or a room in doubt, before any move; ASKING while a command waits
for the user to confirm it, ``confirm.*``) and
``esni/reply`` (std_msgs/String: the final status's message, the question of an
ASKING one, and what the robot must say mid-task: it waits at a closed door, an object is
not where it was last seen; people must hear these), all with EVENTS QoS. Serves
the ``esni/execute`` action (ExecuteTask: goals share the command queue; feedback per
basic task) and ``esni/parse_command`` (the parser node's service, without executing).

Drives the robot through :class:`esni_commander.ros_robot.RosRobot` (``esni/navigate``,
``esni/explore``, ``esni/sim/pickup``, ``esni/sim/drop``; knows only ``map``,
``esni/objects``, ``esni/sections`` and ``esni/pose``). The queue and the plan executor
are pure (:mod:`esni_commander.task_queue`, :mod:`esni_commander.execution`); this module
only converts messages and wires callbacks. Callbacks run on one ReentrantCallbackGroup
under a MultiThreadedExecutor (the command and utterance subscriptions on their own
mutually exclusive group, so that commands are numbered in arrival order and an answer
comes after its question); plans run on the commander's own
worker thread, which waits for service and action answers handled by the executor threads.
"""

import dataclasses
import sys
import threading
from typing import Any, Optional

from esni_commander.confirmation import (ConfirmationPolicy, DEFAULT_MIN_PARSE_CONFIDENCE,
                                         DEFAULT_MIN_SPEECH_CONFIDENCE, DEFAULT_TIMEOUT)
from esni_commander.execution import Executor, ExecutorConfig
from esni_commander.ros_robot import RobotSettings, RosRobot
from esni_commander.task_queue import Commander, Status, Task
from esni_core.codes import TaskState
from esni_core.knowledge import load_knowledge_base
from esni_interfaces.action import ExecuteTask
from esni_interfaces.msg import TaskPlan as TaskPlanMsg
from esni_interfaces.msg import TaskStatus, Utterance
from esni_language.conversions import to_task_plan_msg
from esni_language.corpus import load_corpus
from esni_language.parse_service import ParseCommandService
from esni_language.parser import Parser, ParseResult
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import EVENTS
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from std_msgs.msg import Header, String

PLANNERS = ('', 'esni', 'astar')

PARAMETERS = [
    Param('queue_size', 10, 'most commands waiting behind the running task; one more is '
          'refused (queue full)', bounds=(1, 1000), read_only=True),
    Param('default_user_place', 'living_room', 'section the user is in until they say where '
          '("I am in the bedroom"); a knowledge-base section name'),
    Param('planner', '', "planner of navigate goals (esni: the paper's section planner, "
          "astar); empty: the navigator's default", choices=PLANNERS),
    Param('explore.max_steps', 2000, 'step budget of the exploration a find starts when no '
          'matching object is remembered [steps]', bounds=(1, 1000000)),
    Param('explore.strategy', 'frontier', 'strategy of a find whose find.strategy the '
          "explorer does not know (frontier sees the most per step); empty: the explorer's "
          'default'),
    Param('find.strategy', 'semantic', "explore strategy of a find's search (semantic: the "
          'places where the object most likely is first, by the knowledge base and where it '
          'was last seen; rescan: blind re-exploration); empty: explore.strategy'),
    Param('find.max_searches', 3, 'searches again for an object the navigator finds gone on '
          'the way (someone moved it) before the step fails', bounds=(0, 100)),
    Param('doors.wait', 30.0, 'how long a navigate goal behind a closed door (DOOR_CLOSED) '
          'is tried again before the step fails; a cancel ends the wait at once [s]',
          bounds=(0.0, 3600.0)),
    Param('doors.retry_period', 5.0, 'time between those tries [s]', bounds=(0.01, 600.0)),
    Param('explore.memory_wait', 2.0, 'longest wait for an object an exploration saw to '
          "reach esni/objects (navigate goals are sent once: the navigator's input_wait "
          'waits for their targets) [s]', bounds=(0.0, 60.0)),
    Param('min_confidence', 0.75, 'least confidence of the segmentation in a room (SectionMap '
          'confidence) for the robot to go there; below it the task is refused, saying which '
          "room it thinks is meant [1]; joint's confidence is P(its name) against the next "
          'best, 0.5 to 1: 0.75 = three times likelier', bounds=(0.0, 1.0)),
    Param('hands_wait', 1.0, "longest lag of the gripper's report (esni/held) behind a "
          'pickup or drop; a report that disagrees for longer is believed [s]',
          bounds=(0.0, 60.0)),
    Param('timeouts.server', 5.0, 'longest wait for an action server or service to be '
          'available [s]', bounds=(0.1, 600.0)),
    Param('timeouts.service', 5.0, 'longest wait for a pickup or drop answer, a goal '
          'acceptance or a cancel [s]', bounds=(0.1, 600.0)),
    Param('timeouts.navigate', 300.0, 'longest navigate goal before the step fails [s]',
          bounds=(0.1, 36000.0)),
    Param('timeouts.explore', 600.0, 'longest explore goal before the step fails [s]',
          bounds=(0.1, 36000.0)),
    Param('confirm.enabled', True, 'ask the user to confirm a command heard or understood '
          'without enough confidence before anything moves (false: act on every command as '
          'understood)'),
    Param('confirm.min_speech_confidence', DEFAULT_MIN_SPEECH_CONFIDENCE, 'least confidence '
          'of the hearing (esni/heard Utterance.confidence) to act without asking; typed '
          'commands are heard with 1 [1]', bounds=(0.0, 1.0)),
    Param('confirm.min_parse_confidence', DEFAULT_MIN_PARSE_CONFIDENCE, 'least probability '
          "of the parser's intent classifier for the query's kind to act without asking "
          '(bench/confirmation_bench.py measures it) [1]', bounds=(0.0, 1.0)),
    Param('confirm.timeout', DEFAULT_TIMEOUT, 'how long a question waits for yes or no; '
          'then the command is refused, nothing done [s]', bounds=(0.1, 3600.0)),
    Param('knowledge_base', '', 'knowledge base YAML file; empty: the one shipped with '
          'esni_core', read_only=True),
    Param('corpus', '', 'command corpus YAML that trains the parser; empty: the one shipped '
          'with esni_language', read_only=True),
]

# Wait for rclpy to mark a goal canceling after our cancel callback accepted it [s].
_CANCEL_STATE_WAIT = 2.0


class _Goal:
    """
    An esni/execute goal and its task: execute() once the task starts or ends.

    A task that is ASKING (waiting for the user's yes or no) neither started nor ended:
    its goal stays accepted, not executing, until the answer queues it or ends it.
    """

    def __init__(self, handle: ServerGoalHandle):
        self.handle = handle
        self.task: Optional[Task] = None
        self.cancel_asked = False
        self._lock = threading.Lock()
        self._wanted = False
        self._executing = False

    def on_status(self, status: Status) -> None:
        if status.state is TaskState.RUNNING:
            try:
                self.handle.publish_feedback(ExecuteTask.Feedback(
                    step_index=status.step_index, step_count=status.step_count,
                    current_step=status.current_step))
            except Exception:  # noqa: B902 - feedback is best effort (goal may be gone)
                pass
        elif status.state is TaskState.STARTED or status.final:
            with self._lock:
                self._wanted = True
            self._start()

    def attach(self, task: Task) -> None:
        with self._lock:
            self.task = task
        self._start()

    def _start(self) -> None:
        with self._lock:
            if not self._wanted or self.task is None or self._executing:
                return
            self._executing = True
        self.handle.execute()


class CommanderNode(Node):
    """Parse commands, queue them, execute their plans and tell the user."""

    def __init__(self, **kwargs: Any):
        super().__init__('commander', **kwargs)
        values = declare_parameters(self, PARAMETERS, check=self._check_parameter,
                                    on_change=self._apply)
        self.knowledge_base = load_knowledge_base(values['knowledge_base'] or None)
        self._check_place(values['default_user_place'])
        self.parser = Parser(self.knowledge_base, load_corpus(values['corpus'] or None))
        group = ReentrantCallbackGroup()
        self.robot = RosRobot(self, group, RobotSettings())
        self.task_executor = Executor(self.robot, self.knowledge_base, ExecutorConfig())
        self._apply(values)

        self._status_pub = self.create_publisher(TaskStatus, 'esni/task_status', EVENTS)
        self._plan_pub = self.create_publisher(TaskPlanMsg, 'esni/task_plan', EVENTS)
        self._reply_pub = self.create_publisher(String, 'esni/reply', EVENTS)
        self.commander = Commander(self.task_executor, self._parse, self.knowledge_base,
                                   self._publish_status, self._publish_plan,
                                   values['queue_size'], self._policy(values))
        self._goals: dict[bytes, _Goal] = {}
        self._goals_lock = threading.Lock()
        # Bursts of commands are kept by the EVENTS QoS depth until read; a mutually
        # exclusive group takes them one at a time, so task ids follow the arrival order.
        # Typed and heard commands share it: a spoken question's typed answer (or the
        # reverse) is taken after the question, never beside it.
        commands = MutuallyExclusiveCallbackGroup()
        self.create_subscription(String, 'esni/command', self._on_command, EVENTS,
                                 callback_group=commands)
        self.create_subscription(Utterance, 'esni/heard', self._on_heard, EVENTS,
                                 callback_group=commands)
        self.parse_service = ParseCommandService(self, self.parser, self.robot.rooms,
                                                 callback_group=group)
        self._action = ActionServer(self, ExecuteTask, 'esni/execute',
                                    execute_callback=self._execute,
                                    goal_callback=self._on_goal,
                                    handle_accepted_callback=self._on_accepted,
                                    cancel_callback=self._on_cancel,
                                    callback_group=group)
        self.commander.start()
        self.get_logger().info(
            f'ready: queue size {values["queue_size"]}, user place '
            f'{values["default_user_place"]}, explore budget {values["explore.max_steps"]} '
            f'steps')

    def _parse(self, text: str) -> ParseResult:
        """Parse a command with the rooms of the current section map (their given names)."""
        return self.parser.parse(text, self.robot.rooms())

    # --- parameters -----------------------------------------------------------------------

    def _check_parameter(self, name: str, value: Any) -> None:
        """Refuse a default_user_place that is no section (esni_ros checks the rest)."""
        if name == 'default_user_place':
            self._check_place(value)

    def _check_place(self, place: str) -> None:
        if place not in self.knowledge_base.sections:
            raise ValueError(f'parameter default_user_place: {place!r} is not a section; use '
                             f'one of {", ".join(self.knowledge_base.section_names)}')

    def _apply(self, values: dict) -> None:
        config = self.task_executor.config
        config.default_user_place = values.get('default_user_place', config.default_user_place)
        config.explore_max_steps = values.get('explore.max_steps', config.explore_max_steps)
        config.memory_wait = values.get('explore.memory_wait', config.memory_wait)
        config.hands_wait = values.get('hands_wait', config.hands_wait)
        config.min_confidence = values.get('min_confidence', config.min_confidence)
        config.find_strategy = values.get('find.strategy', config.find_strategy)
        config.max_searches = values.get('find.max_searches', config.max_searches)
        config.door_wait = values.get('doors.wait', config.door_wait)
        config.door_retry_period = values.get('doors.retry_period', config.door_retry_period)
        settings = self.robot.settings
        settings.planner = values.get('planner', settings.planner)
        settings.explore_strategy = values.get('explore.strategy', settings.explore_strategy)
        settings.server_timeout = values.get('timeouts.server', settings.server_timeout)
        settings.service_timeout = values.get('timeouts.service', settings.service_timeout)
        settings.navigate_timeout = values.get('timeouts.navigate', settings.navigate_timeout)
        settings.explore_timeout = values.get('timeouts.explore', settings.explore_timeout)
        if hasattr(self, 'commander'):  # at start the commander is built with the policy
            self.commander.confirmation = self._policy(values)

    def _policy(self, values: dict) -> ConfirmationPolicy:
        """Return the confirmation policy of ``values`` over the current one."""
        current = self.commander.confirmation if hasattr(self, 'commander') \
            else ConfirmationPolicy()
        return dataclasses.replace(
            current, enabled=values.get('confirm.enabled', current.enabled),
            min_speech_confidence=values.get('confirm.min_speech_confidence',
                                             current.min_speech_confidence),
            min_parse_confidence=values.get('confirm.min_parse_confidence',
                                            current.min_parse_confidence),
            timeout=values.get('confirm.timeout', current.timeout))

    # --- publishing -----------------------------------------------------------------------

    def _header(self) -> Header:
        return Header(stamp=self.get_clock().now().to_msg())

    def _publish_status(self, status: Status) -> None:
        self._status_pub.publish(TaskStatus(
            header=self._header(), task_id=status.task_id, command=status.command,
            state=status.state, step_index=status.step_index, step_count=status.step_count,
            current_step=status.current_step, message=status.message,
            robot_steps=status.robot_steps))
        if status.final or status.spoken or status.state is TaskState.ASKING:
            self._reply_pub.publish(String(data=status.message))
            steps = '' if status.state is TaskState.ASKING else f' ({status.robot_steps} steps)'
            self.get_logger().info(f'task {status.task_id} {status.state.name}{steps}: '
                                   f'{status.message}')

    def _publish_plan(self, task: Task) -> None:
        self._plan_pub.publish(to_task_plan_msg(task.plan, self.get_clock().now().to_msg()))

    # --- commands -------------------------------------------------------------------------

    def _on_command(self, msg: String) -> None:
        self.commander.submit(msg.data)

    def _on_heard(self, msg: Utterance) -> None:
        self.commander.submit(msg.text, confidence=msg.confidence)

    # --- esni/execute -----------------------------------------------------------------------

    def _on_goal(self, goal: ExecuteTask.Goal) -> GoalResponse:
        # Every goal is accepted: a refused command ends aborted with NOT_UNDERSTOOD or
        # QUEUE_FULL and the reason, which a rejection could not carry.
        return GoalResponse.ACCEPT

    def _on_accepted(self, handle: ServerGoalHandle) -> None:
        goal = _Goal(handle)
        with self._goals_lock:
            self._goals[bytes(handle.goal_id.uuid)] = goal
        # execute() is deferred until the task starts (or ends at once): waiting goals hold
        # no executor thread.
        goal.attach(self.commander.submit(handle.request.command, goal.on_status))

    def _on_cancel(self, handle: ServerGoalHandle) -> CancelResponse:
        with self._goals_lock:
            goal = self._goals.get(bytes(handle.goal_id.uuid))
        if goal is None or goal.task is None or goal.task.done.is_set():
            return CancelResponse.REJECT
        goal.cancel_asked = True
        self.commander.cancel(goal.task)
        return CancelResponse.ACCEPT

    def _execute(self, handle: ServerGoalHandle) -> ExecuteTask.Result:
        with self._goals_lock:
            goal = self._goals.get(bytes(handle.goal_id.uuid))
        task = goal.task
        task.wait()
        final = task.final
        result = ExecuteTask.Result(success=final.state is TaskState.SUCCEEDED,
                                    error_code=task.error_code, message=final.message,
                                    robot_steps=final.robot_steps)
        result.error_msg = '' if result.success else final.message
        if task.plan is not None:
            result.plan = to_task_plan_msg(task.plan, self.get_clock().now().to_msg())
        if final.state is TaskState.CANCELED and goal.cancel_asked:
            waited = threading.Event()
            for _ in range(int(_CANCEL_STATE_WAIT / 0.01)):
                if handle.is_cancel_requested:
                    break
                waited.wait(0.01)
        with self._goals_lock:
            self._goals.pop(bytes(handle.goal_id.uuid), None)
        if final.state is TaskState.SUCCEEDED:
            handle.succeed()
        elif final.state is TaskState.CANCELED and handle.is_cancel_requested:
            handle.canceled()
        else:
            handle.abort()
        return result

    # --- shutdown -------------------------------------------------------------------------

    def destroy_node(self) -> None:
        """Stop the worker (the running task is canceled), then destroy the node."""
        self.robot.closing = True
        self.commander.stop(timeout=5.0)
        self._action.destroy()
        super().destroy_node()


def main(args: Optional[list[str]] = None) -> int:
    """Run the commander node until Ctrl-C."""
    return run_node(lambda: CommanderNode(), args)


if __name__ == '__main__':
    sys.exit(main())
