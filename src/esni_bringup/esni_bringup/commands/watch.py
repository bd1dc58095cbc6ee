"""``esni watch [--duration S]``: task statuses, replies, plans and robot moves, live."""

import argparse
import sys
import threading
import time
from typing import Callable, Optional, TextIO

HELP = 'print task statuses, replies, task plans and pose changes live (until Ctrl-C)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``watch``."""
    parser.add_argument('--duration', type=float, metavar='S',
                        help='stop after S seconds (default: at Ctrl-C)')


def stamp(now: Optional[float] = None) -> str:
    """Return the local wall-clock time as ``HH:MM:SS.mmm``."""
    now = time.time() if now is None else now
    return time.strftime('%H:%M:%S', time.localtime(now)) + f'.{int(now % 1 * 1000):03d}'


class Watcher:
    """Turn ESNI messages into one line each."""

    def __init__(self, write: Callable[[str], None], state=None):
        """
        Write each line with ``write``.

        :param state: the ``SceneState`` that knows the map geometry and sections (poses
            become cells and sections); a new empty one by default.
        """
        from esni_ros.topic_snapshot import SceneState
        self.write = write
        self.state = SceneState() if state is None else state
        self._last_cell = None
        self._last_point = None

    def _line(self, kind: str, text: str) -> None:
        self.write(f'{stamp()} {kind:<7} {text}')

    def on_status(self, msg) -> None:
        """Print a TaskStatus: task id, state name, step, moves, message (or the question)."""
        from esni_core.codes import TaskState
        from esni_ros.codes import code_name
        state = code_name(TaskState, msg.state)
        if msg.state == TaskState.ASKING:  # the question about a command, before any step
            self._line('status', f'#{msg.task_id} ASKING about "{msg.command}": {msg.message}')
            return
        parts = [f'#{msg.task_id} {state}']
        if msg.step_count:
            step = min(msg.step_index + 1, msg.step_count)
            parts.append(f'step {step}/{msg.step_count}')
        if msg.current_step:
            parts.append(msg.current_step)
        if msg.robot_steps:
            parts.append(f'{msg.robot_steps} moves')
        line = ' '.join(parts)
        if msg.message:
            line += f': {msg.message}'
        elif msg.command and state == 'ACCEPTED':
            line += f': "{msg.command}"'
        self._line('status', line)

    def on_reply(self, msg) -> None:
        """Print a reply sentence."""
        self._line('reply', msg.data)

    def on_plan(self, msg) -> None:
        """Print a TaskPlan: the command, its contextual query and its basic tasks."""
        query = f'{msg.query}[{", ".join(msg.args)}]' if msg.query else '(no query)'
        steps = ' -> '.join(step.text or f'{step.action}({step.target})' for step in msg.steps)
        text = f'"{msg.command}" => {query}' if msg.command else query
        self._line('plan', f'{text}: {steps}' if steps else text)

    def on_snapshot(self, topic: str, msg) -> None:
        """
        Print a change of the robot's cell or of its section (``state`` has the message).

        Until a map or section map gives the grid geometry, poses are printed in metres; the
        cell is printed as soon as the geometry arrives, and again with its room once the
        section map names it (or renames it), said as a person would ("in the kitchen").
        """
        from esni_ros.topic_snapshot import POSE
        cell = self.state.robot_cell()
        if cell is None:
            if topic == POSE:
                point = (round(msg.pose.position.x, 3), round(msg.pose.position.y, 3))
                if point != self._last_point:
                    self._last_point = point
                    self._line('pose', f'({point[0]:.2f}, {point[1]:.2f}) m')
            return
        room = self.state.room_at(cell)  # as a person says it: in the second bedroom
        if (cell, room) == self._last_cell:
            return
        self._last_cell = (cell, room)
        self._line('pose', f'{cell}' + (f' in {room}' if room else ''))


def run(args: argparse.Namespace, out: Optional[TextIO] = None) -> int:
    """
    Print the lines until Ctrl-C or the duration ends.

    :returns: 0.
    """
    from esni_interfaces.msg import TaskPlan, TaskStatus
    from esni_ros.qos import EVENTS
    from esni_ros.topic_snapshot import (MAP, POSE, RosSession, SECTIONS, SNAPSHOT_TOPICS,
                                         TopicSnapshot, TRUTH_MAP)
    from std_msgs.msg import String

    out = out or sys.stdout
    writing = threading.Lock()

    def write(line: str) -> None:
        # One write per line, one line at a time: callbacks on two threads once split a
        # line ("22:54" ... a whole other line ... ":06.893 pose").
        with writing:
            out.write(line + '\n')
            out.flush()

    if args.duration is not None and args.duration <= 0:
        print('esni watch: --duration must be positive', file=sys.stderr)
        return 2
    with RosSession('esni_watch') as session:
        node = session.node
        watcher = Watcher(write)
        # Events are volatile: only what happens from now on. Commander topics may also be
        # latched by their publisher; a volatile subscription matches both.
        node.create_subscription(TaskStatus, 'esni/task_status', watcher.on_status, EVENTS)
        node.create_subscription(String, 'esni/reply', watcher.on_reply, EVENTS)
        node.create_subscription(TaskPlan, 'esni/task_plan', watcher.on_plan, EVENTS)
        # The map geometry turns poses into cells, the section map names their section.
        snapshot = TopicSnapshot(node, {topic: SNAPSHOT_TOPICS[topic]
                                        for topic in (MAP, TRUTH_MAP, SECTIONS, POSE)},
                                 on_message=watcher.on_snapshot)
        watcher.state = snapshot.state
        until = f'for {args.duration:g} s' if args.duration else 'until Ctrl-C'
        write(f'{stamp()} watch   /esni/task_status, /esni/reply, /esni/task_plan, '
              f'/esni/pose {until}')
        session.spin_until(None if args.duration is None
                           else time.monotonic() + args.duration)
        session.drain()
    return 0
