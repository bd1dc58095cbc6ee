"""
The web page in a real browser against the whole graph on `flat`: what a caregiver would do.

One graph for the module (started as `esni up` starts it, the web node on a free port), the
home explored once; each test opens its own headless chromium. The tests wait for what the
page shows (``window.esni``, the task list, the replies), never for a fixed time.
"""

import pathlib
import re
import signal
import threading
import urllib.request

from browser import axe_violations, chromium, OUT
from esni_bringup.graph import load_graph
from esni_bringup.robot_client import RobotClient
from esni_bringup.supervisor import Supervisor
from esni_core.render import FIGURE_SIZE_PX
from esni_ros.testing import ClientNode, wait_for
import matplotlib.image
import numpy as np
import pytest
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select, WebDriverWait
import yaml

PAGE_URL = re.compile(r'\[web\].*page: (http://\S+)')
TASK_TIMEOUT = 120.0


class Graph:
    """The started graph: its page's URL, its supervisor, its log lines."""

    def __init__(self, url: str, supervisor: Supervisor, lines: list[str]):
        self.url = url
        self.supervisor = supervisor
        self.lines = lines


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    state = tmp_path_factory.mktemp('web-graph')
    params = state / 'web-params.yaml'
    # The robot drives at a pace a person watches (as `esni watch` shows it), so that a
    # task runs long enough to be stopped.
    params.write_text(yaml.safe_dump({'web': {'ros__parameters': {'port': 0}},
                                      'navigator': {'ros__parameters': {'step_delay': 0.05}}}))
    lines: list[str] = []
    lock = threading.Lock()

    def sink(name: str, line: str) -> None:
        with lock:
            lines.append(f'[{name}] {line}')

    supervisor = Supervisor(load_graph(), sink, home='flat', params_files=(str(params),),
                            state_dir=state, restart=True)
    supervisor.start()
    try:
        supervisor.wait_ready(180, lambda spec, seconds: None)
        url = next(m.group(1) for m in map(PAGE_URL.search, list(lines)) if m)
        with ClientNode('web_e2e_explore', num_threads=2,
                        start_parameter_services=False) as session:
            session.spin_in_background()
            result = RobotClient(session.node).explore(20000, 'nearest_unvisited', lambda f: None)
            assert result.error_code == 0, result.error_msg
        yield Graph(url, supervisor, lines)
    finally:
        supervisor.stop()


def open_page(graph: Graph, **kwargs):
    """Return a browser on the page, once its map shows the rooms and the robot."""
    driver = chromium(**kwargs)
    try:
        driver.get(graph.url)
        wait_page(driver, 'the map, its rooms and the robot on the page',
                  'return esni.connected && esni.grid !== null && esni.rooms.length > 0 '
                  '&& esni.robot !== null && esni.draws > 0')
    except BaseException:
        driver.quit()  # no browser left behind by a failed test
        raise
    return driver


def wait_page(driver, what: str, script: str, timeout: float = 60.0):
    """Wait until ``script`` returns something true on the page; return it."""
    try:
        return WebDriverWait(driver, timeout, poll_frequency=0.1).until(
            lambda d: d.execute_script(script))
    except TimeoutException:
        seen = driver.execute_script(
            'return JSON.stringify({connected: esni.connected, grid: esni.grid && '
            '[esni.grid.width, esni.grid.height], rooms: esni.rooms.map((r) => r.name), '
            'robot: esni.robot, draws: esni.draws, tasks: [...esni.tasks.values()], '
            'replies: document.getElementById("replies").textContent})')
        pytest.fail(f'{what} not reached within {timeout} s; the page has {seen}; its log: '
                    f'{driver.get_log("browser")}')


def type_command(driver, text: str) -> None:
    box = driver.find_element(By.ID, 'command')
    box.clear()
    box.send_keys(text)
    driver.find_element(By.ID, 'send').click()


def task_state(driver, command: str) -> str:
    """Return the state of the newest task of ``command`` on the page ('' if none yet)."""
    return driver.execute_script(
        'const tasks = [...esni.tasks.values()].filter((t) => t.command === arguments[0]);'
        'return tasks.length ? tasks[tasks.length - 1].state : "";', command)


def wait_final(driver, command: str) -> str:
    return wait_page(driver, f'the end of the task {command!r}',
                     'const tasks = [...esni.tasks.values()].filter('
                     '(t) => t.command === arguments[0] && t.final);'
                     'return tasks.length ? tasks[tasks.length - 1].state : "";'
                     .replace('arguments[0]', repr(command)), TASK_TIMEOUT)


