"""``ros2 topic list|echo|pub``, with ros2topic's (Jazzy) options and output."""

import argparse
import sys
import time
from typing import Optional, Union

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.node import add_graph_arguments, add_qos_arguments
from esni_bringup.ros2cli.node import add_spin_time_argument, apply_qos_arguments, DirectNode
from esni_bringup.ros2cli.node import subscription_qos
from esni_bringup.ros2cli.strategy import NodeStrategy
from rclpy.exceptions import InvalidTopicNameException
from rclpy.expand_topic_name import expand_topic_name
from rclpy.qos import QoSProfile
from rclpy.validate_full_topic_name import validate_full_topic_name


def _positive_float(text: str) -> float:
    value = float(text)
    if value <= 0.0:
        raise argparse.ArgumentTypeError('value must be positive')
    return value


def _nonnegative_int(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError('value must be a non-negative integer')
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``list``, ``echo`` and ``pub`` verbs."""
    verbs = parser.add_subparsers(dest='verb', metavar='Commands')
    common = {'epilog': STANDIN_NOTE,
              'formatter_class': argparse.RawDescriptionHelpFormatter}

    sub = verbs.add_parser('list', help='Output a list of available topics',
                           description='Output a list of available topics', **common)
    sub.add_argument('-t', '--show-types', action='store_true',
                     help='Additionally show the topic type')
    sub.add_argument('-c', '--count-topics', action='store_true',
                     help='Only display the number of topics discovered')
    sub.add_argument('--include-hidden-topics', action='store_true',
                     help='Consider hidden topics as well')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=list_main)

    sub = verbs.add_parser('echo', help='Output messages from a topic',
                           description='Output messages from a topic', **common)
    sub.add_argument('topic_name', help="Name of the ROS topic to listen to (e.g. '/chatter')")
    sub.add_argument('message_type', nargs='?',
                     help="Type of the ROS message (e.g. 'std_msgs/msg/String'); "
                          'default: the type the graph shows for the topic')
    sub.add_argument('--once', action='store_true',
                     help='Print the first message received and then exit')
    sub.add_argument('--timeout', type=_positive_float, metavar='SECONDS',
                     help='Give up (exit code 1) after this many seconds without a message '
                          '(stand-in option)')
    sub.add_argument('-f', '--full-length', action='store_true',
                     help='Output all elements for arrays, bytes, and string with a length > '
                          "'--truncate-length', by default they are truncated after "
                          "'--truncate-length' elements with '...'")
    sub.add_argument('-l', '--truncate-length', type=_nonnegative_int,
                     default=api.DEFAULT_TRUNCATE_LENGTH,
                     help='The length to truncate arrays, bytes, and string to '
                          '(default: %(default)s)')
    sub.add_argument('--no-arr', action='store_true', help="Don't print array fields of messages")
    sub.add_argument('--no-str', action='store_true',
                     help="Don't print string fields of messages")
    sub.add_argument('--flow-style', action='store_true',
                     help='Print collections in the block style (not available with csv format)')
    add_qos_arguments(sub, 'subscribe')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=echo_main)

    sub = verbs.add_parser('pub', help='Publish a message to a topic',
                           description='Publish a message to a topic', **common)
    sub.add_argument('topic_name', help="Name of the ROS topic to publish to (e.g. '/chatter')")
    sub.add_argument('message_type', help="Type of the ROS message (e.g. 'std_msgs/String')")
    sub.add_argument('values', nargs='?', default='{}',
                     help='Values to fill the message with in YAML format (e.g. "data: Hello '
                          'World"), otherwise the message will be published with default '
                          'values')
    sub.add_argument('-r', '--rate', metavar='N', type=_positive_float, default=1.0,
                     help='Publishing rate in Hz (default: 1)')
    sub.add_argument('-p', '--print', metavar='N', type=int, default=1,
                     help='Only print every N-th published message (default: 1)')
    group = sub.add_mutually_exclusive_group()
    group.add_argument('-1', '--once', action='store_true', help='Publish one message and exit')
    group.add_argument('-t', '--times', type=_nonnegative_int, default=0,
                       help='Publish this number of times and then exit')
    sub.add_argument('--keep-alive', metavar='N', type=_positive_float, default=0.1,
                     help='Keep publishing node alive for N seconds after the last msg '
                          '(default: 0.1)')
    sub.add_argument('-n', '--node-name', help='Name of the created publishing node')
    sub.add_argument('-w', '--wait-matching-subscriptions', type=_nonnegative_int,
                     metavar='N',
                     help='Wait until finding the specified number of matching subscriptions. '
                          'Defaults to 1 when using "-1"/"--once"/"--times", otherwise '
                          'defaults to 0.')
    sub.add_argument('--wait-timeout', type=_positive_float, metavar='SECONDS',
                     help='Give up (exit code 1) when the subscriptions are not matched within '
                          'this many seconds (stand-in option; default: wait, as ros2cli does)')
    add_qos_arguments(sub, 'publish')
    add_spin_time_argument(sub)
    sub.set_defaults(verb_main=pub_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


def _expand(node: DirectNode, topic_name: str) -> str:
    try:
        expanded = expand_topic_name(topic_name, node.node.get_name(), node.node.get_namespace())
        validate_full_topic_name(expanded)
    except (ValueError, InvalidTopicNameException) as error:
        raise RuntimeError(str(error)) from error
    return expanded


# --- list -----------------------------------------------------------------------------------

def list_main(args: argparse.Namespace) -> int:
    """Print the topics of the graph, sorted, one a line."""
    with NodeStrategy(args) as strategy:
        topics = strategy.graph().topics
    lines = api.topic_list_lines(topics, args.show_types, args.include_hidden_topics)
    if args.count_topics:
        print(len(lines))
    else:
        for line in lines:
            print(line)
    return 0


# --- echo -----------------------------------------------------------------------------------

# How often echo looks again at the publishers it matched, to follow their QoS [s].
QOS_FOLLOW_PERIOD = 0.2


def _single_type(topic: str, types: Optional[list]) -> Optional[str]:
    if types and len(types) > 1:
        raise RuntimeError(f"Cannot echo topic '{topic}', as it contains more than one "
                           f"type: [{', '.join(types)}]")
    return types[0] if types else None


def _publisher_types(node: DirectNode, topic: str) -> Optional[list]:
    types = sorted({info.topic_type for info in node.node.get_publishers_info_by_topic(topic)})
    return types or None


class _Subscriber:
    """
    The echo's subscription, made again when the publishers' QoS asks for another.

    A late subscriber gets a latched message only with transient-local durability, and that
    is chosen from the publishers' offers. A publisher that appears after the subscription
    was made (or that this node discovers later than the daemon did) can change the choice:
    the subscription is then made again with it, so that ``--once /map`` always gets the map.
    QoS options given on the command line are kept as they are.
    """

    def __init__(self, node: DirectNode, msg_class: type, topic: str, callback,
                 args: argparse.Namespace, offered: list):
        self._node, self._msg_class, self._topic = node, msg_class, topic
        self._callback, self._args = callback, args
        self._follow = args.qos_reliability is None and args.qos_durability is None
        self._subscription = None
        self._policies = None
        self._checked = time.monotonic()
        self._subscribe(offered, print_notes=True)

    def _subscribe(self, offered: list, print_notes: bool = False) -> None:
        profile, notes = subscription_qos(offered)
        if print_notes:
            for note in notes:
                print(note)
        profile = apply_qos_arguments(profile, self._args)
        policies = (profile.reliability, profile.durability)
        if policies == self._policies:
            return
        if self._subscription is not None:
            self._node.node.destroy_subscription(self._subscription)
        self._subscription = self._node.node.create_subscription(
            self._msg_class, self._topic, self._callback, profile)
        self._policies = policies

    def follow(self) -> None:
        """Subscribe again if the publishers this node now sees ask for other policies."""
        now = time.monotonic()
        if not self._follow or now - self._checked < QOS_FOLLOW_PERIOD:
            return
        self._checked = now
        offered = [info.qos_profile
                   for info in self._node.node.get_publishers_info_by_topic(self._topic)]
        if offered:
            self._subscribe(offered)


def echo_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the messages of a topic as YAML, each followed by ``---``."""
    msg_class = None
    if args.message_type is not None:
        try:
            msg_class = api.import_interface(args.message_type, 'msg')
        except ValueError:
            return 'The passed message type is invalid'
    deadline = None if args.timeout is None else time.monotonic() + args.timeout
    truncate_length = None if args.full_length else args.truncate_length
    with NodeStrategy(args) as strategy:
        graph = strategy.graph()
        node = strategy.direct_node()
        topic = _expand(node, args.topic_name)
        offered = [endpoint.qos for endpoint in graph.publishers(topic)]
        if msg_class is None:
            type_text = _single_type(topic, graph.topic_types(topic))
            if type_text is None:
                print(f'WARNING: topic [{args.topic_name}] does not appear to be published yet',
                      flush=True)
                while type_text is None:
                    if deadline is not None and time.monotonic() >= deadline:
                        return f'No publisher of {topic} appeared within {args.timeout:g} s'
                    node.spin_once(0.1)
                    type_text = _single_type(topic, _publisher_types(node, topic))
                offered = [info.qos_profile
                           for info in node.node.get_publishers_info_by_topic(topic)]
            try:
                msg_class = api.import_interface(type_text, 'msg')
            except ValueError:
                return f"The message type '{type_text}' is invalid"
        received = 0

        def on_message(msg) -> None:
            nonlocal received
            if args.once and received:
                return
            received += 1
            print(api.format_echo(msg, truncate_length, args.no_arr, args.no_str,
                                  args.flow_style), flush=True)

        subscriber = _Subscriber(node, msg_class, topic, on_message, args, offered)

        def done() -> bool:
            subscriber.follow()
            return args.once and received > 0

        left = None if deadline is None else max(0.0, deadline - time.monotonic())
        if not node.spin_until(done, left):
            return f'No message on {topic} within {args.timeout:g} s'
    return 0


# --- pub ------------------------------------------------------------------------------------

def pub_main(args: argparse.Namespace) -> Union[int, str]:
    """Publish a message built from YAML, once, N times or at a rate until Ctrl-C."""
    try:
        msg_class = api.import_interface(args.message_type, 'msg')
    except ValueError:
        return 'The passed message type is invalid'
    try:
        values = api.load_values(args.values)
        msg, stamp_setters = api.populate_message(msg_class, values)
    except ValueError as error:
        return str(error)
    times = 1 if args.once else args.times
    wait_for = args.wait_matching_subscriptions
    if wait_for is None:
        wait_for = 1 if times else 0
    qos = apply_qos_arguments(QoSProfile(depth=10), args)
    with DirectNode(node_name=args.node_name, spin_time=args.spin_time) as node:
        publisher = node.node.create_publisher(msg_class, args.topic_name, qos)
        started = time.monotonic()
        last_note = None
        while publisher.get_subscription_count() < wait_for:
            now = time.monotonic()
            if args.wait_timeout is not None and now - started >= args.wait_timeout:
                return (f'Timed out waiting for {wait_for} matching subscription(s) after '
                        f'{args.wait_timeout:g} s')
            if last_note is None or now - last_note >= 1.0:
                print(f'Waiting for at least {wait_for} matching subscription(s)...',
                      flush=True)
                last_note = now
            node.spin_once(0.1)
        print('publisher: beginning loop')
        count = 0

        def publish() -> None:
            nonlocal count
            stamp = node.node.get_clock().now().to_msg()
            for setter in stamp_setters:
                setter(stamp)
            count += 1
            if args.print and count % args.print == 0:
                print('publishing #%d: %r\n' % (count, msg), flush=True)
            publisher.publish(msg)

        publish()
        if times != 1:
            timer = node.node.create_timer(1.0 / args.rate, publish)
            node.spin_until(lambda: times != 0 and count >= times)
            node.node.destroy_timer(timer)
        # Give the last message time to reach the wire (and late joiners of a transient
        # local topic time to get it) before the node goes away.
        node.spin_for(args.keep_alive)
    sys.stdout.flush()
    return 0
