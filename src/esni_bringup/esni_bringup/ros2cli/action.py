"""``ros2 action send_goal [-f] NAME TYPE 'YAML'``, with ros2action's (Jazzy) output."""

import argparse
from typing import Union

from action_msgs.msg import GoalStatus
from esni_bringup.ros2cli import api
from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.node import DirectNode
from rclpy.action import ActionClient
import yaml


# A goal in these states is still running on the server: cancel it when interrupted.
# UNKNOWN too: the status topic may not have told the client yet that it was accepted.
_ACTIVE = (GoalStatus.STATUS_UNKNOWN, GoalStatus.STATUS_ACCEPTED, GoalStatus.STATUS_EXECUTING)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``send_goal`` verb."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    sub = verbs.add_parser('send_goal', help='Send an action goal',
                           description='Send an action goal', epilog=STANDIN_NOTE,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
    sub.add_argument('action_name', help="Name of the ROS action (e.g. '/fibonacci')")
    sub.add_argument('action_type',
                     help="Type of the ROS action (e.g. 'example_interfaces/action/Fibonacci')")
    sub.add_argument('goal', nargs='?', default='{}',
                     help="Goal request values in YAML format (e.g. '{order: 10}')")
    sub.add_argument('-f', '--feedback', action='store_true',
                     help='Echo feedback messages for the goal')
    sub.set_defaults(verb_main=send_goal_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


def _on_feedback(feedback) -> None:
    print('Feedback:\n    {}'.format(api.message_to_yaml(feedback.feedback)), flush=True)


def send_goal_main(args: argparse.Namespace) -> Union[int, str]:
    """Send one goal, print its feedback (with -f) and result; Ctrl-C cancels the goal."""
    try:
        action_class = api.import_interface(args.action_type, 'action')
    except ValueError:
        return 'The passed action type is invalid'
    try:
        goal_values = yaml.safe_load(args.goal)
    except yaml.YAMLError as error:
        return 'Failed to populate message fields: {!r}'.format(error)
    goal = action_class.Goal()
    try:
        api.set_message_fields(goal, goal_values)
    except Exception as error:
        return 'Failed to populate message fields: {!r}'.format(error)

    with DirectNode(spin_time=0.0) as node:
        client = ActionClient(node.node, action_class, args.action_name)
        goal_handle = None
        try:
            print('Waiting for an action server to become available...', flush=True)
            node.spin_until(client.server_is_ready)
            print('Sending goal:\n     {}'.format(api.message_to_yaml(goal)), flush=True)
            goal_future = client.send_goal_async(
                goal, feedback_callback=_on_feedback if args.feedback else None)
            goal_handle = node.spin_until_future_complete(goal_future)
            if goal_handle is None:
                return 'Exception while sending goal: {!r}'.format(goal_future.exception())
            if not goal_handle.accepted:
                print('Goal was rejected.')
                goal_handle = None
                return 0
            print('Goal accepted with ID: {}\n'.format(bytes(goal_handle.goal_id.uuid).hex()),
                  flush=True)
            result_future = goal_handle.get_result_async()
            result = node.spin_until_future_complete(result_future)
            goal_handle = None  # finished: nothing to cancel any more
            if result is None:
                return 'Exception while getting result: {!r}'.format(result_future.exception())
            print('Result:\n    {}'.format(api.message_to_yaml(result.result)))
            print('Goal finished with status: {}'.format(api.goal_status_name(result.status)))
            return 0
        finally:
            if goal_handle is not None and goal_handle.status in _ACTIVE:
                _cancel(node, goal_handle)
            client.destroy()


def _cancel(node: DirectNode, goal_handle) -> None:
    print('Canceling goal...', flush=True)
    response = node.spin_until_future_complete(goal_handle.cancel_goal_async())
    if response is None or len(response.goals_canceling) == 0:
        print('Failed to cancel goal', flush=True)
    elif response.goals_canceling[0].goal_id != goal_handle.goal_id:
        print('Canceled goal with incorrect goal ID', flush=True)
    else:
        print('Goal canceled.', flush=True)
