"""
Bad parameters at start, for every node executable: exit code 1, one fatal line, no traceback.

Each case starts the node as a user would (``python -m`` with ``--ros-args``) and checks that
the process ends with code 1 and a ``FATAL ... cannot start: ...`` line that names the bad
value (the params file, the parameter and its value) and, where there is a choice, what is
accepted. The cases run a few processes at a time in one module fixture. Cases already
tested in the node packages are not repeated here (sim: negative radius, unknown home,
malformed home file, bad spawn as ``-p``; segmentation: unknown method; commander: unknown
default_user_place; parser: bad knowledge base).
"""

from concurrent.futures import ThreadPoolExecutor
import os
import subprocess
import sys

import pytest

NODES = {  # executable -> (module, node name)
    'sim_node': ('esni_sim.sim_node', 'sim'),
    'explorer_node': ('esni_explorer.explorer_node', 'explorer'),
    'segmentation_node': ('esni_segmentation.segmentation_node', 'segmentation'),
    'navigator_node': ('esni_navigator.navigator_node', 'navigator'),
    'commander_node': ('esni_commander.commander_node', 'commander'),
    'parser_node': ('esni_language.parser_node', 'parser'),
    'speech_node': ('esni_language.speech_node', 'speech'),
}
TIMEOUT = 60.0  # one node start and exit on a loaded 2-core machine [s]

MALFORMED = 'NODE:\n  ros__parameters:\n    seed: [unclosed\n'
NOT_A_MAPPING = '- 1\n- 2\n'


def _cases():
    """Yield (id, executable, params file text or None, extra args, words in the fatal line)."""
    for executable in NODES:
        yield (f'{executable}-malformed-yaml', executable, MALFORMED, [],
               ['PARAMS', 'near line 3'])
    for executable in ('sim_node', 'commander_node'):  # the same code path for every node
        yield (f'{executable}-missing-params-file', executable, None, [],
               ['PARAMS', 'Error opening YAML file'])
    yield ('sim_node-not-a-mapping', 'sim_node', NOT_A_MAPPING, [], ['PARAMS', 'line 1'])
    yield ('sim_node-negative-radius-in-file', 'sim_node',
           'sim:\n  ros__parameters:\n    sensor_radius: -3.0\n', [],
           ['sensor_radius', '-3.0', 'Min: 0.0'])
    yield ('sim_node-radius-not-a-number', 'sim_node',
           'sim:\n  ros__parameters:\n    sensor_radius: far\n', [],
           ['sensor_radius', "'far' is not a number"])
    yield ('sim_node-missing-home-file', 'sim_node',
           'sim:\n  ros__parameters:\n    home: /nonexistent/home.yaml\n', [],
           ['home', '/nonexistent/home.yaml', 'no such file', 'built-in homes: paper'])
    yield ('navigator_node-unknown-planner', 'navigator_node',
           'navigator:\n  ros__parameters:\n    planner: dijkstra\n', [],
           ['planner', "'dijkstra'", 'esni, astar'])
    yield ('navigator_node-negative-timeout', 'navigator_node', None,
           ['-p', 'move_timeout:=-1.0'], ['move_timeout', '-1.0'])
    yield ('explorer_node-unknown-strategy', 'explorer_node', None,
           ['-p', 'default_strategy:=spiral'], ['default_strategy', "'spiral'", 'frontier'])
    yield ('explorer_node-negative-seed', 'explorer_node', None, ['-p', 'seed:=-5'],
           ['seed', '-5'])
    yield ('commander_node-queue-size-0', 'commander_node', None, ['-p', 'queue_size:=0'],
           ['queue_size', '0'])
    yield ('commander_node-unknown-planner', 'commander_node', None,
           ['-p', 'planner:=dijkstra'], ['planner', "'dijkstra'", 'astar'])


CASES = list(_cases())


def _run(case, directory):
    name, executable, text, extra, _ = case
    module, node_name = NODES[executable]
    params = directory / f'{name}.yaml'
    if text is not None:
        params.write_text(text.replace('NODE', node_name))
    command = [sys.executable, '-m', module, '--ros-args', '--params-file', str(params), *extra]
    if text is None and extra:
        command = [sys.executable, '-m', module, '--ros-args', *extra]
    env = {**os.environ, 'PYTHONUNBUFFERED': '1'}
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT,
                              env=env, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired as expired:
        return None, f'still running after {TIMEOUT:g} s: {expired.stdout} {expired.stderr}', \
            str(params)
    return done.returncode, done.stdout + done.stderr, str(params)


@pytest.fixture(scope='module')
def outcomes(tmp_path_factory):
    directory = tmp_path_factory.mktemp('params')
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda case: _run(case, directory), CASES))
    return {case[0]: result for case, result in zip(CASES, results)}


@pytest.mark.parametrize('case', CASES, ids=[case[0] for case in CASES])
def test_a_bad_start_exits_1_with_one_fatal_line_naming_the_value(outcomes, case):
    name, _, _, _, words = case
    code, output, params = outcomes[name]
    assert code == 1, output
    fatal = [line for line in output.splitlines() if 'FATAL' in line]
    assert len(fatal) == 1 and 'cannot start: ' in fatal[0], output
    for word in words:
        assert word.replace('PARAMS', params) in fatal[0], (word, fatal[0])
    assert 'Traceback' not in output, output
