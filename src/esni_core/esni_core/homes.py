"""
The built-in homes shipped with esni_core, found by name.

``paper`` (the default) is a 40×40 six-section home like the paper's; ``flat`` is a small
four-room flat; ``house`` is an 80×60 house with two bedrooms and a corridor. Each is an
ASCII YAML home under ``esni_core/data/homes/`` (installed to ``share/esni_core/homes`` too).
"""

import importlib.resources
import pathlib

DEFAULT_HOME = 'paper'
BUILTIN_HOMES = ('paper', 'flat', 'house')


def builtin_homes_dir() -> pathlib.Path:
    """Return the directory holding the built-in home files."""
    return pathlib.Path(str(importlib.resources.files('esni_core') / 'data' / 'homes'))


def builtin_home_path(name: str) -> pathlib.Path:
    """
    Return the file of the built-in home ``name``.

    :raises ValueError: naming the home and the built-in ones.
    """
    if name not in BUILTIN_HOMES:
        raise ValueError(f'unknown built-in home {name!r} '
                         f'(built-in homes: {", ".join(BUILTIN_HOMES)})')
    return builtin_homes_dir() / f'{name}.yaml'
