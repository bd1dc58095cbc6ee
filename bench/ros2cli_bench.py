"""
Measure the ``ros2`` stand-in as a ROS user meets it: the ESNI graph up and idle.

Usage: source env.sh && python3 bench/ros2cli_bench.py [--repeats 20] [--via run|up|both]
       [--home paper] [--write [FILE]]

Starts the five nodes in a ROS domain of their own (LOCALHOST discovery), either each with
``ros2 run PKG EXE --ros-args --params-file ...`` as a user would (``--via run``) or with
``./esni up`` (``--via up``), waits until every node is ready (config/graph.yaml's ``ready``),
stops any daemon of that domain, then repeats, each as a separate ``ros2`` process:

- ``ros2 topic list``: passes when every topic of the interface contract (DESIGN.md) is
  listed;
- ``ros2 topic echo --once /map`` and ``/esni/sections``: pass when the latched message is
  printed within 5 s (``--timeout 5``).

The first call finds no daemon: it starts one and waits for the daemon's settled answer.
The same list is then repeated with ``--no-daemon`` (a direct node every time) for
comparison. Last, the
``ros2 param`` checks of the issue on ``/navigator``: get, a valid set, an out-of-range set,
describe, and dump to a params file that a second navigator accepts with ``--params-file``.
Prints one row per check (passed, median, p95 and worst time [s]) and the outputs of the
param checks.
"""

import argparse
import os
import pathlib
import signal
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / 'bench'))

from result_file import add_write_argument, write_result  # noqa: E402

# The topics of DESIGN.md's interface contract, as the graph publishes or subscribes them.
CONTRACT_TOPICS = (
    '/map', '/esni/sim/map', '/esni/pose', '/esni/observation', '/esni/objects',
    '/esni/sections', '/esni/section_graph', '/esni/plan', '/esni/command',
    '/esni/task_plan', '/esni/task_status', '/esni/reply')
ECHO_TOPICS = ('/map', '/esni/sections')
ECHO_TIMEOUT = 5.0
ROS2 = [sys.executable, '-m', 'esni_bringup.ros2cli.main']


def ros2(*args: str, timeout: float = 60.0) -> tuple[subprocess.CompletedProcess, float]:
    """Run one ``ros2`` command; return it and its wall time [s]."""
    start = time.perf_counter()
    done = subprocess.run([*ROS2, *args], capture_output=True, text=True, timeout=timeout)
    return done, time.perf_counter() - start


def start_graph(via: str, home: str, state_dir: str) -> list[subprocess.Popen]:
    """Start the five nodes; return their processes (one for ``up``)."""
    from ament_index_python.packages import get_package_share_directory
    from esni_bringup.graph import load_graph, ros_arguments
    if via == 'up':
        return [subprocess.Popen(
            [sys.executable, '-m', 'esni_bringup.cli', 'up', '--home', home,
             '--state-dir', state_dir], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            start_new_session=True)]
    processes = []
    for spec in load_graph().nodes:
        share = pathlib.Path(get_package_share_directory(spec.package))
        overrides = {'home': home} if spec.name == 'sim' else None
        arguments = ros_arguments(spec, share, overrides=overrides)
        processes.append(subprocess.Popen(
            [*ROS2, 'run', spec.package, spec.executable, *arguments],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=state_dir,
            start_new_session=True))
    return processes


def stop(process: subprocess.Popen) -> str:
    """
    Stop a process started in its own session as Ctrl-C would; return its output, if kept.

    Ctrl-C reaches the whole process group: ``ros2 run`` leaves it to its child.
    """
    try:
        os.killpg(process.pid, signal.SIGINT)
        output = process.communicate(timeout=30)[0]
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output = process.communicate()[0]
    except ProcessLookupError:
        output = process.communicate()[0]
    return output or ''


