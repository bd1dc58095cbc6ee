"""``esni up``: start every node of the graph, stream their logs, stop them on Ctrl-C."""

import argparse
import pathlib
import signal
import sys
import threading
import time

from esni_bringup.graph import load_graph
from esni_bringup.run_home import add_scale_arguments, check_scale_without_home, load_run_home
from esni_bringup.supervisor import Supervisor
from esni_core.knowledge import load_knowledge_base
from esni_web.page_url import find_page_url
import yaml

HELP = 'start the whole ESNI graph (one process per node) until Ctrl-C'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``up``."""
    parser.add_argument('--home', help='home for the sim: built-in name, home file or '
                        'floor-plan picture')
    parser.add_argument('--params', action='append', default=[], metavar='FILE',
                        help='extra ROS params file for every node (keys: node names); '
                        'may be repeated, later files win')
    parser.add_argument('--graph', help='graph description (default: config/graph.yaml)')
    parser.add_argument('--restart', action='store_true',
                        help='restart a node that dies (default: report it and keep going)')
    parser.add_argument('--state-dir', default='out/up', metavar='DIR',
                        help='where nodes keep what they learnt across a restart (the '
                        "explorer's memory; default: out/up)")
    parser.add_argument('--host', default='127.0.0.1', metavar='ADDR',
                        help='address of the web page (default: 127.0.0.1, this machine only; '
                        'any other, e.g. 0.0.0.0 for a tablet on the home network, gets a '
                        'token printed in the URL)')
    parser.add_argument('--port', type=int, default=8080,
                        help='port of the web page (default: 8080; 0: any free port)')
    parser.add_argument('--foxglove', action='store_true',
                        help='also serve the topics to Foxglove / Lichtblick on '
                        'ws://127.0.0.1:8765 (the foxglove.* parameters of the web node); '
                        'its protocol has no token: any program or web page on this '
                        'machine can read the topics while it runs')
    parser.add_argument('--ready-timeout', type=float, default=60.0, metavar='S',
                        help='seconds to wait for every node to be ready (default: 60)')
    add_scale_arguments(parser)


def web_params_file(state_dir: str, host: str = '127.0.0.1', port: int = 0,
                    foxglove: bool = False) -> str:
    """Write a params file of the web node's address and Foxglove switch; return its path."""
    state = pathlib.Path(state_dir)
    state.mkdir(parents=True, exist_ok=True)
    path = state / 'web_params.yaml'
    path.write_text(yaml.safe_dump({'web': {'ros__parameters': {
        'host': host, 'port': port, 'foxglove': {'enabled': foxglove}}}}))
    return str(path)


def run(args: argparse.Namespace) -> int:
    """Run the graph until SIGINT/SIGTERM; return 0 on a clean stop, 1 if it failed to start."""
    lock = threading.Lock()

    urls = []

    def sink(name: str, line: str) -> None:
        with lock:
            print(f'[{name}] {line}', flush=True)
            if name == 'web' and find_page_url(line):
                urls.append(find_page_url(line))

    def say(text: str) -> None:
        sink('esni', text)

    stop = threading.Event()
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    note = ''
    try:
        home = args.home
        if home is None:
            check_scale_without_home(args)
        else:
            run_home = load_run_home(home, args, load_knowledge_base(),
                                     pathlib.Path(args.state_dir))
            home, note = run_home.source, run_home.note
        graph = load_graph(args.graph)
        params_files = (web_params_file(args.state_dir, args.host, args.port, args.foxglove),
                        *args.params)
        supervisor = Supervisor(graph, sink, home=home, params_files=params_files,
                                restart=args.restart, state_dir=args.state_dir)
        supervisor.start()
    except (ValueError, LookupError) as error:
        print(f'esni up: {error}', file=sys.stderr)
        return 1
    code = 0
    try:
        if note:
            say(note)
        say(f'starting {len(graph.nodes)} nodes: {", ".join(s.name for s in graph.nodes)}')
        try:
            supervisor.wait_ready(args.ready_timeout,
                                  lambda spec, seconds: say(f'ready: {spec.name} '
                                                            f'({seconds:.1f} s)'))
        except RuntimeError as error:
            say(f'error: {error}')
            return 1
        say('all nodes ready; Ctrl-C stops them')
        for url in urls:
            say(f'open the page: {url}')
        while not stop.is_set():
            for message in supervisor.check():
                say(message)
            time.sleep(0.2)
    finally:
        say('stopping')
        codes = supervisor.stop()
        say('stopped: ' + ', '.join(f'{name} ({code})' for name, code in codes.items()))
    return code
