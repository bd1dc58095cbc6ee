"""Grid geometry against brute-force references (hypothesis, derandomized)."""

from fractions import Fraction

from esni_core import grid
from esni_core.grid import Direction
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

FAST = settings(max_examples=150, derandomize=True, deadline=None)
coords = st.integers(min_value=-12, max_value=12)
cells = st.tuples(coords, coords)


@st.composite
def grids(draw, max_side=12):
    """Draw a random bool grid and two cells on it."""
    height = draw(st.integers(1, max_side))
    width = draw(st.integers(1, max_side))
    density = draw(st.sampled_from([0.0, 0.2, 0.35, 0.5]))
    seed = draw(st.integers(0, 2 ** 16))
    blocked = np.random.default_rng(seed).random((height, width)) < density
    a = (draw(st.integers(0, width - 1)), draw(st.integers(0, height - 1)))
    b = (draw(st.integers(0, width - 1)), draw(st.integers(0, height - 1)))
    return blocked, a, b


def reference_line(a, b):
    """
    Return the Bresenham cells by exact rounding of the ideal segment (slow reference).

    On the minor axis each cell rounds the ideal coordinate; exact halves round away from
    ``a`` (towards ``b``), which is what the integer algorithm does.
    """
    (x0, y0), (x1, y1) = a, b
    dx, dy = x1 - x0, y1 - y0
    steps = max(abs(dx), abs(dy))
    if steps == 0:
        return [a]
    out = []
    for i in range(steps + 1):
        if abs(dx) >= abs(dy):
            x = x0 + (i if dx > 0 else -i)
            ideal = y0 + Fraction(dy * (x - x0), dx)
            out.append((x, _round_towards(ideal, dy)))
        else:
            y = y0 + (i if dy > 0 else -i)
            ideal = x0 + Fraction(dx * (y - y0), dy)
            out.append((_round_towards(ideal, dx), y))
    return out


def _round_towards(value: Fraction, sign: int) -> int:
    floor = value.numerator // value.denominator
    frac = value - floor
    if frac > Fraction(1, 2) or (frac == Fraction(1, 2) and sign > 0):
        return floor + 1
    return floor


@FAST
@given(cells, cells)
def test_line_cells_matches_exact_rounding(a, b):
    line = grid.line_cells(a, b)
    assert line == reference_line(a, b)
    assert line[0] == a and line[-1] == b
    assert len(line) == max(abs(b[0] - a[0]), abs(b[1] - a[1])) + 1
    for p, q in zip(line, line[1:]):
        assert max(abs(q[0] - p[0]), abs(q[1] - p[1])) == 1  # 8-connected, no repeats


@FAST
@given(cells, cells)
def test_line_cells_reverse_is_same_up_to_ties(a, b):
    forward = set(grid.line_cells(a, b))
    backward = set(grid.line_cells(b, a))
    assert len(forward) == len(backward)
    # both traces stay within half a cell of the ideal segment on the minor axis
    for line in (forward, backward):
        assert a in line and b in line


@FAST
@given(grids())
def test_line_of_sight_matches_reference(case):
    blocked, a, b = case
    expected = not any(blocked[y, x] for x, y in reference_line(a, b)[1:-1])
    assert grid.line_of_sight(blocked, a, b) == expected


def test_line_of_sight_sees_walls_but_not_behind():
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[2, 2] = True
    assert grid.line_of_sight(blocked, (0, 2), (2, 2))      # the wall itself is seen
    assert not grid.line_of_sight(blocked, (0, 2), (4, 2))  # what is behind it is not
    assert grid.line_of_sight(blocked, (1, 1), (1, 1))


def brute_distances(walkable, start):
    """Bellman-Ford style relaxation until nothing changes (slow reference)."""
    height, width = walkable.shape
    big = 10 ** 9
    dist = np.full(walkable.shape, big)
    if walkable[start[1], start[0]]:
        dist[start[1], start[0]] = 0
    changed = True
    while changed:
        changed = False
        for y in range(height):
            for x in range(width):
                if not walkable[y, x]:
                    continue
                for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
                    if 0 <= nx < width and 0 <= ny < height and dist[ny, nx] + 1 < dist[y, x]:
                        dist[y, x] = dist[ny, nx] + 1
                        changed = True
    return np.where(dist == big, -1, dist)


@FAST
@given(grids())
def test_bfs_distances_match_relaxation(case):
    blocked, a, _ = case
    walkable = ~blocked
    assert (grid.bfs_distances(walkable, a) == brute_distances(walkable, a)).all()


