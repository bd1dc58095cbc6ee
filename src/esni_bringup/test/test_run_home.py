"""The home of esni demo and esni up: a floor-plan picture with its scale options."""

import argparse

from esni_bringup.run_home import add_scale_arguments, check_scale_without_home, load_run_home
from esni_core.home_io import load_home
from esni_core.knowledge import load_knowledge_base
import numpy as np
from PIL import Image
import pytest

KB = load_knowledge_base()


def options(*words: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    add_scale_arguments(parser)
    return parser.parse_args(list(words))


@pytest.fixture
def picture(tmp_path):
    """Write the paper home's walls as a picture: 5 px per cell, a 10 px white margin."""
    walls = load_home('paper', KB).walls
    image = np.kron(np.flipud(~walls).astype(np.uint8) * 255, np.ones((5, 5), dtype=np.uint8))
    path = tmp_path / 'plan.png'
    Image.fromarray(np.pad(image, 10, constant_values=255)).save(path)
    return path


def test_a_picture_is_loaded_at_its_scale_and_written_for_the_simulator(tmp_path, picture):
    run = load_run_home(str(picture), options('--pixels-per-metre', '20'), KB, tmp_path / 'out')
    assert run.home.shape == (40, 40) and run.home.resolution == 0.25
    assert run.source == str(tmp_path / 'out' / 'home.yaml')
    written = load_home(run.source, KB)
    assert (written.walls == run.home.walls).all() and written.spawn == run.home.spawn
    assert [(o.name, o.cell) for o in written.objects] == \
        [(o.name, o.cell) for o in run.home.objects]
    assert run.note == (f'floor plan {picture} (220 x 220 px): 20 px/m (given), 0.25 m per '
                        f'cell; no ground truth; grid with its sampled objects written to '
                        f'{run.source}')
    finer = load_run_home(str(picture), options('--pixels-per-metre', '20', '--resolution',
                                                '0.125'), KB, tmp_path / 'out')
    assert finer.home.shape == (80, 80)


def test_scale_options_need_a_picture(tmp_path):
    assert load_run_home('paper', options(), KB, tmp_path).source == 'paper'
    with pytest.raises(ValueError, match='--door-width: only for a floor-plan picture '
                       r"\(--home plan.png\), and home 'paper' is not one"):
        load_run_home('paper', options('--door-width', '0.9'), KB, tmp_path)
    with pytest.raises(ValueError, match='--resolution, --pixels-per-metre: only for a '
                       'floor-plan picture, and no --home is given'):
        check_scale_without_home(options('--pixels-per-metre', '20', '--resolution', '0.2'))
    check_scale_without_home(options())


def test_bad_scale_options_say_what_is_wrong(tmp_path, picture):
    with pytest.raises(ValueError, match='give pixels_per_metre'):
        load_run_home(str(picture), options('--pixels-per-metre', '20', '--door-width', '0.8'),
                      KB, tmp_path)
    with pytest.raises(ValueError, match='resolution -1.0 must be a number > 0'):
        load_run_home(str(picture), options('--resolution', '-1'), KB, tmp_path)