def far_room(driver) -> str:
    """Return what a person calls the room farthest from the robot (``the kitchen``)."""
    return driver.execute_script(
        'const [rx, ry] = esni.robot;'
        'const d = (r) => (r.anchor[0] - rx) ** 2 + (r.anchor[1] - ry) ** 2;'
        'return [...esni.rooms].sort((a, b) => d(b) - d(a))[0].name;')


def test_the_page_shows_the_robot_and_a_typed_command_moves_it_to_success(graph):
    driver = open_page(graph)
    try:
        start = driver.execute_script('return esni.robot')
        room = far_room(driver)
        command = f'go to {room}'
        type_command(driver, command)
        wait_page(driver, 'the typed task in the task list',
                  f'return document.querySelector("#tasks li") !== null && '
                  f'document.querySelector("#tasks").textContent.includes({command!r})')
        assert wait_final(driver, command) == 'SUCCEEDED'
        end = driver.execute_script('return esni.robot')
        assert end != start, f'the robot stayed at {start}'
        reply = driver.execute_script(
            'return [...esni.tasks.values()].filter((t) => t.command === arguments[0])'
            '.pop().message', command)
        assert reply, 'the task ended without a sentence for the person'
        wait_page(driver, 'the reply in the replies box',
                  f'return document.getElementById("replies").textContent.includes({reply!r})')
        # The canvas shows the robot where the page says it is, in the renderer's colour.
        OUT.mkdir(parents=True, exist_ok=True)
        canvas = driver.find_element(By.ID, 'map')
        shot = OUT / 'page-after-command.png'
        canvas.screenshot(str(shot))
        image = matplotlib.image.imread(shot)[:, :, :3]
        width, height = driver.execute_script('return [esni.grid.width, esni.grid.height]')
        column = int((end[0] + 0.5) / width * image.shape[1])
        row = int((height - end[1] - 0.5) / height * image.shape[0])
        colour = driver.execute_script('return esni.palette.robot')
        expected = np.array([int(colour[i:i + 2], 16) / 255 for i in (1, 3, 5)])
        assert np.abs(image[row, column] - expected).max() < 0.08, \
            f'pixel {image[row, column]} at the robot cell {end} is not the robot {colour}'
        driver.save_screenshot(str(OUT / 'page.png'))
        # The download is esni render's picture, of its fixed size.
        with urllib.request.urlopen(graph.url.rstrip('/') + '/map.png', timeout=30) as answer:
            assert answer.headers['Content-Type'] == 'image/png'
            png = answer.read()
        (OUT / 'map.png').write_bytes(png)
        picture = matplotlib.image.imread(OUT / 'map.png')
        assert (picture.shape[1], picture.shape[0]) == FIGURE_SIZE_PX
    finally:
        driver.quit()


def test_cancel_stops_a_running_task(graph):
    driver = open_page(graph)
    try:
        command = f'go to {far_room(driver)}'
        type_command(driver, command)
        wait_page(driver, f'{command!r} running',
                  f'return {{"STARTED": 1, "RUNNING": 1}}[({task_js(command)})] === 1',
                  TASK_TIMEOUT)
        driver.find_element(By.ID, 'cancel').click()
        assert wait_final(driver, command) == 'CANCELED'
    finally:
        driver.quit()


def send_and_name(driver, command: str) -> str:
    """Forget the page's earlier tasks of ``command``, type it; return it."""
    driver.execute_script('for (const [id, t] of esni.tasks) '
                          'if (t.command === arguments[0]) esni.tasks.delete(id);', command)
    type_command(driver, command)
    return command


def task_js(command: str) -> str:
    return ('(() => { const t = [...esni.tasks.values()].filter((t) => t.command === '
            f'{command!r}); return t.length ? t[t.length - 1].state : ""; }})()')


def test_axe_finds_nothing_serious_on_a_tablet_or_a_phone(graph):
    for width, height in ((1280, 900), (390, 844)):
        driver = open_page(graph, width=width, height=height)
        try:
            # The corrections panel open: axe leaves hidden content out.
            driver.find_element(By.ID, 'corrections').click()
            wait_page(driver, 'the corrections panel open',
                      'return document.getElementById("corrections").open && '
                      'document.getElementById("rename-room").options.length > 0')
            bad = [v for v in axe_violations(driver) if v['impact'] in ('serious', 'critical')]
            assert not bad, f'at {width} x {height}: {bad}'
            overflow = driver.execute_script(
                'return document.documentElement.scrollWidth - window.innerWidth')
            assert overflow <= 0, f'at {width} x {height} the page is {overflow} px too wide'
        finally:
            driver.quit()


