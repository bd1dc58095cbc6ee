"""
``esni demo``: the main job, end to end, through the running graph.

Starts every node, explores the unseen home with the best strategy, lets segmentation
finish, runs the paper's five example commands through /esni/command, prints what happened
to each and a short report, writes pictures under out/demo/, and shuts the graph down.
"""

import argparse
import pathlib
import sys
import threading

from esni_bringup.commands.up import web_params_file
from esni_bringup.demo_session import run_session, Stopwatch
from esni_bringup.graph import load_graph
from esni_bringup.run_home import add_scale_arguments, load_run_home
from esni_bringup.supervisor import Supervisor
from esni_core.homes import DEFAULT_HOME
from esni_core.knowledge import load_knowledge_base
from esni_web.page_url import find_page_url

HELP = ("run the main demo: explore, segment, then the paper's five commands "
        '(pictures in out/demo/)')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the demo's options."""
    parser.add_argument('--home', default=DEFAULT_HOME,
                        help=f'built-in home name, home file or floor-plan picture '
                        f'(default: {DEFAULT_HOME})')
    parser.add_argument('--strategy', default='nearest_unvisited',
                        help='exploration strategy (default: nearest_unvisited)')
    parser.add_argument('--max-steps', type=int, default=0, metavar='N',
                        help='exploration budget (default: 20 x the walkable cells)')
    parser.add_argument('--out', default='out/demo', help='picture folder (default: out/demo)')
    parser.add_argument('--command', action='append', dest='commands', metavar='TEXT',
                        help="a command to run instead of the paper's five (repeatable)")
    parser.add_argument('--task-timeout', type=float, default=300.0, metavar='S',
                        help='seconds allowed per command (default: 300)')
    add_scale_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the demo; return 0 only if every stage and every command succeeded."""
    knowledge_base = load_knowledge_base()
    out = pathlib.Path(args.out)
    try:
        run_home = load_run_home(args.home, args, knowledge_base, out)
        graph = load_graph()
    except ValueError as error:
        print(f'esni demo: {error}', file=sys.stderr)
        return 1
    home = run_home.home
    (out / 'logs').mkdir(parents=True, exist_ok=True)
    logs = {spec.name: open(out / 'logs' / f'{spec.name}.log', 'w') for spec in graph.nodes}
    logs_lock = threading.Lock()

    def sink(name: str, line: str) -> None:
        with logs_lock:
            logs[name].write(line + '\n')
            logs[name].flush()
        if name == 'web' and find_page_url(line):
            print(f'  watch it live: {find_page_url(line)}', flush=True)

    clock = Stopwatch()
    print(f'ESNI demo on home {home.name!r} ({home.width} x {home.height} cells); '
          f'node logs in {out / "logs"}')
    if run_home.note:
        print(f'  {run_home.note}')
    # The page on any free port: a demo must not fail because `esni up` holds 8080.
    supervisor = Supervisor(graph, sink, home=run_home.source, state_dir=out,
                            params_files=(web_params_file(str(out)),))
    try:
        supervisor.start()
        supervisor.wait_ready(120, lambda spec, s: print(f'  ready: {spec.name} ({s:.1f} s)'))
    except (LookupError, RuntimeError) as error:
        print(f'esni demo: the graph did not start: {error}', file=sys.stderr)
        supervisor.stop()
        return 1
    clock.lap('start-up')
    try:
        return run_session(args, home, knowledge_base, out, clock, supervisor)
    finally:
        supervisor.stop()
        for handle in logs.values():
            handle.close()
