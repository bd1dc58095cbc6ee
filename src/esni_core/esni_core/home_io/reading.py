"""
Reading home files: names and paths, text, YAML, images and the shipped knowledge base.

All three loaders read through these functions, so a missing file, undecodable bytes, bad
YAML or a broken image get the same message whichever format was being read.
"""

import functools
import pathlib
from typing import Union

from esni_core import image_io
from esni_core.home_io.errors import HomeFormatError
from esni_core.homes import (builtin_home_path, builtin_homes_dir, HOME_SETS, SHIPPED_HOMES,
                             shipped_homes_text)
from esni_core.knowledge import KnowledgeBase, load_knowledge_base
import yaml

PathLike = Union[str, pathlib.Path]
_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)  # libyaml when available: ~10x faster


def key_lines(text: str) -> dict:
    """Map top-level keys (and ``esni.`` keys, list items) to their 1-based file lines."""
    try:
        root = yaml.compose(text, Loader=_LOADER)
    except yaml.YAMLError:
        return {}
    lines: dict = {}

    def visit(node, prefix):
        if not isinstance(node, yaml.MappingNode):
            return
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                continue
            key = prefix + str(key_node.value)
            lines[key] = key_node.start_mark.line + 1
            if isinstance(value_node, yaml.ScalarNode) and value_node.style == '|':
                lines[(key, 'block')] = value_node.start_mark.line + 1
            if isinstance(value_node, yaml.SequenceNode):
                for i, item in enumerate(value_node.value):
                    lines[(key, i)] = item.start_mark.line + 1
            if key == 'esni':
                visit(value_node, 'esni.')

    visit(root, '')
    return lines


@functools.lru_cache(maxsize=1)
def shipped_knowledge_base() -> KnowledgeBase:
    """Return the shipped knowledge base, parsed once (callers do not modify it)."""
    return load_knowledge_base()


def resolve(name_or_path: PathLike) -> pathlib.Path:
    """Return the file of a shipped home name or an existing path; raise for neither."""
    if isinstance(name_or_path, str) and name_or_path in SHIPPED_HOMES:
        return builtin_home_path(name_or_path)
    path = pathlib.Path(name_or_path)
    if not path.exists():
        # A set name here is a common slip (--home real for --homes real): say what it is.
        what = 'a set of homes, not a home' if str(name_or_path) in HOME_SETS else \
            'no such file, and not a built-in home'
        raise HomeFormatError(str(name_or_path), f'{what} ({shipped_homes_text()})')
    return path


def source_name(path: pathlib.Path) -> str:
    """Return how messages name ``path``: a shipped home relative to its folder, others in full."""
    try:
        return str(path.resolve().relative_to(builtin_homes_dir().resolve()))
    except (OSError, ValueError):
        return str(path)


def read_text(path: pathlib.Path) -> str:
    """Return the text of ``path``; an unreadable or undecodable file is a format error."""
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, 'strerror', None) or str(error)
        raise HomeFormatError(source_name(path), f'cannot read: {reason}') from None


def parse_yaml(text: str, source: str):
    """Return the YAML data of ``text``; bad YAML is a format error with line and column."""
    try:
        return yaml.load(text, Loader=_LOADER)  # noqa: S506 (a safe loader)
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f'line {mark.line + 1}, column {mark.column + 1}: ' if mark else ''
        problem = getattr(error, 'problem', None) or str(error)
        raise HomeFormatError(source, f'{where}not valid YAML: {problem}') from None


def read_image(path: pathlib.Path, err, key, rgba=False, palette=False):
    """Read the image ``path`` through ``image_io``; a missing image is reported at ``key``."""
    try:
        return image_io.read_image(path, rgba=rgba, palette=palette)
    except FileNotFoundError:
        err.fail(key, f'image {str(path)!r} not found')
    except image_io.ImageFormatError as error:
        raise HomeFormatError(str(path), str(error)) from None
