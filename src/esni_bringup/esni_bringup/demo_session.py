"""
The demo's conversation with a running graph: explore, segment, command, report, draw.

Only public interfaces are used (the Explore action, latched topics, /esni/command and
/esni/task_status); the home file is read only to score the segmentation against its
ground truth, when it has one (a floor-plan picture has none).
"""

import argparse
import pathlib
import sys
import time

from esni_bringup.robot_client import RobotClient
from esni_core.codes import ExploreError, TaskState
from esni_core.home import Home
from esni_core.knowledge import KnowledgeBase
from esni_core.room_names import person_names, Rooms
from esni_language.corpus import PAPER_COMMANDS
from esni_ros.codes import code_name, code_of
from esni_ros.task_client import TaskClient, TaskOutcome
import numpy as np


class Stopwatch:
    """Wall time per demo stage, for the closing report."""

    def __init__(self):
        self.stages: list[tuple[str, float]] = []
        self._start = time.monotonic()
        self._mark = self._start

    def lap(self, stage: str) -> None:
        """End ``stage`` now."""
        now = time.monotonic()
        self.stages.append((stage, now - self._mark))
        self._mark = now

    def report(self) -> str:
        """Return one line per stage with its share of the total."""
        total = max(time.monotonic() - self._start, 1e-9)
        lines = [f'  {stage:<14s} {seconds:6.1f} s  {100 * seconds / total:4.0f} %'
                 for stage, seconds in self.stages]
        return '\n'.join(lines + [f'  {"total":<14s} {total:6.1f} s'])


def progress_bar(fraction: float, width: int = 30) -> str:
    """Return ``[#####-----]`` for a fraction in [0, 1]."""
    filled = int(round(max(0.0, min(fraction, 1.0)) * width))
    return '[' + '#' * filled + '-' * (width - filled) + ']'


class Progress:
    """An exploration progress line: redrawn in place on a terminal, every 10 % otherwise."""

    def __init__(self, stream=sys.stdout):
        self.stream = stream
        self.tty = stream.isatty()
        self._last_decile = -1

    def update(self, step: int, visited: float, seen: float) -> None:
        """Show the exploration's progress."""
        line = f'  exploring {progress_bar(visited)} {100 * visited:5.1f} % visited, ' \
               f'{100 * seen:5.1f} % seen, step {step}'
        if self.tty:
            self.stream.write('\r' + line)
        elif int(visited * 10) > self._last_decile:
            self._last_decile = int(visited * 10)
            self.stream.write(line + '\n')
        self.stream.flush()

    def done(self) -> None:
        """End the progress line."""
        if self.tty:
            self.stream.write('\n')


def run_session(args: argparse.Namespace, home: Home, knowledge_base: KnowledgeBase,
                out: pathlib.Path, clock: Stopwatch, supervisor) -> int:
    """Run the demo against the started graph; return the exit code."""
    from esni_ros.client_node import ClientNode
    # Its close() joins the spin thread before rclpy goes (see ClientNode.close).
    with ClientNode('esni_demo', num_threads=2, start_parameter_services=False) as session:
        session.spin_in_background()
        robot = RobotClient(session.node)
        tasks = TaskClient(session.node)
        return _session(args, home, knowledge_base, out, clock, supervisor, robot, tasks)


