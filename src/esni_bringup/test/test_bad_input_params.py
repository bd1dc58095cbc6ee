"""
Bad parameters for every node: at start, and changed at run time.

**At start**, for every node executable: exit code 1, one fatal line, no traceback. Each case
starts the node as a user would (``python -m`` with ``--ros-args``) and checks that the
process ends with code 1 and a ``FATAL ... cannot start: ...`` line that names the bad
value (the params file, the parameter and its value) and, where there is a choice, what is
accepted. The cases run a few processes at a time in one module fixture. Cases already
tested in the node packages are not repeated here (sim: negative radius, unknown home,
malformed home file, bad spawn as ``-p``; segmentation: unknown method; commander: unknown
default_user_place; parser: bad knowledge base).

**At run time**, for every node class, in process (``set_parameters``, what ``ros2 param
set`` calls): the cases come from each declared parameter's descriptor, rclpy's own
(``use_sim_time``) included, so a new parameter is covered without a line here. Out of
range (also an integer below a float range: ``timeouts.server 0``), off a step, of another
type, not one of the choices (``additional_constraints``), read-only: refused with a reason,
value and descriptor unchanged. In range, on the edges, an integer for a float: taken, and
stored as the declared type. The node's own rules (the commander's place) are tested in its
package.
"""

from concurrent.futures import ThreadPoolExecutor
import math
import os
import subprocess
import sys
from typing import Any, Iterator, NamedTuple

from esni_commander.commander_node import CommanderNode
from esni_explorer.explorer_node import ExplorerNode
from esni_language.parser_node import ParserNode
from esni_language.speech_node import SpeechNode
from esni_navigator.navigator_node import NavigatorNode
from esni_segmentation.segmentation_node import SegmentationNode
from esni_sim.sim_node import SimNode
import pytest
from rcl_interfaces.msg import ParameterDescriptor, ParameterType
import rclpy
from rclpy.parameter import Parameter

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


# --- at run time ----------------------------------------------------------------------------

NODE_CLASSES = [SimNode, ExplorerNode, SegmentationNode, NavigatorNode, ParserNode, SpeechNode,
                CommanderNode]
INT64 = (-2 ** 63, 2 ** 63 - 1)
# A value of each type, for "another type" cases; an int is no wrong type for a double.
SAMPLES = {ParameterType.PARAMETER_BOOL: True, ParameterType.PARAMETER_INTEGER: 7,
           ParameterType.PARAMETER_DOUBLE: 2.5, ParameterType.PARAMETER_STRING: 'text',
           ParameterType.PARAMETER_INTEGER_ARRAY: [1, 2],
           ParameterType.PARAMETER_STRING_ARRAY: ['a', 'b']}


class Case(NamedTuple):
    """One change: parameter, value, taken or not, and what the reason or stored value is."""

    kind: str      # out_of_range, off_step, wrong_type, not_a_choice, read_only, valid
    name: str
    value: Any
    words: tuple = ()  # refused: words of the reason
    stored: Any = None  # taken: the value get_parameter then gives


def choices(descriptor: ParameterDescriptor) -> list[str]:
    text = descriptor.additional_constraints
    return text[len('one of: '):].split(', ') if text.startswith('one of: ') else []


def _range_cases(name: str, descriptor: ParameterDescriptor) -> Iterator[Case]:
    """Yield values outside the range, off its step, and inside (the edges, an integer)."""
    if descriptor.integer_range:
        bounds, as_stored = descriptor.integer_range[0], int
        low, high, step = bounds.from_value, bounds.to_value, bounds.step
        outside = [value for value in (low - 1, high + 1) if INT64[0] <= value <= INT64[1]]
        inside = [low] if step else [low, high]
        off_step = [low + 1] if step > 1 else []
    elif descriptor.floating_point_range:
        bounds, as_stored = descriptor.floating_point_range[0], float
        low, high, step = bounds.from_value, bounds.to_value, bounds.step
        # Integers just outside are converted, then refused (rclpy alone would store them).
        outside = [low - 1.0, high + 1.0, math.ceil(low) - 1, math.floor(high) + 1]
        inside = [low] if step else [low, high, (low + high) / 2]
        inside += [value for value in (math.ceil(low), math.floor(high)) if low <= value <= high
                   and (not step or math.isclose(value, low + round((value - low) / step) * step))
                   ][:1]  # an integer: taken as a float
        off_step = [low + step / 2] if step else []
    else:
        return
    for value in outside:
        yield Case('out_of_range', name, value, (name, 'range', str(as_stored(value))))
    for value in off_step:
        yield Case('off_step', name, value, (name, 'step'))
    for value in inside:
        yield Case('valid', name, value, stored=as_stored(value))


