"""
Logic of ``ros2 interface list|show|package|packages``: the ament index and interface files.

Mirrors ros2cli's (Jazzy) ``ros2interface/api/__init__.py`` and ``ros2interface/verb/list.py``,
``show.py``, ``package.py`` and ``packages.py``, with the rosidl_runtime_py functions they call
(``get_interfaces``, ``get_interface_path``), which are not published as wheels:

- the interfaces of a package are the lines of its ``rosidl_interfaces`` resource in the ament
  index (``<prefix>/share/ament_index/resource_index/rosidl_interfaces/<pkg>``, the first prefix
  of AMENT_PREFIX_PATH that has it, the wheels' ``.venv`` included), extensions dropped, sorted;
- ``show`` reads ``<share>/<pkg>/<msg|srv|action>/<Type>.<msg|srv|action>`` and prints it as
  it is (comments, blank lines); every field of a message type is followed by that type's
  definition, one tab deeper, without comments or blank lines unless ``--all-comments``
  (``--no-comments`` drops them at the top level too). Lines are classified by rosidl_adapter's
  parser, as ros2interface does.
- Fallback: when a package has no file for the interface installed but its Python class
  imports, the definition is made from the class's fields (``type name`` a line, ``---``
  between the parts of a service or action; no comments, constants or defaults) and
  ``FALLBACK_NOTE`` says so on stderr. ros2interface would fail with ``Could not find the
  interface``.
"""

import importlib
import os
import re
from typing import Callable, Iterable, Iterator, Optional

from ament_index_python import get_package_share_directory, get_resource, get_resources
from rosidl_adapter.parser import ACTION_REQUEST_RESPONSE_SEPARATOR, parse_message_string
from rosidl_adapter.parser import SERVICE_REQUEST_RESPONSE_SEPARATOR

INTERFACES_RESOURCE = 'rosidl_interfaces'
KINDS = ('msg', 'srv', 'action')
SECTION_TITLES = {'msg': 'Messages:', 'srv': 'Services:', 'action': 'Actions:'}
FALLBACK_NOTE = ("No interface file of '{identifier}' is installed: its definition below is "
                 'made from the Python class (no comments, constants or default values)')
# The parts of a service (request, response) and an action (goal, result, feedback).
PARTS = {'msg': (None,), 'srv': ('Request', 'Response'), 'action': ('Goal', 'Result', 'Feedback')}


# --- list, package, packages ----------------------------------------------------------------

def get_interface_packages() -> dict[str, str]:
    """Return the packages that have interfaces, each with its prefix (first one wins)."""
    return get_resources(INTERFACES_RESOURCE)


def get_interfaces(package_names: Iterable[str] = ()) -> dict[str, list[str]]:
    """
    Return ``{package: ['msg/Name', 'srv/Name', ...]}`` (sorted) for the packages named.

    :param package_names: all packages with interfaces when empty.
    :raises LookupError: ``Unknown package 'NAME'`` for a package without interfaces.
    """
    known = get_interface_packages()
    interfaces = {}
    for package_name in list(package_names) or sorted(known):
        if package_name not in known:
            raise LookupError(f"Unknown package '{package_name}'")
        content, _ = get_resource(INTERFACES_RESOURCE, package_name)
        interfaces[package_name] = sorted({
            line.rsplit('.', 1)[0] for line in content.splitlines()
            if line.split('/', 1)[0] in KINDS and '/' in line})
    return interfaces


def of_kind(interfaces: dict[str, list[str]], kind: str) -> dict[str, list[str]]:
    """Return the interfaces of one kind (``msg``, ``srv``, ``action``), by package."""
    filtered = {package: [name for name in names if name.startswith(kind + '/')]
                for package, names in interfaces.items()}
    return {package: names for package, names in filtered.items() if names}


def _chosen_kinds(only_msgs: bool, only_srvs: bool, only_actions: bool) -> tuple[str, ...]:
    chosen = tuple(kind for kind, only in zip(KINDS, (only_msgs, only_srvs, only_actions))
                   if only)
    return chosen or KINDS


