"""
Start the ESNI graph as one process per node, know when it is ready, stop it cleanly.

``./esni up`` and ``./esni demo`` use it. Each node runs in its own session (process group)
so that stopping is under our control: SIGINT to every node, a grace period, then SIGKILL
for what is left, so no orphan process survives.
"""

import os
import pathlib
import re
import signal
import subprocess
import threading
import time
from typing import Callable, Optional

from esni_bringup.graph import Graph, NodeSpec, ros_arguments
from esni_ros.node_main import READY_MESSAGE

LogSink = Callable[[str, str], None]  # (node name, line)

# Nodes that keep what they learnt across a restart in a file: the parameter naming it and
# the file's name in the supervisor's state directory.
STATE_FILES = {'explorer': ('memory_file', 'explorer_memory.npz'),
               'segmentation': ('corrections_file', 'section_corrections.yaml')}


def home_slug(home: str) -> str:
    """Return a file-name-safe name of a home: ``real/he_0b9a23c7.yaml`` -> ``he_0b9a23c7``."""
    return re.sub(r'[^A-Za-z0-9_.-]+', '_', pathlib.Path(home).stem) or 'home'


def find_executable(package: str, executable: str) -> tuple[pathlib.Path, pathlib.Path]:
    """
    Return ``(executable path, package share dir)`` as ``ros2 run`` finds them.

    :raises LookupError: naming the package or executable and what to do.
    """
    from ament_index_python.packages import get_package_prefix, PackageNotFoundError
    try:
        prefix = pathlib.Path(get_package_prefix(package))
    except PackageNotFoundError:
        raise LookupError(f"package '{package}' not found in AMENT_PREFIX_PATH: build it with "
                          f'./esni build (or source env.sh)') from None
    path = prefix / 'lib' / package / executable
    if not (path.is_file() and os.access(path, os.X_OK)):
        raise LookupError(f"no executable '{executable}' in {prefix / 'lib' / package}")
    return path, prefix / 'share' / package