def cases(node) -> list[Case]:
    """Return the changes to try on ``node``, from the descriptors of all its parameters."""
    found = []
    for name in sorted(node.list_parameters([], 0).names):
        descriptor = node.describe_parameter(name)
        current = node.get_parameter_or(name).value
        kind = descriptor.type
        for sample_type, sample in SAMPLES.items():
            integer_for_double = kind == ParameterType.PARAMETER_DOUBLE and \
                sample_type == ParameterType.PARAMETER_INTEGER
            if sample_type != kind and not integer_for_double:
                found.append(Case('wrong_type', name, sample,
                                  (Parameter.Type(kind).name,) if not descriptor.read_only
                                  else ('read-only', name)))
        if descriptor.read_only:
            value = current if current is not None else SAMPLES.get(kind)
            found.append(Case('read_only', name, value, ('read-only', name)))
            continue
        found.extend(_range_cases(name, descriptor))
        options = choices(descriptor)
        if options:
            found.append(Case('not_a_choice', name, 'not_a_choice',
                              (name, "'not_a_choice'", ', '.join(options))))
            found.extend(Case('valid', name, option, stored=option) for option in options)
        elif kind == ParameterType.PARAMETER_BOOL:
            found.append(Case('valid', name, not current, stored=not current))
        elif not descriptor.integer_range and not descriptor.floating_point_range:
            found.append(Case('valid', name, current, stored=current))  # free: its own value
    return found


@pytest.fixture(scope='module', params=NODE_CLASSES, ids=lambda kind: kind.__name__)
def live_node(request, tmp_path_factory):
    context = rclpy.Context()
    rclpy.init(context=context)
    overrides = []
    if request.param is SpeechNode:  # its language model files, not in the user's cache
        overrides = [Parameter('cache_dir', value=str(tmp_path_factory.mktemp('lm-cache')))]
    node = request.param(context=context, parameter_overrides=overrides)
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)


def _state(node, name: str) -> tuple:
    descriptor = node.describe_parameter(name)
    return (node.get_parameter_or(name).get_parameter_value(), descriptor.type,
            descriptor.dynamic_typing)


def _try(node, case: Case) -> str:
    """Make the change of ``case``; return what went wrong, or '' (a taken one is undone)."""
    before = _state(node, case.name)
    old = node.get_parameter_or(case.name).value
    result = node.set_parameters([Parameter(case.name, value=case.value)])[0]
    what = f'{case.kind} {case.name} := {case.value!r}'
    if case.kind != 'valid':
        if result.successful:
            return f'{what}: taken'
        if _state(node, case.name) != before:
            return f'{what}: refused, but the value or descriptor changed'
        missing = [word for word in case.words if word not in result.reason]
        return f'{what}: the reason {result.reason!r} lacks {missing}' if missing else ''
    if not result.successful:
        return f'{what}: refused: {result.reason}'
    stored = node.get_parameter(case.name).value
    restored = node.set_parameters([Parameter(case.name, value=old)])[0]
    if stored != case.stored or type(stored) is not type(case.stored):
        return f'{what}: stored as {stored!r}, expected {case.stored!r}'
    return '' if restored.successful else f'{what}: the old value was refused: {restored.reason}'


KINDS = ['out_of_range', 'off_step', 'wrong_type', 'not_a_choice', 'read_only', 'valid']


@pytest.mark.parametrize('kind', KINDS)
def test_a_live_change_is_checked_against_the_descriptor(live_node, kind):
    problems = [problem for case in cases(live_node) if case.kind == kind
                for problem in [_try(live_node, case)] if problem]
    assert not problems, '\n'.join(problems)


def test_every_parameter_is_tried(live_node):
    tried = {}
    for case in cases(live_node):
        tried.setdefault(case.name, set()).add(case.kind)
    for name in live_node.list_parameters([], 0).names:
        kinds = tried.get(name, set())
        assert 'wrong_type' in kinds and kinds & {'read_only', 'valid'}, (name, kinds)
        descriptor = live_node.describe_parameter(name)
        if (descriptor.integer_range or descriptor.floating_point_range) and \
                not descriptor.read_only:
            assert 'out_of_range' in kinds, name
