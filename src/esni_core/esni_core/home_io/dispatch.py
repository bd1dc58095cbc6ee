"""
``load_home`` and ``save_home``: which format a file is, decided in one place.

``load_home`` goes by content (an image suffix, a ``layout`` key or an ``image`` key),
``save_home`` by its ``format`` argument; each format module then knows only its own format.
"""

import pathlib
from typing import Optional

from esni_core.home import Home
from esni_core.home_io.ascii_format import ascii_home_text, parse_ascii_home
from esni_core.home_io.errors import HomeFormatError
from esni_core.home_io.image_format import IMAGE_SUFFIXES, load_floor_plan, PlanScale
from esni_core.home_io.map_server_format import load_map_server_home, save_map_server
from esni_core.home_io.reading import (parse_yaml, PathLike, read_text, resolve,
                                       shipped_knowledge_base, source_name)
from esni_core.knowledge import KnowledgeBase

OBJECT_MODES = ('home', 'sampled', 'none')


def load_home(name_or_path: PathLike, knowledge_base: Optional[KnowledgeBase] = None,
              seed: int = 0, objects: str = 'home', *,
              plan_scale: PlanScale = PlanScale()) -> Home:
    """
    Load a built-in home by name, or a home file of any supported format.

    The format is chosen by content: a YAML file with ``layout`` is an ASCII home, one with
    ``image`` a map_server pair; an image file is a floor plan cut into cells by ``plan_scale``.

    :param name_or_path: a built-in name (``paper``, ``flat``, ``house``) or a file path.
    :param knowledge_base: the knowledge base objects are checked against (the shipped one
        if None).
    :param seed: seed for sampled objects.
    :param objects: ``home`` (the file's objects; sampled if the file says ``sampled``),
        ``sampled`` (replace them by ``placement.sample_objects(home, kb, seed)``) or
        ``none`` (no objects).
    :param plan_scale: the cell size and the picture's scale (or its door width) for a
        floor-plan image (see ``image_format.PlanScale``).
    :raises HomeFormatError: naming the file, the place and the bad value.
    """
    knowledge_base = knowledge_base or shipped_knowledge_base()
    if objects not in OBJECT_MODES:
        raise ValueError(f'objects={objects!r}: expected one of {", ".join(OBJECT_MODES)}')
    path = resolve(name_or_path)
    if path.suffix.lower() in IMAGE_SUFFIXES:
        home = load_floor_plan(path, knowledge_base, seed, scale=plan_scale)
        if objects == 'none':
            home.objects = []
        return home
    source = source_name(path)
    text = read_text(path)
    data = parse_yaml(text, source)
    if isinstance(data, dict) and 'image' in data and 'layout' not in data:
        return load_map_server_home(path, knowledge_base, seed, objects)
    if isinstance(data, dict) and 'layout' not in data:
        raise HomeFormatError(source, 'not a home file: expected an ASCII home (a `layout` '
                              'key) or a map_server YAML (an `image` key)')
    return parse_ascii_home(text, knowledge_base, seed, objects, source=source,
                            default_name=path.stem)


def save_home(home: Home, path: PathLike, format: str = 'ascii',  # noqa: A002
              knowledge_base: Optional[KnowledgeBase] = None) -> list[pathlib.Path]:
    """
    Write ``home`` to ``path`` as an ASCII YAML home or a map_server pair.

    ``format='map_server'`` writes ``path`` (YAML), ``<stem>.pgm`` and, if the home has
    ground-truth sections, ``<stem>_sections.pgm`` beside it. Loading the result gives back
    an equal home (walls, sections, objects, spawn, resolution, origin, name).

    :param knowledge_base: gives the section letters when the home has no ``legend`` in its
        metadata (the shipped knowledge base if None).
    :returns: the files written.
    :raises ValueError: for an unknown format or a section without a letter.
    """
    path = pathlib.Path(path)
    if format == 'ascii':
        path.write_text(ascii_home_text(home, knowledge_base))
        return [path]
    if format == 'map_server':
        return save_map_server(home, path)
    raise ValueError(f'unknown home format {format!r} (accepted: ascii, map_server)')
