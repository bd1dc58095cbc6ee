"""``esni render [-o FILE] [--timeout S] [--truth]``: a picture of what the robot knows now."""

import argparse
import sys

HELP = 'draw the live map, sections, boundary points, objects, robot and path into a PNG'

DEFAULT_OUTPUT = 'out/render.png'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``render``."""
    parser.add_argument('-o', '--output', default=DEFAULT_OUTPUT, metavar='FILE',
                        help=f'PNG file to write (default: {DEFAULT_OUTPUT})')
    parser.add_argument('--timeout', type=float, default=5.0, metavar='S',
                        help='wait up to S seconds for the latched topics (default: 5)')
    parser.add_argument('--truth', action='store_true',
                        help='draw the ground truth /esni/sim/map instead of /map')


def run(args: argparse.Namespace) -> int:
    """
    Collect the latched topics, draw them and print what was drawn.

    :returns: 0 when the PNG is written, 1 when no map arrived within the timeout.
    """
    from esni_core.render import render_scene
    from esni_ros.topic_snapshot import MAP, RosSession, SECTIONS, TopicSnapshot, TRUTH_MAP

    with RosSession('esni_render') as session:
        snapshot = TopicSnapshot(session.node)
        snapshot.wait(lambda: session.spin_once(0.05), args.timeout)
        state = snapshot.state
        now_ns = session.node.get_clock().now().nanoseconds  # the objects' ages count from now
    if not state.has_grid(args.truth):
        waited = ', '.join(sorted(snapshot.topics))
        need = TRUTH_MAP if args.truth else f'{MAP} or {SECTIONS}'
        got = ', '.join(sorted(snapshot.received)) or 'nothing'
        print(f'esni render: no {need} within {args.timeout:g} s (waited for {waited}; '
              f'received: {got}). Is the robot running (./esni up)?', file=sys.stderr)
        return 1
    title = 'ground truth' if args.truth else 'what the robot knows'
    robot = state.robot_cell()
    if robot is not None:
        room = state.room_at(robot)
        title += f': robot at {robot}' + (f' in {room}' if room else '')
    result = render_scene(args.output, **state.scene(truth=args.truth, title=title,
                                                     now_ns=now_ns))
    print(f'wrote {result.path} ({result.width_px}x{result.height_px}): {state.describe()}')
    for error in state.errors:
        print(f'esni render: ignored a message: {error}', file=sys.stderr)
    return 0