def _session(args, home, knowledge_base, out, clock, supervisor, robot: RobotClient,
             tasks: TaskClient) -> int:
    # Imported here: matplotlib and scipy are slow to import for every other esni command.
    from esni_core.render import render_scene
    from esni_segmentation.scoring import score
    from esni_segmentation.segmentation import Segmentation

    immovable = {name for name, info in knowledge_base.objects.items() if not info.movable}
    walkable = int(np.sum(~home.blocked(immovable)))
    max_steps = args.max_steps or 20 * walkable
    print(f'\n1. Exploration ({args.strategy}, at most {max_steps} steps)')
    progress = Progress()
    try:
        result = robot.explore(max_steps, args.strategy,
                               lambda f: progress.update(f.step, f.visited_fraction,
                                                         f.seen_fraction))
    except RuntimeError as error:
        progress.done()
        print(f'esni demo: exploration failed: {error}', file=sys.stderr)
        return 1
    progress.done()
    explored = code_of(result) is ExploreError.NONE
    print(f'  {"done" if explored else "FAILED"}: {result.steps} steps, '
          f'{100 * result.visited_fraction:.1f} % visited, {100 * result.seen_fraction:.1f} % '
          f'seen, {result.objects_found} objects remembered'
          + ('' if explored else f' ({result.error_msg})'))
    clock.lap('exploration')

    print('\n2. Segmentation')
    try:
        sections = robot.wait_for_sections(60)
    except RuntimeError as error:
        print(f'esni demo: {error}', file=sys.stderr)
        return 1
    labels = robot.labels()
    segmentation = Segmentation(labels, list(sections.names), sections.method)
    quality = score(segmentation, home, knowledge_base)
    # A home without ground-truth sections (a floor plan) has no cell to score.
    scored = quality.evaluated_cells > 0
    # the commander's words
    rooms = person_names(Rooms.from_labels(labels, sections.names,
                                           given_names=list(sections.given_names)))
    print(f'  {sections.method}: {len(sections.names)} sections ({", ".join(rooms.values())}), '
          + (f'accuracy {100 * quality.accuracy:.1f} % against the ground truth' if scored
             else 'not scored: the home has no ground truth'))
    scene = {'occupancy': robot.occupancy(), 'labels': labels,
             'section_names': list(sections.names),
             'boundary_points': robot.boundary_points(),
             'objects': robot.remembered_objects()}
    explored_path = robot.take_trajectory()
    render_scene(out / 'map.png', **scene, robot=explored_path[-1] if explored_path else None,
                 trajectory=explored_path,
                 title=f'{home.name}: explored map, {sections.method} sections')
    clock.lap('segmentation')

    print('\n3. Commands')
    outcomes: list[TaskOutcome] = []
    if not tasks.wait_for_commander(30):
        print('esni demo: nothing subscribes /esni/command', file=sys.stderr)
        return 1
    for index, text in enumerate(args.commands or PAPER_COMMANDS, start=1):
        robot.take_trajectory()
        outcome = tasks.send(text)
        finished = tasks.wait(outcome, args.task_timeout)
        outcomes.append(outcome)
        _print_outcome(index, outcome, finished)
        trajectory = robot.take_trajectory()
        scene['objects'] = robot.remembered_objects()
        render_scene(out / f'task_{index}.png', **scene,
                     robot=trajectory[-1] if trajectory else None, trajectory=trajectory,
                     title=f'{index}. {text}')
        if supervisor is not None:
            for message in supervisor.check():
                print(f'  ! {message}')
    clock.lap('commands')

    succeeded = sum(outcome.succeeded for outcome in outcomes)
    print('\nReport')
    print(f'  coverage: {100 * result.visited_fraction:.1f} % of the known walkable cells '
          f'visited, {100 * result.seen_fraction:.1f} % of the map seen, '
          f'{result.steps} steps')
    print(f'  segmentation: {100 * quality.accuracy:.1f} % of cells right, '
          f'{quality.sections_recognised}/{quality.sections_truth} sections recognised'
          if scored else f'  segmentation: {len(sections.names)} sections, no ground truth '
          f'to score them against')
    print(f'  tasks: {succeeded}/{len(outcomes)} succeeded, '
          f'{sum(_steps(o) for o in outcomes)} robot steps')
    print(f'  pictures: {out}/map.png, {out}/task_1.png … task_{len(outcomes)}.png')
    print('  wall time:')
    print(clock.report())
    return 0 if explored and succeeded == len(outcomes) else 1


def _steps(outcome: TaskOutcome) -> int:
    return outcome.final.robot_steps if outcome.final is not None else 0


def _print_outcome(index: int, outcome: TaskOutcome, finished: bool) -> None:
    print(f'\n  {index}. "{outcome.command}"')
    if outcome.plan is not None and outcome.plan.query:
        print(f'     query: {outcome.plan.query}[{", ".join(outcome.plan.args)}]')
        print(f'     tasks: {" -> ".join(step.text for step in outcome.plan.steps)}')
    for status in outcome.statuses:
        if status.state == TaskState.ASKING:  # nobody answers a demo: it times out, refused
            print(f'     asked: {status.message}')
    if not finished:
        print('     outcome: TIMED OUT (no final status)')
        return
    state = code_name(TaskState, outcome.final.state)
    print(f'     outcome: {state}: {outcome.reply} ({_steps(outcome)} steps)')
