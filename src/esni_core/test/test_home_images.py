"""The map_server pair (YAML + PGM/PNG) and plain floor-plan images."""

from esni_core import image_io
from esni_core.home import NO_SECTION
from esni_core.home_io import HomeFormatError, load_floor_plan, load_home, PlanScale, save_home
from esni_core.knowledge import load_knowledge_base
from esni_core.typed_rooms import typed_sections
import numpy as np
from PIL import Image
import pytest

KB = load_knowledge_base()

# Image rows, top first (image row 0 = map row y = 3): 0 wall, 254 free, 128 unknown.
PIXELS = np.array([[0, 0, 0, 0, 0],
                   [0, 254, 254, 128, 0],
                   [0, 254, 0, 254, 0],
                   [0, 0, 0, 0, 0]], dtype=np.uint8)
# Walls in map order (row 0 = bottom) for the pixels above with default thresholds.
WALLS = np.flipud(PIXELS != 254)
MAP_YAML = """\
image: {image}
resolution: 0.05
origin: [-1.0, 2.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.25
"""


def write_pair(tmp_path, extra='', image='map.pgm', pixels=PIXELS, plain=False, **values):
    if image.endswith('.pgm'):
        image_io.write_pgm(tmp_path / image, pixels, plain=plain)
    else:
        Image.fromarray(pixels).save(tmp_path / image)
    text = MAP_YAML.format(image=image)
    for key, value in values.items():
        text = text.replace(f'{key}: ', f'{key}: {value} #', 1)
    path = tmp_path / 'map.yaml'
    path.write_text(text + extra)
    return path


@pytest.mark.parametrize('image, plain', [('map.pgm', False), ('map.pgm', True),
                                          ('map.png', False)])
def test_map_server_pair_loads_flipped(tmp_path, image, plain):
    path = write_pair(tmp_path, 'esni:\n  spawn: [1, 1]\n  objects: []\n', image, plain=plain)
    home = load_home(path, KB)
    assert (home.walls == WALLS).all()
    assert home.walls[2, 3]  # unknown (128: p = 0.5) is a wall
    assert not home.walls[2, 1] and not home.walls[1, 3]
    assert home.resolution == 0.05 and home.origin == (-1.0, 2.0)
    assert home.spawn == (1, 1) and home.objects == [] and home.name == 'map'
    assert (home.sections == NO_SECTION).all()
    assert home.metadata['format'] == 'map_server'


def test_negate_and_thresholds(tmp_path):
    inverted = (255 - PIXELS.astype(int)).astype(np.uint8)
    path = write_pair(tmp_path, 'esni: {spawn: [1, 1], objects: []}\n', pixels=inverted,
                      negate=1)
    assert (load_home(path, KB).walls == WALLS).all()
    # a free_thresh above p(128) = 0.498 makes the unknown grey free
    path = write_pair(tmp_path, 'esni: {spawn: [1, 1], objects: []}\n', free_thresh=0.55)
    assert not load_home(path, KB).walls[2, 3]


def test_rgb_png_is_averaged_and_mode_raw(tmp_path):
    rgb = np.stack([PIXELS] * 3, axis=2)
    rgb[1, 1] = (254, 254, 0)  # average 169: p = 0.34, between thresholds -> wall
    Image.fromarray(rgb).save(tmp_path / 'rgb.png')
    path = tmp_path / 'map.yaml'
    path.write_text(MAP_YAML.format(image='rgb.png') + 'esni: {spawn: [2, 2], objects: []}\n')
    walls = load_home(path, KB).walls
    assert walls[2, 1] and not walls[2, 2]
    raw = np.where(PIXELS == 254, 0, 100).astype(np.uint8)
    path = write_pair(tmp_path, 'mode: raw\nesni: {spawn: [1, 1], objects: []}\n', pixels=raw)
    assert (load_home(path, KB).walls == np.flipud(raw != 0)).all()


def test_defaults_without_esni_extras(tmp_path):
    home = load_home(write_pair(tmp_path), KB, seed=4)
    # spawn: the floor-plan rule (image_format.floor_plan_spawn), the cell nearest the
    # bottom-right corner (4, 0) of the largest free region {(1, 1), (1, 2), (2, 2)}; the lone
    # free cell (3, 1) is nearer the corner but its region is smaller. Objects sampled.
    assert home.spawn == (2, 2)
    assert home.metadata['objects'] == 'sampled'
    assert home.objects == load_home(write_pair(tmp_path), KB, seed=4).objects