def wait_ready(timeout: float) -> float:
    """Wait until every node's ready services, actions and topics exist; return the time."""
    from esni_bringup.graph import load_graph
    from esni_ros.testing import ClientNode
    from rclpy.action import get_action_names_and_types
    specs = load_graph().nodes
    start = time.perf_counter()
    with ClientNode('ros2cli_bench_ready') as client:
        while True:
            node = client.node
            services = {name for name, _ in node.get_service_names_and_types()}
            actions = {name for name, _ in get_action_names_and_types(node)}
            published = {name for name, _ in node.get_topic_names_and_types()
                         if node.count_publishers(name)}
            missing = [name for spec in specs for name in
                       [*(s for s in spec.services if s not in services),
                        *(a for a in spec.actions if a not in actions),
                        *(t for t in spec.topics if t not in published)]]
            if not missing:
                return time.perf_counter() - start
            if time.perf_counter() - start > timeout:
                raise SystemExit(f'not ready within {timeout:g} s: {", ".join(missing)}')
            client.spin()


class Check:
    """The passes and times of one repeated check."""

    def __init__(self, name: str):
        self.name = name
        self.times: list[float] = []
        self.failures: list[str] = []

    def add(self, passed: bool, seconds: float, why: str = '') -> None:
        self.times.append(seconds)
        if not passed:
            self.failures.append(why)

    def row(self) -> dict:
        ordered = sorted(self.times)
        return {'check': self.name, 'runs': len(ordered),
                'passed': len(ordered) - len(self.failures),
                'median_s': round(statistics.median(ordered), 3),
                'p95_s': round(ordered[max(0, int(0.95 * len(ordered)) - 1)], 3),
                'max_s': round(ordered[-1], 3), 'failures': self.failures[:3]}


def repeat_graph_checks(repeats: int) -> list[dict]:
    """Run the list and echo checks ``repeats`` times each, and list with --no-daemon."""
    listing = Check('topic list (daemon)')
    echoes = {topic: Check(f'topic echo --once {topic}') for topic in ECHO_TOPICS}
    direct = Check('topic list --no-daemon')
    for _ in range(repeats):
        for check, extra in ((listing, ()), (direct, ('--no-daemon',))):
            done, seconds = ros2('topic', 'list', *extra)
            missing = sorted(set(CONTRACT_TOPICS) - set(done.stdout.split()))
            check.add(done.returncode == 0 and not missing, seconds,
                      f'missing {", ".join(missing)}' if missing else done.stderr.strip())
        for topic, check in echoes.items():
            done, seconds = ros2('topic', 'echo', '--once', topic, '--timeout',
                                 f'{ECHO_TIMEOUT:g}')
            printed = done.returncode == 0 and done.stdout.rstrip().endswith('---') and \
                'header:' in done.stdout
            check.add(printed and seconds <= ECHO_TIMEOUT + 2.0, seconds,
                      done.stderr.strip() or f'{seconds:.1f} s')
    return [listing.row(), *(check.row() for check in echoes.values()), direct.row()]


def param_checks(workdir: str) -> list[dict]:
    """The issue's ``ros2 param`` checks on /navigator; one row each with its output."""
    dump_file = pathlib.Path(workdir) / 'navigator_params.yaml'
    rows = []

    def check(name: str, args: tuple, passed) -> subprocess.CompletedProcess:
        done, seconds = ros2('param', *args)
        rows.append({'check': name, 'command': 'ros2 param ' + ' '.join(args),
                     'passed': bool(passed(done)), 'seconds': round(seconds, 3),
                     'output': (done.stdout + done.stderr).strip()})
        return done

    check('get', ('get', '/navigator', 'planner'),
          lambda d: d.returncode == 0 and 'String value is:' in d.stdout)
    check('set, valid', ('set', '/navigator', 'planner', 'astar'),
          lambda d: d.stdout.strip() == 'Set parameter successful')
    check('set, out of range', ('set', '/navigator', 'max_replans', '-5'),
          lambda d: 'failed' in (d.stdout + d.stderr) and 'Min: 0' in (d.stdout + d.stderr))
    check('describe', ('describe', '/navigator', 'max_replans'),
          lambda d: 'Min value: 0' in d.stdout and 'Description:' in d.stdout)
    dumped = check('dump', ('dump', '/navigator'),
                   lambda d: d.returncode == 0 and d.stdout.startswith('/navigator:'))
    dump_file.write_text(dumped.stdout)
    rows.append(reload_dump(dump_file))
    return rows


