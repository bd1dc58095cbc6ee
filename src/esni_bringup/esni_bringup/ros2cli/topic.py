"""
``ros2 topic list|echo|pub|info|type|find|hz|bw``, with ros2topic's (Jazzy) options and output.

Mirrors ``ros2topic/ros2topic/verb/{list,echo,pub,info,type,find,hz,bw}.py`` and
``ros2topic/ros2topic/api/__init__.py`` (``get_msg_class``: the type from the graph, waiting
with a warning while nothing publishes). The text and the hz and bw statistics are
``api.topic``; here is the argument parsing and the node. Unlike ros2topic's hz and bw, which
subscribe with the sensor-data profile (best effort, volatile), they subscribe as echo does,
with what the publishers offer, so that a latched topic's message counts too.
"""

import argparse
import sys
import time
from typing import Callable, Optional, Union

from esni_bringup.ros2cli import api
from esni_bringup.ros2cli import STANDIN_NOTE
from esni_bringup.ros2cli.api import topic as topic_api
from esni_bringup.ros2cli.direct import add_graph_arguments, add_qos_arguments
from esni_bringup.ros2cli.direct import add_spin_time_argument, apply_qos_arguments, DirectNode
from esni_bringup.ros2cli.direct import endpoint_of, full_topic_name, subscription_qos
from esni_bringup.ros2cli.strategy import NodeStrategy
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.qos import QoSProfile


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