def list_lines(interfaces: dict[str, list[str]], only_msgs: bool = False,
               only_srvs: bool = False, only_actions: bool = False) -> list[str]:
    """
    Return ``ros2 interface list``'s lines: ``Messages:``, ``Services:``, ``Actions:``.

    Each section lists ``pkg/kind/Name`` sorted, four spaces in; ``-m``, ``-s``, ``-a`` keep
    the sections they name.
    """
    lines = []
    for kind in _chosen_kinds(only_msgs, only_srvs, only_actions):
        lines.append(SECTION_TITLES[kind])
        selected = of_kind(interfaces, kind)
        lines += [f'    {package}/{name}' for package in sorted(selected)
                  for name in sorted(selected[package])]
    return lines


def package_lines(interfaces: dict[str, list[str]], only_msgs: bool = False,
                  only_srvs: bool = False, only_actions: bool = False) -> list[str]:
    """Return ``ros2 interface package``'s lines: ``pkg/kind/Name`` of the kinds chosen."""
    kinds = _chosen_kinds(only_msgs, only_srvs, only_actions)
    return [f'{package}/{name}' for package in sorted(interfaces)
            for name in interfaces[package] if name.split('/', 1)[0] in kinds]


def packages_lines(interfaces: dict[str, list[str]], only_msgs: bool = False,
                   only_srvs: bool = False, only_actions: bool = False) -> list[str]:
    """Return ``ros2 interface packages``'s lines: the packages with interfaces of those kinds."""
    kinds = _chosen_kinds(only_msgs, only_srvs, only_actions)
    return sorted(package for package, names in interfaces.items()
                  if any(name.split('/', 1)[0] in kinds for name in names))


# --- show -----------------------------------------------------------------------------------

def get_interface_path(identifier: str) -> str:
    """
    Return the file of ``pkg/kind/Name`` (rosidl_runtime_py's ``get_interface_path``).

    Without an extension in Name, the kind is the extension (``msg/Pose`` → ``msg/Pose.msg``).

    :raises ValueError: for a name of fewer than three parts or with an empty part.
    :raises LookupError: for an unknown package or a missing file.
    """
    parts = identifier.rsplit('/', 2)
    if len(parts) < 3:
        raise ValueError(f"Invalid name '{identifier}'. Expected at least three parts "
                         "separated by '/'")
    if not all(parts):
        raise ValueError(f"Invalid name '{identifier}'. Must not contain empty parts")
    path = os.path.join(get_package_share_directory(parts[0]), parts[1], parts[2])
    if '.' not in parts[2]:
        path += f'.{parts[1]}'
    if not os.path.exists(path):
        raise LookupError(f"Could not find the interface '{path}'")
    return path


_SEQUENCE = re.compile(r'sequence<(?P<type>[^,>]+)(, (?P<bound>\d+))?>')
_BASE = re.compile(r'[^\[<]+')
# The IDL names Python classes give for .msg primitive types.
_MSG_PRIMITIVES = {'boolean': 'bool', 'octet': 'byte', 'float': 'float32', 'double': 'float64'}


def msg_field_type(python_type: str) -> str:
    """
    Return a field type in .msg syntax from the one Python classes give.

    ``sequence<T>`` → ``T[]``, ``sequence<T, N>`` → ``T[<=N]``, IDL primitive names to .msg
    ones (``boolean`` → ``bool``, ``double`` → ``float64``...); ``T[N]``, ``string<=N``,
    ``pkg/Type`` stay as they are.
    """
    match = _SEQUENCE.fullmatch(python_type)
    suffix = ''
    if match is not None:
        python_type = match.group('type')
        suffix = f"[<={match.group('bound')}]" if match.group('bound') else '[]'
    base = _BASE.match(python_type).group()
    return _MSG_PRIMITIVES.get(base, base) + python_type[len(base):] + suffix


def class_definition(interface: type, kind: str) -> str:
    """
    Return a definition made from an interface's Python class (fields only, see FALLBACK_NOTE).

    :param kind: ``msg``, ``srv`` or ``action``.
    """
    blocks = []
    for part in PARTS[kind]:
        msg_class = interface if part is None else getattr(interface, part)
        blocks.append(''.join(f'{msg_field_type(field_type)} {name}\n' for name, field_type
                              in msg_class.get_fields_and_field_types().items()))
    return '---\n'.join(blocks)