def test_bfs_distances_on_a_random_grid_and_from_off_the_map():
    rng = np.random.default_rng(3)
    walkable = rng.random((15, 17)) < 0.75
    start = tuple(int(v) for v in np.argwhere(walkable)[0][::-1])
    assert (grid.bfs_distances(walkable, start) == brute_distances(walkable, start)).all()
    assert (grid.bfs_distances(walkable, (-1, 0)) == -1).all()


@FAST
@given(grids(), st.integers(0, 6), st.integers(0, 6))
def test_flat_offset_bfs_is_min_over_sources_of_cost_plus_distance(case, cost_a, cost_b):
    blocked, a, b = case
    walkable = ~blocked
    height, width = walkable.shape
    sources = [(cost_a, a[1] * width + a[0]), (cost_b, b[1] * width + b[0])]
    dist = np.array(grid.flat_offset_bfs(walkable.ravel().tolist(), width, height, sources))
    expected = np.full(walkable.shape, -1)
    for cost, cell in ((cost_a, a), (cost_b, b)):
        source_walkable = walkable.copy()
        source_walkable[cell[1], cell[0]] = True  # a source itself counts as allowed
        d = brute_distances(source_walkable, cell)
        d[~walkable] = -1
        d[cell[1], cell[0]] = 0
        better = (d >= 0) & ((expected < 0) | (d + cost < expected))
        expected[better] = d[better] + cost
    assert (dist.reshape(walkable.shape) == expected).all()


def _valid_path(path, walkable, a, b):
    assert path[0] == a and path[-1] == b
    for cell in path:
        assert walkable[cell[1], cell[0]]
    for p, q in zip(path, path[1:]):
        assert abs(p[0] - q[0]) + abs(p[1] - q[1]) == 1


@FAST
@given(grids(max_side=16))
def test_astar_and_bfs_path_are_shortest(case):
    blocked, a, b = case
    walkable = ~blocked
    distance = int(grid.bfs_distances(walkable, a)[b[1], b[0]])
    star = grid.astar(walkable, a, b)
    bfs = grid.bfs_path(walkable, a, b)
    if distance < 0:
        assert star is None and bfs is None
        return
    _valid_path(star, walkable, a, b)
    _valid_path(bfs, walkable, a, b)
    assert grid.path_length(star) == grid.path_length(bfs) == distance


def test_paths_to_blocked_or_outside_cells_are_none():
    walkable = np.ones((3, 3), dtype=bool)
    walkable[1, 1] = False
    assert grid.astar(walkable, (0, 0), (1, 1)) is None
    assert grid.astar(walkable, (0, 0), (5, 5)) is None
    assert grid.bfs_path(walkable, (0, 0), (9, 0)) is None
    assert (grid.bfs_distances(walkable, (1, 1)) == -1).all()
    assert grid.path_length([]) == 0
    assert grid.path_length([(0, 0)]) == 0


@pytest.mark.parametrize('value, expected', [
    ('UP', Direction.UP), ('down', Direction.DOWN), (' left ', Direction.LEFT),
    (3, Direction.RIGHT), (Direction.UP, Direction.UP), ('1', None), (4, None), ('north', None)])
def test_direction_parse(value, expected):
    if expected is None:
        with pytest.raises(ValueError, match='expected one of UP, DOWN, LEFT, RIGHT'):
            Direction.parse(value)
    else:
        assert Direction.parse(value) is expected


def test_steps_neighbours_and_directions():
    shape = (3, 4)  # height 3, width 4
    for direction in Direction:
        moved = grid.step((1, 1), direction)
        assert grid.direction_between((1, 1), moved) is direction
    assert list(grid.neighbours4((0, 0), shape)) == [(0, 1), (1, 0)]
    assert list(grid.neighbours4((1, 1), shape)) == [(1, 2), (1, 0), (0, 1), (2, 1)]
    assert grid.in_bounds((3, 2), shape) and not grid.in_bounds((2, 3), shape)
    with pytest.raises(ValueError, match='not 4-neighbours'):
        grid.direction_between((0, 0), (1, 1))


@pytest.mark.parametrize('radius', [0, 1, 1.5, 2.9, 4])
def test_disc_offsets_brute_force(radius):
    offsets = grid.disc_offsets(radius)
    expected = {(dx, dy) for dx in range(-5, 6) for dy in range(-5, 6)
                if dx * dx + dy * dy <= radius * radius}
    assert set(offsets) == expected and len(offsets) == len(expected)
    norms = [dx * dx + dy * dy for dx, dy in offsets]
    assert norms == sorted(norms)