def test_a_wav_played_as_the_microphone_becomes_a_task_that_succeeds(graph, tmp_path):
    from esni_language.speech_synth import synthesise
    driver = chromium()
    try:
        driver.get(graph.url)
        wait_page(driver, 'the rooms on the page', 'return esni.rooms.length > 0')
        sections = driver.execute_script('return esni.rooms.map((r) => r.section)')
    finally:
        driver.quit()
    room = next(s for s in ('kitchen', 'bathroom', 'bedroom') if s in sections)
    command = f'go to the {room}'
    wav = synthesise(command, tmp_path / 'command.wav', padding=1.0)
    driver = open_page(graph, fake_audio=pathlib.Path(wav))
    try:
        before = driver.execute_script('return Math.max(0, ...esni.tasks.keys())')
        button = driver.find_element(By.ID, 'talk-button')
        # Hold the button as a person does, until the speech node has heard the sentence.
        driver.execute_script('arguments[0].dispatchEvent(new PointerEvent("pointerdown"))',
                              button)
        heard = wait_page(driver, 'what the speech node heard',
                          'return esni.heard.length ? esni.heard[0].text : ""', 60)
        driver.execute_script('arguments[0].dispatchEvent(new PointerEvent("pointerup"))',
                              button)
        assert room in heard, f'heard {heard!r}, said {command!r}'

        def newest(condition: str) -> str:
            """Return a script: the state of the heard task once ``condition`` holds."""
            return ('const t = [...esni.tasks.values()].filter((t) => t.task_id > '
                    f'{before} && t.command.includes({room!r}));'
                    f'return t.length && ({condition}) ? t[0].state : "";')

        state = wait_page(driver, 'the task heard from the microphone',
                          newest('t[0].final || t[0].state === "ASKING"'), TASK_TIMEOUT)
        if state == 'ASKING':  # the robot asks back what it was not sure it heard: yes
            type_command(driver, 'yes')
            state = wait_page(driver, 'the task after the answer', newest('t[0].final'),
                              TASK_TIMEOUT)
        assert state == 'SUCCEEDED', f'the spoken task {heard!r} ended {state}'
    finally:
        driver.quit()


def test_a_room_renamed_on_the_page_is_one_to_go_to_and_survives_a_segmentation_restart(
        graph):
    driver = open_page(graph)
    try:
        room = driver.execute_script(
            'const [rx, ry] = esni.robot;'
            'const d = (r) => (r.anchor[0] - rx) ** 2 + (r.anchor[1] - ry) ** 2;'
            'return [...esni.rooms].sort((a, b) => d(b) - d(a))[0].section;')
        driver.find_element(By.ID, 'corrections').click()  # open the details
        Select(driver.find_element(By.ID, 'rename-room')).select_by_value(room)
        driver.find_element(By.ID, 'rename-name').send_keys("Anna's room")
        driver.find_element(By.CSS_SELECTOR, '#rename-form button').click()
        wait_page(driver, 'the room renamed on the map',
                  'return esni.rooms.some((r) => r.section === arguments[0] '
                  '&& r.name === "Anna\'s room")'.replace('arguments[0]', repr(room)))
        command = "go to Anna's room"
        type_command(driver, command)
        assert wait_final(driver, command) == 'SUCCEEDED'
        assert driver.execute_script(
            'const r = esni.rooms.find((r) => r.name === "Anna\'s room");'
            'return esni.grid.codes[esni.robot[1] * esni.grid.width + esni.robot[0]] '
            '=== 16 + r.index'), 'the robot is not in the renamed room'

        # The segmentation node dies and comes back: the name is still there.
        managed = graph.supervisor.nodes['segmentation']
        managed.signal(signal.SIGKILL)
        wait_for(lambda: managed.returncode is not None, 30, lambda: None, 'its death')
        assert any('segmentation' in m for m in graph.supervisor.check())
        wait_for(lambda: graph.supervisor.nodes['segmentation'].spinning.is_set(), 60,
                 lambda: None, 'the restarted segmentation node')
        # The restarted node lists the correction it took back from its file ...
        driver.execute_script('esni.corrections = [];'
                              'document.getElementById("corrections").open = false;')
        driver.find_element(By.ID, 'corrections').click()  # opening the panel lists them
        wait_page(driver, 'the correction listed by the restarted node',
                  'return esni.corrections.some((c) => c.includes("Anna\'s room"))', 60)
        # ... and the name still leads there from another room.
        other = next(r for r in driver.execute_script('return esni.rooms.map((r) => r.name)')
                     if r != "Anna's room")
        assert wait_final(driver, send_and_name(driver, f'go to {other}')) == 'SUCCEEDED'
        assert wait_final(driver, send_and_name(driver, command)) == 'SUCCEEDED'
    finally:
        driver.quit()
