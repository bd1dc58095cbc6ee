"""
``ros2 action list|info|send_goal``, with ros2action's (Jazzy) options and output.

Mirrors ros2cli's ``ros2action/verb/list.py``, ``info.py`` and ``send_goal.py``; the logic of
``list`` and ``info`` is ``api.action``.
"""

import argparse
from typing import Union

from action_msgs.msg import GoalStatus
from esni_bringup.ros2cli import api
from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.api import action as action_api
from esni_bringup.ros2cli.direct import add_graph_arguments, DirectNode, full_topic_name
from esni_bringup.ros2cli.strategy import NodeStrategy
from esni_ros.actions import ActionClient
import yaml


# A goal in these states is still running on the server: cancel it when interrupted.
# UNKNOWN too: the status topic may not have told the client yet that it was accepted.
# How long Ctrl-C waits for the server's answer to a goal sent just before [s], to cancel it.
ANSWER_WAIT = 2.0
_ACTIVE = (GoalStatus.STATUS_UNKNOWN, GoalStatus.STATUS_ACCEPTED, GoalStatus.STATUS_EXECUTING)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``info``, ``list`` and ``send_goal`` verbs."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}

    sub = verbs.add_parser('info', help='Print information about an action',
                           description='Print information about an action', **common)
    sub.add_argument('action_name',
                     help="Name of the ROS action to get info (e.g. '/fibonacci')")
    sub.add_argument('-t', '--show-types', action='store_true',
                     help='Additionally show the action type')
    sub.add_argument('-c', '--count', action='store_true',
                     help='Only display the number of action clients and action servers')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=info_main)

    sub = verbs.add_parser('list', help='Output a list of action names',
                           description='Output a list of action names', **common)
    sub.add_argument('-t', '--show-types', action='store_true',
                     help='Additionally show the action type')
    sub.add_argument('-c', '--count-actions', action='store_true',
                     help='Only display the number of actions discovered')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=list_main)

    sub = verbs.add_parser('send_goal', help='Send an action goal',
                           description='Send an action goal', **common)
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


def list_main(args: argparse.Namespace) -> int:
    """Print the actions of the graph, sorted, one a line."""
    with NodeStrategy(args) as strategy:
        actions = strategy.graph().actions
    for line in action_api.list_lines(actions, args.show_types, args.count_actions):
        print(line)
    return 0


def info_main(args: argparse.Namespace) -> int:
    """Print an action's clients and servers (the nodes that have them)."""
    # Relative names are expanded as ros2action's direct node (in /) would.
    expanded = full_topic_name(args.action_name)
    with NodeStrategy(args) as strategy:
        graph = strategy.graph()
    for line in action_api.info_lines(graph, args.action_name, expanded, args.show_types,
                                      args.count):
        print(line)
    return 0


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
        goal_future = None
        try:
            print('Waiting for an action server to become available...', flush=True)
            node.spin_until(client.server_is_ready)
            print('Sending goal:\n     {}'.format(api.message_to_yaml(goal)), flush=True)
            goal_future = client.send_goal_async(
                goal, feedback_callback=_on_feedback if args.feedback else None)
            goal_handle = node.spin_until_future_complete(goal_future)
            goal_future = None  # answered: accepted (goal_handle) or not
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
            if goal_future is not None:
                # Interrupted before the server answered: the goal may still be accepted.
                node.spin_until(goal_future.done, ANSWER_WAIT)
                if goal_future.done() and goal_future.result() is not None and \
                        goal_future.result().accepted:
                    goal_handle = goal_future.result()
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