def test_sections_image_with_palette_png(tmp_path):
    values = np.array([[0, 0, 0, 0, 0],
                       [0, 3, 3, 9, 0],
                       [0, 5, 0, 3, 0],
                       [0, 0, 0, 0, 0]], dtype=np.uint8)
    palette = Image.fromarray(values, mode='P')
    palette.putpalette([v for i in range(256) for v in (i, 255 - i, 0)])
    palette.save(tmp_path / 'sections.png')
    extra = ('esni:\n  name: pal\n  spawn: [1, 1]\n  objects: [{name: bed, cell: [2, 2]}]\n'
             '  sections_image: sections.png\n  legend: {3: bedroom, 5: bathroom}\n')
    home = load_home(write_pair(tmp_path, extra), KB)
    assert home.section_at((1, 2)) == 'bedroom' and home.section_at((1, 1)) == 'bathroom'
    assert home.section_at((3, 1)) == 'bedroom'
    assert home.section_at((3, 2)) == ''  # value 9 lies on a wall (unknown grey): ignored
    assert home.name == 'pal' and home.objects[0].name == 'bed'


def test_map_server_round_trip_of_builtin(tmp_path):
    home = load_home('paper', KB)
    files = save_home(home, tmp_path / 'paper_map.yaml', format='map_server')
    assert [f.name for f in files] == ['paper_map.yaml', 'paper_map.pgm',
                                       'paper_map_sections.pgm']
    again = load_home(tmp_path / 'paper_map.yaml', KB)
    assert (again.walls == home.walls).all() and (again.sections == home.sections).all()
    assert again.objects == home.objects and again.spawn == home.spawn
    assert again.name == 'paper' and again.metadata['description'] == home.metadata[
        'description']
    pixels, maxval = image_io.read_pgm(tmp_path / 'paper_map.pgm')
    assert maxval == 255 and set(np.unique(pixels)) == {0, 254}
    assert (pixels[0] == 0).all()  # the top image row is the top wall, y = 39


@pytest.mark.parametrize('extra, values, message', [
    ('mode: fancy\n', {}, "mode (line 7): unknown mode 'fancy' (accepted: trinary, scale, "
     'raw)'),
    ('', {'negate': 2}, 'negate (line 4): expected 0 or 1, got 2'),
    ('', {'free_thresh': 0.9}, 'free_thresh (line 6): free_thresh 0.9 is above '
     'occupied_thresh 0.65'),
    ('', {'occupied_thresh': 1.5}, 'occupied_thresh (line 5): expected a number in [0, 1]'),
    ('', {'resolution': 0}, 'resolution (line 2): expected a positive number'),
    ('', {'origin': '[0, 0, 1.57]'}, 'origin (line 3): yaw 1.57 is not supported'),
    ('colour: red\n', {}, 'unknown key `colour` (accepted: image, mode, resolution'),
    ('esni: {spwan: [1, 1]}\n', {}, 'unknown key `esni.spwan` (accepted: name, description, '
     'spawn, objects, object_seed, object_count, sections_image, legend); did you mean '
     '`spawn`?'),
    ('esni: [1]\n', {}, 'esni (line 7): expected a mapping'),
    ('esni: {spawn: [0, 0]}\n', {}, 'esni.spawn (line 7): spawn [0, 0] is in a wall'),
    ('esni: {spawn: [1, 1], objects: [{name: sofa, cell: [0, 0]}]}\n', {},
     "esni.objects[0] (line 7): furniture 'sofa' at [0, 0] is on a wall"),
    ('esni: {spawn: [1, 1], legend: {1: kitchen}}\n', {},
     'esni.legend (line 7): a legend needs esni.sections_image'),
    ('esni: {spawn: [1, 1], sections_image: nope.pgm}\n', {}, 'esni.sections_image (line 7): '
     "image '"),
    ('esni: {spawn: [1, 1], sections_image: map.pgm, legend: {one: kitchen}}\n', {},
     "esni.legend (line 7): 'one': legend keys are pixel values 1..65535"),
    ('esni: {spawn: [1, 1], sections_image: map.pgm, legend: {1: garage}}\n', {},
     "esni.legend (line 7): 1: unknown section 'garage'"),
])
def test_map_server_errors(tmp_path, extra, values, message):
    path = write_pair(tmp_path, extra, **values)
    with pytest.raises(HomeFormatError) as caught:
        load_home(path, KB)
    assert str(caught.value).startswith(f'{path}: ')
    assert message in str(caught.value)


