"""
Measure the simulator: World steps per second, and the round trip of /esni/sim/move.

Usage: source env.sh && python3 bench/sim_bench.py [--steps N] [--calls N] [--home NAME]
Runs from the sources (every src/* package goes first on the path, as tools/dev-pytest does);
esni_interfaces comes from install/. Prints:
- World: a seeded random legal walk on the home (move + observe per step), steps/s, and the
  estimate for the paper's experiment (20 trials x 40 MAS values x up to 2000 steps, 1.6 M
  steps if every MAS value were a separate run; 40 k steps when each trial runs once to the
  largest MAS and coverage is read at every MAS on the way);
- the node: median / p95 / mean round trip of 1000 esni/sim/move calls from this process to
  sim_node started as a subprocess.
"""

import argparse
import os
import pathlib
import random
import statistics
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES

PAPER_STEPS = 20 * 40 * 2000      # every (trial, MAS) pair a separate run, up to 2000 steps
SHARED_PREFIX_STEPS = 20 * 2000   # one run per trial to the largest MAS


def legal_directions(world, cell) -> list[int]:
    """Return the direction values whose target cell the robot may enter."""
    walkable = world.walkable
    height, width = walkable.shape
    found = []
    for value, (dx, dy) in enumerate(((0, 1), (0, -1), (-1, 0), (1, 0))):
        x, y = cell[0] + dx, cell[1] + dy
        if 0 <= x < width and 0 <= y < height and walkable[y, x]:
            found.append(value)
    return found


def bench_world(home: str, steps: int, seed: int) -> float:
    """Time a seeded random legal walk; print and return steps per second."""
    from esni_core.knowledge import load_knowledge_base
    from esni_sim.world import World
    kb = load_knowledge_base()
    start = time.perf_counter()
    world = World.load(home, kb, seed=seed)
    built = time.perf_counter() - start
    rng = random.Random(seed)
    legal = {}  # the walk's own choice is not what is measured: cache it per cell
    start = time.perf_counter()
    for _ in range(steps):
        cell = world.robot
        options = legal.get(cell)
        if options is None:
            options = legal[cell] = legal_directions(world, cell)
        world.move(rng.choice(options))
    elapsed = time.perf_counter() - start
    rate = steps / elapsed
    start = time.perf_counter()
    for _ in range(20):
        world.reset(seed=seed)
    reset = (time.perf_counter() - start) / 20
    sampled = World.load(home, kb, seed=seed, objects='sampled')
    start = time.perf_counter()
    for trial in range(1, 6):
        sampled.reset(seed=seed + trial)
    resample = (time.perf_counter() - start) / 5
    print(f'World ({home}, {world.home.width}x{world.home.height}, sensor radius '
          f'{world.sensor_radius:g}): load {built * 1000:.0f} ms, reset {reset * 1000:.1f} ms, '
          f'reset with a new seed (objects sampled) {resample * 1000:.0f} ms')
    print(f'  random legal walk: {steps} steps in {elapsed:.2f} s = {rate:,.0f} steps/s '
          f'(move + observe)')
    print(f'  paper experiment, each (trial, MAS) a run: {PAPER_STEPS / 1e6:.1f} M steps / '
          f'{rate:,.0f} = {PAPER_STEPS / rate:.1f} s')
    print(f'  paper experiment, one run per trial to MAS 2000: {SHARED_PREFIX_STEPS:,} steps = '
          f'{SHARED_PREFIX_STEPS / rate:.2f} s (+ 20 resets)')
    return rate


def bench_node(home: str, calls: int, seed: int) -> None:
    """Start sim_node, call esni/sim/move ``calls`` times, print the round-trip figures."""
    from esni_interfaces.srv import Move
    from esni_ros.testing import claim_domain_id, ClientNode, NodeProcess
    claim_domain_id()
    env = {'PYTHONPATH': os.pathsep.join(SOURCES + [os.environ.get('PYTHONPATH', '')])}
    command = [sys.executable, '-m', 'esni_sim.sim_node', '--ros-args', '-p', f'home:={home}']
    with NodeProcess(command, env=env) as process, ClientNode('sim_bench') as bench:
        client = bench.node.create_client(Move, 'esni/sim/move')
        if not client.wait_for_service(timeout_sec=30.0):
            sys.exit(f'esni/sim/move never appeared:\n{process.output()}')
        rng = random.Random(seed)
        times = []
        refused = 0
        options = [0, 1, 2, 3]
        for _ in range(calls):
            request = Move.Request(direction=rng.choice(options))
            start = time.perf_counter()
            future = client.call_async(request)
            bench.executor.spin_until_future_complete(future, timeout_sec=10.0)
            times.append(time.perf_counter() - start)
            reply = future.result()
            if reply is None:
                sys.exit(f'no reply from esni/sim/move:\n{process.output()}')
            refused += not reply.success
            # Next direction: a legal one as seen in the reply's observation.
            cell = (reply.cell.x, reply.cell.y)
            free = {(c.x, c.y) for c in reply.observation.free_cells}
            options = [value for value, (dx, dy) in
                       enumerate(((0, 1), (0, -1), (-1, 0), (1, 0)))
                       if (cell[0] + dx, cell[1] + dy) in free] or [0, 1, 2, 3]
    times_ms = sorted(t * 1000 for t in times)
    p95 = times_ms[min(len(times_ms) - 1, int(round(0.95 * len(times_ms))) - 1)]
    print(f'esni/sim/move round trip from another process ({calls} calls, {refused} refused): '
          f'median {statistics.median(times_ms):.2f} ms, p95 {p95:.2f} ms, '
          f'mean {statistics.fmean(times_ms):.2f} ms, max {times_ms[-1]:.1f} ms')


def main() -> int:
    """Run both benchmarks and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--home', default='paper', help='built-in home or file (default paper)')
    parser.add_argument('--steps', type=int, default=200_000, help='World steps to time')
    parser.add_argument('--calls', type=int, default=1000, help='esni/sim/move calls to time')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--no-node', action='store_true', help='skip the node round trip')
    args = parser.parse_args()
    print('load average (1, 5, 15 min): %.1f %.1f %.1f on %d cores'
          % (*os.getloadavg(), os.cpu_count()))
    bench_world(args.home, args.steps, args.seed)
    if not args.no_node:
        bench_node(args.home, args.calls, args.seed)
    return 0


if __name__ == '__main__':
    sys.exit(main())
