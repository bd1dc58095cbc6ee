"""
Tests of ``esni render`` and ``esni watch`` as a user runs them, against topics published here.

A publisher node in this process plays the robot: latched map, sections, graph, objects,
pose and plan, then task events. The commands run as ``python -m esni_bringup.cli``.
"""

import argparse
import subprocess
import sys
import time

from esni_bringup.commands import render as render_command
from esni_bringup.commands.watch import Watcher
from esni_core.render import FIGURE_SIZE_PX
from esni_interfaces.msg import (BasicTask, ObjectArray, SectionEdge, SectionGraph, SectionMap,
                                 TaskPlan, TaskStatus)
from esni_ros.conversions import (cell_to_pose, grid_to_occupancy, labels_to_section_map,
                                  map_info, to_cell_msgs, to_object_msg)
from esni_ros.qos import EVENTS, LATCHED
from esni_ros.testing import ClientNode, NodeProcess
from esni_ros.topic_snapshot import SceneState
from geometry_msgs.msg import PoseStamped
import matplotlib.image
from nav_msgs.msg import OccupancyGrid, Path
import numpy as np
import pytest
from std_msgs.msg import String

CLI = [sys.executable, '-m', 'esni_bringup.cli']
NAMES = ['kitchen', 'bedroom']
RESOLUTION = 0.25


def home_arrays():
    """Return (occupancy, labels) of a 12 x 10 two-room home with a door at (6, 4)."""
    occupancy = np.zeros((10, 12), dtype=np.int8)
    occupancy[0, :] = occupancy[-1, :] = occupancy[:, 0] = occupancy[:, -1] = 100
    occupancy[:, 6] = 100
    occupancy[4, 6] = 0
    labels = np.full((10, 12), -1, dtype=np.int16)
    labels[1:-1, 1:6] = 0
    labels[1:-1, 7:-1] = 1
    labels[4, 6] = 0
    return occupancy, labels


@pytest.fixture
def robot():
    """Yield a node publishing the latched topics of a robot standing in the kitchen."""
    robot = ClientNode('render_watch_test_robot')
    node = robot.node
    occupancy, labels = home_arrays()
    info = map_info(occupancy.shape, RESOLUTION)
    publishers = {}

    def latched(msg_type, topic, msg):
        publishers[topic] = node.create_publisher(msg_type, topic, LATCHED)
        publishers[topic].publish(msg)

    latched(OccupancyGrid, '/map', grid_to_occupancy(occupancy, RESOLUTION))
    latched(SectionMap, '/esni/sections', labels_to_section_map(labels, NAMES, info, 'voting'))
    latched(SectionGraph, '/esni/section_graph', SectionGraph(sections=NAMES, edges=[
        SectionEdge(section_a='kitchen', section_b='bedroom', boundary_a=to_cell_msgs([(6, 4)]),
                    boundary_b=to_cell_msgs([(7, 4)]))]))
    latched(ObjectArray, '/esni/objects', ObjectArray(objects=[
        to_object_msg(1, 'banana', (2, 2), True, 'fruit'),
        to_object_msg(2, 'bed', (10, 8), False)]))
    latched(PoseStamped, '/esni/pose', cell_to_pose((3, 4), RESOLUTION))
    path = Path(poses=[cell_to_pose(cell, RESOLUTION)
                       for cell in [(3, 4), (4, 4), (5, 4), (6, 4), (7, 4), (8, 4)]])
    latched(Path, '/esni/plan', path)
    try:
        yield node, publishers
    finally:
        robot.close()


def test_render_from_live_topics(robot, tmp_path):
    output = tmp_path / 'live.png'
    result = subprocess.run(CLI + ['render', '-o', str(output), '--timeout', '20'],
                            capture_output=True, text=True, timeout=90)
    assert result.returncode == 0, result.stdout + result.stderr
    assert output.is_file()
    image = matplotlib.image.imread(str(output))
    assert (image.shape[1], image.shape[0]) == FIGURE_SIZE_PX
    # Everything that was published is in the picture.
    assert 'map 12x10' in result.stdout and '2 sections' in result.stdout
    assert '2 objects' in result.stdout and 'robot at (3, 4)' in result.stdout
    assert 'plan of 6 cells' in result.stdout and '2 boundary points' in result.stdout


