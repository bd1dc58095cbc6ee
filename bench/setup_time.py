"""
Measure ESNI's set-up time: a fresh clone's first `./esni build`, then a warm second one.

Usage: python3 bench/setup_time.py [--keep]
The fresh run creates the venv (pip install of the pinned wheels) and builds every package;
the warm run must find nothing to do. Prints both times and their ratio.
"""

import argparse
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def timed(command: list[str], cwd: pathlib.Path) -> float:
    """Run ``command`` in ``cwd``; return its wall time in seconds (exit on failure)."""
    start = time.monotonic()
    completed = subprocess.run(command, cwd=cwd, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
    elapsed = time.monotonic() - start
    if completed.returncode != 0:
        sys.exit(f'{" ".join(command)} failed in {cwd}:\n{completed.stderr[-3000:]}')
    return elapsed


def main() -> int:
    """Clone, time the fresh and the warm build, print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--keep', action='store_true', help='keep the temporary clone')
    args = parser.parse_args()
    workdir = pathlib.Path(tempfile.mkdtemp(prefix='esni-setup-'))
    clone = workdir / 'esni'
    try:
        subprocess.run(['git', 'clone', '--quiet', str(ROOT), str(clone)], check=True)
        fresh = timed(['./esni', 'build'], clone)
        warm = timed(['./esni', 'build'], clone)
        demo = timed(['./esni', '--help'], clone)
    finally:
        if not args.keep:
            shutil.rmtree(workdir, ignore_errors=True)
    print(f'fresh set-up (venv + pip + colcon build): {fresh:7.1f} s')
    print(f'warm set-up (nothing to do):              {warm:7.1f} s')
    print(f'warm ./esni --help (set-up check + CLI):  {demo:7.1f} s')
    print(f'fresh / warm: {fresh / warm:.0f}x')
    return 0


if __name__ == '__main__':
    sys.exit(main())