def reload_dump(dump_file: pathlib.Path) -> dict:
    """Start a second navigator with the dumped file; check it took the changed planner."""
    from esni_ros.testing import ClientNode
    from rcl_interfaces.srv import GetParameters
    start = time.perf_counter()
    text = dump_file.read_text().replace('/navigator:', '/navigator_reloaded:', 1)
    reloaded_file = dump_file.with_name('navigator_reloaded.yaml')
    reloaded_file.write_text(text)
    process = subprocess.Popen(
        [*ROS2, 'run', 'esni_navigator', 'navigator_node', '--ros-args', '-r',
         '__node:=navigator_reloaded', '--params-file', str(reloaded_file)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        with ClientNode('ros2cli_bench_reload') as client:
            service = client.node.create_client(GetParameters,
                                                '/navigator_reloaded/get_parameters')
            passed = service.wait_for_service(timeout_sec=30.0)
            value = None
            if passed:
                future = service.call_async(GetParameters.Request(names=['planner']))
                deadline = time.monotonic() + 10
                while not future.done() and time.monotonic() < deadline:
                    client.spin()
                value = future.result().values[0].string_value if future.done() else None
    finally:
        output = stop(process)
    return {'check': 'dump accepted by --params-file', 'passed': value == 'astar',
            'seconds': round(time.perf_counter() - start, 3),
            'command': f'ros2 run esni_navigator navigator_node --ros-args --params-file '
                       f'{reloaded_file.name}',
            'output': f'planner: {value}' if value else output[-400:]}


def run(via: str, repeats: int, home: str) -> dict:
    """Bring the graph up one way, run every check, bring it down."""
    from esni_bringup.ros2cli.strategy import shutdown_daemon
    with tempfile.TemporaryDirectory(prefix='ros2cli_bench_') as workdir:
        processes = start_graph(via, home, workdir)
        try:
            ready = wait_ready(120.0)
            shutdown_daemon()  # as on a fresh login: the first call starts it
            rows = repeat_graph_checks(repeats)
            params = param_checks(workdir)
        finally:
            shutdown_daemon()
            for process in processes:
                stop(process)
    return {'via': via, 'data_set': 'development', 'ready_s': round(ready, 2), 'checks': rows,
            'params': params}


def print_result(result: dict) -> None:
    """Print one way's table and the param outputs."""
    how = 'ros2 run (one per node)' if result['via'] == 'run' else './esni up'
    print(f"\n== graph started with {how}; ready after {result['ready_s']:.1f} s ==")
    print(f"{'check':34} {'passed':>9} {'median':>8} {'p95':>8} {'worst':>8}")
    for row in result['checks']:
        print(f"{row['check']:34} {row['passed']:>4}/{row['runs']:<4} {row['median_s']:>7.2f}s "
              f"{row['p95_s']:>7.2f}s {row['max_s']:>7.2f}s")
        for why in row['failures']:
            print(f'    failed: {why}')
    for row in result['params']:
        mark = 'ok  ' if row['passed'] else 'FAIL'
        print(f"{mark} {row['check']:34} {row['seconds']:5.2f}s  $ {row['command']}")
        for line in row['output'].splitlines()[:12]:
            print(f'       {line}')


def main() -> int:
    """Parse the arguments, isolate the domain, run and print."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--repeats', type=int, default=20)
    parser.add_argument('--via', choices=('run', 'up', 'both'), default='both')
    parser.add_argument('--home', default='paper')
    add_write_argument(parser, 'ros2cli')
    args = parser.parse_args()
    from esni_ros.testing import claim_domain_id
    claim_domain_id()  # a domain of our own, LOCALHOST discovery; the children inherit it
    started = time.perf_counter()
    results = []
    for via in (('run', 'up') if args.via == 'both' else (args.via,)):
        results.append(run(via, args.repeats, args.home))
        print_result(results[-1])
    failed = sum(row['runs'] - row['passed'] for result in results for row in result['checks'])
    failed += sum(not row['passed'] for result in results for row in result['params'])
    print(f'\n{failed} failed check(s)')
    if args.write:
        write_result(args.write, 'bench/ros2cli_bench.py', 'python3 bench/ros2cli_bench.py',
                     {'repeats': args.repeats, 'via': args.via, 'home': args.home},
                     time.perf_counter() - started, ['development'],
                     {'results': results})
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
