"""
The homes shipped with esni_core, found by name, and named sets of homes.

``paper`` (the default) is a 40×40 six-section home like the paper's; ``flat`` is a small
four-room flat; ``house`` is an 80×60 house with two bedrooms and a corridor. Each is an
ASCII YAML home under ``esni_core/data/homes/`` (installed to ``share/esni_core/homes`` too).
``real/he_<id>`` are eight real HouseExpo apartments in ``data/homes/real/`` (its README has
their source and licence). The sets (``HOME_SETS``) are what ``--homes`` runs: ``builtin``,
``real``, and the split of the real homes into ``real_dev`` (tuned on) and ``real_heldout``,
frozen by the sha256 of the names before any tuning, so that a figure on the held-out homes
stays a held-out measure.
"""

import importlib.resources
import pathlib
from typing import Optional, Union

DEFAULT_HOME = 'paper'
BUILTIN_HOMES = ('paper', 'flat', 'house')
REAL_DEV = ('real/he_0b9a23c7', 'real/he_0e1b7541', 'real/he_272ac183', 'real/he_65e9511c',
            'real/he_7e80c5f4')
REAL_HELDOUT = ('real/he_2deaa98e', 'real/he_2e33f6cb', 'real/he_c6d16f35')
HOME_SETS = {
    'builtin': BUILTIN_HOMES,
    'real': tuple(sorted(REAL_DEV + REAL_HELDOUT)),
    'real_dev': REAL_DEV,
    'real_heldout': REAL_HELDOUT,
}
# Every home name load_home accepts besides a path.
SHIPPED_HOMES = BUILTIN_HOMES + HOME_SETS['real']


def data_set(home: str) -> Optional[str]:
    """
    Return the data set a shipped home's figures belong to (``esni_bringup.report.DATA_SETS``).

    ``development`` for the built-in homes, ``real_dev`` or ``real_heldout`` for the real
    ones; None for any other home (a file of one's own is in no data set).
    """
    if home in REAL_DEV:
        return 'real_dev'
    if home in REAL_HELDOUT:
        return 'real_heldout'
    return 'development' if home in BUILTIN_HOMES else None


def builtin_homes_dir() -> pathlib.Path:
    """Return the directory holding the built-in home files."""
    return pathlib.Path(str(importlib.resources.files('esni_core') / 'data' / 'homes'))


def builtin_home_path(name: str) -> pathlib.Path:
    """
    Return the file of the shipped home ``name`` (``paper``, or ``real/he_0b9a23c7``).

    :raises ValueError: naming the home and the shipped ones.
    """
    if name not in SHIPPED_HOMES:
        raise ValueError(f'unknown built-in home {name!r} ({shipped_homes_text()})')
    return builtin_homes_dir() / f'{name}.yaml'


def shipped_homes_text() -> str:
    """Return the shipped home names for an error message: what could have been meant."""
    return (f'built-in homes: {", ".join(BUILTIN_HOMES)}; real homes: '
            f'{", ".join(HOME_SETS["real"])}')


def home_set(name_or_dir: Union[str, pathlib.Path]) -> list[str]:
    """
    Return the homes of a set: the names of a named set, or the ``*.yaml`` files of a DIR.

    A name in ``HOME_SETS`` wins over a directory of the same name. The files of a
    directory are returned sorted, as path strings (what ``load_home`` takes).

    :raises ValueError: for an unknown set (listing the known ones) or a directory without
        ``*.yaml`` files.
    """
    if isinstance(name_or_dir, str) and name_or_dir in HOME_SETS:
        return list(HOME_SETS[name_or_dir])
    path = pathlib.Path(name_or_dir)
    if not path.is_dir():
        raise ValueError(f'unknown set of homes {str(name_or_dir)!r}: not a directory and not '
                         f'a set (sets: {", ".join(HOME_SETS)})')
    files = sorted(str(file) for file in path.glob('*.yaml') if file.is_file())
    if not files:
        raise ValueError(f'{path}: the directory holds no home files (*.yaml)')
    return files
