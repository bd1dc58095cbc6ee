"""
``esni rooms`` as a user runs it, against a segmentation node running as its own process.

This process plays the explorer: the paper home fully known, latched on ``map`` and
``esni/objects``. The command runs as ``python -m esni_bringup.cli rooms ...`` over DDS.
"""

import os
import subprocess
import sys
import time

from esni_core.agent_view import full_view
from esni_core.home_io import load_home
from esni_core.knowledge import load_knowledge_base
from esni_interfaces.msg import ObjectArray, SectionMap
from esni_ros.conversions import grid_to_occupancy, header, to_object_msg
from esni_ros.qos import LATCHED
from esni_ros.testing import ClientNode, NodeProcess, wait_for
from nav_msgs.msg import OccupancyGrid
import pytest

CLI = [sys.executable, '-m', 'esni_bringup.cli', 'rooms']
TIMEOUT = 60.0
ANNA = "Anna's room"


@pytest.fixture(scope='module')
def robot(tmp_path_factory):
    """Yield the corrections file of a running segmentation node that knows the paper home."""
    path = tmp_path_factory.mktemp('rooms') / 'section_corrections.yaml'
    kb = load_knowledge_base()
    home = load_home('paper', kb)
    occupancy, objects = full_view(home, kb)
    node = NodeProcess([sys.executable, '-m', 'esni_segmentation.segmentation_node',
                        '--ros-args', '-p', f'corrections_file:={path}', '-p', 'max_rate:=20.0'])
    explorer = ClientNode('rooms_cli_test_explorer')
    try:
        sections = []
        explorer.node.create_subscription(SectionMap, 'esni/sections', sections.append, LATCHED)
        objects_pub = explorer.node.create_publisher(ObjectArray, 'esni/objects', LATCHED)
        map_pub = explorer.node.create_publisher(OccupancyGrid, 'map', LATCHED)
        objects_pub.publish(ObjectArray(header=header(), objects=[
            to_object_msg(o.id, o.name, o.cell, o.movable, o.category) for o in objects]))
        map_pub.publish(grid_to_occupancy(occupancy, home.resolution, home.origin))
        explorer.spin_in_background()
        try:
            wait_for(lambda: sections and len(sections[-1].names) == 6 or not node.alive(),
                     TIMEOUT, lambda: time.sleep(0.05), 'the six rooms')
            assert node.alive()
        except (TimeoutError, AssertionError):
            raise AssertionError(node.output()) from None
        yield path, node
    finally:
        explorer.close()
        node.stop()


def rooms(*args, env=None, timeout=TIMEOUT) -> subprocess.CompletedProcess:
    return subprocess.run(CLI + list(args), capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, **(env or {})})


def test_rooms_lists_the_rooms_and_no_corrections(robot):
    done = rooms()
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [
        '0 corrections in force.', 'rooms:', '  kitchen', '  living_room', '  bedroom',
        '  studio', '  bathroom', '  balcony', 'corrections:', '  none']


def test_rename_merge_split_undo_clear_as_a_user_types_them(robot):
    path, node = robot
    renamed = rooms('rename', 'bedroom', ANNA)
    assert renamed.returncode == 0, renamed.stderr
    lines = renamed.stdout.splitlines()
    assert lines[0] == 'Done: The bedroom, at (1.62, 4.88) m, is called "Anna\'s room".'
    assert f'  bedroom      "{ANNA}"' in lines
    assert ANNA in path.read_text()
    merged = rooms('merge', 'kitchen', 'living_room')
    assert merged.returncode == 0, merged.stderr
    assert '  living_room' not in merged.stdout.splitlines()
    split = rooms('split', ANNA, '--line', '0.2', '5.0', '3.1', '5.0')
    assert split.returncode == 0, split.stderr
    assert '  bedroom_2' in split.stdout.splitlines()
    assert f'  3. {ANNA}, at ' in split.stdout  # said by what the robot called it then

    def numbered(text):
        return [line for line in text.splitlines() if line[:4] in ('  1.', '  2.', '  3.')]
    assert len(numbered(split.stdout)) == 3
    assert numbered(rooms().stdout) == numbered(split.stdout)
    undone = rooms('undo')
    assert undone.returncode == 0 and undone.stdout.startswith('Undone: ')
    assert '  bedroom_2' not in undone.stdout.splitlines()
    cleared = rooms('clear')
    assert cleared.returncode == 0 and cleared.stdout.startswith('Cleared 2 corrections.')
    assert 'corrections: []' in path.read_text()
    assert node.alive()


@pytest.mark.parametrize('args, words', [
    (('rename', 'attic', 'x'), "Not done: there is no room 'attic' on the map (rooms: kitchen"),
    (('rename', 'kitchen', ''), 'Not done: the name is empty'),
    (('merge', 'bathroom', 'balcony'), 'share no border'),
    (('split', 'kitchen', '--line', '1', '1', '2', '1'), 'does not cut the room in two'),
    (('undo',), 'there is no correction to undo'),
])
def test_a_refusal_exits_1_and_says_why_on_stderr(robot, args, words):
    refused = rooms(*args)
    assert refused.returncode == 1
    assert refused.stderr.startswith('esni rooms: ') and words in refused.stderr
    assert refused.stdout.startswith('rooms:\n  kitchen')
    assert robot[1].alive()


def test_without_a_running_graph_it_exits_4_and_says_so():
    alone = rooms('--timeout', '1', env={'ROS_DOMAIN_ID': '231'})
    assert alone.returncode == 4
    assert alone.stderr == ('esni rooms: no segmentation node answers /esni/correct_sections '
                            'within 1 s: start the robot with ./esni up\n')
