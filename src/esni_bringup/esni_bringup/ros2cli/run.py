"""``ros2 run [--prefix CMD] PKG EXE [args...]``: run a package specific executable."""

import argparse
import signal
import subprocess
from typing import Optional, Sequence, Union

from esni_bringup.ros2cli import api


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ros2run's arguments."""
    parser.add_argument(
        '--prefix', metavar='PREFIX',
        help='Prefix command, which should go before the executable. Command must be wrapped '
             "in quotes if it contains spaces (e.g. --prefix 'gdb -ex run --args').")
    parser.add_argument('package_name', help='Name of the ROS package')
    parser.add_argument('executable_name', help='Name of the executable')
    parser.add_argument(
        'argv', nargs=argparse.REMAINDER,
        help='Pass arbitrary arguments to the executable (they are not parsed here)')


def run_executable(command: Sequence[str]) -> Union[int, str]:
    """
    Run ``command`` in the foreground and return its exit code (negative: signal).

    Ctrl-C is left to the child: the terminal sends SIGINT to the whole process group, the
    child handles it, and this process ignores it while it waits for the child to end.
    A command that cannot start returns an error text instead.
    """
    try:
        process = subprocess.Popen(list(command))
    except OSError as error:
        return f"Failed to run '{command[0]}': {error.strerror}"
    # Ignore SIGINT only once the child runs: a child started with SIGINT ignored would
    # inherit that and could not be stopped with Ctrl-C.
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        while True:
            try:
                returncode = process.wait()
                break
            except KeyboardInterrupt:  # arrived before SIGINT was ignored
                continue
    finally:
        signal.signal(signal.SIGINT, previous)
    message = api.failure_message(returncode)
    if message:
        print(message, flush=True)
    return returncode


def main(args: argparse.Namespace) -> Union[int, str]:
    """Find the executable through the ament index and run it."""
    try:
        path: Optional[str] = api.get_executable_path(args.package_name, args.executable_name)
    except (api.PackageNotFound, api.MultipleExecutables) as error:
        return str(error)
    if path is None:
        return 'No executable found'
    return run_executable(api.build_command(path, args.argv, args.prefix))
