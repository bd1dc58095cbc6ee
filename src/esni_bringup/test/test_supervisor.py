"""The supervisor starts nodes as processes, sees them ready, reports deaths, stops them all."""

import os
import signal
import sys
import textwrap
import time

from esni_bringup.graph import Graph, NodeSpec
from esni_bringup.supervisor import find_executable, Supervisor
import pytest

FAKE_NODE = textwrap.dedent('''\
    #!{python}
    """A node offering one service; its name comes from the __node remap."""
    import os
    import pathlib
    import sys
    import time
    from esni_ros.node_main import READY_MESSAGE
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from std_srvs.srv import Trigger

    rclpy.init(args=sys.argv)
    node = rclpy.create_node('fake')
    node.create_service(Trigger, 'esni/' + node.get_name() + '/ping',
                        lambda request, response: response)
    node.get_logger().info('fake node up')
    gate = os.environ.get('FAKE_NODE_GATE')  # say READY only once this file exists
    while gate and not pathlib.Path(gate).exists():
        time.sleep(0.05)
    node.get_logger().info(READY_MESSAGE)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    ''')


@pytest.fixture
def fake_prefix(tmp_path, monkeypatch):
    """Install package `fakepkg` with executable `fake_node` into a prefix on the path."""
    (tmp_path / 'share' / 'ament_index' / 'resource_index' / 'packages').mkdir(parents=True)
    (tmp_path / 'share' / 'ament_index' / 'resource_index' / 'packages' / 'fakepkg').touch()
    (tmp_path / 'share' / 'fakepkg').mkdir()
    executable = tmp_path / 'lib' / 'fakepkg' / 'fake_node'
    executable.parent.mkdir(parents=True)
    executable.write_text(FAKE_NODE.format(python=sys.executable))
    executable.chmod(0o755)
    monkeypatch.setenv('AMENT_PREFIX_PATH',
                       f'{tmp_path}{os.pathsep}{os.environ.get("AMENT_PREFIX_PATH", "")}')
    return tmp_path


def graph_of(*names):
    return Graph(tuple(NodeSpec(name=name, package='fakepkg', executable='fake_node',
                                services=(f'/esni/{name}/ping',)) for name in names), 'test')


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_find_executable_errors_say_what_to_do(fake_prefix):
    path, share = find_executable('fakepkg', 'fake_node')
    assert path == fake_prefix / 'lib' / 'fakepkg' / 'fake_node'
    assert share == fake_prefix / 'share' / 'fakepkg'
    with pytest.raises(LookupError, match="package 'nopkg' not found .*./esni build"):
        find_executable('nopkg', 'x')
    with pytest.raises(LookupError, match="no executable 'other'"):
        find_executable('fakepkg', 'other')


def test_start_ready_logs_death_and_stop(fake_prefix):
    lines = []
    ready = []
    supervisor = Supervisor(graph_of('alpha', 'beta'), lambda name, line: lines.append(
        (name, line)))
    supervisor.start()
    try:
        supervisor.wait_ready(60, lambda spec, seconds: ready.append(spec.name))
        assert sorted(ready) == ['alpha', 'beta']
        deadline = time.monotonic() + 10
        while not any('fake node up' in line for name, line in lines if name == 'alpha'):
            assert time.monotonic() < deadline, lines
            time.sleep(0.1)
        os.killpg(supervisor.nodes['beta'].process.pid, signal.SIGKILL)
        supervisor.nodes['beta'].wait(10)
        messages = supervisor.check()
        assert len(messages) == 1 and messages[0].startswith('node beta was killed by SIGKILL')
        assert supervisor.check() == []  # reported once
    finally:
        pids = [managed.process.pid for managed in supervisor.nodes.values()]
        codes = supervisor.stop()
    assert codes['alpha'] == 0
    assert not any(alive(pid) for pid in pids)


def test_restart_brings_a_dead_node_back(fake_prefix):
    supervisor = Supervisor(graph_of('gamma'), lambda name, line: None, restart=True)
    supervisor.start()
    try:
        supervisor.wait_ready(60, lambda spec, seconds: None)
        first = supervisor.nodes['gamma'].process.pid
        os.killpg(first, signal.SIGKILL)
        supervisor.nodes['gamma'].wait(10)
        assert supervisor.check()[0].endswith('; restarted')
        assert supervisor.nodes['gamma'].process.pid != first
        supervisor.wait_ready(60, lambda spec, seconds: None)
    finally:
        supervisor.stop()


