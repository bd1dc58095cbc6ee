"""The real HouseExpo homes: loaded by name, the named sets, the frozen split, a DIR as a set."""

import hashlib
import json

from esni_core.home_io import HomeFormatError, load_home
from esni_core.homes import (builtin_home_path, BUILTIN_HOMES, builtin_homes_dir, home_set,
                             HOME_SETS, REAL_DEV, REAL_HELDOUT)
from esni_core.knowledge import load_knowledge_base
import numpy as np
import pytest

KB = load_knowledge_base()
REAL_DIR = builtin_homes_dir() / 'real'
INDEX = json.loads((REAL_DIR / 'index.json').read_text())


def test_every_file_is_in_the_real_set():
    files = sorted(f'real/{path.stem}' for path in REAL_DIR.glob('*.yaml'))
    assert files == list(HOME_SETS['real']) and len(files) == 8
    assert sorted(INDEX) == [name.split('/')[1] for name in files]


@pytest.mark.parametrize('name', HOME_SETS['real'])
def test_loads_by_name_as_in_the_index(name):
    home = load_home(name, KB)
    entry = INDEX[name.split('/')[1]]
    assert home.name == name.split('/')[1]
    assert list(home.shape) == entry['shape_hw'] and home.resolution == entry['resolution_m']
    assert int((~home.walls).sum()) == entry['free_cells']
    assert len(home.objects) == entry['objects']
    assert (home.sections >= 0).any()
    assert builtin_home_path(name) == REAL_DIR / f'{home.name}.yaml'


def test_named_sets():
    assert home_set('builtin') == list(BUILTIN_HOMES)
    assert home_set('real_dev') == ['real/he_0b9a23c7', 'real/he_0e1b7541', 'real/he_272ac183',
                                    'real/he_65e9511c', 'real/he_7e80c5f4']
    assert home_set('real_heldout') == ['real/he_2deaa98e', 'real/he_2e33f6cb',
                                        'real/he_c6d16f35']
    assert not set(REAL_DEV) & set(REAL_HELDOUT)
    assert sorted(REAL_DEV + REAL_HELDOUT) == home_set('real')


def test_split_is_the_frozen_sha256_rule():
    """The five lowest sha256 of the names are dev, the three highest held out (README)."""
    names = [name.split('/')[1] for name in HOME_SETS['real']]
    ranked = sorted(names, key=lambda name: hashlib.sha256(name.encode()).hexdigest())
    assert sorted(ranked[:5]) == [name.split('/')[1] for name in REAL_DEV]
    assert sorted(ranked[5:]) == [name.split('/')[1] for name in REAL_HELDOUT]


def test_readme_keeps_the_attribution():
    text = (REAL_DIR / 'README.md').read_text()
    for words in ('HouseExpo', 'Li et al.', 'IROS 2020', 'MIT licence', 'Tingguang Li',
                  'real_heldout', 'home_set'):
        assert words in text


def test_unknown_set_lists_the_known_ones():
    with pytest.raises(ValueError, match="unknown set of homes 'castles': not a directory and "
                       r'not a set \(sets: builtin, real, real_dev, real_heldout\)'):
        home_set('castles')


def test_a_directory_is_a_set(tmp_path):
    text = builtin_home_path('flat').read_text()
    for name in ('b.yaml', 'a.yaml'):
        (tmp_path / name).write_text(text)
    (tmp_path / 'notes.txt').write_text('not a home')
    assert home_set(tmp_path) == [str(tmp_path / 'a.yaml'), str(tmp_path / 'b.yaml')]
    assert home_set(str(tmp_path)) == home_set(tmp_path)
    home = load_home(home_set(tmp_path)[0], KB)
    assert np.array_equal(home.walls, load_home('flat', KB).walls)


def test_an_empty_directory_says_so(tmp_path):
    with pytest.raises(ValueError, match='the directory holds no home files'):
        home_set(tmp_path)


def test_a_set_name_is_not_a_home():
    with pytest.raises(HomeFormatError, match='real: a set of homes, not a home'):
        load_home('real', KB)
    with pytest.raises(HomeFormatError, match='real/he_nope: no such file'):
        load_home('real/he_nope', KB)