class ManagedNode:
    """A node process and the thread that forwards its output."""

    def __init__(self, spec: NodeSpec, command: list[str], env: dict, sink: LogSink):
        self.spec = spec
        self.command = command
        self.started = time.monotonic()
        self.ready = False
        self.spinning = threading.Event()  # the process logged READY_MESSAGE
        self.tail: list[str] = []  # the last lines, for error messages
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                        env=env, start_new_session=True, text=True,
                                        errors='replace')
        self._reader = threading.Thread(target=self._forward, args=(sink,), daemon=True)
        self._reader.start()

    def _forward(self, sink: LogSink) -> None:
        for line in self.process.stdout:
            line = line.rstrip('\n')
            self.tail = (self.tail + [line])[-20:]
            if READY_MESSAGE in line:
                self.spinning.set()
            sink(self.spec.name, line)

    def last_words(self) -> Optional[str]:
        """Return the last line the node printed, read to the end once it has exited."""
        if self.process.poll() is not None:
            self._reader.join(2.0)  # the pipe closes with the process: the rest is coming
        return self.tail[-1] if self.tail else None

    @property
    def returncode(self) -> Optional[int]:
        """Return the exit code, or None while the process runs."""
        return self.process.poll()

    def signal(self, signum: int) -> None:
        """Send ``signum`` to the node's process group if it still runs."""
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signum)
            except ProcessLookupError:
                pass

    def wait(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for the process to end; return whether it did."""
        try:
            self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            return False
        self._reader.join(1.0)
        return True


class Supervisor:
    """Start, watch, restart and stop the nodes of a Graph."""

    def __init__(self, graph: Graph, sink: LogSink, *, home: Optional[str] = None,
                 params_files: tuple[str, ...] = (), restart: bool = False,
                 env: Optional[dict] = None, state_dir: Optional[pathlib.Path] = None):
        self.graph = graph
        self.sink = sink
        self.home = home
        self.params_files = tuple(str(pathlib.Path(p).resolve()) for p in params_files)
        self.restart = restart
        self.state_dir = pathlib.Path(state_dir).resolve() if state_dir else None
        self.env = {**os.environ, 'PYTHONUNBUFFERED': '1', **(env or {})}
        self.nodes: dict[str, ManagedNode] = {}
        self._reported_dead: set[str] = set()

    def command(self, spec: NodeSpec) -> list[str]:
        """Return the command line that starts ``spec``."""
        executable, share = find_executable(spec.package, spec.executable)
        return [str(executable),
                *ros_arguments(spec, share, self.params_files, self.overrides(spec))]

    def overrides(self, spec: NodeSpec) -> dict:
        """Return the parameters set on the node's command line: the home, the state file."""
        overrides = {}
        if self.home and spec.name == 'sim':
            overrides['home'] = self.home
        if self.state_dir is not None and spec.name in STATE_FILES:
            parameter, file_name = STATE_FILES[spec.name]
            if spec.name == 'segmentation' and self.home:
                # Corrections are metres on one home's map: another home gets its own file
                # (the explorer's memory checks its home itself).
                file_name = f'{pathlib.Path(file_name).stem}-{home_slug(self.home)}.yaml'
            overrides[parameter] = str(self.state_dir / file_name)
        return overrides

    def start(self) -> None:
        """
        Start every node of the graph.

        :raises LookupError: if a package or executable is missing (nothing is left running).
        """
        commands = {spec.name: self.command(spec) for spec in self.graph.nodes}
        for spec in self.graph.nodes:
            self.nodes[spec.name] = ManagedNode(spec, commands[spec.name], self.env, self.sink)

    def wait_ready(self, timeout: float, on_ready: Callable[[NodeSpec, float], None]) -> None:
        """
        Wait until every node's process logged READY_MESSAGE and its ready names are up.

        The ready names are the services, actions and topics its NodeSpec lists.

        :raises RuntimeError: naming a node that died or what is still missing at the timeout.
        """
        import rclpy
        from rclpy.action import get_action_names_and_types
        from rclpy.node import Node
        context = rclpy.Context()
        rclpy.init(context=context)
        probe = Node('esni_supervisor', context=context, start_parameter_services=False)
        deadline = time.monotonic() + timeout
        try:
            while True:
                services = {name for name, _ in probe.get_service_names_and_types()}
                actions = {name for name, _ in get_action_names_and_types(probe)}
                topics = {name for name, _ in probe.get_topic_names_and_types()}
                waiting = []
                for managed in self.nodes.values():
                    if managed.ready:
                        continue
                    spec = managed.spec
                    if managed.returncode is not None:
                        raise RuntimeError(self._death_message(managed))
                    if not managed.spinning.is_set():
                        waiting.append(f'{spec.name} (has not logged "{READY_MESSAGE}")')
                        continue
                    missing = [n for n in spec.services if n not in services]
                    missing += [n for n in spec.actions if n not in actions]
                    missing += [n for n in spec.topics if n not in topics]
                    if missing:
                        waiting.append(f'{spec.name} ({", ".join(missing)})')
                        continue
                    managed.ready = True
                    on_ready(spec, time.monotonic() - managed.started)
                if not waiting:
                    return
                if time.monotonic() > deadline:
                    raise RuntimeError(f'not ready after {timeout:.0f} s: {"; ".join(waiting)}')
                time.sleep(0.2)
        finally:
            probe.destroy_node()
            rclpy.shutdown(context=context)

    def check(self) -> list[str]:
        """
        Report nodes that died since the last call, restarting them if asked to.

        :returns: one message per newly dead node.
        """
        messages = []
        for name, managed in list(self.nodes.items()):
            if managed.returncode is None or name in self._reported_dead:
                continue
            message = self._death_message(managed)
            if self.restart:
                self.nodes[name] = ManagedNode(managed.spec, managed.command, self.env,
                                               self.sink)
                message += '; restarted'
            else:
                self._reported_dead.add(name)
            messages.append(message)
        return messages

    def stop(self, grace: float = 10.0) -> dict[str, int]:
        """SIGINT every node, SIGKILL what is left after ``grace`` s; return exit codes."""
        for managed in self.nodes.values():
            managed.signal(signal.SIGINT)
        deadline = time.monotonic() + grace
        for managed in self.nodes.values():
            if not managed.wait(max(deadline - time.monotonic(), 0.0)):
                managed.signal(signal.SIGKILL)
                managed.wait(5.0)
        return {name: managed.returncode for name, managed in self.nodes.items()}

    def __enter__(self) -> 'Supervisor':
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    @staticmethod
    def _death_message(managed: ManagedNode) -> str:
        code = managed.returncode
        how = f'was killed by {signal.Signals(-code).name}' if code < 0 else \
            f'exited with code {code}'
        words = managed.last_words()
        last = f': {words}' if words else ''
        return f'node {managed.spec.name} {how}{last}'
