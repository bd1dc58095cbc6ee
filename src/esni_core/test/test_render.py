"""Tests of esni_core.render: pure drawing, no ROS."""

import colorsys

from esni_core.render import (FIGURE_SIZE_PX, render_scene, scene_image, section_colour,
                              section_kind, UNKNOWN_COLOUR, WALL_COLOUR)
import matplotlib.image
import numpy as np
import pytest

NAMES = ('kitchen', 'living_room', 'bedroom', 'studio', 'bathroom', 'balcony', 'bedroom_2')


def two_room_home(size: int = 40):
    """Return (occupancy, labels) of a walled square split into a kitchen and a bedroom_2."""
    occupancy = np.zeros((size, size), dtype=np.int8)
    occupancy[0, :] = occupancy[-1, :] = occupancy[:, 0] = occupancy[:, -1] = 100
    middle = size // 2
    occupancy[:, middle] = 100
    occupancy[size // 4, middle] = 0  # a door
    occupancy[-size // 4:, 1:middle] = -1  # a corner not seen yet
    labels = np.full((size, size), -1, dtype=np.int16)
    labels[1:-1, 1:middle] = NAMES.index('kitchen')
    labels[1:-1, middle + 1:-1] = NAMES.index('bedroom_2')
    labels[occupancy != 0] = -1
    return occupancy, labels


def pixel(image: np.ndarray, xy: tuple[int, int]) -> np.ndarray:
    """Return the RGB (0..1) of an image pixel given as (column, row)."""
    return image[xy[1], xy[0], :3]


def test_section_kinds_and_shades():
    assert section_kind('bedroom_2') == ('bedroom', 2)
    assert section_kind('living_room') == ('living_room', 1)
    assert section_kind('bedroom') == ('bedroom', 1)
    base, second = section_colour('bedroom'), section_colour('bedroom_2')
    assert not np.allclose(base, second)
    hue_base = colorsys.rgb_to_hls(*base)[0]
    hue_second = colorsys.rgb_to_hls(*second)[0]
    assert hue_base == pytest.approx(hue_second, abs=0.02)  # a shade of the same colour
    colours = {section_colour(name) for name in NAMES}
    assert len(colours) == len(NAMES)  # every section distinguishable
    assert section_colour('garage') == section_colour('garage')  # stable for unknown kinds


def test_scene_image_colours_cells():
    occupancy, labels = two_room_home()
    image = scene_image(occupancy, labels, NAMES)
    assert image.shape == (40, 40, 3)
    assert np.allclose(image[5, 5], section_colour('kitchen'))
    assert np.allclose(image[5, 30], section_colour('bedroom_2'))
    assert np.allclose(image[0, 0], WALL_COLOUR)
    assert np.allclose(image[35, 5], UNKNOWN_COLOUR)


def test_render_writes_png_of_fixed_size_with_section_colours(tmp_path):
    occupancy, labels = two_room_home()
    path = tmp_path / 'scene.png'
    result = render_scene(
        str(path), occupancy, labels, NAMES, boundary_points=[(19, 10), (21, 10)],
        objects=[('banana', (5, 5), True), ('bed', (30, 30), False)], robot=(25, 25),
        plan=[(25, 25), (25, 10), (21, 10)], trajectory=[(30, 5), (30, 10), (25, 10), (25, 25)],
        title='two rooms')
    assert path.is_file()
    image = matplotlib.image.imread(str(path))
    assert (image.shape[1], image.shape[0]) == FIGURE_SIZE_PX
    assert (result.width_px, result.height_px) == FIGURE_SIZE_PX
    # Cells far from every marker show their section's colour.
    for cell, name in (((10, 15), 'kitchen'), ((32, 15), 'bedroom_2')):
        assert pixel(image, result.cell_pixel(cell)) == pytest.approx(section_colour(name),
                                                                      abs=0.02)
    assert pixel(image, result.cell_pixel((0, 20))) == pytest.approx(WALL_COLOUR, abs=0.02)
    assert pixel(image, result.cell_pixel((5, 35))) == pytest.approx(UNKNOWN_COLOUR, abs=0.02)
    # The robot is drawn over its cell.
    assert not np.allclose(pixel(image, result.cell_pixel((25, 25))), section_colour('bedroom_2'),
                           atol=0.05)


def test_render_large_grid(tmp_path):
    occupancy, labels = two_room_home(400)
    rng = np.random.default_rng(0)
    objects = [(f'thing_{i}', (int(x), int(y)), bool(i % 2))
               for i, (x, y) in enumerate(rng.integers(1, 399, size=(40, 2)))]
    boundary = [(199, y) for y in range(1, 399)] + [(201, y) for y in range(1, 399)]
    trajectory = [(300, y) for y in range(10, 300)] + [(x, 300) for x in range(300, 250, -1)]
    result = render_scene(str(tmp_path / 'big.png'), occupancy, labels, NAMES, boundary,
                          objects, robot=(250, 300), plan=trajectory[::-1],
                          trajectory=trajectory)
    image = matplotlib.image.imread(result.path)
    assert (image.shape[1], image.shape[0]) == FIGURE_SIZE_PX
    assert pixel(image, result.cell_pixel((100, 150))) == pytest.approx(
        section_colour('kitchen'), abs=0.02)


def test_render_map_only_and_empty_extras(tmp_path):
    occupancy = np.full((12, 20), -1, dtype=np.int8)
    occupancy[3:9, 3:17] = 0
    result = render_scene(str(tmp_path / 'sub' / 'plain.png'), occupancy, boundary_points=[],
                          objects=[], plan=[], trajectory=[(4, 4)])
    image = matplotlib.image.imread(result.path)
    assert pixel(image, result.cell_pixel((10, 5))) == pytest.approx((0.98, 0.98, 0.97),
                                                                     abs=0.02)


def test_render_rejects_bad_arrays(tmp_path):
    occupancy, labels = two_room_home()
    with pytest.raises(ValueError, match='shape'):
        render_scene(str(tmp_path / 'x.png'), occupancy, labels[:10], NAMES)
    with pytest.raises(ValueError, match='no section name'):
        render_scene(str(tmp_path / 'x.png'), occupancy, labels, NAMES[:2])
    with pytest.raises(ValueError, match='2-D'):
        render_scene(str(tmp_path / 'x.png'), occupancy.ravel())


def test_closed_doors_are_drawn_in_their_own_colour(tmp_path):
    from esni_core.render import CLOSED_DOOR_COLOUR
    from matplotlib import colors
    occupancy, labels = two_room_home()
    door = (20, 10)
    occupancy[door[1], door[0]] = 100  # the robot sees the shut door as a wall
    open_image = render_scene(str(tmp_path / 'open.png'), occupancy, labels, NAMES)
    shut = render_scene(str(tmp_path / 'shut.png'), occupancy, labels, NAMES,
                        closed_doors=[door])
    image = matplotlib.image.imread(str(tmp_path / 'shut.png'))
    assert pixel(image, shut.cell_pixel(door)) == pytest.approx(
        colors.to_rgb(CLOSED_DOOR_COLOUR), abs=0.02)
    before = matplotlib.image.imread(str(tmp_path / 'open.png'))
    assert pixel(before, open_image.cell_pixel(door)) == pytest.approx(WALL_COLOUR, abs=0.02)


def test_gone_objects_are_hollow_and_ages_are_written(tmp_path):
    from esni_core.render import MOVABLE_COLOUR
    from matplotlib import colors
    occupancy, labels = two_room_home()
    result = render_scene(str(tmp_path / 'notes.png'), occupancy, labels, NAMES,
                          objects=[('cup', (6, 6), True, 'gone'),
                                   ('banana', (12, 6), True, '3 min ago')])
    image = matplotlib.image.imread(str(tmp_path / 'notes.png'))
    # A gone object's marker is white inside; a present one is filled red.
    assert pixel(image, result.cell_pixel((6, 6))) == pytest.approx((1, 1, 1), abs=0.05)
    assert pixel(image, result.cell_pixel((12, 6))) == pytest.approx(
        colors.to_rgb(MOVABLE_COLOUR), abs=0.05)
