"""
``esni rooms``: the robot's rooms and the person's corrections of them.

``esni rooms`` lists the rooms (with the names people gave them) and the corrections in
force; ``rename ROOM NAME``, ``merge ROOM OTHER``, ``split ROOM --line X1 Y1 X2 Y2``,
``undo`` and ``clear`` correct them. ROOM is a section id (``bedroom_2``) or a given name
(``"Anna's room"``); NAME a section kind (``kitchen``: the room's kind changes) or any other
name (the room keeps its kind and gains the name); the line's ends are in metres, frame
``map``. It calls ``esni/correct_sections`` (the segmentation node) on the running graph.
"""

import argparse
import sys

from esni_core.codes import CorrectAction

HELP = ('list the rooms and correct them: rename, merge or split rooms, undo, clear '
        '(esni/correct_sections)')

EXIT_REFUSED = 1
EXIT_NO_GRAPH = 4
EXIT_TIMEOUT = 5


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the actions of ``rooms`` and their arguments."""
    parser.add_argument('--timeout', type=float, default=10.0, metavar='S',
                        help='wait S seconds for the segmentation node (default: 10)')
    actions = parser.add_subparsers(dest='action', metavar='ACTION')
    actions.add_parser('list', help='list the rooms and the corrections (the default)')
    rename = actions.add_parser('rename', help='give a room a kind or a name')
    rename.add_argument('room', help='a section id (bedroom_2) or a given name')
    rename.add_argument('name', help='a section kind (kitchen) or a name ("Anna\'s room")')
    merge = actions.add_parser('merge', help='make two rooms that touch one room')
    merge.add_argument('room', help='the room that stays (its kind and name)')
    merge.add_argument('other', help='the room that joins it')
    split = actions.add_parser('split', help='cut a room in two along a line')
    split.add_argument('room', nargs='?', help='the room (default: the one under the line)')
    split.add_argument('--line', type=float, nargs=4, required=True,
                       metavar=('X1', 'Y1', 'X2', 'Y2'),
                       help="the line's ends in the map frame [m], drawn across the room")
    actions.add_parser('undo', help='take back the last correction')
    actions.add_parser('clear', help='take back every correction')


def request_of(args: argparse.Namespace):
    """Return the CorrectSections request the arguments ask for."""
    from esni_interfaces.srv import CorrectSections
    from geometry_msgs.msg import Point
    action = args.action or 'list'
    request = CorrectSections.Request(action=CorrectAction[action.upper()])
    if action == 'rename':
        request.rooms, request.new_name = [args.room], args.name
    elif action == 'merge':
        request.rooms = [args.room, args.other]
    elif action == 'split':
        request.rooms = [args.room] if args.room else []
        x1, y1, x2, y2 = args.line
        request.line_start, request.line_end = Point(x=x1, y=y1), Point(x=x2, y=y2)
    return request


def report(response) -> str:
    """Return what a response says, as printed: the message, the rooms, the corrections."""
    lines = [response.message, 'rooms:']
    given = list(response.given_names) or [''] * len(response.names)
    width = max((len(name) for name in response.names), default=0)
    lines += [f'  {name:<{width}}  "{text}"' if text else f'  {name}'
              for name, text in zip(response.names, given)] or ['  none yet']
    lines.append('corrections:')
    lines += [f'  {number}. {text}' for number, text in
              enumerate(response.corrections, start=1)] or ['  none']
    return '\n'.join(lines)


def run(args: argparse.Namespace) -> int:
    """
    Call the service and print the answer.

    :returns: 0 done, 1 refused (the reason on stderr), 4 no segmentation node, 5 timeout.
    """
    from esni_interfaces.srv import CorrectSections
    from esni_ros.client_node import ClientNode
    from esni_ros.services import call_with_timeout, wait_for_answer
    request = request_of(args)
    with ClientNode('esni_rooms', start_parameter_services=False) as session:
        session.spin_in_background()
        client = session.node.create_client(CorrectSections, 'esni/correct_sections')
        # A list changes nothing: asked until answered, so that the real request's answer
        # is not lost to a server that has not matched this client yet (esni_ros.services).
        listed = wait_for_answer(client, lambda: CorrectSections.Request(
            action=CorrectAction.LIST), args.timeout)
        if listed is None:
            print('esni rooms: no segmentation node answers /esni/correct_sections within '
                  f'{args.timeout:g} s: start the robot with ./esni up', file=sys.stderr)
            return EXIT_NO_GRAPH
        response = listed if request.action == CorrectAction.LIST else \
            call_with_timeout(client, request, args.timeout)
        if response is None:
            print(f'esni rooms: no answer within {args.timeout:g} s', file=sys.stderr)
            return EXIT_TIMEOUT
    if not response.success:
        print(f'esni rooms: {response.message}', file=sys.stderr)
        print(report(response).split('\n', 1)[1])
        return EXIT_REFUSED
    print(report(response))
    return 0
