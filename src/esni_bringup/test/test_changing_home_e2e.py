"""
A home that changes under the whole graph: objects moved and doors closed mid-task.

One graph for the module (config/graph.yaml, each node its own process) on the paper home,
explored once. The changes come from the sim's ``esni/sim/change`` service, as a person in
the home would make them, at an event of the task (its status says RUNNING a step and the
robot has moved since), never after a fixed sleep. Every outcome is judged by the sim's
ground truth. The paper home's doors: the bathroom has one (to the bedroom); the studio
two (to the kitchen and the balcony).

1. a door closed on the route: the robot replans through the other door and arrives;
2. the only door closed: the task fails naming the door, after the commander's bounded
   wait; opened during the wait, the same task succeeds;
3. the object of a Bring moved while the robot drives to it: the robot searches again and
   brings it;
4. an object taken away while the robot looks at it: "where is my ..." says where it was
   last seen and that it is not there any more, searches, and finds it.
"""

from esni_bringup import reliability
from esni_interfaces.msg import TaskStatus
from esni_interfaces.srv import Change
import pytest

COMMAND = 120.0  # longest wait for one command's final status [s]
DOOR_WAIT = 6.0  # the commander's doors.wait [s]


@pytest.fixture(scope='module')
def rig(tmp_path_factory):
    log_dir = tmp_path_factory.mktemp('logs')
    print(f'node logs in {log_dir}')
    with reliability.explored_graph('paper', 'changing_home_user', overrides={
            'commander': {'doors.wait': DOOR_WAIT, 'doors.retry_period': 1.0},
            'navigator': {'step_delay': 0.05}}, log_dir=log_dir) as rig:
        yield rig


def change(user, event: str) -> None:
    """Change the home now, through the sim's service; fail on a refusal."""
    response = user.call('change', Change.Request(event=event))
    assert response.success, f'{event!r}: {response.message}'


def on_its_way(user, outcome, step: str) -> None:
    """Wait until the task runs ``step`` and the robot has moved since."""
    reliability.wait(lambda: any(s.state == TaskStatus.RUNNING and s.current_step == step
                                 for s in outcome.statuses) or outcome.final is not None,
                     COMMAND, f'{outcome.command!r} at {step}')
    assert outcome.final is None, f'ended before {step}: {outcome.final.message}'
    assert user.wait_moved(user.moves, COMMAND, unless=lambda: outcome.final is not None), \
        f'{outcome.command!r} ended before a move in {step}'


def true_room(truth: dict, cell) -> str:
    """Return the true section of ``cell`` or of a 4-neighbour ('' for none)."""
    labels, names = truth['labels'], truth['section_names']
    x, y = cell
    for nx, ny in ((x, y), (x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
        if 0 <= ny < labels.shape[0] and 0 <= nx < labels.shape[1] and labels[ny, nx] >= 0:
            return names[labels[ny, nx]]
    return ''


def object_cell(truth: dict, name: str):
    """Return the true cell of the only object called ``name``."""
    cells = [cell for (n, cell, _) in truth['objects'].values() if n == name]
    assert len(cells) == 1, f'{name}: {cells}'
    return cells[0]


def start_in(user, room: str) -> None:
    final = user.run(f'go to the {room}', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message


def test_a_door_closed_on_the_route_makes_the_robot_go_round(rig):
    _, user = rig
    start_in(user, 'bedroom')
    outcome = user.say('go to the studio')
    on_its_way(user, outcome, 'navigate(studio)')
    change(user, 'close door kitchen|studio')
    try:
        final = user.wait_final(outcome, COMMAND)
        assert final.state == TaskStatus.SUCCEEDED, final.message
        assert true_room(user.truth(), user.truth()['robot']) == 'studio'
    finally:
        change(user, 'open door kitchen|studio')


def test_the_only_door_closed_fails_naming_it_and_an_opened_door_lets_it_through(rig):
    _, user = rig
    start_in(user, 'kitchen')
    change(user, 'close door bathroom|bedroom')
    try:
        final = user.run('go to the bathroom', COMMAND)
        assert final.state == TaskStatus.FAILED, final.message
        assert 'door between the bathroom and the bedroom is closed' in final.message, \
            final.message
        assert true_room(user.truth(), user.truth()['robot']) != 'bathroom'
        # Again, and the door opens while the commander waits: it goes through.
        outcome = user.say('go to the bathroom')
        reliability.wait(lambda: any('closed' in s.message for s in outcome.statuses)
                         or outcome.final is not None, COMMAND, 'the robot waiting at the door')
        assert outcome.final is None, outcome.final.message
    finally:
        change(user, 'open door bathroom|bedroom')
    final = user.wait_final(outcome, COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert true_room(user.truth(), user.truth()['robot']) == 'bathroom'


def test_a_bring_whose_object_is_moved_on_the_way_searches_again(rig):
    _, user = rig
    start_in(user, 'living room')
    user.run('I am in the living room', COMMAND)
    outcome = user.say('bring me the toothbrush')
    on_its_way(user, outcome, 'navigate(toothbrush)')
    change(user, 'move toothbrush to studio')
    final = user.wait_final(outcome, COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    truth = user.truth()
    assert true_room(truth, object_cell(truth, 'toothbrush')) == 'living_room'
    assert truth['held'] == 0


def test_where_is_an_object_moved_from_under_the_robots_eyes(rig):
    _, user = rig
    final = user.run('where is my book', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    truth = user.truth()
    was = true_room(truth, object_cell(truth, 'book'))
    elsewhere = 'living_room' if was != 'living_room' else 'balcony'
    # Taken away while the robot looks at it: its memory sees the cell empty at once.
    change(user, f'move book to {elsewhere}')
    final = user.run('where is my book', COMMAND)
    assert final.state == TaskStatus.SUCCEEDED, final.message
    assert 'not there any more' in final.message, final.message
    truth = user.truth()
    book = object_cell(truth, 'book')
    assert true_room(truth, book) == elsewhere
    robot = truth['robot']
    assert abs(book[0] - robot[0]) + abs(book[1] - robot[1]) <= 1, (book, robot)
