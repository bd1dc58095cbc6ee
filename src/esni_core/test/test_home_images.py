"""The map_server pair (YAML + PGM/PNG) and plain floor-plan images."""

from esni_core import image_io
from esni_core.home import NO_SECTION
from esni_core.home_io import HomeFormatError, load_floor_plan, load_home, save_home
from esni_core.knowledge import load_knowledge_base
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


def plan_of(walls: np.ndarray, scale: int, path, colour=(255, 255, 255)):
    """Write a floor plan picture of ``walls`` (map order) scaled by ``scale``."""
    image = np.zeros(walls.shape + (3,), dtype=np.uint8)
    image[~np.flipud(walls)] = colour
    image = np.kron(image, np.ones((scale, scale, 1), dtype=np.uint8))
    Image.fromarray(image).save(path)
    return path


@pytest.mark.parametrize('name, scale', [('paper', 5), ('flat', 3), ('paper', 1)])
def test_floor_plan_recovers_builtin_walls(tmp_path, name, scale):
    home = load_home(name, KB)
    path = plan_of(home.walls, scale, tmp_path / 'plan.png')
    plan = load_floor_plan(path, (home.width, home.height), KB, seed=1)
    assert (plan.walls == home.walls).all()
    assert (plan.sections == NO_SECTION).all()
    ys, xs = np.nonzero(~home.walls)
    nearest = np.argmin((xs - (home.width - 1)) ** 2 + ys ** 2)
    assert plan.spawn == (xs[nearest], ys[nearest])  # nearest the bottom-right corner
    assert plan.metadata['format'] == 'floor_plan' and plan.name == 'plan'
    assert plan.objects and plan.objects == load_floor_plan(path, (home.width, home.height),
                                                            KB, seed=1).objects


def test_area_sampling_majority_and_threshold(tmp_path):
    # 4x2 pixels -> 2x1 cells; left cell 3 of 4 white (free), right cell 2 of 4 (wall: not
    # more than half)
    image = np.array([[255, 255, 255, 0], [255, 0, 255, 0]], dtype=np.uint8)
    Image.fromarray(image).save(tmp_path / 'p.png')
    from esni_core.home_io.image_format import _area_sample
    white = image_io.white_mask(image_io.read_image(tmp_path / 'p.png', rgba=True)[0], 200)
    assert _area_sample(white, 2, 1).tolist() == [[True, False]]
    # light grey counts as white only under a low threshold
    grey = np.full((3, 3, 3), 230, dtype=np.uint8)
    assert image_io.white_mask(np.dstack([grey, np.full((3, 3), 255)]), 200).all()
    assert not image_io.white_mask(np.dstack([grey, np.full((3, 3), 255)]), 240).any()
    # transparent pixels are not white
    assert not image_io.white_mask(np.dstack([grey, np.zeros((3, 3))]), 200).any()


def test_floor_plan_outside_margin_and_specks_become_walls(tmp_path):
    walls = np.ones((12, 14), dtype=bool)
    walls[3:9, 3:11] = False            # the home, closed by walls
    walls[1, 1] = False                 # a white speck outside the home
    walls[0:2, 0:14] = False            # a white margin touching the border (outside)
    path = plan_of(walls, 2, tmp_path / 'plan.png')
    plan = load_floor_plan(path, (14, 12), KB, seed=0)
    assert plan.spawn == (10, 3)
    assert plan.walls[0].all() and plan.walls[-1].all()
    assert plan.walls[:, 0].all() and plan.walls[:, -1].all()
    assert (~plan.walls).sum() == 6 * 8
    assert plan.metadata['unreachable_cells_walled'] > 0


@pytest.mark.parametrize('size, message', [
    ((2, 40), 'size (2, 40) must be (width, height), integers >= 3'),
    ((40,), 'must be (width, height)'), ((4.5, 4), 'must be (width, height)')])
def test_floor_plan_bad_size(tmp_path, size, message):
    path = plan_of(np.zeros((4, 4), dtype=bool), 1, tmp_path / 'plan.png')
    with pytest.raises(ValueError) as caught:
        load_floor_plan(path, size, KB)
    assert message in str(caught.value)


def test_floor_plan_errors(tmp_path):
    path = plan_of(np.ones((6, 6), dtype=bool), 2, tmp_path / 'black.png')
    with pytest.raises(HomeFormatError, match='black.png: no walkable area: no 6x6 cell is '
                       'mostly white'):
        load_floor_plan(path, (6, 6), KB)
    with pytest.raises(HomeFormatError, match='no such file'):
        load_home(tmp_path / 'missing.png', KB)
    with pytest.raises(ValueError, match='threshold 300 must be an integer 0..255'):
        load_floor_plan(path, (6, 6), KB, threshold=300)


def test_load_home_dispatches_images_with_size(tmp_path):
    home = load_home('paper', KB)
    path = plan_of(home.walls, 2, tmp_path / 'plan.png')
    small = load_home(path, KB, size=(20, 20))
    assert small.shape == (20, 20)
    assert load_home(path, KB, objects='none').objects == []
