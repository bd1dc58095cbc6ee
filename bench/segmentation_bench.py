"""
Measure segmentation time: voting and rooms on the paper home and on a 400x400 grid.

Usage: source env.sh && python3 bench/segmentation_bench.py [--repeat N] [--seed S]
Runs from the sources (every src/* package goes first on the path). For each case it prints
the first call (``cold``: imports done, but the cached sight-line matrix is built on the
first voting call) and the median of ``--repeat`` further calls (``warm``), plus the
boundary points and section graph time. Cases:
- the built-in ``paper`` home, fully known (true occupancy and all its objects);
- a procedurally generated 400x400 home (seeded): rooms made by recursive splitting with
  1-cell walls and a 2-cell door in every split wall, and 200 objects of the knowledge base
  on random free cells (furniture occupies its cell). Target: under 1 s per method.
"""

import argparse
import os
import pathlib
import statistics
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES

from esni_core.agent_view import KnownObject  # noqa: E402
from esni_core.home_io import load_home  # noqa: E402
from esni_core.knowledge import load_knowledge_base  # noqa: E402
from esni_core.agent_view import full_view  # noqa: E402
from esni_segmentation.graph import section_graph  # noqa: E402
from esni_segmentation.segmentation import segment  # noqa: E402
import numpy as np  # noqa: E402


def generated_home(size: int, objects: int, seed: int, knowledge_base,
                   min_room: int = 24, max_room: int = 60):
    """Return (occupancy, objects) of a seeded procedural home of ``size`` x ``size`` cells."""
    rng = np.random.default_rng(seed)
    occupancy = np.zeros((size, size), dtype=np.int8)
    occupancy[0, :] = occupancy[-1, :] = occupancy[:, 0] = occupancy[:, -1] = 100

    def split(x0, y0, x1, y1):
        """Split the room with inner cells [x0, x1) x [y0, y1) by a wall with a door."""
        width, height = x1 - x0, y1 - y0
        small = max(width, height) < 2 * min_room + 1
        if max(width, height) <= max_room and (small or rng.random() < 0.3):
            return
        if width >= height:
            x = int(rng.integers(x0 + min_room, x1 - min_room))
            occupancy[y0:y1, x] = 100
            door = int(rng.integers(y0, y1 - 2))
            occupancy[door:door + 2, x] = 0
            split(x0, y0, x, y1)
            split(x + 1, y0, x1, y1)
        else:
            y = int(rng.integers(y0 + min_room, y1 - min_room))
            occupancy[y, x0:x1] = 100
            door = int(rng.integers(x0, x1 - 2))
            occupancy[y, door:door + 2] = 0
            split(x0, y0, x1, y)
            split(x0, y + 1, x1, y1)

    split(1, 1, size - 1, size - 1)
    free = np.argwhere(occupancy == 0)
    names = sorted(knowledge_base.objects)
    placed = []
    for index in rng.choice(len(free), size=objects, replace=False):
        y, x = (int(v) for v in free[index])
        name = names[int(rng.integers(len(names)))]
        movable = knowledge_base.objects[name].movable
        placed.append(KnownObject(name, (x, y), movable, len(placed) + 1))
        if not movable:
            occupancy[y, x] = 100
    return occupancy, placed


def timed(function, repeat: int) -> tuple[float, float, float, object]:
    """
    Return the first call's wall time, the median wall and CPU time of ``repeat`` more calls.

    The CPU time (this process) is what the call costs on a machine shared with other
    work; the wall time is what a caller waits. Times in seconds; last: the last result.
    """
    start = time.perf_counter()
    result = function()
    cold = time.perf_counter() - start
    walls, cpus = [], []
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.process_time()
        result = function()
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    return cold, statistics.median(walls), statistics.median(cpus), result


def main() -> int:
    """Time both methods on both cases and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--repeat', type=int, default=5, help='warm calls per case (default 5)')
    parser.add_argument('--seed', type=int, default=0, help='seed of the generated home')
    parser.add_argument('--size', type=int, default=400, help='generated grid side [cells]')
    parser.add_argument('--objects', type=int, default=200, help='objects in the generated home')
    args = parser.parse_args()
    knowledge_base = load_knowledge_base()
    home = load_home('paper', knowledge_base)
    cases = [(f'paper 40x40, {len(home.objects)} objects', *full_view(home, knowledge_base))]
    occupancy, objects = generated_home(args.size, args.objects, args.seed, knowledge_base)
    cases.append((f'generated {args.size}x{args.size}, {len(objects)} objects (seed '
                  f'{args.seed})', occupancy, objects))
    print(f'{"case":<42}{"method":<8}{"cold":>9}{"warm":>9}{"cpu":>9}{"graph":>9}  sections')
    worst = 0.0
    for label, occupancy, objects in cases:
        for method in ('voting', 'rooms'):
            cold, warm, cpu, result = timed(
                lambda: segment(method, occupancy, objects, knowledge_base), args.repeat)
            _, graph_time, _, graph = timed(
                lambda: section_graph(result.labels, result.names), args.repeat)
            if label.startswith('generated'):
                worst = max(worst, warm)
            print(f'{label:<42}{method:<8}{1000 * cold:7.1f}ms{1000 * warm:7.1f}ms'
                  f'{1000 * cpu:7.1f}ms{1000 * graph_time:7.1f}ms  {len(result.names)} '
                  f'({graph.number_of_edges()} edges)')
    verdict = 'meets' if worst < 1.0 else 'MISSES'
    print(f'slowest warm method on the generated grid: {1000 * worst:.0f} ms wall ({verdict} '
          f'the 1 s target); load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs')
    return 0


if __name__ == '__main__':
    sys.exit(main())