def test_render_draws_a_door_the_events_say_is_closed(robot, tmp_path):
    from esni_core.render import CLOSED_DOOR_COLOUR
    from esni_interfaces.msg import WorldEvent
    from esni_ros.qos import WORLD_EVENTS
    from matplotlib import colors
    node, publishers = robot
    events = node.create_publisher(WorldEvent, '/esni/sim/events', WORLD_EVENTS)
    events.publish(WorldEvent(kind=WorldEvent.CLOSED, door='bedroom|kitchen',
                              door_cells=to_cell_msgs([(6, 4)]), text='the door closed'))
    output = tmp_path / 'door.png'
    result = subprocess.run(CLI + ['render', '-o', str(output), '--timeout', '20'],
                            capture_output=True, text=True, timeout=90)
    assert result.returncode == 0, result.stdout + result.stderr
    assert '1 closed doors' in result.stdout, result.stdout
    image = matplotlib.image.imread(str(output))
    # The map takes the left 74 % of the picture, the legend the rest: the door's cell is
    # drawn in the map, not only named in the legend.
    door = np.all(np.abs(image[:, :, :3] - colors.to_rgb(CLOSED_DOOR_COLOUR)) < 0.02, axis=2)
    assert door[:, :int(0.74 * image.shape[1])].sum() > 100, 'no closed door on the map'


def test_render_without_topics_names_them(tmp_path, capsys):
    # In this process (a CLI start costs seconds): nothing publishes in this test's domain.
    output = tmp_path / 'none.png'
    args = argparse.Namespace(output=str(output), timeout=1.0, truth=False)
    assert render_command.run(args) == 1
    assert not output.exists()
    error = capsys.readouterr().err
    assert '/map' in error and '/esni/sections' in error and '/esni/pose' in error
    assert 'within 1 s' in error


def test_watch_prints_status_reply_plan_and_pose(robot):
    node, publishers = robot
    status_pub = node.create_publisher(TaskStatus, '/esni/task_status', EVENTS)
    reply_pub = node.create_publisher(String, '/esni/reply', EVENTS)
    plan_pub = node.create_publisher(TaskPlan, '/esni/task_plan', EVENTS)
    with NodeProcess(CLI + ['watch'], env={'PYTHONUNBUFFERED': '1'}) as watch:
        deadline = time.monotonic() + 40
        while not (status_pub.get_subscription_count() and reply_pub.get_subscription_count()
                   and plan_pub.get_subscription_count()
                   and '(3, 4) in the kitchen' in watch.output()):
            assert time.monotonic() < deadline, watch.output()
            time.sleep(0.05)
        plan_pub.publish(TaskPlan(command='I want a banana', query='Bring',
                                  args=['banana', 'kitchen'], steps=[
                                      BasicTask(action=BasicTask.FIND, text='find(banana)'),
                                      BasicTask(action=BasicTask.NAVIGATE,
                                                text='navigate(banana)')]))
        status_pub.publish(TaskStatus(task_id=3, command='I want a banana',
                                      state=TaskStatus.RUNNING, step_index=1, step_count=2,
                                      current_step='navigate(banana)', robot_steps=4))
        publishers['/esni/pose'].publish(cell_to_pose((8, 4), RESOLUTION))
        status_pub.publish(TaskStatus(task_id=3, state=TaskStatus.SUCCEEDED, step_index=1,
                                      step_count=2, message='banana found'))
        reply_pub.publish(String(data='The banana is in the kitchen.'))
        while 'The banana is in the kitchen.' not in watch.output():
            assert time.monotonic() < deadline, watch.output()
            time.sleep(0.05)
        code = watch.stop()
        output = watch.output()
    assert code == 0, output
    lines = output.splitlines()
    assert any('status' in line and '#3 RUNNING step 2/2 navigate(banana) 4 moves' in line
               for line in lines), output
    assert any('#3 SUCCEEDED' in line and 'banana found' in line for line in lines), output
    assert any('plan' in line and 'Bring[banana, kitchen]: find(banana) -> navigate(banana)'
               in line for line in lines), output
    assert any('pose' in line and '(8, 4) in the bedroom' in line for line in lines), output
    # Every line starts with a time stamp.
    assert all(line[2] == ':' and line[8] == '.' for line in lines if line.strip()), output


