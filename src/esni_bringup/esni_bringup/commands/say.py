"""
``esni say "TEXT"`` / ``esni say --wav FILE``: give the robot a command and follow it.

When the commander is not sure of the command it asks back (the task is ASKING): the
question is printed with how to answer, and ``esni say`` keeps waiting for the task's end;
the user answers with another ``esni say yes`` (or ``no``, or the right command).
"""

import argparse
import sys
import time

from esni_core.codes import TaskState
from esni_ros.codes import code_name
from esni_ros.qos import EVENTS
from esni_ros.task_client import TaskClient
from std_msgs.msg import String

HELP = 'publish a command on /esni/command and follow it until the task ends'

EXIT_CODES = {TaskState.SUCCEEDED: 0, TaskState.FAILED: 1, TaskState.REFUSED: 2,
              TaskState.CANCELED: 3}
EXIT_NO_COMMANDER = 4
EXIT_TIMEOUT = 5
REPLY_WAIT = 5.0  # longest wait for the reply sentence after the final status [s]
ANSWER_HINT = ('  (the robot asks before it acts: answer with esni say yes, esni say no, or '
               'esni say "the right command"; this one waits for the answer)')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``say``."""
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument('text', nargs='?', help='the command, e.g. "bring me a banana"')
    source.add_argument('--wav', metavar='FILE', help='a WAV recording of the command (heard '
                        'as the speech node hears it, then published on /esni/heard with '
                        'its confidence)')
    parser.add_argument('--timeout', type=float, default=600.0, metavar='S',
                        help='give up after S seconds (default: 600)')


def run(args: argparse.Namespace) -> int:
    """
    Send the command and print its statuses and reply.

    :returns: 0 succeeded, 1 failed, 2 refused, 3 canceled, 4 no commander, 5 timeout.
    """
    text, heard, alternatives = args.text, None, ()
    if args.wav:
        heard_file = _hear(args.wav)
        if heard_file is None:
            return 2
        heard, alternatives = heard_file
        text = heard.text
        rescored = ' (rescored from the n-best list)' if heard.rescored else ''
        print(f'heard: "{text}", confidence {heard.confidence:.2f}{rescored}')
    from esni_ros.client_node import ClientNode
    # Its close() joins the spin thread before rclpy goes (see ClientNode.close).
    with ClientNode('esni_say', start_parameter_services=False) as session:
        session.spin_in_background()
        node = session.node
        client = TaskClient(node)
        replies = []

        def on_reply(msg: String) -> None:
            print(f'reply: {msg.data}', flush=True)
            replies.append(msg.data)

        node.create_subscription(String, 'esni/reply', on_reply, EVENTS)

        def on_status(outcome, status) -> None:
            print(_status_line(status), flush=True)
            if status.state == TaskState.ASKING and outcome.command == text:
                print(ANSWER_HINT, flush=True)

        client.on_status = on_status
        if not client.wait_for_commander(10.0, heard=heard is not None):
            topic = '/esni/command' if heard is None else '/esni/command and /esni/heard'
            print(f'esni say: nothing subscribes {topic}: start the robot with ./esni up',
                  file=sys.stderr)
            return EXIT_NO_COMMANDER
        outcome = client.send(text) if heard is None else \
            client.hear(text, heard.confidence, alternatives, source=args.wav)
        if not client.wait(outcome, args.timeout):
            print(f'esni say: no final status within {args.timeout:.0f} s', file=sys.stderr)
            return EXIT_TIMEOUT
        # The reply sentence comes on its own topic just after the final status (a question
        # asked before it was a reply too).
        deadline = time.monotonic() + REPLY_WAIT
        while outcome.final.message not in replies and time.monotonic() < deadline:
            time.sleep(0.02)
        return EXIT_CODES[TaskState(outcome.final.state)]


def _hear(path: str):
    """
    Return what a WAV file says, and the n-best list; None on an error (printed).

    :returns: ``(esni_language.hearing.Understanding, alternatives)`` or None.
    """
    from esni_core.knowledge import load_knowledge_base
    from esni_language.hearing import understand
    from esni_language.parser import Parser
    from esni_language.transcribe import Transcriber
    knowledge_base = load_knowledge_base()
    try:
        hearing = Transcriber(knowledge_base).hear_wav(path)
    except (OSError, ValueError) as error:
        print(f'esni say: cannot transcribe {path}: {error}', file=sys.stderr)
        return None
    if not hearing.text:
        print(f'esni say: heard no words in {path}', file=sys.stderr)
        return None
    return understand(hearing, Parser(knowledge_base).parse), hearing.alternatives


def _status_line(status) -> str:
    step = f' [{status.step_index + 1}/{status.step_count}] {status.current_step}' \
        if status.current_step else ''
    message = f': {status.message}' if status.message else ''
    return f'task {status.task_id} {code_name(TaskState, status.state)}{step}{message}'