def test_missing_image_and_keys(tmp_path):
    path = tmp_path / 'map.yaml'
    path.write_text('image: missing.pgm\nresolution: 0.05\n')
    with pytest.raises(HomeFormatError, match="image \\(line 1\\): image '.*missing.pgm' not "
                       'found'):
        load_home(path, KB)
    path.write_text('image: missing.pgm\n')
    with pytest.raises(HomeFormatError, match='missing key `resolution`'):
        load_home(path, KB)


def test_sections_image_errors_name_the_pixel(tmp_path):
    values = np.zeros_like(PIXELS)
    values[2, 1] = 7  # image column 1, row 2 -> map cell [1, 1] (free)
    image_io.write_pgm(tmp_path / 'sections.pgm', values)
    extra = 'esni: {spawn: [1, 1], sections_image: sections.pgm, legend: {1: kitchen}}\n'
    with pytest.raises(HomeFormatError) as caught:
        load_home(write_pair(tmp_path, extra), KB)
    assert str(caught.value) == (
        f'{tmp_path / "sections.pgm"}: pixel (column 1, row 2) (cell [1, 1]): value 7 is not '
        'in esni.legend (accepted: 0 (no section), 1 kitchen)')
    image_io.write_pgm(tmp_path / 'sections.pgm', np.zeros((2, 2), dtype=np.uint8))
    with pytest.raises(HomeFormatError, match='sections.pgm is 2x2 pixels, the map is 5x4'):
        load_home(write_pair(tmp_path, extra), KB)


@pytest.mark.parametrize('content, message', [
    (b'P6\n1 1\n255\n\x00\x00\x00', "not a PGM file (expected magic P2 or P5, got b'P6')"),
    (b'P5\n2 2\n255\n\x00\x00\x00', 'truncated: 2x2 needs 4 bytes of pixels, found 3'),
    (b'P2\n2 2\n255\n0 0 0', 'truncated: 2x2 needs 4 samples, found 3'),
    (b'P2\n2 2\n255\n0 0 0 300', 'pixel (column 1, row 1): value 300 exceeds maxval 255'),
    (b'P2\n2 2\n255\n0 x 0 0', "pixel (column 1, row 0): 'x' is not an integer"),
    (b'P2\n2 -2\n255\n', "header value '-2' is not a positive integer"),
    (b'P2\n2 2\n0\n0 0 0 0', 'bad header 2x2 maxval 0 (width, height >= 1, maxval 1..65535)'),
    (b'P2\n# comment\n2', 'truncated header (expected width, height, maxval)'),
])
def test_pgm_errors(tmp_path, content, message):
    (tmp_path / 'bad.pgm').write_bytes(content)
    (tmp_path / 'map.yaml').write_text(MAP_YAML.format(image='bad.pgm'))
    with pytest.raises(HomeFormatError) as caught:
        load_home(tmp_path / 'map.yaml', KB)
    assert str(caught.value) == f'{tmp_path / "bad.pgm"}: bad.pgm: {message}'


def test_pgm_plain_with_comments_and_16_bit(tmp_path):
    (tmp_path / 'a.pgm').write_bytes(b'P2\n# made by hand\n3 1 # width height\n65535\n'
                                     b'0 65535 1000\n')
    pixels, maxval = image_io.read_pgm(tmp_path / 'a.pgm')
    assert maxval == 65535 and pixels.tolist() == [[0, 65535, 1000]]
    (tmp_path / 'b.pgm').write_bytes(b'P5\n2 1\n65535\n\x01\x00\xff\xff')
    pixels, _ = image_io.read_pgm(tmp_path / 'b.pgm')
    assert pixels.tolist() == [[256, 65535]]


def test_not_an_image(tmp_path):
    (tmp_path / 'plan.png').write_text('hello')
    with pytest.raises(HomeFormatError, match='plan.png: not an image Pillow can read'):
        load_home(tmp_path / 'plan.png', KB)


# --------------------------------------------------------------------------------------------
# Floor plans


