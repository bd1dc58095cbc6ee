#!/usr/bin/env python3
"""
The web page on a 200 x 200 map: from a map change to the page having drawn it, and CPU cost.

Usage: source env.sh && python3 bench/web_bench.py [--size 200] [--changes 40]
       [--seconds 10] [--write [FILE]]

Runs from the sources (every src/* package goes first on the path). Starts ``web_node`` as
its own process (``python -m esni_web.web_node``, any free port), a publisher node of this
process, and Debian's chromium headless on the page (selenium, as the browser tests). The
publisher plays an exploration of a ``--size`` square home at the rates the graph
publishes while exploring: ``/map`` at the explorer's ``publish_rate`` (5 Hz), each map
revealing the cells within the sensor radius (3 cells) of a robot sweeping the home, the
robot's ``/esni/pose`` at 50 Hz (the sim's step rate is higher still, but the web node draws
at 10 Hz whatever comes in) and ``/esni/sections`` at the segmentation's ``max_rate``
(2 Hz), with six rooms.

Measured:

- **change to drawn**: ``--changes`` times, paced at the explorer's map rate, one new map
  (the sweep a step further) is published and the time until the page has drawn a frame
  that shows it (``window.esni``'s ``onDrawn`` hook, with the changed cell checked), both
  clocks this machine's wall clock; median, p95 and worst. A change that comes within
  1 / ``update_rate`` (100 ms) of the last update waits for the rest of it, by design;
- **draw**: how long the page takes to draw one frame of the whole map (``esni.drawMs``);
- **CPU of web_node** (user + system time from ``/proc``, as a share of one core) over
  ``--seconds``: idle (one page open, nothing published) and while the exploration plays.

``--write [FILE]`` writes ``bench/results/web.json`` (format of ``esni_bringup.report``).
"""

import argparse
import os
import pathlib
import re
import statistics
import subprocess
import sys
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = sorted(str(p) for p in (ROOT / 'src').iterdir() if p.is_dir())
sys.path[:0] = SOURCES + [str(ROOT / 'bench'), str(ROOT / 'src' / 'esni_bringup' / 'test')]

from browser import chromium  # noqa: E402  (the browser tests' chromium)
from esni_interfaces.msg import SectionMap  # noqa: E402
from esni_ros.conversions import (cell_to_pose, grid_to_occupancy,  # noqa: E402
                                  labels_to_section_map)
from esni_ros.qos import LATCHED  # noqa: E402
from esni_ros.testing import ClientNode, isolate_test_process  # noqa: E402
from esni_web.page_url import find_page_url  # noqa: E402
from geometry_msgs.msg import PoseStamped  # noqa: E402
from nav_msgs.msg import OccupancyGrid  # noqa: E402
import numpy as np  # noqa: E402
from result_file import add_write_argument, write_result  # noqa: E402

RESOLUTION = 0.05  # [m/cell]: a 10 m x 10 m home at 200 x 200
SENSOR_RADIUS = 3
ROOMS = ('kitchen', 'living_room', 'bedroom', 'bathroom', 'studio', 'balcony')
MAP_RATE, POSE_RATE, SECTIONS_RATE = 5.0, 50.0, 2.0  # [Hz], the graph's while exploring


class Exploration:
    """A robot sweeping a square home row by row, and the map it has seen so far."""

    def __init__(self, size: int):
        self.size = size
        self.truth = np.zeros((size, size), dtype=np.int8)
        self.truth[0, :] = self.truth[-1, :] = self.truth[:, 0] = self.truth[:, -1] = 100
        third = size // 3
        self.truth[third, 1:-1] = self.truth[2 * third, 1:-1] = 100   # two inner walls
        self.truth[third, size // 2] = self.truth[2 * third, size // 4] = 0   # their doors
        self.known = np.full((size, size), -1, dtype=np.int8)
        path = []
        for row, y in enumerate(range(2, size - 2, 2 * SENSOR_RADIUS)):
            xs = range(2, size - 2) if row % 2 == 0 else range(size - 3, 1, -1)
            path += [(x, y) for x in xs]
        self.path = path
        self.step = 0
        yy, xx = np.mgrid[0:size, 0:size]
        self._yy, self._xx = yy, xx
        self.labels = np.full((size, size), -1, dtype=np.int16)
        for index in range(len(ROOMS)):
            band = (yy * 3 // size) * 2 + (xx * 2 // size)
            self.labels[band == index] = index

    def robot(self) -> tuple[int, int]:
        return self.path[self.step % len(self.path)]

    def advance(self, steps: int) -> tuple[int, int]:
        """Move ``steps`` along the sweep, seeing around each cell; return a newly seen cell."""
        fresh = None
        for _ in range(steps):
            self.step += 1
            x, y = self.robot()
            seen = (self._xx - x) ** 2 + (self._yy - y) ** 2 <= SENSOR_RADIUS ** 2
            new = seen & (self.known < 0)
            if new.any():
                ys, xs = np.nonzero(new)
                fresh = (int(xs[0]), int(ys[0]))
            self.known[seen] = self.truth[seen]
        if fresh is None:  # the sweep came round: forget the map and start over
            self.known[:] = -1
            return self.advance(1)
        return fresh

    def sections(self) -> np.ndarray:
        return np.where(self.known == 0, self.labels, -1).astype(np.int16)


def cpu_seconds(pid: int) -> float:
    """Return the user + system CPU time of a process so far [s]."""
    fields = pathlib.Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def percentile(values: list[float], share: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(share * (len(ordered) - 1))))]


