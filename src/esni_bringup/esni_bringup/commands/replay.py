"""``esni replay FILE.mcap [-o DIR] [--every N]``: pictures from a recording."""

import argparse
import os
import sys

HELP = 'render a recording made by "esni record" to PNGs and print its message counts'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``replay``."""
    parser.add_argument('file', metavar='FILE.mcap', help='the recording')
    parser.add_argument('-o', '--output', metavar='DIR',
                        help='directory for the PNGs (default: out/replay/<FILE name>)')
    parser.add_argument('--every', type=int, metavar='N',
                        help='also draw a frame every N changes of the robot cell')
    parser.add_argument('--truth', action='store_true',
                        help='also draw the final state over the recorded ground truth')


def run(args: argparse.Namespace) -> int:
    """
    Print the recording's topics and counts, then draw its final state (and frames).

    :returns: 0 on success, 1 if the file cannot be read, 2 on bad options.
    """
    from esni_bringup.recording import iter_recording, topic_counts
    from esni_core.render import render_scene
    from esni_ros.topic_snapshot import POSE, SceneState

    if args.every is not None and args.every < 1:
        print('esni replay: --every must be at least 1', file=sys.stderr)
        return 2
    try:
        counts = topic_counts(args.file)
    except Exception as error:  # the mcap reader raises its own error types
        print(f'esni replay: cannot read {args.file}: {error}', file=sys.stderr)
        return 1
    print_counts(args.file, counts)
    stem = os.path.splitext(os.path.basename(args.file))[0]
    directory = args.output or os.path.join('out', 'replay', stem)
    state = SceneState()
    start_time = None
    last_time = 0
    changes = 0
    last_cell = None
    frames = []
    try:
        for topic, _, log_time, msg in iter_recording(args.file):
            start_time = log_time if start_time is None else start_time
            last_time = log_time
            if isinstance(msg, bytes) or not state.ingest(topic, msg) or topic != POSE:
                continue
            cell = state.robot_cell()
            if cell is None or cell == last_cell:
                continue
            if last_cell is not None:
                changes += 1
            last_cell = cell
            if args.every and changes and changes % args.every == 0 and state.has_grid():
                seconds = (log_time - start_time) / 1e9
                path = os.path.join(directory, f'frame_{len(frames) + 1:04d}.png')
                render_scene(path, **state.scene(
                    title=f'{stem}: t = {seconds:.1f} s, move {changes}, robot at {cell}'))
                frames.append(path)
    except Exception as error:  # a truncated file ends the replay, what was read is drawn
        print(f'esni replay: stopped reading {args.file}: {error}', file=sys.stderr)
    if frames:
        print(f'wrote {len(frames)} frames: {frames[0]} ... {frames[-1]}')
    if not state.has_grid():
        print('esni replay: the recording holds no /map, /esni/sim/map or /esni/sections: '
              'nothing to draw', file=sys.stderr)
        return 0 if counts else 1
    seconds = 0.0 if start_time is None else (last_time - start_time) / 1e9
    title = f'{stem}: end ({seconds:.1f} s, {changes} moves)'
    final = render_scene(os.path.join(directory, 'final.png'), **state.scene(title=title))
    print(f'wrote {final.path}: {state.describe()}')
    if args.truth and state.has_grid(truth=True):
        truth = render_scene(os.path.join(directory, 'final_truth.png'),
                             **state.scene(truth=True, title=title + ', ground truth'))
        print(f'wrote {truth.path}')
    for error in state.errors:
        print(f'esni replay: ignored a message: {error}', file=sys.stderr)
    return 0


def print_counts(path: str, counts: dict) -> None:
    """Print one line per topic (count, type) and the total."""
    print(f'{path}:')
    if counts:
        width = max(len(topic) for topic in counts)
        for topic in sorted(counts):
            type_name, count = counts[topic]
            print(f'  {topic:<{width}}  {count:>6}  {type_name}')
    print(f'{sum(count for _, count in counts.values())} messages on {len(counts)} topics')