def plan_of(walls: np.ndarray, scale: int, path, colour=(255, 255, 255), margin=0):
    """Write a floor plan picture of ``walls`` (map order), ``scale`` px a cell, white margin."""
    image = np.zeros(walls.shape + (3,), dtype=np.uint8)
    image[~np.flipud(walls)] = colour
    image = np.kron(image, np.ones((scale, scale, 1), dtype=np.uint8))
    image = np.pad(image, ((margin, margin), (margin, margin), (0, 0)), constant_values=255)
    Image.fromarray(image).save(path)
    return path


def scale_of(home, pixels_per_cell) -> PlanScale:
    """Return the PlanScale of a picture drawn by ``plan_of`` at ``pixels_per_cell``."""
    return PlanScale(home.resolution, pixels_per_metre=pixels_per_cell / home.resolution)


@pytest.mark.parametrize('name, scale, margin', [('paper', 5, 7), ('flat', 3, 0),
                                                 ('paper', 1, 2)])
def test_floor_plan_recovers_builtin_walls(tmp_path, name, scale, margin):
    home = load_home(name, KB)
    path = plan_of(home.walls, scale, tmp_path / 'plan.png', margin=margin)
    plan = load_floor_plan(path, KB, seed=1, scale=scale_of(home, scale))
    assert (plan.walls == home.walls).all()  # the margin is cut off, the grid is aligned
    assert plan.resolution == home.resolution and plan.metadata['scale'] == 'given'
    assert (plan.sections == NO_SECTION).all()
    ys, xs = np.nonzero(~home.walls)
    nearest = np.argmin((xs - (home.width - 1)) ** 2 + ys ** 2)
    assert plan.spawn == (xs[nearest], ys[nearest])  # nearest the bottom-right corner
    assert plan.metadata['format'] == 'floor_plan' and plan.name == 'plan'
    assert plan.objects and plan.objects == load_floor_plan(path, KB, seed=1,
                                                            scale=scale_of(home, scale)).objects


def test_area_sampling_majority_and_threshold(tmp_path):
    # 4x2 pixels -> 2x1 cells; left cell 3 of 4 white (free), right cell 2 of 4 (wall: not
    # more than half)
    image = np.array([[255, 255, 255, 0], [255, 0, 255, 0]], dtype=np.uint8)
    Image.fromarray(image).save(tmp_path / 'p.png')
    from esni_core.home_io.image_format import _sample
    white = image_io.white_mask(image_io.read_image(tmp_path / 'p.png', rgba=True)[0], 200)
    walls, thin = _sample(white, 2.0)
    assert walls.tolist() == [[False, True]] and thin == []
    # light grey counts as white only under a low threshold
    grey = np.full((3, 3, 3), 230, dtype=np.uint8)
    assert image_io.white_mask(np.dstack([grey, np.full((3, 3), 255)]), 200).all()
    assert not image_io.white_mask(np.dstack([grey, np.full((3, 3), 255)]), 240).any()
    # transparent pixels are not white
    assert not image_io.white_mask(np.dstack([grey, np.zeros((3, 3))]), 200).any()


def test_floor_plan_outside_and_specks_become_walls(tmp_path):
    walls = np.ones((12, 14), dtype=bool)
    walls[3:9, 3:11] = False            # the home, closed by walls
    walls[10, 1] = False                # a white speck outside the home
    walls[0:2, 0:14] = False            # a white margin below the drawing
    path = plan_of(walls, 2, tmp_path / 'plan.png')
    plan = load_floor_plan(path, KB, seed=0, scale=PlanScale(0.25, pixels_per_metre=8))
    assert plan.shape == (10, 14)       # the margin is cut off
    assert plan.spawn == (10, 1)
    assert plan.walls[0].all() and plan.walls[-1].all()
    assert plan.walls[:, 0].all() and plan.walls[:, -1].all()
    assert (~plan.walls).sum() == 6 * 8
    assert plan.metadata['unreachable_cells_walled'] > 0


def test_floor_plan_errors(tmp_path):
    path = plan_of(np.ones((6, 6), dtype=bool), 2, tmp_path / 'black.png')
    with pytest.raises(HomeFormatError, match='black.png: no walkable area: no cell of 2 px is '
                       'mostly white'):
        load_floor_plan(path, KB, scale=PlanScale(0.25, pixels_per_metre=8))
    with pytest.raises(HomeFormatError, match='no such file'):
        load_home(tmp_path / 'missing.png', KB)
    with pytest.raises(ValueError, match='threshold 300 must be an integer 0..255'):
        load_floor_plan(path, KB, threshold=300)


