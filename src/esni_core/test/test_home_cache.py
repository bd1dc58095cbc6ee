"""load_home_cached: one parse per file version, the seed only for sampled objects."""

import os

from esni_core.home_io import load_home, load_home_cached, save_home
from esni_core.knowledge import load_knowledge_base
import pytest

KB = load_knowledge_base()


def test_a_built_in_home_is_parsed_once_and_equals_load_home():
    home = load_home_cached('paper', KB, 0, 'home')
    assert load_home_cached('paper', KB, 7, 'home') is home  # the seed is not in the key
    fresh = load_home('paper', KB)
    assert home.name == fresh.name and (home.walls == fresh.walls).all()
    assert [(o.name, o.cell) for o in home.objects] == [(o.name, o.cell) for o in fresh.objects]


def test_sampled_objects_are_cached_per_seed():
    one = load_home_cached('paper', KB, 1, 'sampled')
    assert load_home_cached('paper', KB, 1, 'sampled') is one
    two = load_home_cached('paper', KB, 2, 'sampled')
    assert two is not one
    assert [(o.name, o.cell) for o in two.objects] == \
        [(o.name, o.cell) for o in load_home('paper', KB, seed=2, objects='sampled').objects]


def test_a_changed_file_is_read_again(tmp_path):
    path = tmp_path / 'home.yaml'
    save_home(load_home('flat', KB), path)
    first = load_home_cached(str(path), KB, 0, 'home')
    assert load_home_cached(str(path), KB, 0, 'home') is first
    text = path.read_text().replace('name: flat', 'name: flat_changed')
    path.write_text(text)
    stat = path.stat()
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10 ** 9))
    second = load_home_cached(str(path), KB, 0, 'home')
    assert second is not first and second.name == 'flat_changed'


def test_errors_are_those_of_load_home(tmp_path):
    with pytest.raises(ValueError, match='no_such_home: no such file'):
        load_home_cached('no_such_home', KB, 0, 'home')