class Rig:
    """The web node process, the publisher and the page."""

    def __init__(self):
        self.driver = self.web = self.client = self.log = None

    def start(self, size: int) -> None:
        """Start the web node, the publisher and the page; ``close`` stops what started."""
        env = {**os.environ, 'PYTHONPATH': os.pathsep.join(SOURCES + [
            os.environ.get('PYTHONPATH', '')])}
        self.log = open(ROOT / 'out' / 'web_bench_node.log', 'w+')
        self.web = subprocess.Popen([sys.executable, '-m', 'esni_web.web_node', '--ros-args',
                                     '-p', 'port:=0', '-p',
                                     f'static_dir:={ROOT / "src" / "esni_web" / "static"}'],
                                    env=env, stdout=self.log,
                                    stderr=subprocess.STDOUT)
        self.client = ClientNode('web_bench', num_threads=2)
        node = self.client.node
        self.map_pub = node.create_publisher(OccupancyGrid, 'map', LATCHED)
        self.pose_pub = node.create_publisher(PoseStamped, 'esni/pose', LATCHED)
        self.sections_pub = node.create_publisher(SectionMap, 'esni/sections', LATCHED)
        self.client.spin_in_background()
        self.home = Exploration(size)
        self.lock = threading.Lock()
        self.url = self._wait_url()
        self.publish_map()
        self.publish_pose()
        self.publish_sections()
        self.driver = chromium()
        self.driver.get(self.url)
        self._wait_page(f'return esni.grid && esni.grid.width === {size} && esni.draws > 0')

    def _wait_url(self, timeout: float = 60.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.log.flush()
            text = (ROOT / 'out' / 'web_bench_node.log').read_text()
            urls = [find_page_url(line) for line in text.splitlines()]
            if any(urls):
                return next(u for u in urls if u)
            if self.web.poll() is not None:
                raise SystemExit(f'web_node exited:\n{text}')
            time.sleep(0.1)
        raise SystemExit('web_node did not print its page within 60 s')

    def _wait_page(self, script: str, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while not self.driver.execute_script(script):
            if time.monotonic() > deadline:
                raise SystemExit(f'the page did not reach: {script}')
            time.sleep(0.05)

    def publish_map(self) -> None:
        with self.lock:
            grid = self.home.known.copy()
        self.map_pub.publish(grid_to_occupancy(grid, RESOLUTION, (0.0, 0.0)))

    def publish_pose(self) -> None:
        self.pose_pub.publish(cell_to_pose(self.home.robot(), RESOLUTION, (0.0, 0.0)))

    def publish_sections(self) -> None:
        with self.lock:
            labels = self.home.sections()
        info = grid_to_occupancy(labels.astype(np.int8), RESOLUTION, (0.0, 0.0)).info
        self.sections_pub.publish(labels_to_section_map(labels, list(ROOMS), info, 'joint'))

    def change_to_drawn(self) -> float:
        """Publish one new map; return the time until the page drew it [ms]."""
        with self.lock:
            x, y = self.home.advance(SENSOR_RADIUS)
        index = y * self.home.size + x
        self.driver.execute_script(
            'window.__drawn = new Promise((resolve) => {'
            '  const check = (t) => { if (esni.grid.codes[arguments[0]] !== 0) resolve(t);'
            '                         else esni.onDrawn = check; };'
            '  esni.onDrawn = check; });', index)
        sent = time.time() * 1000.0
        self.publish_map()
        drawn = self.driver.execute_async_script(
            'window.__drawn.then(arguments[arguments.length - 1]);')
        return drawn - sent

    def cpu_share(self, seconds: float, explore: bool) -> tuple[float, int]:
        """Return web_node's CPU share of one core over ``seconds``, and the frames drawn."""
        stop = threading.Event()
        threads = []
        if explore:
            def every(period: float, action) -> None:
                next_time = time.monotonic()
                while not stop.is_set():
                    action()
                    next_time += period
                    stop.wait(max(0.0, next_time - time.monotonic()))

            def step_and_publish() -> None:
                with self.lock:
                    self.home.advance(1)
                self.publish_pose()
            threads = [threading.Thread(target=every, args=(1 / POSE_RATE, step_and_publish)),
                       threading.Thread(target=every, args=(1 / MAP_RATE, self.publish_map)),
                       threading.Thread(target=every,
                                        args=(1 / SECTIONS_RATE, self.publish_sections))]
        draws = self.driver.execute_script('return esni.draws')
        start_cpu, start = cpu_seconds(self.web.pid), time.monotonic()
        for thread in threads:
            thread.start()
        time.sleep(seconds)  # the measuring window itself, not a wait for an event
        stop.set()
        for thread in threads:
            thread.join()
        share = (cpu_seconds(self.web.pid) - start_cpu) / (time.monotonic() - start)
        return share, self.driver.execute_script('return esni.draws') - draws

    def close(self) -> None:
        """Stop whatever was started, also after a start that failed half-way."""
        if self.driver is not None:
            self.driver.quit()
        if self.web is not None:
            self.web.terminate()
            self.web.wait(10)
        if self.client is not None:
            self.client.close()
        if self.log is not None:
            self.log.close()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--size', type=int, default=200, help='side of the home [cells]')
    parser.add_argument('--changes', type=int, default=40, help='map changes timed')
    parser.add_argument('--seconds', type=float, default=10.0, help='each CPU window [s]')
    add_write_argument(parser, 'web')
    args = parser.parse_args()
    isolate_test_process()
    (ROOT / 'out').mkdir(exist_ok=True)
    began = time.monotonic()
    rig = Rig()
    try:
        rig.start(args.size)
        latencies = []
        for _ in range(args.changes):  # paced as the explorer publishes its map
            began_change = time.monotonic()
            latencies.append(rig.change_to_drawn())
            time.sleep(max(0.0, 1 / MAP_RATE - (time.monotonic() - began_change)))
        idle, _ = rig.cpu_share(args.seconds, explore=False)
        exploring, frames = rig.cpu_share(args.seconds, explore=True)
        draw_ms = rig.driver.execute_script('return esni.drawMs.slice(-100)')
    finally:
        rig.close()
    figures = {
        'data_set': 'web_load',
        'size': args.size,
        'change_to_drawn_ms': {'median': statistics.median(latencies),
                               'p95': percentile(latencies, 0.95), 'worst': max(latencies),
                               'count': len(latencies)},
        'draw_ms': {'median': statistics.median(draw_ms), 'p95': percentile(draw_ms, 0.95)},
        'cpu_idle': idle, 'cpu_exploring': exploring,
        'frames_per_second_exploring': frames / args.seconds,
    }
    lat = figures['change_to_drawn_ms']
    print(f'{args.size} x {args.size} map, {args.changes} changes:')
    print(f'  change to drawn: median {lat["median"]:.0f} ms, p95 {lat["p95"]:.0f} ms, '
          f'worst {lat["worst"]:.0f} ms (the web node sends at most 10 updates a second)')
    print(f'  drawing one frame in the page: median {figures["draw_ms"]["median"]:.1f} ms, '
          f'p95 {figures["draw_ms"]["p95"]:.1f} ms')
    print(f'  web_node CPU: idle {100 * idle:.1f} % of a core, exploring '
          f'{100 * exploring:.1f} % (pose {POSE_RATE:g} Hz, map {MAP_RATE:g} Hz, sections '
          f'{SECTIONS_RATE:g} Hz); the page drew {figures["frames_per_second_exploring"]:.1f} '
          'frames a second')
    if args.write:
        write_result(args.write, 'bench/web_bench.py', 'python3 bench/web_bench.py --write', vars(args) | {
            'write': None}, time.monotonic() - began, ['web_load'], {'figures': figures})
    return 0


if __name__ == '__main__':
    sys.exit(main())