def test_watcher_lines_use_state_names():
    lines = []
    watcher = Watcher(lines.append, SceneState())
    watcher.on_status(TaskStatus(task_id=2, state=TaskStatus.REFUSED, message='not understood'))
    watcher.on_status(TaskStatus(task_id=4, state=TaskStatus.ACCEPTED, command='come here'))
    assert 'status  #2 REFUSED: not understood' in lines[0]
    assert '#4 ACCEPTED: "come here"' in lines[1]
    pose = cell_to_pose((3, 4), RESOLUTION)
    watcher.state.ingest('/esni/pose', pose)
    watcher.on_snapshot('/esni/pose', pose)  # no map geometry yet: metres
    assert lines[2].endswith('pose    (0.88, 1.12) m')
    occupancy, labels = home_arrays()
    sections = labels_to_section_map(labels, NAMES, map_info(labels.shape, RESOLUTION), 'voting')
    watcher.state.ingest('/esni/sections', sections)
    watcher.on_snapshot('/esni/sections', sections)  # the geometry arrives: the cell
    assert lines[3].endswith('pose    (3, 4) in the kitchen')
    watcher.on_snapshot('/esni/pose', pose)  # same cell and section: no line
    assert len(lines) == 4
    watcher = Watcher(lines.append, SceneState())
    watcher.state.ingest('/map', grid_to_occupancy(occupancy, RESOLUTION))
    watcher.state.ingest('/esni/pose', pose)
    watcher.on_snapshot('/esni/pose', pose)
    assert lines[4].endswith('pose    (3, 4)')  # no section map yet
    watcher.state.ingest('/esni/sections', sections)
    watcher.on_snapshot('/esni/sections', sections)
    assert lines[5].endswith('pose    (3, 4) in the kitchen')


def test_watch_shows_the_question():
    lines = []
    watcher = Watcher(lines.append, SceneState())
    watcher.on_status(TaskStatus(task_id=7, state=TaskStatus.ASKING, command='go to the bedroom',
                                 step_count=1, message='Did you say: go to the bedroom? Please '
                                 'say yes or no.'))
    assert lines[0].endswith('status  #7 ASKING about "go to the bedroom": Did you say: go to '
                             'the bedroom? Please say yes or no.')


def test_say_prints_the_question_and_how_to_answer():
    from esni_bringup.commands import say
    line = say._status_line(TaskStatus(task_id=3, state=TaskStatus.ASKING,
                                       message='Do you mean: find the keys? Please say yes or '
                                       'no.'))
    assert line == 'task 3 ASKING: Do you mean: find the keys? Please say yes or no.'
    assert 'esni say yes' in say.ANSWER_HINT and 'esni say no' in say.ANSWER_HINT
    assert set(say.EXIT_CODES) == {state for state in say.TaskState if state.final}


def test_watch_says_rooms_as_people_do_never_ids():
    lines = []
    watcher = Watcher(lines.append, SceneState())
    labels = np.array([[0, 0, 0, 1, 1]], dtype=np.int16)
    sections = labels_to_section_map(labels, ['bedroom', 'bedroom_2'],
                                     map_info(labels.shape, RESOLUTION), 'rooms')
    pose = cell_to_pose((4, 0), RESOLUTION)
    for topic, msg in (('/esni/sections', sections), ('/esni/pose', pose)):
        watcher.state.ingest(topic, msg)
        watcher.on_snapshot(topic, msg)
    assert lines[-1].endswith('pose    (4, 0) in the second bedroom')
