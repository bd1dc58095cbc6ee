"""
Home files: load, save and describe homes in ESNI's formats.

Three formats are read (see the package README for the full description):

- **ASCII YAML**: ``name``, ``resolution``, ``origin``, ``legend``, a ``layout`` block of
  ``#`` (wall), ``.`` (free, no ground-truth section) and section letters, ``spawn`` and
  ``objects`` (a list of ``{name, cell}`` or the word ``sampled``).
- **map_server pair**: a map_server YAML (``image``, ``resolution``, ``origin``, ``negate``,
  ``occupied_thresh``, ``free_thresh``) with ESNI extras under ``esni:``, plus the image.
- **floor-plan image** (PNG, PGM, …): white = walkable, cut into cells of a known size
  (``PlanScale``: pixels per metre, or measured from its doors).

Every loading error is a ``HomeFormatError`` (a ``ValueError``) whose message names the
file, the line/column, key or pixel, the bad value and what is accepted.

One module per format (``ascii_format``, ``map_server_format``, ``image_format``), so each
can be read and changed alone; ``dispatch`` decides which format a file is, ``cache`` and
``describe`` work on loaded homes, and ``errors``, ``reading`` and ``fields`` hold what the
formats share. Import from ``esni_core.home_io``: the names below are the public API.
"""

from esni_core.home_io.ascii_format import ascii_home_text, layout_lines, parse_ascii_home
from esni_core.home_io.cache import load_home_cached
from esni_core.home_io.describe import describe_home, section_adjacency
from esni_core.home_io.dispatch import load_home, save_home
from esni_core.home_io.errors import HomeFormatError
from esni_core.home_io.image_format import load_floor_plan, PlanScale
from esni_core.home_io.map_server_format import load_map_server_home

__all__ = [
    'ascii_home_text', 'describe_home', 'HomeFormatError', 'layout_lines', 'load_floor_plan',
    'load_home', 'load_home_cached', 'load_map_server_home', 'parse_ascii_home', 'PlanScale',
    'save_home', 'section_adjacency',
]