def test_load_home_dispatches_images_with_plan_scale(tmp_path):
    home = load_home('paper', KB)
    path = plan_of(home.walls, 2, tmp_path / 'plan.png')
    coarse = load_home(path, KB, plan_scale=PlanScale(0.5, pixels_per_metre=8))
    assert coarse.shape == (20, 20) and coarse.resolution == 0.5
    assert load_home(path, KB, objects='none', plan_scale=scale_of(home, 2)).objects == []


# A plan drawn in metres (x right, y down): a 22 m² room opening onto two of 12 m² and one of
# 4.5 m², walls 0.25 m thick, doors 0.8 m wide.
LARGE, MEDIUM_EAST, MEDIUM_SOUTH, SMALL = ((0.25, 0.25, 5.75, 4.25), (6.0, 0.25, 9.0, 4.25),
                                           (0.25, 4.5, 4.25, 7.5), (4.5, 4.5, 6.5, 6.75))
DOORS = ((5.75, 1.0, 6.0, 1.8), (1.0, 4.25, 1.8, 4.5), (4.7, 4.25, 5.5, 4.5))


def draw_plan(path, pixels_per_metre, rooms=(LARGE, MEDIUM_EAST, MEDIUM_SOUTH, SMALL),
              doors=DOORS, wall=0.25, margin=0.5):
    """Write a picture: black walls around white rooms and doors (rectangles in metres)."""
    right = max(room[2] for room in rooms) + wall
    bottom = max(room[3] for room in rooms) + wall
    shape = tuple(int(round((side + 2 * margin) * pixels_per_metre)) for side in (bottom, right))
    image = np.full(shape, 255, dtype=np.uint8)
    for value, rectangles in ((0, [(0, 0, right, bottom)]), (255, list(rooms) + list(doors))):
        for rectangle in rectangles:
            x0, y0, x1, y1 = (int(round((v + margin) * pixels_per_metre)) for v in rectangle)
            image[y0:y1, x0:x1] = value
    Image.fromarray(image).save(path)
    return path


def test_floor_plan_keeps_the_aspect_ratio(tmp_path):
    path = draw_plan(tmp_path / 'plan.png', 40)       # drawing 9.25 m x 7.75 m
    plan = load_floor_plan(path, KB, scale=PlanScale(0.25, pixels_per_metre=40))
    assert plan.shape == (31, 37)                     # ceil(7.75 / 0.25), ceil(9.25 / 0.25)
    assert plan.metadata['image_size'] == (410, 350)  # with its 0.5 m margin
    fine = load_floor_plan(path, KB, scale=PlanScale(0.1, pixels_per_metre=40))
    assert fine.shape == (78, 93) and fine.resolution == 0.1
    wide = draw_plan(tmp_path / 'wide.png', 20, rooms=[(0.25, 0.25, 11.75, 2.75)], doors=[])
    assert load_floor_plan(wide, KB, scale=PlanScale(0.25, pixels_per_metre=20)).shape == \
        (12, 48)


@pytest.mark.parametrize('pixels_per_metre', [40, 200])  # 200: measured on a reduced copy
@pytest.mark.parametrize('door_width', [0.8, 1.0])
def test_floor_plan_scale_from_its_doors(tmp_path, pixels_per_metre, door_width):
    path = draw_plan(tmp_path / 'plan.png', pixels_per_metre)
    plan = load_floor_plan(path, KB, scale=PlanScale(0.25, door_width=door_width))
    # the doors are 0.8 m: saying they are 1 m makes the plan 1.25 times larger
    assert plan.metadata['pixels_per_metre'] == pytest.approx(
        pixels_per_metre * 0.8 / door_width, rel=0.05)
    assert plan.metadata['scale'].startswith(f'doors {door_width:g} m wide: median of 3 '
                                             f'openings')


def test_floor_plan_default_scale_assumes_common_doors(tmp_path, caplog):
    plan = load_floor_plan(draw_plan(tmp_path / 'plan.png', 40), KB)
    assert plan.resolution == 0.25
    assert plan.metadata['pixels_per_metre'] == pytest.approx(40, rel=0.05)
    assert plan.metadata['scale'].startswith('doors assumed 0.8 m wide')
    assert not caplog.records
    room = draw_plan(tmp_path / 'room.png', 40, rooms=[(0.25, 0.25, 5.75, 4.25)], doors=[])
    single = load_floor_plan(room, KB)
    assert single.shape == (30, 40) and single.metadata['scale'] == \
        'guessed: longer side 40 cells'
    assert 'no scale given and no door to measure it by' in caplog.text
    with pytest.raises(HomeFormatError, match='room.png: no door to measure: no narrowing '
                       r'splits the plan into rooms, so door_width \(0.9 m\) cannot give its '
                       'scale; give pixels_per_metre'):
        load_floor_plan(room, KB, scale=PlanScale(door_width=0.9))


