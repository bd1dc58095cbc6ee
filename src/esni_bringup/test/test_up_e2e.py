"""
`esni up` end to end: the whole graph as processes, driven with standard ROS 2 messages only.

A user's view: start `esni up`, publish a std_msgs/String on /esni/command and follow its
/esni/task_status (``esni_ros.task_client.TaskClient``, which speaks only those topics),
watch the latched /map and /esni/sections, then Ctrl-C: no ESNI process is left.
"""

import os
import pathlib
import re
import signal
import subprocess
import sys
import threading
import urllib.request

from esni_interfaces.msg import SectionMap, TaskStatus
from esni_ros.task_client import TaskClient
from esni_ros.testing import ClientNode, wait_for
from nav_msgs.msg import OccupancyGrid
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

NODE_EXECUTABLES = ('sim_node', 'explorer_node', 'segmentation_node', 'navigator_node',
                    'commander_node', 'speech_node', 'web_node')


def children_of(pid: int) -> set[int]:
    """Return the pids whose parent is ``pid``."""
    found = set()
    for stat in pathlib.Path('/proc').glob('[0-9]*/stat'):
        try:
            fields = stat.read_text().rsplit(')', 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.add(int(stat.parent.name))
    return found


def alive(pid: int) -> bool:
    """Return whether ``pid`` runs (a zombie counts as gone)."""
    try:
        state = pathlib.Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0]
    except OSError:
        return False
    return state != 'Z'


@pytest.fixture
def ros():
    with ClientNode('user') as user:
        yield user


def test_up_runs_a_command_from_plain_ros_messages_and_stops_cleanly(ros, tmp_path):
    user = ros
    node = user.node
    log = open(tmp_path / 'up.log', 'w+')
    up = subprocess.Popen([sys.executable, '-m', 'esni_bringup.cli', 'up', '--home', 'paper',
                           '--state-dir', str(tmp_path / 'state'), '--port', '0'],
                          stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    node_pids: set[int] = set()

    def output() -> str:
        log.flush()
        return (tmp_path / 'up.log').read_text()

    def spin() -> None:
        user.spin()
        node_pids.update(children_of(up.pid))
        assert up.poll() is None, f'esni up exited early:\n{output()}'

    try:
        wait_for(lambda: 'all nodes ready' in output(), 180, spin, 'esni up ready')
        for name in ('sim', 'explorer', 'segmentation', 'navigator', 'commander', 'speech',
                     'web'):
            assert f'[esni] ready: {name}' in output()
        # The page's URL is printed, and the page is there.
        url = re.search(r'\[esni\] open the page: (http://127\.0\.0\.1:\d+/)\n', output())
        assert url, output()
        with urllib.request.urlopen(url.group(1), timeout=30) as page:
            assert b'<title>ESNI' in page.read()
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        maps, sections = [], []
        node.create_subscription(OccupancyGrid, '/map', maps.append, latched)
        node.create_subscription(SectionMap, '/esni/sections', sections.append, latched)
        tasks = TaskClient(node)  # its callbacks run in spin(), on this thread
        wait_for(lambda: tasks.commander_count() > 0, 30, spin, 'a commander')
        outcome = tasks.send("Hey, where is my computer? I can't find it.")
        wait_for(lambda: outcome.final is not None, 300, spin, 'the task to end')
        assert outcome.final.state == TaskStatus.SUCCEEDED, outcome.final.message
        wait_for(lambda: maps and sections, 30, spin, 'the latched map and sections')
        assert maps[-1].info.width == 40 and maps[-1].header.frame_id == 'map'
        assert sections[-1].names and sections[-1].info.width == 40
        assert len(sections[-1].data) == 40 * 40
        assert len(node_pids) == len(NODE_EXECUTABLES)

        # `esni say` follows a command to its end; its exit code is the outcome.
        said = subprocess.run([sys.executable, '-m', 'esni_bringup.cli', 'say',
                               'Hey robot, where is my laptop?'],
                              capture_output=True, text=True, timeout=300)
        assert said.returncode == 0, said.stdout + said.stderr
        assert 'SUCCEEDED' in said.stdout and 'reply: ' in said.stdout
        refused = subprocess.run([sys.executable, '-m', 'esni_bringup.cli', 'say',
                                  'tell me a joke'], capture_output=True, text=True,
                                 timeout=120)
        assert refused.returncode == 2 and 'REFUSED' in refused.stdout

        # ... and so does a spoken one.
        from esni_language.speech_synth import synthesise
        wav = tmp_path / 'command.wav'
        synthesise('where is my computer', wav)
        spoken = subprocess.Popen([sys.executable, '-m', 'esni_bringup.cli', 'say', '--wav',
                                   str(wav)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True)
        lines = []
        deadline = threading.Timer(300, spoken.kill)  # a hung say ends the loop below
        deadline.start()
        try:
            for line in spoken.stdout:  # a heard command may be asked back: answer yes
                lines.append(line)
                if ' ASKING' in line and 'computer' in line:
                    subprocess.run([sys.executable, '-m', 'esni_bringup.cli', 'say', 'yes'],
                                   capture_output=True, text=True, timeout=120)
        finally:
            deadline.cancel()
        assert spoken.wait(10) == 0, ''.join(lines)
        assert lines and 'heard: "' in lines[0] and 'confidence' in lines[0], lines
        assert 'computer' in lines[0] and 'SUCCEEDED' in ''.join(lines)
    finally:
        if up.poll() is None:
            os.killpg(up.pid, signal.SIGINT)
        try:
            code = up.wait(60)
        except subprocess.TimeoutExpired:
            os.killpg(up.pid, signal.SIGKILL)
            code = 'killed'
    assert code == 0, output()
    assert '[esni] stopped:' in output()
    assert not [pid for pid in node_pids if alive(pid)], 'ESNI processes left after SIGINT'