def test_a_node_dying_before_ready_is_named(fake_prefix):
    broken = fake_prefix / 'lib' / 'fakepkg' / 'broken_node'
    broken.write_text('#!/bin/sh\necho "loading"\necho "cannot start: bad home"\nexit 1\n')
    broken.chmod(0o755)
    graph = Graph((NodeSpec(name='sim', package='fakepkg', executable='broken_node',
                            services=('/esni/sim/move',)),), 'test')
    # A slow log sink: the death is seen before the last line has been read, which must
    # still be the one named.
    supervisor = Supervisor(graph, lambda name, line: time.sleep(0.4))
    supervisor.start()
    try:
        with pytest.raises(RuntimeError, match='node sim exited with code 1: cannot start'):
            supervisor.wait_ready(30, lambda spec, seconds: None)
    finally:
        supervisor.stop()


def test_a_restarted_node_is_ready_only_once_its_new_process_says_so(fake_prefix, tmp_path):
    gate = tmp_path / 'gate'
    supervisor = Supervisor(graph_of('delta'), lambda name, line: None, restart=True,
                            env={'FAKE_NODE_GATE': str(gate)})
    gate.touch()
    supervisor.start()
    try:
        supervisor.wait_ready(60, lambda spec, seconds: None)
        gate.unlink()  # the new process offers its service, then waits before READY
        os.killpg(supervisor.nodes['delta'].process.pid, signal.SIGKILL)
        supervisor.nodes['delta'].wait(10)
        assert supervisor.check()[0].endswith('; restarted')
        with pytest.raises(RuntimeError, match=r'not ready after 3 s: delta \(has not logged'):
            supervisor.wait_ready(3, lambda spec, seconds: None)
        gate.touch()
        ready = []
        supervisor.wait_ready(60, lambda spec, seconds: ready.append(spec.name))
        assert ready == ['delta']
    finally:
        supervisor.stop()


def test_not_ready_in_time_names_what_is_missing(fake_prefix):
    graph = Graph((NodeSpec(name='delta', package='fakepkg', executable='fake_node',
                            actions=('/esni/never',)),), 'test')
    supervisor = Supervisor(graph, lambda name, line: None)
    supervisor.start()
    try:
        with pytest.raises(RuntimeError, match=r'not ready after 3 s: delta \(/esni/never\)'):
            supervisor.wait_ready(3, lambda spec, seconds: None)
    finally:
        supervisor.stop()
    assert not alive(supervisor.nodes['delta'].process.pid)


def test_the_state_dir_gives_the_explorer_its_memory_file_and_the_sim_its_home(
        fake_prefix, tmp_path):
    graph = graph_of('sim', 'explorer', 'commander')
    supervisor = Supervisor(graph, lambda name, line: None, home='flat',
                            state_dir=tmp_path / 'state')
    commands = {spec.name: supervisor.command(spec) for spec in graph.nodes}
    assert f'memory_file:={tmp_path / "state" / "explorer_memory.npz"}' in \
        commands['explorer']
    assert 'home:=flat' in commands['sim']
    assert not any('memory_file' in arg for arg in commands['sim'] + commands['commander'])
    stateless = Supervisor(graph, lambda name, line: None)
    assert not any('memory_file' in arg for spec in graph.nodes
                   for arg in stateless.command(spec))


def test_the_state_dir_keeps_the_room_corrections_next_to_the_explorer_memory(
        fake_prefix, tmp_path):
    graph = graph_of('explorer', 'segmentation')
    supervisor = Supervisor(graph, lambda name, line: None, state_dir=tmp_path / 'state')
    commands = {spec.name: supervisor.command(spec) for spec in graph.nodes}
    assert f'corrections_file:={tmp_path / "state" / "section_corrections.yaml"}' in \
        commands['segmentation']
    assert not any('corrections_file' in arg for arg in commands['explorer'])


def test_each_home_keeps_its_own_room_corrections(fake_prefix, tmp_path):
    # Metres on one home's map mean another room on another home's.
    graph = graph_of('segmentation')
    files = set()
    for home in ('flat', 'real/he_0b9a23c7', '/tmp/my home.yaml'):
        supervisor = Supervisor(graph, lambda name, line: None, home=home,
                                state_dir=tmp_path / 'state')
        [argument] = [arg for arg in supervisor.command(graph.nodes[0])
                      if arg.startswith('corrections_file:=')]
        files.add(argument)
    assert files == {f'corrections_file:={tmp_path / "state" / name}' for name in (
        'section_corrections-flat.yaml', 'section_corrections-he_0b9a23c7.yaml',
        'section_corrections-my_home.yaml')}
