"""
`esni up` end to end: the whole graph as processes, driven with standard ROS 2 messages only.

A user's view: start `esni up`, publish a std_msgs/String on /esni/command, watch the
latched /map and /esni/sections and the task status, then Ctrl-C: no ESNI process is left.
"""

import os
import pathlib
import signal
import subprocess
import sys

from esni_interfaces.msg import SectionMap, TaskStatus
from esni_ros.testing import wait_for
from nav_msgs.msg import OccupancyGrid
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

NODE_EXECUTABLES = ('sim_node', 'explorer_node', 'segmentation_node', 'navigator_node',
                    'commander_node')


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
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('user', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    yield node, executor
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=context)


def test_up_runs_a_command_from_plain_ros_messages_and_stops_cleanly(ros, tmp_path):
    node, executor = ros
    log = open(tmp_path / 'up.log', 'w+')
    up = subprocess.Popen([sys.executable, '-m', 'esni_bringup.cli', 'up', '--home', 'paper',
                           '--state-dir', str(tmp_path / 'state')],
                          stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    node_pids: set[int] = set()

    def output() -> str:
        log.flush()
        return (tmp_path / 'up.log').read_text()

    def spin() -> None:
        executor.spin_once(timeout_sec=0.1)
        node_pids.update(children_of(up.pid))
        assert up.poll() is None, f'esni up exited early:\n{output()}'

    try:
        wait_for(lambda: 'all nodes ready' in output(), 180, spin, 'esni up ready')
        for name in ('sim', 'explorer', 'segmentation', 'navigator', 'commander'):
            assert f'[esni] ready: {name}' in output()
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        maps, sections, statuses = [], [], []
        node.create_subscription(OccupancyGrid, '/map', maps.append, latched)
        node.create_subscription(SectionMap, '/esni/sections', sections.append, latched)
        node.create_subscription(TaskStatus, '/esni/task_status', statuses.append, 10)
        publisher = node.create_publisher(String, '/esni/command', 10)
        wait_for(lambda: publisher.get_subscription_count() > 0, 30, spin, 'a commander')
        command = "Hey, where is my computer? I can't find it."
        publisher.publish(String(data=command))

        def final() -> bool:
            return any(s.command == command and s.state in (
                TaskStatus.SUCCEEDED, TaskStatus.FAILED, TaskStatus.REFUSED,
                TaskStatus.CANCELED) for s in statuses)
        wait_for(final, 300, spin, 'the task to end')
        last = [s for s in statuses if s.command == command][-1]
        assert last.state == TaskStatus.SUCCEEDED, last.message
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
        spoken = subprocess.run([sys.executable, '-m', 'esni_bringup.cli', 'say', '--wav',
                                 str(wav)], capture_output=True, text=True, timeout=300)
        assert spoken.returncode == 0, spoken.stdout + spoken.stderr
        assert 'heard: "' in spoken.stdout and 'computer' in spoken.stdout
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
