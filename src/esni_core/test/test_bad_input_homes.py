"""
Home files that are wrong in every way: a Home or a HomeFormatError, never another exception.

The precise messages of each known mistake (ragged rows, unknown letters, no spawn, spawn in
a wall or on furniture, unknown objects, bad YAML) are tested in ``test_home_ascii.py``;
this file adds what it lacks: random ASCII text anywhere in the file (layout rows with any
printable or control character, whole files, object lists), undecodable bytes, homes with
regions the robot cannot reach (accepted, and said so) and huge maps (accepted; the parser's
work, counted in executed lines rather than timed, grows linearly with the cells).
Hypothesis runs derandomized.
"""

import pathlib
import string
import sys

import esni_core.home_io
from esni_core.home_io import describe_home, HomeFormatError, load_home, parse_ascii_home
from esni_core.knowledge import load_knowledge_base
from hypothesis import given, HealthCheck, settings, strategies as st
import pytest
import yaml

KB = load_knowledge_base()
FUZZ = settings(max_examples=200, derandomize=True, deadline=None,
                suppress_health_check=[HealthCheck.too_slow])
ASCII = string.printable + '\x00\x01\x07\x1b\x7f'  # printable ASCII, tab, newlines, controls
LAYOUT_CHARS = '#.KLBSWY' * 4 + ASCII  # mostly layout letters, sometimes anything


def _load_or_refuse(text: str):
    """Return the Home, or None when a HomeFormatError names the source; nothing else."""
    try:
        home = parse_ascii_home(text, KB, source='fuzz.yaml')
    except HomeFormatError as error:
        assert str(error).startswith('fuzz.yaml'), error
        assert len(str(error)) < 2000, 'an error message must stay readable'
        return None
    height, width = home.shape
    assert height > 0 and width > 0
    x, y = home.spawn
    assert 0 <= x < width and 0 <= y < height and not home.walls[y, x]
    assert not home.furniture_mask(_immovable())[y, x]
    for obj in home.objects:
        assert obj.name in KB.objects and not home.walls[obj.cell[1], obj.cell[0]]
    return home


def _immovable():
    return {name for name, info in KB.objects.items() if not info.movable}


@FUZZ
@given(st.lists(st.text(alphabet=LAYOUT_CHARS, max_size=12), min_size=0, max_size=8),
       st.tuples(st.integers(-2, 12), st.integers(-2, 9)))
def test_random_ascii_layout_rows_give_a_home_or_a_format_error(rows, spawn):
    text = 'layout: |\n' + ''.join(f'  {row}\n' for row in rows) + f'spawn: {list(spawn)}\n'
    _load_or_refuse(text)


@FUZZ
@given(st.text(alphabet=ASCII, max_size=400))
def test_random_whole_files_give_a_home_or_a_format_error(text):
    _load_or_refuse(text)


_NAMES = sorted(KB.objects) + ['stove', 'appel', 'piano', '', 'Banana', '42']
_OBJECT = st.fixed_dictionaries({
    'name': st.one_of(st.sampled_from(_NAMES), st.integers(), st.none()),
    'cell': st.one_of(st.tuples(st.integers(-1, 7), st.integers(-1, 6)).map(list),
                      st.lists(st.integers(0, 5), max_size=3), st.text(max_size=3)),
})


@FUZZ
@given(st.lists(st.one_of(_OBJECT, st.integers(), st.text(max_size=5)), max_size=6))
def test_random_object_lists_give_a_home_or_a_format_error(objects):
    text = ('spawn: [4, 1]\nlayout: |\n  ######\n  #KK#L#\n  #K..L#\n  #WW#L#\n  ######\n'
            + yaml.safe_dump({'objects': objects}, default_flow_style=True))
    home = _load_or_refuse(text)
    if home is not None:
        furniture = [o.cell for o in home.objects if o.name in _immovable()]
        assert len(furniture) == len(set(furniture))


@pytest.mark.parametrize('content', [bytes(range(256)) * 4, b'\xff\xfe\x00l\x00a\x00y',
                                     b'layout: |\n  #\xe9#\n'])
def test_undecodable_bytes_are_a_format_error_naming_the_file(tmp_path, content):
    path = tmp_path / 'garbage.yaml'
    path.write_bytes(content)
    with pytest.raises(HomeFormatError, match=f'^{path}: cannot read'):
        load_home(path, KB)


UNREACHABLE = """\
name: islands
spawn: [1, 1]
layout: |
  ##########
  #KK#LLLL##
  #KK#LLLL##
  #KK####.##
  ##########
objects:
  - {name: gas_cooker, cell: [1, 3]}
  - {name: banana, cell: [5, 2]}
"""


def test_unreachable_regions_are_accepted_and_reported(tmp_path):
    path = tmp_path / 'islands.yaml'
    path.write_text(UNREACHABLE)
    home = load_home(path, KB)
    assert home.spawn == (1, 1) and len(home.objects) == 2
    text = describe_home(home, KB)
    # the 5 walkable kitchen cells are reachable; the living room and its '.' are an island
    assert 'free cells: 15 (14 walkable, 5 reachable from spawn)' in text, text


def _open_layout(width: int, height: int) -> str:
    """Return an ASCII home of ``width`` x ``height`` cells: one room inside a wall."""
    rows = ['#' * width] + ['#' + '.' * (width - 2) + '#'] * (height - 2) + ['#' * width]
    return 'layout: |\n' + ''.join(f'  {row}\n' for row in rows) + 'spawn: [1, 1]\n'


def _home_io_lines(text: str) -> int:
    """Return how many lines of ``esni_core.home_io`` code parsing ``text`` executes."""
    package = str(pathlib.Path(esni_core.home_io.__file__).parent)
    count = 0

    def count_lines(frame, event, arg):
        nonlocal count
        count += event == 'line'
        return count_lines

    def in_home_io(frame, event, arg):
        return count_lines if frame.f_code.co_filename.startswith(package) else None

    previous = sys.gettrace()  # a coverage tracer, if any, comes back afterwards
    sys.settrace(in_home_io)
    try:
        parse_ascii_home(text, KB, source='counted.yaml')
    finally:
        sys.settrace(previous)
    return count


@pytest.mark.parametrize('size', [400, 1000])
def test_huge_maps_are_accepted(size):
    home = parse_ascii_home(_open_layout(size, size), KB, source='huge.yaml')
    assert home.shape == (size, size) and int((~home.walls).sum()) == (size - 2) ** 2


@pytest.mark.parametrize('wider, taller', [(8, 1), (1, 8)])
def test_parsing_work_grows_linearly_with_the_cells(wider, taller):
    # Counted, not timed: the Python lines home_io executes (libyaml and numpy run in C and
    # are not counted). 8 times the cells, in width or in height, must cost at most about 8
    # times the lines: n log n would be 10 times, quadratic 64.
    small = _home_io_lines(_open_layout(40, 40))
    big = _home_io_lines(_open_layout(40 * wider, 40 * taller))
    assert small > 40 * 40, 'the per-cell loop of the layout must be counted'
    assert big <= 8.5 * small, f'8 times the cells cost {big / small:.2f} times the lines'


def test_a_huge_ragged_map_names_the_row():
    rows = ['#' * 500] * 300 + ['#' * 499] + ['#' * 500] * 10
    text = 'layout: |\n' + ''.join(f'  {row}\n' for row in rows) + 'spawn: [1, 1]\n'
    with pytest.raises(HomeFormatError, match='layout line 301 .*row is 499 characters wide, '
                       'line 1 is 500'):
        parse_ascii_home(text, KB, source='ragged.yaml')
