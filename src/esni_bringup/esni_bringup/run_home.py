"""
The home of ``esni demo`` and ``esni up``: a built-in name, a home file or a floor-plan picture.

A picture becomes a grid only with its scale: ``--resolution`` (the cell size),
``--pixels-per-metre`` (the picture's scale) or ``--door-width`` (measure the scale from
the plan's doors). The command loads it once and writes the grid as an ASCII home beside
its other output; the simulator loads that file. So the simulator's ``home`` parameter
stays a file name, and the command (which scores and reports) and the simulator see the
same home, sampled objects included.
"""

import argparse
from dataclasses import dataclass
import pathlib

from esni_core.home import Home
from esni_core.home_io import load_home, PlanScale, save_home
from esni_core.home_io.image_format import DEFAULT_DOOR_WIDTH
from esni_core.knowledge import KnowledgeBase

SCALE_OPTIONS = ('resolution', 'pixels_per_metre', 'door_width')


@dataclass(frozen=True)
class RunHome:
    """The home of a run, and what the simulator loads to get the same one."""

    home: Home
    source: str     # the home given, or the file written for a floor-plan picture
    note: str = ''  # for a picture: its scale and the file written


def add_scale_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options that turn a floor-plan picture into a grid."""
    group = parser.add_argument_group('floor-plan pictures (--home plan.png, white = free)')
    group.add_argument('--resolution', type=float, metavar='M',
                       help=f'metres per cell of the grid (default: {PlanScale().resolution:g})')
    group.add_argument('--pixels-per-metre', type=float, metavar='PX',
                       help="the picture's scale, if known")
    group.add_argument('--door-width', type=float, metavar='M',
                       help="else the width of the plan's doors [m]: the scale is measured "
                       f'from its narrowest openings (default: doors of {DEFAULT_DOOR_WIDTH} m)')


def _scale_options(args: argparse.Namespace) -> dict[str, float]:
    """Return the scale options given on the command line, by PlanScale field name."""
    return {name: getattr(args, name) for name in SCALE_OPTIONS
            if getattr(args, name) is not None}


def check_scale_without_home(args: argparse.Namespace) -> None:
    """
    Refuse scale options when no ``--home`` is given: they would do nothing.

    :raises ValueError: naming the options.
    """
    given = _scale_options(args)
    if given:
        raise ValueError(f'{_flags(given)}: only for a floor-plan picture, and no --home is '
                         f'given (--home plan.png)')


def _flags(options: dict) -> str:
    return ', '.join('--' + name.replace('_', '-') for name in options)


def load_run_home(name_or_path: str, args: argparse.Namespace, knowledge_base: KnowledgeBase,
                  folder: pathlib.Path) -> RunHome:
    """
    Load the home of a run; a floor-plan picture's grid is written to ``folder/home.yaml``.

    :raises ValueError: for a home that cannot be loaded, a bad scale option, or a scale
        option given with a home that is not a picture.
    """
    given = _scale_options(args)
    home = load_home(name_or_path, knowledge_base, plan_scale=PlanScale(**given))
    if home.metadata.get('format') != 'floor_plan':
        if given:
            raise ValueError(f'{_flags(given)}: only for a floor-plan picture (--home '
                             f'plan.png), and home {name_or_path!r} is not one')
        return RunHome(home, name_or_path)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / 'home.yaml'
    save_home(home, path, knowledge_base=knowledge_base)
    width, height = home.metadata['image_size']
    note = (f'floor plan {name_or_path} ({width} x {height} px): '
            f'{home.metadata["pixels_per_metre"]:.3g} px/m ({home.metadata["scale"]}), '
            f'{home.resolution:g} m per cell; no ground truth; grid with its sampled objects '
            f'written to {path}')
    return RunHome(home, str(path), note)