def _positive_int(text: str) -> int:
    # ros2topic's hz and bw positive_int, with its message.
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value <= 0:
        raise argparse.ArgumentTypeError('value must be a positive integer')
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``list``, ``echo``, ``pub``, ``info``, ``type``, ``find``, ``hz``, ``bw`` verbs."""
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
    _add_graph_verbs(verbs, common)
    _add_statistics_verbs(verbs, common)


def _add_graph_verbs(verbs, common: dict) -> None:
    sub = verbs.add_parser('info', help='Print information about a topic',
                           description='Print information about a topic', **common)
    sub.add_argument('topic_name', help="Name of the ROS topic to get info (e.g. '/chatter')")
    sub.add_argument('--verbose', '-v', action='store_true',
                     help='Prints detailed information like the node name, node namespace, '
                          'topic type, GUID and QoS Profile of the publishers and subscribers '
                          'to this topic')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=info_main)

    sub = verbs.add_parser('type', help="Print a topic's type",
                           description="Print a topic's type", **common)
    sub.add_argument('topic_name', help="Name of the ROS topic to get type (e.g. '/chatter')")
    sub.add_argument('--include-hidden-topics', action='store_true',
                     help="Consider hidden topics as well (in ros2cli an option of 'ros2 "
                          "topic' itself)")
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=type_main)

    text = 'Output a list of available topics of a given type'
    sub = verbs.add_parser('find', help=text, description=text, **common)
    sub.add_argument('topic_type',
                     help="Name of the ROS topic type to filter for (e.g. 'std_msg/msg/String')")
    sub.add_argument('-c', '--count-topics', action='store_true',
                     help='Only display the number of topics discovered')
    sub.add_argument('--include-hidden-topics', action='store_true',
                     help='Consider hidden topics as well')
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=find_main)


def _add_stop_arguments(sub) -> None:
    sub.add_argument('--reports', type=_positive_int, metavar='N',
                     help='Exit after printing N reports (stand-in option)')
    sub.add_argument('--timeout', type=_positive_float, metavar='SECONDS',
                     help='Stop after this many seconds; exit code 1 if no report was printed '
                          'by then (stand-in option)')
    # The subscription follows the publishers' QoS as echo's does, with no --qos-* options.
    sub.set_defaults(qos_depth=None, qos_history=None, qos_reliability=None,
                     qos_durability=None)


def _add_statistics_verbs(verbs, common: dict) -> None:
    text = 'Print the average receiving rate to screen'
    sub = verbs.add_parser(
        'hz', help=text, description=(
            'Print the average receiving rate to screen.\n\nnote:\n  This rate reflects the '
            'receiving rate on subscription, which might be affected by platform resources '
            "and QoS configuration, and may not exactly match the publisher's rate."),
        **common)
    sub.add_argument('topic_name', help="Name of the ROS topic to listen to (e.g. '/chatter')")
    sub.add_argument('--window', '-w', dest='window_size', type=_positive_int,
                     default=topic_api.HZ_DEFAULT_WINDOW, metavar='WINDOW',
                     help='window size, in # of messages, for calculating rate '
                          f'(default: {topic_api.HZ_DEFAULT_WINDOW})')
    sub.add_argument('--filter', dest='filter_expr', default=None, metavar='EXPR',
                     help='only measure messages matching the specified Python expression')
    sub.add_argument('--wall-time', dest='use_wtime', default=False, action='store_true',
                     help='calculates rate using wall time which can be helpful when clock is '
                          'not published during simulation')
    _add_stop_arguments(sub)
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=hz_main)

    text = 'Display bandwidth used by topic'
    sub = verbs.add_parser('bw', help=text, description=text, **common)
    sub.add_argument('topic', help='Topic name to monitor for bandwidth utilization')
    sub.add_argument('--window', '-w', type=_positive_int, default=topic_api.BW_DEFAULT_WINDOW,
                     metavar='WINDOW',
                     help='maximum window size, in # of messages, for calculating rate '
                          f'(default: {topic_api.BW_DEFAULT_WINDOW})')
    _add_stop_arguments(sub)
    add_graph_arguments(sub)
    sub.set_defaults(verb_main=bw_main)


def main(args: argparse.Namespace) -> Union[int, str, None]:
    """Run the chosen verb."""
    return args.verb_main(args)


# --- list -----------------------------------------------------------------------------------

def list_main(args: argparse.Namespace) -> int:
    """Print the topics of the graph, sorted, one a line."""
    with NodeStrategy(args) as strategy:
        topics = strategy.graph().topics
    _print_lines(api.topic_list_lines(topics, args.show_types, args.include_hidden_topics),
                 args.count_topics)
    return 0


def _print_lines(lines: list[str], count_only: bool) -> None:
    """Print the lines, one a line, or only how many there are (list and find ``-c``)."""
    if count_only:
        print(len(lines))
    else:
        for line in lines:
            print(line)


# --- echo -----------------------------------------------------------------------------------

# Longest wait of pub for its subscribers to acknowledge the last message [s].
ACK_WAIT = 5.0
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


class FollowingSubscription:
    """
    The echo's subscription, made again when the publishers' QoS asks for another.

    hz and bw subscribe through it too (bw and an unfiltered hz ``raw``: the serialized
    bytes, as ros2topic's bw takes them for their size).

    A late subscriber gets a latched message only with transient-local durability, and that
    is chosen from the publishers' offers. A publisher that appears after the subscription
    was made (or that this node discovers later than the daemon did) can change the choice:
    the subscription is then made again with it, so that ``--once /map`` always gets the map.
    The offers are merged by publisher (GID), so that a node still discovering the graph never
    narrows what the daemon knew; a policy given on the command line stays as given; and once
    a message arrived the subscription is kept (made again, a transient-local one would
    deliver the history a second time).
    """

    def __init__(self, node: DirectNode, msg_class: type, topic: str, callback,
                 args: argparse.Namespace, publishers: list, raw: bool = False):
        """
        Subscribe with the QoS that ``publishers`` (``api.graph.Endpoint``s) offer.

        :param args: the verb's ``--qos-*`` options, applied over the choice.
        """
        self._node, self._msg_class, self._topic = node, msg_class, topic
        self._callback, self._args, self._raw = callback, args, raw
        self._offers = {endpoint.gid: endpoint.qos for endpoint in publishers}
        self._subscription = None
        self.received = 0
        self.policies = None
        """The subscription's (reliability, durability)."""
        self._checked = time.monotonic()
        self._subscribe(print_notes=True)

    def _on_message(self, msg) -> None:
        self.received += 1
        self._callback(msg)

    def _subscribe(self, print_notes: bool = False) -> None:
        profile, notes = subscription_qos(list(self._offers.values()))
        if print_notes:
            for note in notes:
                print(note)
        profile = apply_qos_arguments(profile, self._args)
        policies = (profile.reliability, profile.durability)
        if policies == self.policies:
            return
        if self._subscription is not None:
            self._node.node.destroy_subscription(self._subscription)
        self._subscription = self._node.node.create_subscription(
            self._msg_class, self._topic, self._on_message, profile, raw=self._raw)
        self.policies = policies

    def follow(self) -> None:
        """Subscribe again if the publishers this node now sees ask for other policies."""
        now = time.monotonic()
        if self.received or now - self._checked < QOS_FOLLOW_PERIOD:
            return
        self._checked = now
        seen = [endpoint_of(info)
                for info in self._node.node.get_publishers_info_by_topic(self._topic)]
        new = {endpoint.gid: endpoint.qos for endpoint in seen
               if endpoint.gid not in self._offers}
        if new:
            self._offers.update(new)
            self._subscribe()


def _subscription_inputs(strategy: NodeStrategy, topic_name: str, msg_class: Optional[type],
                         left: Callable[[], Optional[float]],
                         timeout: Optional[float]) -> Union[str, tuple]:
    """
    Return ``(node, topic, message class, publishers)`` for a verb that subscribes.

    The type and the publishers come from the graph; while nothing publishes the topic, the
    verb's own node waits for a publisher (at most ``left()`` s), saying so as ros2topic does.
    Returns an error text instead when none appeared or the type cannot be imported.
    """
    graph = strategy.graph()
    node = strategy.direct_node()
    topic = full_topic_name(topic_name, node.node.get_name(), node.node.get_namespace())
    publishers = graph.publishers(topic)
    if msg_class is not None:
        return node, topic, msg_class, publishers
    type_text = _single_type(topic, graph.topic_types(topic))
    if type_text is None:
        print(f'WARNING: topic [{topic_name}] does not appear to be published yet', flush=True)
        if not node.spin_until(
                lambda: _single_type(topic, _publisher_types(node, topic)) is not None, left()):
            return f'No publisher of {topic} appeared within {timeout:g} s'
        type_text = _single_type(topic, _publisher_types(node, topic))
        publishers = [endpoint_of(info) for info in node.node.get_publishers_info_by_topic(topic)]
    try:
        return node, topic, api.import_interface(type_text, 'msg'), publishers
    except ValueError:
        return f"The message type '{type_text}' is invalid"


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

    def left() -> Optional[float]:
        return None if deadline is None else max(0.0, deadline - time.monotonic())

    with NodeStrategy(args) as strategy:
        inputs = _subscription_inputs(strategy, args.topic_name, msg_class, left, args.timeout)
        if isinstance(inputs, str):
            return inputs
        node, topic, msg_class, publishers = inputs
        received = 0

        def on_message(msg) -> None:
            nonlocal received
            if args.once and received:
                return
            received += 1
            print(api.format_echo(msg, truncate_length, args.no_arr, args.no_str,
                                  args.flow_style), flush=True)

        subscriber = FollowingSubscription(node, msg_class, topic, on_message, args, publishers)

        def done() -> bool:
            subscriber.follow()
            return args.once and received > 0

        if not node.spin_until(done, left()):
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
        # A subscriber this publisher has matched may not have matched it yet, and drops what
        # arrives before: reliable data is sent again until acknowledged, so wait (bounded)
        # for every acknowledgement before the node goes away, then --keep-alive (late
        # joiners of a transient local topic get it meanwhile).
        publisher.wait_for_all_acked(Duration(seconds=ACK_WAIT))
        node.spin_for(args.keep_alive)
    sys.stdout.flush()
    return 0


# --- info / type / find ---------------------------------------------------------------------

def info_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the topic's type, publisher and subscription counts (and endpoints with -v)."""
    with NodeStrategy(args) as strategy:
        graph = strategy.graph()
    try:
        text = topic_api.topic_info_text(graph, args.topic_name, args.verbose)
    except topic_api.UnknownTopic as error:
        return str(error)
    print(text, end='')
    return 0


def type_main(args: argparse.Namespace) -> int:
    """Print the topic's types, one a line; exit code 1 for an unknown topic."""
    with NodeStrategy(args) as strategy:
        topics = strategy.graph().topics
    types = topic_api.topic_types(topics, args.topic_name, args.include_hidden_topics)
    if types is None:
        return 1
    for type_text in types:
        print(type_text)
    return 0


def find_main(args: argparse.Namespace) -> int:
    """Print the topics of a type, one a line (or their number)."""
    with NodeStrategy(args) as strategy:
        topics = strategy.graph().topics
    _print_lines(topic_api.find_topics(topics, args.topic_type, args.include_hidden_topics),
                 args.count_topics)
    return 0


# --- hz / bw --------------------------------------------------------------------------------

class _Monitor:
    """
    What hz and bw share: the topic's type from the graph, the subscription, the stop rules.

    As ros2topic's ``get_msg_class(blocking=True)``: while nothing publishes the topic, a
    warning, then a wait (up to ``--timeout``). ``--reports`` and ``--timeout`` are the
    stand-in's way to end; ros2topic runs until Ctrl-C.
    """

    def __init__(self, args: argparse.Namespace, topic_name: str):
        self.args = args
        self.topic_name = topic_name
        self.reports = 0
        self._deadline = None if args.timeout is None else time.monotonic() + args.timeout

    def left(self) -> Optional[float]:
        """Return the seconds left before ``--timeout`` (None: no limit)."""
        return None if self._deadline is None else max(0.0, self._deadline - time.monotonic())

    def subscribe(self, strategy: NodeStrategy, callback, raw: bool) -> Union[str, tuple]:
        """Subscribe ``callback``; return ``(node, topic, subscriber)`` or an error text."""
        inputs = _subscription_inputs(strategy, self.topic_name, None, self.left,
                                      self.args.timeout)
        if isinstance(inputs, str):
            return inputs
        node, topic, msg_class, publishers = inputs
        subscriber = FollowingSubscription(node, msg_class, topic, callback, self.args,
                                           publishers, raw=raw)
        return node, topic, subscriber

    def printed(self, text: str) -> None:
        """Print one report."""
        print(text, flush=True)
        self.reports += 1

    def run(self, node: DirectNode, topic: str, subscriber: FollowingSubscription,
            step) -> Union[int, str]:
        """Spin, calling ``step`` after each turn, until ``--reports`` or ``--timeout``."""
        def done() -> bool:
            subscriber.follow()
            step()
            return self.args.reports is not None and self.reports >= self.args.reports

        if node.spin_until(done, self.left()) or self.reports:
            return 0
        return f'No report on {topic} within {self.args.timeout:g} s'


def _message_filter(expression: str):
    code = compile(expression, '<filter>', 'eval')

    def evaluate(m) -> bool:  # ros2topic evaluates the expression with the message as m
        return eval(code)
    return evaluate


def hz_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the receiving rate of a topic about once a second."""
    try:
        filter_fn = _message_filter(args.filter_expr) if args.filter_expr else None
    except SyntaxError as error:
        return f"Invalid --filter expression '{args.filter_expr}': {error.msg}"
    monitor = _Monitor(args, args.topic_name)
    window = topic_api.HzWindow(args.window_size)
    with NodeStrategy(args) as strategy:
        clock = (Clock(clock_type=ClockType.SYSTEM_TIME) if args.use_wtime
                 else strategy.direct_node().node.get_clock())

        def on_message(msg) -> None:
            if filter_fn is not None and not filter_fn(msg):
                return
            note = window.add(clock.now().nanoseconds)
            if note is not None:
                print(note, flush=True)

        def step() -> None:
            report = window.report()
            if report is not None:
                monitor.printed(report.text())

        subscribed = monitor.subscribe(strategy, on_message, raw=filter_fn is None)
        if isinstance(subscribed, str):
            return subscribed
        return monitor.run(*subscribed, step)


def bw_main(args: argparse.Namespace) -> Union[int, str]:
    """Print the bandwidth a topic uses, once a second."""
    monitor = _Monitor(args, args.topic)
    window = topic_api.BwWindow(args.window)
    with NodeStrategy(args) as strategy:
        subscribed = monitor.subscribe(
            strategy, lambda data: window.add(time.monotonic(), len(data)), raw=True)
        if isinstance(subscribed, str):
            return subscribed
        node, topic, subscriber = subscribed
        print(f'Subscribed to [{topic}]', flush=True)
        next_report = time.monotonic() + 1.0

        def step() -> None:
            nonlocal next_report
            now = time.monotonic()
            if now < next_report:
                return
            next_report = max(next_report + 1.0, now)  # a 1 s timer, as ros2topic's
            report = window.report(now)
            if report is not None:
                monitor.printed(report.text())

        return monitor.run(node, topic, subscriber, step)
