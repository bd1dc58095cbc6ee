"""
ROS 2 message schemas as MCAP files and Foxglove carry them, read from the ament index.

A schema is named ``pkg/msg/Type``, encoded ``ros2msg``, and holds the full definition the
way rosbag2 (Jazzy) writes it: the type's ``.msg`` text, then for each nested type (depth
first, each once, sorted by name within a file) a line of 80 ``=``, a line ``MSG: pkg/Type``
and its text, read from ``share/<pkg>/msg/`` of the first prefix of ``AMENT_PREFIX_PATH``
that registers the package. A type with no ``.msg`` file falls back to its ``.idl`` files
(``ros2idl``). ``esni record`` writes these into MCAP files; the Foxglove bridge of
``esni_web`` advertises them to live clients.
"""

import os
import re
from typing import Iterable, Optional

SCHEMA_ENCODING = 'ros2msg'
IDL_SCHEMA_ENCODING = 'ros2idl'
DEFINITION_SEPARATOR = '=' * 80
_PACKAGES_INDEX = os.path.join('share', 'ament_index', 'resource_index', 'packages')

# "foo_msgs/Bar" or "foo_msgs/msg/Bar", as rosbag2's message definition cache accepts them.
_TYPE_NAME = re.compile(r'^([a-zA-Z][a-zA-Z0-9_]*)/((?:msg|srv)/)?([a-zA-Z][a-zA-Z0-9_]*)$')
# The field type at the start of a .msg line ("esni_interfaces/Cell" in "Cell[] free_cells").
_MSG_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_IDL_INCLUDE = re.compile(r'(?:^|\n)#include\s+(?:"|<)([a-zA-Z0-9_/]+)\.idl(?:"|>)')
_PRIMITIVES = frozenset(('bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8',
                         'int16', 'uint16', 'int32', 'uint32', 'int64', 'uint64', 'string',
                         'wstring'))


class DefinitionNotFoundError(LookupError):
    """No interface file for a type in the ament index."""


def ament_prefixes() -> list[str]:
    """Return the ``AMENT_PREFIX_PATH`` entries in order (empty entries dropped)."""
    return [entry for entry in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)
            if entry]


def type_name(msg_type: type) -> str:
    """
    Return the ``pkg/msg/Type`` name of a generated ROS 2 message class.

    ``nav_msgs.msg.OccupancyGrid`` (module ``nav_msgs.msg._occupancy_grid``) gives
    ``nav_msgs/msg/OccupancyGrid``.

    :raises ValueError: if the class is not from a ``pkg.msg`` module.
    """
    parts = getattr(msg_type, '__module__', '').split('.')
    if len(parts) < 2 or parts[1] != 'msg':
        raise ValueError(f'{msg_type!r} is not a generated message class (pkg.msg.Type)')
    return f'{parts[0]}/msg/{msg_type.__name__}'


def package_share(package: str, prefixes: Optional[Iterable[str]] = None) -> str:
    """
    Return the share directory of a package registered in the ament index.

    :param prefixes: install prefixes to search in order; ``AMENT_PREFIX_PATH`` by default.
    :raises DefinitionNotFoundError: if no prefix registers the package.
    """
    prefixes = ament_prefixes() if prefixes is None else list(prefixes)
    for prefix in prefixes:
        if os.path.isfile(os.path.join(prefix, _PACKAGES_INDEX, package)):
            return os.path.join(prefix, 'share', package)
    raise DefinitionNotFoundError(f'package {package!r} is not in the ament index '
                                  f'(AMENT_PREFIX_PATH: {os.pathsep.join(prefixes)})')


def _read_interface(name: str, extension: str, prefixes) -> tuple[str, str]:
    """Return ``(text, package)`` of a type's interface file."""
    match = _TYPE_NAME.match(name)
    if not match:
        raise ValueError(f'type name {name!r} is not pkg/Type or pkg/msg/Type')
    package, namespace, base = match.group(1), (match.group(2) or 'msg/')[:-1], match.group(3)
    path = os.path.join(package_share(package, prefixes), namespace, base + extension)
    try:
        with open(path, encoding='utf-8') as handle:
            return handle.read(), package
    except OSError:
        raise DefinitionNotFoundError(f'no {extension} file for {name}: {path}') from None


def _dependencies(text: str, package: str, idl: bool) -> list[str]:
    """Return the sorted nested type names a definition refers to."""
    if idl:
        return sorted(set(_IDL_INCLUDE.findall(text)))
    found = set()
    for field_type in _MSG_FIELD_TYPE.findall(text):
        if field_type in _PRIMITIVES:
            continue
        found.add(field_type if '/' in field_type else f'{package}/{field_type}')
    return sorted(found)


def message_definition(name: str,
                       prefixes: Optional[Iterable[str]] = None) -> tuple[str, str]:
    """
    Return ``(schema encoding, full definition)`` of a message type, as rosbag2 writes it.

    The definition is the type's ``.msg`` text followed, for each nested type not yet
    written, by a separator line of 80 ``=``, ``MSG: pkg/Type`` and that type's text
    (depth first). Where no ``.msg`` exists, the ``.idl`` files are used (``ros2idl``).

    :param name: ``pkg/msg/Type`` (or ``pkg/Type``).
    :param prefixes: install prefixes to search in order; ``AMENT_PREFIX_PATH`` by default.
    :raises DefinitionNotFoundError: if an interface file is missing.
    :raises ValueError: if the name is not ``pkg/msg/Type`` or ``pkg/Type``.
    """
    prefixes = ament_prefixes() if prefixes is None else list(prefixes)

    def expand(current: str, extension: str, seen: set, depth: int) -> str:
        if depth <= 0:
            raise DefinitionNotFoundError(f'definition of {name} nests too deep')
        text, package = _read_interface(current, extension, prefixes)
        parts = [text]
        for dependency in _dependencies(text, package, extension == '.idl'):
            if dependency not in seen:
                seen.add(dependency)
                label = 'IDL' if extension == '.idl' else 'MSG'
                parts.append(f'\n{DEFINITION_SEPARATOR}\n{label}: {dependency}\n')
                parts.append(expand(dependency, extension, seen, depth - 1))
        return ''.join(parts)

    try:
        return SCHEMA_ENCODING, expand(name, '.msg', set(), 50)
    except DefinitionNotFoundError:
        idl_name = name if '/msg/' in name else name.replace('/', '/msg/', 1)
        text = expand(idl_name, '.idl', set(), 50)
        return IDL_SCHEMA_ENCODING, f'{DEFINITION_SEPARATOR}\nIDL: {idl_name}\n{text}'