@pytest.mark.parametrize('arguments, message', [
    ({'resolution': 0}, 'resolution 0 must be a number > 0'),
    ({'pixels_per_metre': -3}, 'pixels_per_metre -3 must be a number > 0'),
    ({'door_width': float('nan')}, 'door_width nan must be a number > 0'),
    ({'door_width': True}, 'door_width True must be a number > 0'),
    ({'pixels_per_metre': 25, 'door_width': 0.8},
     'give pixels_per_metre (25) or door_width (0.8 m), not both')])
def test_plan_scale_refuses_bad_values(arguments, message):
    with pytest.raises(ValueError) as caught:
        PlanScale(**arguments)
    assert message in str(caught.value)


def test_floor_plan_finer_than_its_picture(tmp_path):
    path = draw_plan(tmp_path / 'plan.png', 8)
    with pytest.raises(HomeFormatError, match=r'plan.png: a cell of 0.1 m is 0.80 px at 8 px/m '
                       r'\(given\): the grid would be finer than the picture; use a '
                       r'resolution of at least 0.125 m per cell'):
        load_floor_plan(path, KB, scale=PlanScale(0.1, pixels_per_metre=8))


def test_thin_walls_are_kept_with_a_warning(tmp_path, caplog):
    # walls 0.05 m (2 px) thick, cells 0.25 m (10 px): by area alone every wall would vanish
    path = draw_plan(tmp_path / 'plan.png', 40, rooms=[(0.05, 0.05, 3.0, 3.0),
                                                       (3.05, 0.05, 6.0, 3.0)],
                     doors=[(3.0, 1.0, 3.05, 1.8)], wall=0.05)
    plan = load_floor_plan(path, KB, scale=PlanScale(0.25, pixels_per_metre=40))
    column = plan.walls[:, 12]                        # the wall at x = 3 m
    assert column.sum() == plan.height - 4            # all but the cells the door touches
    assert plan.metadata['thin_wall_cells'] > 0
    assert caplog.records[0].levelname == 'WARNING'
    assert 'plan.png: walls of about 2 px (0.05 m) are thinner than a cell (10 px = 0.25 m): ' \
        in caplog.text
    caplog.clear()
    load_floor_plan(draw_plan(tmp_path / 'thick.png', 40), KB,
                    scale=PlanScale(0.25, pixels_per_metre=40))
    assert not caplog.records                         # walls as thick as a cell: no warning


def test_drawn_plan_rooms_get_plausible_sections(tmp_path):
    plan = load_floor_plan(draw_plan(tmp_path / 'plan.png', 40), KB, seed=3,
                           scale=PlanScale(0.25, pixels_per_metre=40))
    typed = typed_sections(~plan.walls, KB, plan.resolution)

    def section_at(x_m, y_m):
        """Return the section of the cell at a point of the drawing (metres, y down)."""
        index = typed[plan.height - 1 - int(y_m / 0.25), int(x_m / 0.25)]
        return KB.section_names[index] if index != NO_SECTION else None

    assert section_at(3.0, 2.0) == 'living_room'      # the large room, onto which all open
    assert section_at(5.5, 5.5) == 'bathroom'         # the small one
    assert {section_at(7.5, 2.0), section_at(2.0, 6.0)} == {'kitchen', 'bedroom'}
    by_name = {obj.name: section_at((obj.cell[0] + 0.5) * 0.25,
                                    (plan.height - obj.cell[1] - 0.5) * 0.25)
               for obj in plan.objects}
    assert by_name['toilet'] == 'bathroom' and by_name['gas_cooker'] == 'kitchen'
    assert by_name['bed'] == 'bedroom' and by_name['sofa'] == 'living_room'
    for name in ('banana', 'cup', 'computer', 'book', 'cloth', 'toothbrush'):  # the commands'
        assert by_name[name] in KB.objects[name].sections