def interface_text(identifier: str, note: Optional[Callable[[str], None]] = None) -> str:
    """
    Return the definition of ``pkg/kind/Name``: the installed file's text, else the fallback.

    :param note: called with ``FALLBACK_NOTE`` when the definition comes from the Python class.
    :raises ValueError, LookupError: see ``get_interface_path``, when there is no file and
        the class does not import either.
    """
    try:
        with open(get_interface_path(identifier)) as handle:
            return handle.read()
    except LookupError as error:
        package, kind, name = identifier.split('/')
        try:
            interface = getattr(importlib.import_module(f'{package}.{kind}'), name)
        except (ImportError, AttributeError):
            raise error from None
        if note is not None:
            note(FALLBACK_NOTE.format(identifier=identifier))
        return class_definition(interface, kind)


class InterfaceTextLine:
    """One line of an interface file, classified by rosidl_adapter (ros2interface's class)."""

    def __init__(self, pkg_name: str, msg_name: str, line_text: str):
        self._spec = None
        if line_text not in (SERVICE_REQUEST_RESPONSE_SEPARATOR,
                             ACTION_REQUEST_RESPONSE_SEPARATOR):
            self._spec = parse_message_string(pkg_name=pkg_name, msg_name=msg_name,
                                              message_string=line_text)
            if len(self._spec.fields) > 1:
                raise ValueError("'line_text' must be only one line")
        self.text = line_text

    @property
    def _field(self):
        return self._spec.fields[0] if self._spec is not None and self._spec.fields else None

    def is_comment(self) -> bool:
        """Return whether the line is a comment of its own."""
        return bool(self._spec and self._spec.annotations['comment'])

    def trailing_comment(self) -> Optional[str]:
        """Return the comment after a field, if any (as the parser stripped it)."""
        field = self._field
        return field.annotations['comment'][0] if field and field.annotations['comment'] \
            else None

    @property
    def nested_type(self) -> Optional[str]:
        """Return ``pkg/msg/Type`` for a field of a message type, else None."""
        field = self._field
        if field is None or '/' not in str(field.type):
            return None
        type_text = str(field.type)
        if field.type.is_array:
            type_text = type_text[:type_text.find('[')]
        return type_text.replace('/', '/msg/')


def _shown(line: InterfaceTextLine, show_comments: bool) -> Optional[str]:
    # ros2interface's _print_interface_line; None: the line is left out.
    text = line.text
    if not show_comments:
        if not text or line.is_comment():
            return None
        comment = line.trailing_comment()
        if comment is not None:
            text = text[:text.find(comment) - 1].strip()
    return text


def show_lines(identifier: str, show_comments: bool = True, show_nested_comments: bool = False,
               indent: int = 0, read: Callable[[str], str] = interface_text) -> Iterator[str]:
    """
    Yield ``ros2 interface show``'s lines for ``pkg/kind/Name``, nested types expanded.

    A field of a message type is followed by that type's lines, one tab deeper, with
    ``show_nested_comments`` for comments and blank lines. Lines come as they are read, so
    that a verb prints what it has before a nested lookup fails (as ros2interface does).

    :param show_comments: keep comments and blank lines at this level (not ``--no-comments``).
    :param show_nested_comments: keep them in nested types too (``--all-comments``).
    :param read: ``identifier -> definition text`` (``interface_text`` by default).
    :raises ValueError: ``Invalid name ...`` unless the name has three parts.
    :raises LookupError: when a definition cannot be found (see ``interface_text``).
    """
    parts = identifier.split('/')
    if len(parts) != 3:
        raise ValueError(f"Invalid name '{identifier}'. Expected three parts separated by '/'")
    for raw in read(identifier).splitlines():
        line = InterfaceTextLine(parts[0], parts[2], raw.rstrip())
        text = _shown(line, show_comments)
        if text is not None:
            yield indent * '\t' + text if text else ''
        if line.nested_type:
            yield from show_lines(line.nested_type, show_nested_comments, show_nested_comments,
                                  indent + 1, read)
