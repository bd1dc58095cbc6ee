"""
Conversions between esni_language's dataclasses and ``esni_interfaces`` messages.

Message types only, no rclpy: a parse result becomes the ``ParseCommand`` response fields
(``success``, ``message``, ``plan``). A statement travels as the pseudo-query
``Statement`` with the place as its argument, a cancel as ``Cancel``, both without steps.
"""

from typing import Optional

from builtin_interfaces.msg import Time
from esni_core.knowledge import KnowledgeBase
from esni_interfaces.msg import BasicTask as BasicTaskMsg
from esni_interfaces.msg import TaskPlan as TaskPlanMsg
from esni_language.parser import ParseResult
from esni_language.plans import BasicTask, make_plan, TaskPlan
from std_msgs.msg import Header

STATEMENT = 'Statement'  # TaskPlan.query of a location statement (args: [section])
CANCEL = 'Cancel'        # TaskPlan.query of a cancel request (no args)


def to_basic_task_msg(step: BasicTask) -> BasicTaskMsg:
    """Return the esni_interfaces/BasicTask of a basic task."""
    return BasicTaskMsg(action=step.action, target_type=step.target_type,
                        target=step.target, text=step.text)


def from_basic_task_msg(msg: BasicTaskMsg) -> BasicTask:
    """Return the basic task of an esni_interfaces/BasicTask."""
    return BasicTask(int(msg.action), int(msg.target_type), msg.target, msg.text)


def to_task_plan_msg(plan: TaskPlan, stamp: Optional[Time] = None,
                     frame_id: str = '') -> TaskPlanMsg:
    """Return the esni_interfaces/TaskPlan of a task plan."""
    return TaskPlanMsg(header=Header(stamp=stamp or Time(), frame_id=frame_id),
                       command=plan.command, query=plan.query, args=list(plan.args),
                       steps=[to_basic_task_msg(step) for step in plan.steps])


def from_task_plan_msg(msg: TaskPlanMsg) -> TaskPlan:
    """Return the task plan of an esni_interfaces/TaskPlan."""
    return TaskPlan(msg.command, msg.query, tuple(msg.args),
                    tuple(from_basic_task_msg(step) for step in msg.steps))


def result_to_plan(result: ParseResult,
                   knowledge_base: Optional[KnowledgeBase] = None) -> TaskPlan:
    """Return the plan of a parse result (empty query and steps for a refusal)."""
    if result.query is not None:
        return make_plan(result.text, result.query, knowledge_base)
    if result.is_statement:
        return TaskPlan(result.text, STATEMENT, (result.outcome.location,), ())
    if result.is_cancel:
        return TaskPlan(result.text, CANCEL, (), ())
    return TaskPlan(result.text, '', (), ())


def fill_parse_response(response, result: ParseResult,
                        knowledge_base: Optional[KnowledgeBase] = None,
                        stamp: Optional[Time] = None):
    """
    Fill an ``esni_interfaces/srv/ParseCommand`` response from a parse result.

    ``success`` is false only for a refusal, whose sentence is the ``message``; otherwise
    the message is the reply for the user ("Understood: Bring[banana, bedroom].").

    :returns: the response.
    """
    response.success = result.ok
    response.message = result.message()
    response.plan = to_task_plan_msg(result_to_plan(result, knowledge_base), stamp)
    return response
